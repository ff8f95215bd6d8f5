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
    stats.specular_fragments += o.stats.specular_fragments;
    stats.predicate_calls += o.stats.predicate_calls;
    stats.filter_failures += o.stats.filter_failures;
  }
};

// Four children of a triangular beam, through the midpoints of its corners.
// They keep the beam's id: quartering is how the split bounds its work, not a
// new generation of light.
// The midpoint of a shared side is computed the same way by both beams that
// share it (addition is commutative in IEEE arithmetic), so the children of
// neighbouring beams still share their sides bit for bit.
std::vector<Beam> quarter(const Beam& beam) {
  const Vec3 &a = beam.corners[0], &b = beam.corners[1], &c = beam.corners[2];
  const Vec3 ab = (a + b) * 0.5, bc = (b + c) * 0.5, ca = (c + a) * 0.5;
  const std::vector<Vec3> sets[4] = {{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}};
  std::vector<Beam> children;
  for (int i = 0; i < 4; ++i) {
    Beam child = beam;
    child.corners = sets[i];
    child.subdivision = beam.subdivision + 1;
    children.push_back(std::move(child));
  }
  return children;
}

class LightPass {
 public:
  LightPass(const Scene& scene, const TraceOptions& options) : scene_(scene), options_(options) {}

  BeamResult process(const Beam& beam, double total_flux) {
    const PredicateStats before = predicate_stats();
    BeamResult out;
    std::vector<int> candidates;
    beam_candidates(scene_.triangles, scene_.bvh, beam, candidates);
    const bool quarterable = beam.sides() == 3 && beam.subdivision < options_.max_subdivision;
    if (quarterable && int(candidates.size()) > options_.max_candidates) {
      const PredicateStats after = predicate_stats();
      const std::vector<Beam> children = quarter(beam);
      BeamResult parts[4];
      tbb::parallel_for(0, 4, [&](int i) { parts[i] = process(children[i], total_flux); });
      out.stats.subdivided = 1;
      out.stats.predicate_calls = after.calls - before.calls;
      out.stats.filter_failures = after.filter_failures - before.filter_failures;
      for (BeamResult& p : parts) out.append(std::move(p));
      return out;
    }
    split_and_book(beam, candidates, out, total_flux);
    const PredicateStats after = predicate_stats();
    out.stats.predicate_calls = after.calls - before.calls;
    out.stats.filter_failures = after.filter_failures - before.filter_failures;
    return out;
  }

 private:
  void split_and_book(const Beam& beam, const std::vector<int>& candidates, BeamResult& out,
                      double total_flux) {
    const Light& light = scene_.lights[beam.light];
    SplitResult split = split_beam(scene_.triangles, candidates, beam);
    out.stats.beams = 1;
    out.stats.candidates = split.candidates;
    out.stats.fragments = split.fragments.size();
    out.stats.escaped_pieces = split.escaped.size();
    double beam_flux = 0.0;
    for (const ConvexPolygon& piece : split.escaped) {
      const Spectrum f = beam.intensity * falloff_solid_angle(light, piece, beam.apex);
      out.ledger.escaped += f;
      beam_flux += sum(f);
    }
    // Fragments of one triangle in one beam form one footprint.
    std::size_t current = out.footprints.size();  // index: push_back moves the vector
    for (Fragment& frag : split.fragments) {
      const Spectrum flux = beam.intensity * falloff_solid_angle(light, frag.polygon, beam.apex);
      beam_flux += sum(flux);
      const Triangle& tri = scene_.triangles[frag.triangle];
      const Material& mat = scene_.materials[tri.material];
      if (mat.kind != MaterialKind::Diffuse) {
        ++out.stats.specular_fragments;
        out.ledger.absorbed += flux;
        continue;
      }
      if (!frag.front && !mat.double_sided) {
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
        current = out.footprints.size();
        out.footprints.push_back(std::move(f));
      }
      out.footprints[current].bounds.extend(frag.polygon.bounds());
      out.footprints[current].pieces.push_back(std::move(frag.polygon));
    }
    if (options_.progress && total_flux > 0.0) {
      const double done = done_.fetch_add(beam_flux) + beam_flux;
      options_.progress(done / total_flux);
    }
  }

  const Scene& scene_;
  const TraceOptions& options_;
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
  double total_flux = 0.0;
  for (std::size_t l = 0; l < scene.lights.size(); ++l) {
    const Light& light = scene.lights[l];
    LedgerEntry entry;
    entry.light = light.name.empty() ? "light " + std::to_string(l) : light.name;
    if (light.kind == LightKind::Directional) {
      out.stats.warnings.push_back("light '" + entry.light +
                                   "': directional lights are not traced yet; it is left out");
    } else {
      entry.emitted = light.flux();
      total_flux += sum(entry.emitted);
      for (Beam& b : primary_beams(light, int(l))) beams.push_back(std::move(b));
    }
    out.ledger.lights.push_back(entry);
  }
  for (std::size_t i = 0; i < beams.size(); ++i) beams[i].id = std::int64_t(i);

  LightPass pass(scene, options);
  std::vector<BeamResult> results(beams.size());
  tbb::parallel_for(std::size_t(0), beams.size(),
                    [&](std::size_t i) { results[i] = pass.process(beams[i], total_flux); });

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
