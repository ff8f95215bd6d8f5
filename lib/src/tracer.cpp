// The light pass loop. Each primary beam is processed depth first: a beam with
// too many candidates is quartered and its children processed in turn (in
// parallel where TBB has idle threads), otherwise it is split and its fragments
// booked. Results are combined in tree order, so the output does not depend on
// the number of threads, and nothing but the output grows with the tree.
#include "frustra/tracer.h"

#include "frustra/lights.h"
#include "frustra/optics.h"
#include "frustra/ray_field.h"
#include "frustra/splitter.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <chrono>
#include <functional>
#include <iterator>
#include <mutex>
#include <stdexcept>

namespace frustra {
namespace {

// Size of a flux for thresholds: spectral bands may carry negative amounts of
// a channel (colours outside the sRGB gamut), so the channels' magnitudes add.
double magnitude(const Spectrum& s) { return std::abs(s.x) + std::abs(s.y) + std::abs(s.z); }

struct BeamResult {
  std::vector<const Footprint*> footprints;  // in the light pass's arenas
  LedgerEntry ledger;
  TraceStats stats;

  // Takes `o`'s footprints and frees its list at once: the results of a tree
  // are combined up it, and must not be held twice on the way.
  void append(BeamResult&& o) {
    if (footprints.empty() && footprints.capacity() < o.footprints.size()) footprints.swap(o.footprints);
    else footprints.insert(footprints.end(), std::make_move_iterator(o.footprints.begin()),
                           std::make_move_iterator(o.footprints.end()));
    std::vector<const Footprint*>().swap(o.footprints);
    ledger += o.ledger;
    stats.beams += o.stats.beams;
    stats.subdivided += o.stats.subdivided;
    stats.candidates += o.stats.candidates;
    stats.fragments += o.stats.fragments;
    stats.escaped_pieces += o.stats.escaped_pieces;
    stats.reflected += o.stats.reflected;
    stats.culled += o.stats.culled;
    stats.truncated += o.stats.truncated;
    stats.over_budget += o.stats.over_budget;
    stats.max_generation = std::max(stats.max_generation, o.stats.max_generation);
    stats.refracted += o.stats.refracted;
    stats.max_partition_error = std::max(stats.max_partition_error, o.stats.max_partition_error);
    stats.predicate_calls += o.stats.predicate_calls;
    stats.filter_failures += o.stats.filter_failures;
    stats.predicate_zeros += o.stats.predicate_zeros;
  }

  // Appends every part, room for them made first (the pages of a large buffer
  // are only taken as it fills, while each part's are freed).
  void append(std::vector<BeamResult>& parts) {
    std::size_t n = footprints.size();
    for (const BeamResult& p : parts) n += p.footprints.size();
    footprints.reserve(n);
    for (BeamResult& p : parts) append(std::move(p));
  }
};

// The children of a beam with too many candidates: its section subdivided
// (see polygon.h). They keep the beam's generation and parent: quartering is how
// the split bounds its work, not a new generation of light. Neighbouring beams cut a shared side
// at the same midpoint, so their children still share sides bit for bit.
std::vector<Beam> subdivide(const Beam& beam) {
  std::vector<Beam> children;
  const ConvexPolygon section = beam.base();
  const double whole = beam_measure(section, beam.apex);
  for (ConvexPolygon& piece : subdivide(section)) {
    Beam c = beam;
    c.id = beam.id + ".q" + std::to_string(children.size());
    c.corners = std::move(piece.v);
    if (!beam.rays.empty()) {
      c.rays.clear();
      for (const Vec3& q : c.corners) c.rays.push_back(interpolate_ray(section, beam.rays, q));
    }
    c.subdivision = beam.subdivision + 1;
    if (whole > 0.0) {
      const double part = beam_measure(c.base(), c.apex) / whole;
      c.share = beam.share * part;
      c.budget = beam.budget * part;
    }
    children.push_back(std::move(c));
  }
  return children;
}

// A fragment becomes the section of a child beam seen from a new apex. Two
// constructed vertices that stand for one point (three cutting planes through
// nearly one line) are rounding apart, and from the new apex the tiny edge
// between them can point any way, even make the polygon wind twice. They are
// merged when closer than this fraction of the section's size: a clean-up of a
// new construction, which moves the child's boundary by no more than that.
constexpr double kSectionMergeFraction = 1e-9;
// And whatever the section's size, two vertices closer than the rounding of
// their coordinates (this many ulps of the largest) are one point: a section
// no wider than that is rounding noise, not a beam.
constexpr double kSectionMergeUlps = 16.0 * 2.220446049250313e-16;

void clean_section(ConvexPolygon& section, const Apex& apex) {
  const Bounds3 b = section.bounds();
  const double magnitude = std::max(glm::length(b.lo), glm::length(b.hi));
  const double merge = std::max(kSectionMergeFraction * glm::length(b.hi - b.lo), kSectionMergeUlps * magnitude);
  std::vector<Vec3> kept;
  for (const Vec3& p : section.v)
    if (kept.empty() || glm::length(p - kept.back()) > merge) kept.push_back(p);
  while (kept.size() > 1 && glm::length(kept.front() - kept.back()) <= merge)
    kept.pop_back();
  section.v = std::move(kept);
  normalise_against(section, apex);
  // Strictly left turns everywhere and a positive fan from the first vertex:
  // convex and winding once. Anything else is degenerate and carries nothing.
  for (std::size_t i = 1; i + 1 < section.v.size(); ++i)
    if (orient3d(apex, section.v[0], section.v[i], section.v[i + 1]) != Sign::Positive) {
      section.v.clear();
      return;
    }
}

// Mirror image of p in the plane through `o` with normal n.
Vec3 reflect_point(const Vec3& p, const Vec3& o, const Vec3& n) {
  return p - n * (2.0 * glm::dot(p - o, n) / glm::dot(n, n));
}

// How a beam's light meets the plane of one of its fragments. For a beam with
// true rays, `frame` is where its corner rays meet that plane (their true
// directions interpolate over it); when the fragment is a whole one, it has
// been recut to where the true rays land, `frame` is its section there, and
// `density` scales the apex's irradiance to the true rays' (see Footprint).
struct Landing {
  std::optional<ConvexPolygon> frame;
  bool recut = false;
  double density = 1.0;
};

// A footprint while its beam is booked: its pieces arrive fragment by
// fragment, and it is stored in an arena once the beam is done.
struct FootprintDraft {
  Footprint record;  // its views are set when it is stored
  ConvexPolygon section;
  std::optional<PointPlane> medium_entry;
  std::vector<ConvexPolygon> pieces;
};

// A child's true ray at one of its corners, or nothing when it has none.
using RayAt = std::function<std::optional<Vec3>(const Vec3&)>;

class LightPass {
 public:
  LightPass(const Scene& scene, const TraceOptions& options, std::vector<double> light_flux)
      : scene_(scene), options_(options), light_flux_(std::move(light_flux)) {
    for (double f : light_flux_) total_flux_ += f;
  }

  // The arenas the footprints lie in, handed over once the pass is done.
  std::vector<FootprintArena> take_arenas() {
    std::vector<FootprintArena> out;
    for (FootprintArena& a : arenas_) out.push_back(std::move(a));
    return out;
  }

  // Traces `beam` and everything it spawns.
  BeamResult process(const Beam& beam) {
    const KernelScope kernel(options_.kernel);  // per thread, and this runs as a task on any of them
    if (beam.generation > 0 && beam.budget < 1.0) {
      // Over the beam budget: what it carries is booked, untraced.
      BeamResult out;
      out.ledger.truncated += beam.intensity * measure(beam, beam.base());
      ++out.stats.truncated;
      ++out.stats.over_budget;
      return out;
    }
    const PredicateStats before = predicate_stats();
    std::vector<int> candidates;
    beam_candidates(scene_.triangles, scene_.bvh, beam, candidates);
    BeamResult out;
    count_predicates(before, out);
    out.append(process(beam, candidates));
    return out;
  }

 private:
  // Whether a beam with `count` candidates (more than max_candidates) is to be
  // quartered, its quarters having `quarters` candidates each: when that
  // pays. A split costs about the square of its candidates (each pair is
  // ordered), so quartering pays when the quarters' squares add up to no more
  // than the beam's: a sliver of a beam along long triangles keeps them all in
  // every quarter (four times the cost), and a beam whose candidates thin out
  // by a few per quarter gains nothing either, while each quarter spawns its
  // own children (inside glass, quartering every generation this way grew a
  // lamp's tree from 160k beams to 1.9M). A dense mesh wholly inside one
  // quarter keeps its candidates there at no gain while the other quarters
  // cost little, and a level down it straddles the quarters: beyond
  // kQuarteringPaysAbove candidates (a split of a tenth of a second),
  // quartering goes on while it costs at most kQuarteringSlack times the
  // split it replaces (a 78k-triangle asset had splits of 31k candidates, 100 s
  // each): at most kQuarteringSlack^max_subdivision times the work in all.
  static bool quartering_pays(std::size_t count, const std::vector<std::vector<int>>& quarters) {
    double cost = 0.0;
    for (const std::vector<int>& q : quarters) cost += double(q.size()) * double(q.size());
    const double slack = count > std::size_t(kQuarteringPaysAbove) ? kQuarteringSlack : 1.0;
    return cost <= slack * double(count) * double(count);
  }
  static constexpr int kQuarteringPaysAbove = 1024;
  static constexpr double kQuarteringSlack = 1.25;

  // Traces `beam`, whose candidate triangles are `candidates`: quartered while
  // it has too many of them and that pays (see quartering_pays), else split
  // and booked.
  BeamResult process(const Beam& beam, const std::vector<int>& candidates) {
    const KernelScope kernel(options_.kernel);
    BeamResult out;
    if (int(candidates.size()) > options_.max_candidates && beam.subdivision < options_.max_subdivision) {
      const PredicateStats before = predicate_stats();
      const std::vector<Beam> children = subdivide(beam);
      std::vector<std::vector<int>> quarters(children.size());
      for (std::size_t i = 0; i < children.size(); ++i)
        beam_candidates(scene_.triangles, scene_.bvh, children[i], quarters[i]);
      count_predicates(before, out);
      if (quartering_pays(candidates.size(), quarters)) {
        std::vector<BeamResult> parts(children.size());
        tbb::parallel_for(std::size_t(0), children.size(),
                          [&](std::size_t i) { parts[i] = process(children[i], quarters[i]); });
        out.stats.subdivided = 1;
        out.append(parts);
        return out;
      }
    }
    std::vector<Beam> reflected;  // every child beam: reflected and refracted
    const PredicateStats before = predicate_stats();
    split_and_book(beam, candidates, out, reflected);
    count_predicates(before, out);
    if (!reflected.empty()) {
      std::vector<BeamResult> parts(reflected.size());
      tbb::parallel_for(std::size_t(0), reflected.size(), [&](std::size_t i) { parts[i] = process(reflected[i]); });
      out.append(parts);
    }
    return out;
  }

  static void count_predicates(const PredicateStats& before, BeamResult& out) {
    const PredicateStats& after = predicate_stats();
    out.stats.predicate_calls += after.calls - before.calls;
    out.stats.filter_failures += after.filter_failures - before.filter_failures;
    out.stats.predicate_zeros += after.zero_results - before.zero_results;
  }

  // The beam's measure of `poly` (solid angle or cross-section, weighted by a
  // spot's falloff): its flux through `poly` is its intensity times this.
  double measure(const Beam& beam, const ConvexPolygon& poly) const {
    return falloff_measure(scene_.lights[beam.light], beam.axis, poly, beam.apex);
  }
  Spectrum flux_through(const Beam& beam, const ConvexPolygon& poly) const {
    return beam.intensity * measure(beam, poly);
  }

  // Whether a child carrying `kept` may be traced; if not it ends here, booked
  // as culled (below the flux threshold) or truncated (beyond the depth cap).
  // `whole` is the fraction of its fragment's flux that the child's piece
  // holds (cut for accuracy, or into wavelength bands), and the parent's share
  // is what the parent is of the beam its parent's uncut fragment would have
  // spawned (its quarters, pieces and bands): the child is judged as the uncut
  // fragment of that beam would be. Cutting for accuracy must not cull light.
  // Cuts are undone one generation down, no further: undoing every cut up the
  // tree lets chains of total internal reflection (which lose no flux) run to
  // the depth cap, 30 times the beams on the glass sphere.
  bool admit(const Beam& parent, const Spectrum& kept, double whole, BeamResult& out) const {
    if (magnitude(kept) == 0.0 ||
        magnitude(kept) < parent.share * whole * options_.min_flux * light_flux_[parent.light]) {
      out.ledger.culled += kept;
      ++out.stats.culled;
      return false;
    }
    if (parent.generation + 1 > options_.max_depth) {
      out.ledger.truncated += kept;
      ++out.stats.truncated;
      return false;
    }
    return true;
  }

  // A child beam from `apex` through `section` (positively oriented from the
  // parent's apex), beyond the plane of `tri`: on the parent's side of it when
  // reflected, on the far side when transmitted, carrying the flux `kept`,
  // which is the fraction `whole` of what its uncut fragment would send on (see
  // admit). False (and nothing spawned) when the section is degenerate as seen
  // from the new apex.
  bool spawn(const Beam& parent, const Apex& apex, ConvexPolygon section, const Triangle& tri,
             bool parent_on_front, BeamKind kind, const std::optional<Vec3>& axis, const Spectrum& kept,
             double whole, const RayAt& ray_at, std::vector<Beam>& children) const {
    // Seen from a mirror image the section's orientation reverses.
    if (kind == BeamKind::Reflected) std::reverse(section.v.begin(), section.v.end());
    clean_section(section, apex);
    if (section.empty()) return false;
    Beam child;
    child.apex = apex;
    child.corners = std::move(section.v);
    if (ray_at) {
      for (const Vec3& q : child.corners) {
        const std::optional<Vec3> r = ray_at(q);
        if (!r) {
          child.rays.clear();
          break;
        }
        child.rays.push_back(glm::normalize(*r));
      }
    }
    PointPlane near{tri.v[0], tri.v[1], tri.v[2]};
    const bool toward_front = (kind == BeamKind::Reflected) == parent_on_front;
    child.near = toward_front ? near : near.flipped();
    // The apex must lie behind the surface the beam leaves; a fitted apex that
    // does not (a fit gone wrong) would turn the cone inside out.
    if (child.near->side(apex) != Sign::Negative) return false;
    child.light = parent.light;
    child.band = parent.band;
    // Refraction into a solid enters its medium, out of it returns to air;
    // reflections and thin sheets keep the medium the light is in.
    child.medium = parent.medium;
    if (kind == BeamKind::Refracted && !scene_.materials[tri.material].thin_walled)
      child.medium = parent_on_front ? tri.material : -1;
    child.axis = axis;
    // The child carries exactly what its parent booked for it, per band.
    const double m = measure(child, child.base());
    if (!(m > 0.0)) return false;
    child.intensity = kept / m;
    // A piece cut for accuracy (or a band) is judged as part of what the
    // uncut fragment would have spawned (see admit).
    child.share = whole;
    child.generation = parent.generation + 1;
    child.kind = kind;
    children.push_back(std::move(child));
    return true;
  }

  // The direction of the light of `beam` arriving at q, a point of a fragment
  // whose landing is `at`: its true ray where it has them, else the apex's.
  static Vec3 incoming(const Beam& beam, const Landing& at, const Vec3& q) {
    if (at.frame && !beam.rays.empty()) return interpolate_ray(*at.frame, beam.rays, q);
    return beam.apex.at_infinity ? beam.apex.p : glm::normalize(q - beam.apex.p);
  }

  // Sends `kept` of a fragment's flux on as the mirror reflection of `beam` in
  // the plane of `tri`, or books it as ended. Returns the flux that ended here.
  double reflect_piece(const Beam& beam, const ConvexPolygon& piece, const Triangle& tri, bool front,
                       const Spectrum& factor, const Spectrum& flux, double whole, const Landing& at,
                       BeamResult& out, std::vector<Beam>& children) const {
    const Spectrum kept = flux * factor;
    if (!admit(beam, kept, whole, out)) return sum(kept);
    const Vec3 n = tri.normal();
    std::optional<Vec3> axis;
    if (beam.axis) axis = frustra::reflect(*beam.axis, n);
    // The mirror image of the apex; of an apex at infinity, the reflected direction.
    const Apex image = beam.apex.at_infinity ? Apex::infinite(frustra::reflect(beam.apex.p, glm::normalize(n)))
                                             : Apex(reflect_point(beam.apex.p, tri.v[0], n));
    // The image of a fitted apex is fitted too: the true rays reflect with it.
    RayAt ray_at;
    if (!beam.rays.empty())
      ray_at = [&](const Vec3& q) -> std::optional<Vec3> { return frustra::reflect(incoming(beam, at, q), n); };
    if (!spawn(beam, image, piece, tri, front, BeamKind::Reflected, axis, kept, whole, ray_at, children)) {
      out.ledger.culled += kept;  // degenerate as seen from the image: nothing to carry
      ++out.stats.culled;
      return sum(kept);
    }
    ++out.stats.reflected;
    out.stats.max_generation = std::max(out.stats.max_generation, beam.generation + 1);
    return 0.0;
  }

  // A glass fragment: Fresnel split into a reflected and a refracted child.
  // Refracted corner rays do not meet in one point; the child's apex is the
  // least-squares fit, and the piece is subdivided while the fit's angular error
  // or the spread of the Fresnel factor over it exceeds the tolerance; the
  // child keeps the true refracted ray at each corner (ray_field.h). Parallel
  // rays (an apex at infinity) stay parallel through a flat interface, with one
  // Fresnel factor: exact, with nothing to fit.
  double refract_piece(const Beam& beam, const ConvexPolygon& piece, const Triangle& tri, bool front,
                       const Material& mat, int depth, double fragment_measure, double scale, const Landing& at,
                       BeamResult& out, std::vector<Beam>& children) {
    const double m = measure(beam, piece);
    const Spectrum flux = beam.intensity * (m * scale);
    const double whole = fragment_measure > 0.0 ? m / fragment_measure : 1.0;
    const Vec3 n = glm::normalize(tri.normal());
    const Vec3 facing = front ? n : -n;  // towards the side the light comes from
    const bool thin = mat.thin_walled;
    const double ior = beam.band >= 0 ? mat.ior_at(options_.bands.wavelength[beam.band]) : mat.ior;
    const double n1 = thin || front ? 1.0 : ior, n2 = thin || !front ? 1.0 : ior;
    auto reflectance = [&](const Vec3& d) {
      const double c = -glm::dot(d, facing);
      return thin ? fresnel_thin_sheet(c, ior) : fresnel_dielectric(c, n1, n2);
    };
    auto transmitted = [&](const Vec3& d) { return thin ? std::optional<Vec3>(d) : frustra::refract(d, facing, n1, n2); };
    if (beam.apex.at_infinity) {
      const std::optional<Vec3> t = transmitted(beam.apex.p);
      if (!t) return reflect_piece(beam, piece, tri, front, Spectrum(1.0), flux, whole, at, out, children);
      return fresnel_split(beam, piece, tri, front, reflectance(beam.apex.p), Apex::infinite(glm::normalize(*t)),
                           flux, whole, at, {}, out, children);
    }
    std::vector<Vec3> dirs;
    double r_min = 1.0, r_max = 0.0;
    bool any_tir = false, all_tir = true;
    for (const Vec3& q : piece.v) {
      const Vec3 d = incoming(beam, at, q);
      const double r = reflectance(d);
      r_min = std::min(r_min, r);
      r_max = std::max(r_max, r);
      const std::optional<Vec3> t = transmitted(d);
      any_tir |= !t;
      all_tir &= !t;
      if (t) dirs.push_back(*t);
    }
    const bool may_subdivide = depth < options_.max_fragment_subdivision;
    auto split_on = [&]() {
      double ended = 0.0;
      for (const ConvexPolygon& sub : subdivide(piece))
        ended += refract_piece(beam, sub, tri, front, mat, depth + 1, fragment_measure, scale, at, out, children);
      return ended;
    };
    if (any_tir && !all_tir && may_subdivide) return split_on();
    const Vec3 c = piece.centroid();
    const double r = reflectance(incoming(beam, at, c));
    if (all_tir || (any_tir && r >= 1.0))
      return reflect_piece(beam, piece, tri, front, Spectrum(1.0), flux, whole, at, out, children);
    double error = 0.0;
    Vec3 apex = beam.apex.p;
    if (!thin && dirs.size() == piece.v.size()) {
      apex = fit_virtual_apex(piece.v, dirs, error);
      if (!std::isfinite(apex.x + apex.y + apex.z)) error = kPi;
    }
    if ((error > options_.tolerance || r_max - r_min > options_.tolerance) && may_subdivide)
      return split_on();
    if (!std::isfinite(apex.x + apex.y + apex.z) || any_tir) {
      // At the subdivision cap with a fit that failed: the centroid's refracted
      // ray, traced back as far as the parent's apex lies.
      const Vec3 d = incoming(beam, at, c);
      const std::optional<Vec3> t = transmitted(d);
      apex = c - (t ? *t : d) * glm::length(c - beam.apex.p);
    }
    // A fitted apex, or one a thin sheet passes on from a parent with true
    // rays: the child carries them on.
    RayAt ray_at;
    if (!thin || !beam.rays.empty())
      ray_at = [&](const Vec3& q) { return transmitted(incoming(beam, at, q)); };
    return fresnel_split(beam, piece, tri, front, r, apex, flux, whole, at, ray_at, out, children);
  }

  // Reflects r of a glass piece's flux and sends the rest on as a refracted
  // child from `apex`. Returns the flux that ended here.
  // `ray_at` gives the child's true rays, if it has any.
  double fresnel_split(const Beam& beam, const ConvexPolygon& piece, const Triangle& tri, bool front, double r,
                       const Apex& apex, const Spectrum& flux, double whole, const Landing& at, const RayAt& ray_at,
                       BeamResult& out, std::vector<Beam>& children) const {
    double ended = reflect_piece(beam, piece, tri, front, Spectrum(r), flux, whole, at, out, children);
    const Spectrum kept = flux * (1.0 - r);
    if (!admit(beam, kept, whole, out)) return ended + sum(kept);
    // Uniform over the child by construction: its flux over its measure.
    if (!spawn(beam, apex, piece, tri, front, BeamKind::Refracted, std::nullopt, kept, whole, ray_at, children)) {
      out.ledger.culled += kept;
      ++out.stats.culled;
      return ended + sum(kept);
    }
    ++out.stats.refracted;
    out.stats.max_generation = std::max(out.stats.max_generation, beam.generation + 1);
    return ended;
  }

  // Where a fragment's light goes by the material it lands on: absorbed on the
  // back of a one-sided surface, reflected by a mirror, split by glass,
  // deposited on a diffuse surface (as a piece of the beam's footprint on the
  // triangle: the last of `drafts` if that is on the same side of it). `whole`
  // is the fraction of its uncut fragment that frag is (see admit); `at`, how
  // the beam's light lands on it. Returns the flux that ended here.
  double book_fragment(const Beam& beam, Fragment& frag, const Spectrum& flux, double scale, double whole,
                       const Landing& at, BeamResult& out, std::vector<Beam>& children,
                       std::vector<FootprintDraft>& drafts) {
    const Triangle& tri = scene_.triangles[frag.triangle];
    const Material& mat = scene_.materials[tri.material];
    if (!frag.front && !mat.double_sided && mat.kind != MaterialKind::Glass) {
      out.ledger.absorbed += flux;  // the back of a one-sided surface
      return sum(flux);
    }
    if (mat.kind == MaterialKind::Mirror) {
      out.ledger.absorbed += flux * (Spectrum(1.0) - mat.base_color);
      return sum(flux * (Spectrum(1.0) - mat.base_color)) +
             reflect_piece(beam, frag.polygon, tri, frag.front, mat.base_color, flux, whole, at, out, children);
    }
    if (mat.kind == MaterialKind::Glass) {
      const double uncut = measure(beam, frag.polygon) / whole;
      if (!mat.dispersive() || beam.band >= 0)
        return refract_piece(beam, frag.polygon, tri, frag.front, mat, 0, uncut, scale, at, out, children);
      // Dispersion: one beam per band from here on, each with its share of
      // every channel (the shares sum to one, so the flux is unchanged).
      double ended = 0.0;
      for (std::size_t k = 0; k < options_.bands.size(); ++k) {
        Beam banded = beam;
        banded.band = int(k);
        banded.intensity *= options_.bands.colour[k];
        ended += refract_piece(banded, frag.polygon, tri, frag.front, mat, 0, uncut * double(options_.bands.size()),
                               scale, at, out, children);
      }
      return ended;
    }
    out.ledger.deposited += flux;
    if (drafts.empty() || drafts.back().record.triangle != frag.triangle || drafts.back().record.front != frag.front) {
      FootprintDraft& d = drafts.emplace_back();
      Footprint& f = d.record;
      f.triangle = frag.triangle;
      f.light = beam.light;
      f.front = frag.front;
      f.apex = beam.apex;
      f.density = at.density;
      f.intensity = beam.intensity;
      f.axis = beam.axis;
      d.section = at.recut ? *at.frame : beam.base();
      if (beam.medium >= 0 && scene_.materials[beam.medium].attenuates()) {
        d.medium_entry = beam.near;
        f.extinction = scene_.materials[beam.medium].extinction();
      }
    }
    drafts.back().pieces.push_back(std::move(frag.polygon));
    return sum(flux);
  }

  // A fragment reached through an attenuating medium (Beer-Lambert over the
  // path from the beam's near plane, where it entered). On a diffuse surface
  // the footprint applies the transmittance exactly at each point; the ledger
  // and any child beams (which need one intensity) take it at the centroids of
  // pieces small enough that it varies by no more than the tolerance over
  // each. What the medium takes is booked as absorbed.
  double book_in_medium(const Beam& beam, Fragment& frag, const Spectrum& flux, double scale, const Landing& at,
                        BeamResult& out, std::vector<Beam>& children, std::vector<FootprintDraft>& drafts) {
    const Material& medium = scene_.materials[beam.medium];
    const Spectrum k = medium.extinction();
    std::vector<std::pair<ConvexPolygon, Spectrum>> pieces;
    attenuated_pieces(beam, k, frag.polygon, 0, pieces);
    const Triangle& tri = scene_.triangles[frag.triangle];
    const Material& mat = scene_.materials[tri.material];
    const bool deposits = mat.kind == MaterialKind::Diffuse && (frag.front || mat.double_sided);
    Spectrum left(0.0), arrived(0.0);
    for (const auto& [piece, t] : pieces) {
      const Spectrum f = flux_through(beam, piece) * scale;
      arrived += f;
      left += f * t;
    }
    // The pieces' fluxes add up to the fragment's to rounding: book exactly it.
    // (A band's channel may be negative, so test for zero, not for > 0.)
    for (int c = 0; c < 3; ++c) left[c] = arrived[c] != 0.0 ? left[c] * flux[c] / arrived[c] : 0.0;
    out.ledger.absorbed += flux - left;
    double ended = sum(flux - left);
    if (deposits) return ended + book_fragment(beam, frag, left, scale, 1.0, at, out, children, drafts);
    for (auto& [piece, t] : pieces) {
      Beam tinted = beam;
      tinted.intensity *= t;
      Fragment part{frag.triangle, piece, frag.front, false};
      const double whole = measure(beam, piece) / std::max(measure(beam, frag.polygon), 1e-300);
      ended += book_fragment(tinted, part, flux_through(tinted, piece) * scale, scale, whole, at, out, children,
                             drafts);
    }
    return ended;
  }

  // Cuts `poly` (up to max_fragment_subdivision times) until the transmittance
  // along the beam's path inside its medium varies by no more than the
  // tolerance over each piece; each piece comes with it at its centroid.
  void attenuated_pieces(const Beam& beam, const Spectrum& extinction, const ConvexPolygon& poly, int depth,
                         std::vector<std::pair<ConvexPolygon, Spectrum>>& out) const {
    Spectrum lo(1.0), hi(0.0);
    for (const Vec3& p : poly.v) {
      const Spectrum t = transmittance(extinction, path_in_medium(beam.apex, *beam.near, p));
      lo = glm::min(lo, t);
      hi = glm::max(hi, t);
    }
    const Spectrum spread = hi - lo;
    if (std::max({spread.x, spread.y, spread.z}) > options_.tolerance && depth < options_.max_fragment_subdivision) {
      for (const ConvexPolygon& sub : subdivide(poly)) attenuated_pieces(beam, extinction, sub, depth + 1, out);
      return;
    }
    out.emplace_back(poly, transmittance(extinction, path_in_medium(beam.apex, *beam.near, poly.centroid())));
  }

  // How the light of `beam` lands on `frag`; for a beam with true rays, a
  // whole fragment is recut to where they land: its triangle clipped by the
  // planes through the apex and the true rays' hits on its plane (on that
  // plane, the lines through the hits, which two beams sharing a side share),
  // carrying the flux the true rays bring it. Only the whole ones: where
  // something in front took part of a fragment, the split's shadow lines are
  // the apex's, and the fragment stays as it is.
  Landing land(const Beam& beam, Fragment& frag) const {
    Landing at;
    if (beam.rays.empty()) return at;
    const Triangle& tri = scene_.triangles[frag.triangle];
    const Vec3 n = tri.normal();
    const ConvexPolygon section = beam.base();
    std::optional<ConvexPolygon> cone = ray_hits(section, beam.apex, tri.v[0], n);
    std::optional<ConvexPolygon> truth = ray_hits(section, beam.rays, tri.v[0], n);
    if (!cone) return at;
    at.frame = std::move(cone);
    // Where the true rays cross a focal line before the plane, their hits
    // wind the other way: no recut (the fitted cone is all there is).
    if (!frag.whole || !truth || glm::dot(vector_area(*truth), n) * glm::dot(vector_area(*at.frame), n) <= 0.0)
      return at;
    ConvexPolygon recut{{tri.v[0], tri.v[1], tri.v[2]}};
    orient_positive(recut, beam.apex);
    for (std::size_t k = 0; k < truth->v.size() && !recut.empty(); ++k)
      recut = clip(recut, PointPlane{beam.apex, truth->v[k], truth->v[(k + 1) % truth->v.size()]});
    normalise_against(recut, beam.apex);
    if (recut.empty()) {
      // The true rays miss the triangle: their light lands on its neighbours.
      frag.polygon.v.clear();
      at.recut = true;
      return at;
    }
    // The apex's rays through the section cover its hits `cone`; the true
    // rays cover `truth`: so much denser (or sparser) is their light.
    const double m_cone = measure(beam, *at.frame), m_true = measure(beam, *truth);
    if (!(m_cone > 0.0) || !(m_true > 0.0)) return at;
    frag.polygon = std::move(recut);
    at.frame = std::move(truth);
    at.recut = true;
    at.density = m_cone / m_true;
    return at;
  }

  void split_and_book(const Beam& beam, const std::vector<int>& candidates, BeamResult& out,
                      std::vector<Beam>& reflected) {
    const PredicateStats before = predicate_stats();
    SplitResult split = split_beam(scene_.triangles, candidates, beam);
    PredicateStats in_split = predicate_stats();
    in_split.calls -= before.calls;
    in_split.filter_failures -= before.filter_failures;
    in_split.zero_results -= before.zero_results;
    // Booking moves fragments into footprints: an observer sees a copy.
    std::optional<SplitResult> observed;
    if (options_.on_split) observed = split;
    out.stats.beams = 1;
    out.stats.candidates = split.candidates;
    out.stats.fragments = split.fragments.size();
    out.stats.escaped_pieces = split.escaped.size();
    // The parts partition the beam, so their fluxes add up to the beam's to
    // rounding; on slivers (width w at distance |x|) rounding is 1e-16 |x| / w,
    // and down a chain of slivers it would compound. Each beam's parts are
    // therefore scaled to carry exactly what the beam carries (the largest
    // scaling is reported; the partition tests bound it on ordinary beams).
    // (The scale is a ratio of measures, the same for every band.)
    // Recut fragments (see land) carry what the true rays bring them: their
    // flux too is scaled to add up to the beam's (the partition correction
    // reported is the split's own).
    std::vector<Spectrum> escaped_flux, fragment_flux;
    std::vector<Landing> landings;
    double parts = 0.0, split_parts = 0.0;
    for (const ConvexPolygon& piece : split.escaped) {
      const double m = measure(beam, piece);
      escaped_flux.push_back(beam.intensity * m);
      parts += m;
    }
    split_parts = parts;
    for (Fragment& frag : split.fragments) {
      double m = measure(beam, frag.polygon);
      split_parts += m;
      landings.push_back(land(beam, frag));
      if (landings.back().recut) m = measure(beam, frag.polygon) * landings.back().density;
      fragment_flux.push_back(beam.intensity * m);
      parts += m;
    }
    const double carried = measure(beam, beam.base());
    double finished = 0.0;  // flux that ends in this beam, for the progress report
    if (!(parts > 0.0)) {
      // Every part vanished as degenerate (a beam no wider than rounding):
      // what it carried ends here, booked.
      out.ledger.culled += beam.intensity * carried;
      ++out.stats.culled;
      finished = sum(beam.intensity) * carried;
    }
    const double scale = parts > 0.0 ? carried / parts : 1.0;
    // Reported as the audits measure it (splitter.h): for a needle, relative to
    // its width squared. That is at most |scale - 1|, so it is worked out only
    // when it may raise the maximum.
    const double split_scale = split_parts > 0.0 ? carried / split_parts : 1.0;
    if (std::abs(split_scale - 1.0) > out.stats.max_partition_error)
      out.stats.max_partition_error =
          std::max(out.stats.max_partition_error,
                   std::abs(split_scale - 1.0) * beam_measure(beam.base(), beam.apex) / measure_scale(beam));
    for (const Spectrum& f : escaped_flux) {
      out.ledger.escaped += f * scale;
      finished += sum(f) * scale;
    }
    // Fragments of one triangle in one beam form one footprint.
    std::vector<FootprintDraft> drafts;
    for (std::size_t fi = 0; fi < split.fragments.size(); ++fi) {
      Fragment& frag = split.fragments[fi];
      const Spectrum flux = fragment_flux[fi] * scale;
      const Landing& at = landings[fi];
      if (frag.polygon.empty()) continue;  // recut to nothing (see land)
      const double cut_scale = scale * at.density;
      if (beam.medium < 0 || !beam.near || !scene_.materials[beam.medium].attenuates()) {
        finished += book_fragment(beam, frag, flux, cut_scale, 1.0, at, out, reflected, drafts);
        continue;
      }
      finished += book_in_medium(beam, frag, flux, cut_scale, at, out, reflected, drafts);
    }
    FootprintArena& arena = arenas_.local();
    for (const FootprintDraft& d : drafts)
      out.footprints.push_back(&arena.add(d.record, beam.id, d.section, d.medium_entry ? &*d.medium_entry : nullptr,
                                          d.pieces));
    for (std::size_t i = 0; i < reflected.size(); ++i) {
      reflected[i].id = beam.id + "." + std::to_string(i);
      reflected[i].parent = beam.id;
    }
    if (std::isfinite(beam.budget)) {
      // The children share what is left of the budget by the flux they carry.
      std::vector<double> flux;
      double spawned = 0.0;
      for (const Beam& c : reflected) spawned += flux.emplace_back(magnitude(c.intensity) * measure(c, c.base()));
      for (std::size_t i = 0; i < reflected.size(); ++i)
        reflected[i].budget = spawned > 0.0 ? std::max(0.0, beam.budget - 1.0) * flux[i] / spawned : 0.0;
    }
    if (observed) options_.on_split({beam, candidates, *observed, out.ledger, reflected, in_split});
    const std::uint64_t beams = beams_split_.fetch_add(1) + 1;
    if (options_.progress && total_flux_ > 0.0) {
      const double done = done_.fetch_add(finished) + finished;
      options_.progress(std::min(1.0, done / total_flux_), beams);
    }
  }

  const Scene& scene_;
  const TraceOptions& options_;
  tbb::enumerable_thread_specific<FootprintArena> arenas_;  // where each thread stores its footprints
  std::vector<double> light_flux_;
  double total_flux_ = 0.0;
  std::atomic<double> done_{0.0};
  std::atomic<std::uint64_t> beams_split_{0};
};

}  // namespace

Bands default_bands(const Scene& scene) {
  for (const Material& m : scene.materials)
    if (m.kind == MaterialKind::Glass && m.dispersive()) return Bands::spectral(kDefaultSpectralBands);
  return Bands::rgb();
}

LightTransport trace_lights(const Scene& scene, const TraceOptions& options) {
  if (options.shards < 1 || options.shard < 0 || options.shard >= options.shards)
    throw std::invalid_argument("shard " + std::to_string(options.shard) + " of " + std::to_string(options.shards) +
                                ": need 0 <= shard < shards");
  const auto start = std::chrono::steady_clock::now();
  std::optional<tbb::global_control> threads;
  if (options.threads > 0)
    threads.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(options.threads));

  const KernelScope kernel(options.kernel);
  LightTransport out;
  std::vector<Beam> beams;
  std::vector<double> light_flux;
  for (std::size_t l = 0; l < scene.lights.size(); ++l) {
    const Light& light = scene.lights[l];
    LedgerEntry entry;
    entry.light = light.name.empty() ? "light " + std::to_string(l) : light.name;
    // A directional light emits what crosses the section of its prism.
    entry.emitted = light.flux();
    for (Beam& b : primary_beams(light, int(l), scene.bounds())) {
      if (light.kind == LightKind::Directional) entry.emitted += b.intensity * beam_measure(b.base(), b.apex);
      beams.push_back(std::move(b));
    }
    light_flux.push_back(sum(entry.emitted));
    out.ledger.lights.push_back(entry);
  }
  for (std::size_t i = 0; i < beams.size(); ++i) {
    Beam& b = beams[i];
    b.id = std::to_string(i);
    // Each primary beam's part of its light's budget, by the flux it carries.
    if (options.max_beams > 0 && light_flux[b.light] > 0.0)
      b.budget = double(options.max_beams) * sum(b.intensity) *
                 falloff_measure(scene.lights[b.light], b.axis, b.base(), b.apex) / light_flux[b.light];
  }
  if (options.shards > 1) {
    std::vector<Beam> part;
    for (LedgerEntry& e : out.ledger.lights) e.emitted = Spectrum(0.0);
    for (std::size_t i = 0; i < beams.size(); ++i) {
      if (int(i % std::size_t(options.shards)) != options.shard) continue;
      const Beam& b = beams[i];
      out.ledger.lights[b.light].emitted +=
          b.intensity * falloff_measure(scene.lights[b.light], b.axis, b.base(), b.apex);
      part.push_back(b);
    }
    beams = std::move(part);
  }

  LightPass pass(scene, options, light_flux);
  std::vector<BeamResult> results(beams.size());
  tbb::parallel_for(std::size_t(0), beams.size(),
                    [&](std::size_t i) { results[i] = pass.process(beams[i]); });

  BeamResult all;
  std::size_t footprints = 0;
  for (const BeamResult& r : results) footprints += r.footprints.size();
  all.footprints.reserve(footprints);
  for (std::size_t i = 0; i < beams.size(); ++i) {
    LedgerEntry& entry = out.ledger.lights[beams[i].light];
    const Spectrum emitted = entry.emitted;
    results[i].ledger.light = entry.light;
    entry += results[i].ledger;
    entry.emitted = emitted;  // emitted is the light's own flux, booked once above
    results[i].ledger = {};
    all.append(std::move(results[i]));
  }
  out.footprints = FootprintList(std::move(all.footprints), pass.take_arenas());
  auto warnings = std::move(out.stats.warnings);
  out.stats = all.stats;
  out.stats.warnings = std::move(warnings);
  out.stats.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace frustra
