// The light pass loop. Each primary beam is processed depth first: a beam with
// too many candidates is quartered and its children processed in turn (in
// parallel where TBB has idle threads), otherwise it is split and its fragments
// booked. Results are combined in tree order, so the output does not depend on
// the number of threads, and nothing but the output grows with the tree.
#include "frustra/tracer.h"

#include "frustra/lights.h"
#include "frustra/splitter.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <mutex>

namespace frustra {
namespace {

struct BeamResult {
  std::vector<Footprint> footprints;
  LedgerEntry ledger;
  TraceStats stats;

  void append(BeamResult&& o) {
    for (Footprint& f : o.footprints) footprints.push_back(std::move(f));
    ledger += o.ledger;
    stats.beams += o.stats.beams;
    stats.subdivided += o.stats.subdivided;
    stats.candidates += o.stats.candidates;
    stats.fragments += o.stats.fragments;
    stats.escaped_pieces += o.stats.escaped_pieces;
    stats.reflected += o.stats.reflected;
    stats.culled += o.stats.culled;
    stats.truncated += o.stats.truncated;
    stats.max_generation = std::max(stats.max_generation, o.stats.max_generation);
    stats.specular_fragments += o.stats.specular_fragments;
    stats.predicate_calls += o.stats.predicate_calls;
    stats.filter_failures += o.stats.filter_failures;
  }
};

// Four children of a triangular beam, through the midpoints of its corners.
// They keep the beam's id: quartering is how the split bounds its work, not a
// new generation of light. The midpoint of a shared side is computed the same
// way by both beams that share it (addition is commutative in IEEE
// arithmetic), so the children of neighbouring beams still share their sides
// bit for bit. A polygonal beam (a reflection through a fragment) is first cut
// into a fan of triangles.
std::vector<Beam> subdivide(const Beam& beam) {
  std::vector<Beam> children;
  auto child = [&](std::vector<Vec3> corners) {
    Beam c = beam;
    c.corners = std::move(corners);
    c.subdivision = beam.subdivision + 1;
    children.push_back(std::move(c));
  };
  if (beam.sides() > 3) {
    for (std::size_t i = 1; i + 1 < beam.sides(); ++i)
      child({beam.corners[0], beam.corners[i], beam.corners[i + 1]});
    return children;
  }
  const Vec3 &a = beam.corners[0], &b = beam.corners[1], &c = beam.corners[2];
  const Vec3 ab = (a + b) * 0.5, bc = (b + c) * 0.5, ca = (c + a) * 0.5;
  child({a, ab, ca});
  child({ab, b, bc});
  child({ca, bc, c});
  child({ab, bc, ca});
  return children;
}

// Mirror image of p in the plane through `o` with normal n.
Vec3 reflect_point(const Vec3& p, const Vec3& o, const Vec3& n) {
  return p - n * (2.0 * glm::dot(p - o, n) / glm::dot(n, n));
}
Vec3 reflect_direction(const Vec3& d, const Vec3& n) {
  return d - n * (2.0 * glm::dot(d, n) / glm::dot(n, n));
}

class LightPass {
 public:
  LightPass(const Scene& scene, const TraceOptions& options, std::vector<double> light_flux)
      : scene_(scene), options_(options), light_flux_(std::move(light_flux)) {
    for (double f : light_flux_) total_flux_ += f;
  }

  BeamResult process(const Beam& beam) {
    const PredicateStats before = predicate_stats();
    BeamResult out;
    std::vector<int> candidates;
    beam_candidates(scene_.triangles, scene_.bvh, beam, candidates);
    if (int(candidates.size()) > options_.max_candidates && beam.subdivision < options_.max_subdivision) {
      count_predicates(before, out);
      const std::vector<Beam> children = subdivide(beam);
      std::vector<BeamResult> parts(children.size());
      tbb::parallel_for(std::size_t(0), children.size(), [&](std::size_t i) { parts[i] = process(children[i]); });
      out.stats.subdivided = 1;
      for (BeamResult& p : parts) out.append(std::move(p));
      return out;
    }
    std::vector<Beam> reflected;
    split_and_book(beam, candidates, out, reflected);
    count_predicates(before, out);
    if (!reflected.empty()) {
      std::vector<BeamResult> parts(reflected.size());
      tbb::parallel_for(std::size_t(0), reflected.size(), [&](std::size_t i) { parts[i] = process(reflected[i]); });
      for (BeamResult& p : parts) out.append(std::move(p));
    }
    return out;
  }

 private:
  static void count_predicates(const PredicateStats& before, BeamResult& out) {
    const PredicateStats& after = predicate_stats();
    out.stats.predicate_calls += after.calls - before.calls;
    out.stats.filter_failures += after.filter_failures - before.filter_failures;
  }

  Spectrum flux_through(const Beam& beam, const ConvexPolygon& poly) const {
    return beam.intensity * falloff_solid_angle(scene_.lights[beam.light], beam.axis, poly, beam.apex);
  }

  // A mirror fragment: the child beam leaves the mirror image of the apex
  // through the fragment, or ends here (culled, truncated) and is booked so.
  // Returns the flux that ended here (what the child carries ends later).
  double reflect(const Beam& beam, const Fragment& frag, const Material& mat, const Spectrum& flux,
               BeamResult& out, std::vector<Beam>& reflected) {
    const Triangle& tri = scene_.triangles[frag.triangle];
    const Spectrum kept = flux * mat.base_color;
    out.ledger.absorbed += flux - kept;
    if (sum(kept) < options_.min_flux * light_flux_[beam.light] || sum(kept) == 0.0) {
      out.ledger.culled += kept;
      ++out.stats.culled;
      return sum(flux);
    }
    if (beam.generation + 1 > options_.max_depth) {
      out.ledger.truncated += kept;
      ++out.stats.truncated;
      return sum(flux);
    }
    const Vec3 n = tri.normal();
    Beam child;
    child.apex = reflect_point(beam.apex, tri.v[0], n);
    // Seen from the image, the fragment's orientation reverses.
    child.corners.assign(frag.polygon.v.rbegin(), frag.polygon.v.rend());
    ConvexPolygon section{child.corners};
    normalise_against(section, child.apex);
    if (section.empty()) {  // degenerate as seen from the image: nothing to carry
      out.ledger.culled += kept;
      ++out.stats.culled;
      return sum(flux);
    }
    child.corners = std::move(section.v);
    // The mirror's plane, facing the side the light came from and leaves to.
    PointPlane near{tri.v[0], tri.v[1], tri.v[2]};
    if (!frag.front) near = near.flipped();
    child.near = near;
    child.light = beam.light;
    child.intensity = beam.intensity * mat.base_color;
    child.axis = reflect_direction(beam.axis, n);
    child.id = beam.id;
    child.parent = beam.id;
    child.generation = beam.generation + 1;
    child.kind = BeamKind::Reflected;
    ++out.stats.reflected;
    out.stats.max_generation = std::max(out.stats.max_generation, child.generation);
    reflected.push_back(std::move(child));
    return sum(flux - kept);
  }

  void split_and_book(const Beam& beam, const std::vector<int>& candidates, BeamResult& out,
                      std::vector<Beam>& reflected) {
    SplitResult split = split_beam(scene_.triangles, candidates, beam);
    out.stats.beams = 1;
    out.stats.candidates = split.candidates;
    out.stats.fragments = split.fragments.size();
    out.stats.escaped_pieces = split.escaped.size();
    double finished = 0.0;  // flux that ends in this beam, for the progress report
    for (const ConvexPolygon& piece : split.escaped) {
      const Spectrum f = flux_through(beam, piece);
      out.ledger.escaped += f;
      finished += sum(f);
    }
    // Fragments of one triangle in one beam form one footprint.
    std::size_t current = out.footprints.size();  // index: push_back moves the vector
    for (Fragment& frag : split.fragments) {
      const Spectrum flux = flux_through(beam, frag.polygon);
      const Triangle& tri = scene_.triangles[frag.triangle];
      const Material& mat = scene_.materials[tri.material];
      if (!frag.front && !mat.double_sided && mat.kind != MaterialKind::Glass) {
        out.ledger.absorbed += flux;  // the back of a one-sided surface
        finished += sum(flux);
        continue;
      }
      if (mat.kind == MaterialKind::Mirror) {
        finished += reflect(beam, frag, mat, flux, out, reflected);
        continue;
      }
      finished += sum(flux);
      if (mat.kind == MaterialKind::Glass) {
        ++out.stats.specular_fragments;
        out.ledger.absorbed += flux;
        continue;
      }
      out.ledger.deposited += flux;
      if (current == out.footprints.size() || out.footprints[current].triangle != frag.triangle ||
          out.footprints[current].front != frag.front) {
        Footprint f;
        f.triangle = frag.triangle;
        f.light = beam.light;
        f.beam = beam.id;
        f.front = frag.front;
        f.apex = beam.apex;
        f.beam_section = beam.base();
        f.intensity = beam.intensity;
        f.axis = beam.axis;
        current = out.footprints.size();
        out.footprints.push_back(std::move(f));
      }
      out.footprints[current].bounds.extend(frag.polygon.bounds());
      out.footprints[current].pieces.push_back(std::move(frag.polygon));
    }
    if (options_.progress && total_flux_ > 0.0) {
      const double done = done_.fetch_add(finished) + finished;
      options_.progress(std::min(1.0, done / total_flux_));
    }
  }

  const Scene& scene_;
  const TraceOptions& options_;
  std::vector<double> light_flux_;
  double total_flux_ = 0.0;
  std::atomic<double> done_{0.0};
};

}  // namespace

LightTransport trace_lights(const Scene& scene, const TraceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::optional<tbb::global_control> threads;
  if (options.threads > 0)
    threads.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(options.threads));

  LightTransport out;
  std::vector<Beam> beams;
  std::vector<double> light_flux;
  for (std::size_t l = 0; l < scene.lights.size(); ++l) {
    const Light& light = scene.lights[l];
    LedgerEntry entry;
    entry.light = light.name.empty() ? "light " + std::to_string(l) : light.name;
    if (light.kind == LightKind::Directional) {
      out.stats.warnings.push_back("light '" + entry.light +
                                   "': directional lights are not traced yet; it is left out");
    } else {
      entry.emitted = light.flux();
      for (Beam& b : primary_beams(light, int(l))) beams.push_back(std::move(b));
    }
    light_flux.push_back(sum(entry.emitted));
    out.ledger.lights.push_back(entry);
  }
  for (std::size_t i = 0; i < beams.size(); ++i) beams[i].id = std::int64_t(i);

  LightPass pass(scene, options, light_flux);
  std::vector<BeamResult> results(beams.size());
  tbb::parallel_for(std::size_t(0), beams.size(),
                    [&](std::size_t i) { results[i] = pass.process(beams[i]); });

  BeamResult all;
  for (std::size_t i = 0; i < beams.size(); ++i) {
    LedgerEntry& entry = out.ledger.lights[beams[i].light];
    const Spectrum emitted = entry.emitted;
    results[i].ledger.light = entry.light;
    entry += results[i].ledger;
    entry.emitted = emitted;  // emitted is the light's own flux, booked once above
    results[i].ledger = {};
    all.append(std::move(results[i]));
  }
  out.footprints = std::move(all.footprints);
  auto warnings = std::move(out.stats.warnings);
  out.stats = all.stats;
  out.stats.warnings = std::move(warnings);
  out.stats.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace frustra
