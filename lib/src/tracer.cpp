// The light pass loop. Each primary beam is traced depth first: a beam with
// too many candidates is quartered where that pays and its quarters traced in
// turn (in parallel where TBB has idle threads); otherwise it is split, and its
// parts go through the stages of LightPass::trace (measured, corrected to
// partition the beam, booked by the surface they meet, their children named
// and traced). Results are combined in tree order, so the output does not
// depend on the number of threads, and nothing but the output grows with the
// tree.
#include "frustra/tracer.h"

#include "frustra/lights.h"
#include "frustra/medium.h"
#include "ray_field.h"
#include "splitter.h"
#include "floating_point.h"
#include "dcheck.h"
#include "footprint_arena.h"
#include "predicate_state.h"
#include "surface_optics.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <chrono>
#include <functional>
#include <iterator>
#include <stdexcept>

namespace frustra {
namespace {

// Size of a flux for thresholds: spectral bands may carry negative amounts of
// a channel (colours outside the sRGB gamut), so the channels' magnitudes add.
double magnitude(const Spectrum& s) { return std::abs(s.x) + std::abs(s.y) + std::abs(s.z); }

// What the light pass made of a beam and everything it spawned.
struct BeamResult {
  std::vector<const Footprint*> footprints;  // in the light pass's arenas
  std::vector<Shaft> shafts;                 // in scattering media only
  LedgerEntry ledger;
  TraceStats stats;

  // Takes `o`'s footprints and frees its list at once: the results of a tree
  // are combined up it, and must not be held twice on the way.
  void append(BeamResult&& o) {
    if (footprints.empty() && footprints.capacity() < o.footprints.size()) footprints.swap(o.footprints);
    else footprints.insert(footprints.end(), std::make_move_iterator(o.footprints.begin()),
                           std::make_move_iterator(o.footprints.end()));
    std::vector<const Footprint*>().swap(o.footprints);
    shafts.insert(shafts.end(), std::make_move_iterator(o.shafts.begin()), std::make_move_iterator(o.shafts.end()));
    std::vector<Shaft>().swap(o.shafts);
    ledger += o.ledger;
    stats += o.stats;
  }

  // Appends every part, room for them made first (the pages of a large buffer
  // are only taken as it fills, while each part's are freed).
  void append(std::vector<BeamResult>& parts) {
    std::size_t n = footprints.size();
    for (const BeamResult& p : parts) n += p.footprints.size();
    footprints.reserve(n);
    for (BeamResult& p : parts) append(std::move(p));
  }

  // Adds the predicate calls made since `before` (on this thread).
  void count_predicates(const PredicateStats& before) {
    const PredicateStats& after = predicate_stats();
    stats.predicate_calls += after.calls - before.calls;
    stats.filter_failures += after.filter_failures - before.filter_failures;
    stats.predicate_zeros += after.zero_results - before.zero_results;
  }
};

// The part of `poly` (on the plane of `tri`) inside the cone from `apex`
// through the triangle: `poly` clipped by the planes through the apex and its
// edges.
ConvexPolygon within_triangle(ConvexPolygon poly, const Triangle& tri, const Apex& apex) {
  ConvexPolygon on{{tri.v[0], tri.v[1], tri.v[2]}};
  orient_positive(on, apex);
  for (std::size_t k = 0; k < 3 && !poly.empty(); ++k) poly = clip(poly, PointPlane{apex, on.v[k], on.v[(k + 1) % 3]});
  return poly;
}

// The children of a beam with too many candidates: its section subdivided
// (see polygon.h). They keep the beam's generation and parent: quartering is how
// the split bounds its work, not a new generation of light. Neighbouring beams cut a shared side
// at the same midpoint, so their children still share sides bit for bit.
std::vector<Beam> quarter(const Beam& beam) {
  std::vector<Beam> children;
  const ConvexPolygon section = beam.base();
  const double whole = beam_measure(section, beam.apex);
  for (ConvexPolygon& piece : subdivide(section)) {
    Beam c = beam;
    c.finer.reset();  // the quarters are traced as they are
    c.id = beam.id + ".q" + std::to_string(children.size());
    c.corners = std::move(piece.v);
    if (!beam.rays.empty()) {
      c.rays.clear();
      for (const Vec3& q : c.corners) c.rays.push_back(interpolate_ray(section, beam.rays, q));
    }
    if (!beam.ray_origins.empty()) {
      c.ray_origins.clear();
      for (const Vec3& q : c.corners) c.ray_origins.push_back(interpolate(section, beam.ray_origins, q));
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

// Whether a beam with `count` candidates (more than max_candidates) is to be
// quartered, its quarters having `quarters` candidates each: when that pays.
// A split costs about the square of its candidates (each pair is ordered), so
// quartering pays when the quarters' squares add up to no more than the
// beam's: a sliver of a beam along long triangles keeps them all in every
// quarter (four times the cost), and a beam whose candidates thin out by a few
// per quarter gains nothing either, while each quarter spawns its own children
// (inside glass, quartering every generation this way grew a lamp's tree from
// 160k beams to 1.9M). A dense mesh wholly inside one quarter keeps its
// candidates there at no gain while the other quarters cost little, and a
// level down it straddles the quarters: beyond kQuarteringPaysAbove candidates
// (a split of a tenth of a second), quartering goes on while it costs at most
// kQuarteringSlack times the split it replaces (a 78k-triangle asset had
// splits of 31k candidates, 100 s each): at most
// kQuarteringSlack^max_subdivision times the work in all.
constexpr int kQuarteringPaysAbove = 1024;
constexpr double kQuarteringSlack = 1.25;
bool quartering_pays(std::size_t count, const std::vector<std::vector<int>>& quarters) {
  double cost = 0.0;
  for (const std::vector<int>& q : quarters) cost += double(q.size()) * double(q.size());
  const double slack = count > std::size_t(kQuarteringPaysAbove) ? kQuarteringSlack : 1.0;
  return cost <= slack * double(count) * double(count);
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
constexpr double kSectionMergeUlps = 16.0 * kDoubleEpsilon;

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

// A beam whose true rays take more than this share of its light off its
// fragments lands as its fitted apex has it (see LightPass::measure_parts).
constexpr double kRecutMinShare = 0.5;

// On a smooth triangle a child's apex is fit_pencil's rather than its rays'
// lines' nearest point only where it misses them by less than 1 / this of
// that point's angle: where the lines' point fails outright (nearly parallel
// pencils, whose lines come closest anywhere, often at the surface: pinholes
// on a smooth pool's floor). Where both fit about as well (the strongly
// focused pencils inside a glass ball) the lines' point is where the rays
// come closest, and their landing follows it better: with 1 or 2 here, the
// default scene's caustic was speckled with misplaced pieces.
constexpr double kPencilMargin = 4.0;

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
  // The true rays crossed a focus on the way (their hits wind the other way):
  // the footprint's section is `frame` reversed.
  bool crossed = false;
  // The fragment as split, when the recut changed it (see measure_parts).
  std::optional<ConvexPolygon> as_split;
  double density = 1.0;
  // A curved beam's recut fragment shows its light through its section
  // (Footprint::source): its density is then the beam's measure of what the
  // fan triangles' affine maps take it back to there, over the apex's
  // measure of it. `fan` is the fan triangle a carried piece lies in, 0 for
  // a whole fragment (which may span several).
  bool through_source = false;
  int fan = 0;

  // The recut fragment's section as its footprint keeps it: positively
  // oriented from the beam's apex.
  ConvexPolygon section() const {
    ConvexPolygon s = *frame;
    if (crossed) std::reverse(s.v.begin(), s.v.end());
    return s;
  }
};

// A footprint while its beam is booked: its pieces arrive fragment by
// fragment, and it is stored in an arena once the beam is done.
struct FootprintDraft {
  Footprint record;  // its views are set when it is stored
  ConvexPolygon section, source;
  int fan = 0;  // the fan triangle of the section shown through (Footprint::source), or 0
  std::optional<PointPlane> medium_entry;
  std::vector<ConvexPolygon> pieces;
};

// Where a split's outcomes go while its beam is booked: what ends is booked
// in the ledger (and counted towards the progress report), child beams are
// collected to be traced next, and footprints drafted until the beam is done.
struct SplitSink {
  explicit SplitSink(BeamResult& result) : out(result) {}
  BeamResult& out;
  std::vector<Beam> children;  // reflected and refracted
  std::vector<FootprintDraft> drafts;
  double ended = 0.0;  // flux whose path ended here, for the progress report

  void escape(const Spectrum& f) { out.ledger.escaped += f, ended += sum(f); }
  void absorb(const Spectrum& f) { out.ledger.absorbed += f, ended += sum(f); }
  // Light a medium took: `scattered_share` of it scattered, the rest absorbed.
  void lose(const Spectrum& f, const Spectrum& scattered_share) {
    const Spectrum s = f * scattered_share;
    out.ledger.scattered += s;
    out.ledger.absorbed += f - s;
    ended += sum(f);
  }
  void deposit(const Spectrum& f) { out.ledger.deposited += f, ended += sum(f); }
  void cull(const Spectrum& f) { out.ledger.culled += f, ++out.stats.culled, ended += sum(f); }
  void truncate(const Spectrum& f) { out.ledger.truncated += f, ++out.stats.truncated, ended += sum(f); }
  // Light a shading normal's adjoint added (or, negative, took): more to end.
  void gain(const Spectrum& f) { out.ledger.shading_gain += f, ended -= sum(f); }
  void spawned(const Beam& child) { count_spawned(child, out.stats); }
  static void count_spawned(const Beam& child, TraceStats& stats) {
    ++(child.kind == BeamKind::Reflected ? stats.reflected : stats.refracted);
    if (child.converging) ++stats.converging;
    stats.max_generation = std::max(stats.max_generation, child.generation);
  }
};

// A fragment as the stages that book it see it: the beam whose light lands
// on it, its triangle's side and material, how the light lands (see
// LightPass::land), and the factor `scale` by which its measure is multiplied
// to carry its part of the beam's flux (the partition's correction times the
// landing's density).
struct FragmentHit {
  const Beam& beam;
  int triangle;
  const Triangle& tri;
  const Material& material;
  bool front;
  const Landing& at;
  double scale;

  // The direction of the beam's light arriving at q, a point of the fragment:
  // its true ray where it has them, else the apex's.
  Vec3 incoming(const Vec3& q) const {
    if (at.frame && !beam.rays.empty()) return interpolate_ray(*at.frame, beam.rays, q);
    return glm::normalize(beam.travel(q));
  }
  // A smooth triangle's specular interactions use its shading normals.
  bool smooth() const { return tri.shading >= 0; }
};

// A child's true ray at one of its corners, or nothing when it has none.
using RayAt = std::function<std::optional<Vec3>(const Vec3&)>;

// The light pass over one scene: trace(beam) follows a primary beam and all it
// spawns, depth first, and returns what it booked.
class LightPass {
 public:
  LightPass(const Scene& scene, const TraceOptions& options, std::vector<double> light_flux)
      : scene_(scene), options_(options), media_(scene.media()), light_flux_(std::move(light_flux)) {
    for (double f : light_flux_) total_flux_ += f;
  }

  // The arenas the footprints lie in, handed over once the pass is done.
  std::vector<FootprintArena> take_arenas() {
    std::vector<FootprintArena> out;
    for (FootprintArena& a : arenas_) out.push_back(std::move(a));
    return out;
  }

  // Traces `beam` and everything it spawns.
  BeamResult trace(const Beam& beam) {
    const KernelScope kernel(options_.kernel);  // per thread, and this runs as a task on any of them
    BeamResult out;
    if (over_budget(beam, out)) return out;
    const PredicateStats before = predicate_stats();
    std::vector<int> candidates;
    beam_candidates(scene_.triangles, scene_.bvh, beam, candidates);
    out.count_predicates(before);
    out.append(trace(beam, candidates));
    return out;
  }

 private:
  // Traces `beam`, whose candidate triangles are `candidates`: quartered while
  // it has too many of them and that pays (see quartering_pays), else split,
  // its parts booked and its children traced. The stages of a split, in order.
  BeamResult trace(const Beam& beam, const std::vector<int>& candidates) {
    const KernelScope kernel(options_.kernel);
    BeamResult out;
    if (std::optional<std::vector<BeamResult>> quarters = trace_quarters(beam, candidates, out)) {
      out.stats.subdivided = 1;
      out.append(*quarters);
      return out;
    }
    const PredicateStats before = predicate_stats();
    // A converging beam that meets nothing on the way to its focus (it has no
    // candidate, exactly: see Bvh::query_cone) is not split: all of it
    // reaches the focus, and its light goes on past it.
    const bool passes = beam.converging && candidates.empty();
    SplitResult split;
    if (passes) normalise_against(split.escaped.emplace_back(beam.base()), beam.apex);
    else split = split_beam(scene_.triangles, candidates, beam);
    if (!passes) count_split(split, out.stats);
    const PredicateStats in_split = predicate_stats() - before;
    report_progress(0.0, !passes);
    if (beam.finer) {
      const bool unhindered = lands_unhindered(beam, split);
      out.count_predicates(before);
      if (options_.on_split) {
        BeamResult none;
        notify(beam, candidates, split, SplitSink{none}, in_split, !passes);
      }
      std::vector<BeamResult> parts = unhindered ? land_finer(beam, candidates, split) : trace_finer(beam);
      out.append(parts);
      return out;
    }
    book(beam, candidates, split, passes ? 0.0 : 1.0, !passes, before, in_split, out);
    return out;
  }

  // Books `split`, the partition of `beam` (its candidates `candidates`,
  // `spent` of its budget; the predicates counted from `before`, the split's
  // own `in_split`), and traces the children it spawns.
  void book(const Beam& beam, const std::vector<int>& candidates, SplitResult& split, double spent, bool was_split,
            const PredicateStats& before, const PredicateStats& in_split, BeamResult& out) {
    SplitSink sink{out};
    std::optional<SplitResult> observed;  // booking moves fragments into footprints: an observer sees a copy
    if (options_.on_split) observed = split;
    const PartFluxes parts = measure_parts(beam, split);
    const double scale = partition_scale(beam, parts, sink);
    book_escaped(beam, split, parts, scale, sink);
    book_fragments(beam, split, parts, scale, sink);
    store_footprints(beam, sink);
    name_children(beam, sink.children);
    share_budget(beam, spent, sink.children);
    out.count_predicates(before);
    if (observed) notify(beam, candidates, *observed, sink, in_split, was_split);
    report_progress(sink.ended, false);
    std::vector<BeamResult> children = trace_children(sink.children);
    out.append(children);
  }

  // Whether a beam standing for finer ones (Beam::finer) may land them on its
  // split: it meets only triangles nothing hides any of (Fragment::unhidden),
  // nothing of it escapes, each finer true ray lands on one of those
  // triangles, and within the tolerance (of the size of its own true rays'
  // landing there) of where its own rays would put it. Each finer beam then
  // lands on those triangles as the split found them (land_finer). Either
  // answer books the light exactly: this only chooses the cheaper way.
  bool lands_unhindered(const Beam& beam, const SplitResult& split) const {
    if (split.fragments.empty() || !split.escaped.empty()) return false;
    const ConvexPolygon frame = beam.ray_base();
    std::size_t rays = 0, landed = 0;
    for (const Beam& f : *beam.finer) rays += f.corners.size();
    std::vector<bool> done(rays, false);
    std::vector<int> planes;
    for (const Fragment& frag : split.fragments) {
      if (!frag.unhidden) return false;
      if (std::find(planes.begin(), planes.end(), frag.triangle) != planes.end()) continue;
      planes.push_back(frag.triangle);
      const Triangle& tri = scene_.triangles[frag.triangle];
      const Vec3 n = tri.normal();
      const std::optional<ConvexPolygon> truth = ray_hits(frame, beam.rays, tri.v[0], n);
      if (!truth) return false;
      double size = 0.0;
      for (std::size_t k = 0; k < truth->v.size(); ++k)
        size = std::max(size, glm::length(truth->v[k] - truth->v[(k + 1) % truth->v.size()]));
      ConvexPolygon on{{tri.v[0], tri.v[1], tri.v[2]}};
      orient_positive(on, beam.apex);
      std::size_t i = 0;
      for (const Beam& f : *beam.finer) {
        const ConvexPolygon from = f.ray_base();
        const std::optional<ConvexPolygon> hits = ray_hits(from, f.rays, tri.v[0], n);
        for (std::size_t k = 0; k < from.v.size(); ++k, ++i) {
          if (done[i] || !hits) continue;
          bool inside = true;
          for (std::size_t e = 0; e < 3 && inside; ++e)
            inside = PointPlane{beam.apex, on.v[e], on.v[(e + 1) % 3]}.side(hits->v[k]) != Sign::Negative;
          if (!inside) continue;
          if (!(glm::length(hits->v[k] - interpolate(frame, truth->v, from.v[k])) <= options_.tolerance * size))
            return false;
          done[i] = true;
          ++landed;
        }
      }
    }
    return landed == rays;
  }

  // The split of `part`, a finer beam of one whose split `whole` it lands on
  // (see lands_unhindered): on each triangle met, the part of it in its cone
  // (beyond its near plane); nothing where those parts' measures do not add up
  // to its own within the tolerance (its cone reaches past them, or they
  // overlap as seen from its apex): it is then split itself.
  std::optional<SplitResult> split_within(const Beam& part, const SplitResult& whole) const {
    SplitResult split;
    double total = 0.0;
    std::vector<int> planes;
    for (const Fragment& frag : whole.fragments) {
      if (std::find(planes.begin(), planes.end(), frag.triangle) != planes.end()) continue;
      planes.push_back(frag.triangle);
      const Triangle& tri = scene_.triangles[frag.triangle];
      std::optional<ConvexPolygon> cut = ray_hits(part.base(), part.apex, part.converging, tri.v[0], tri.normal());
      if (!cut) continue;
      orient_positive(*cut, part.apex);
      *cut = within_triangle(std::move(*cut), tri, part.apex);
      if (part.near && !cut->empty()) *cut = clip(*cut, *part.near);
      normalise_against(*cut, part.apex);
      if (cut->empty()) continue;
      total += measure(part, *cut);
      split.fragments.push_back(Fragment{frag.triangle, std::move(*cut), frag.front, frag.whole, true});
    }
    const double m = measure(part, part.base());
    if (split.fragments.empty() || !(std::abs(total - m) <= options_.tolerance * m)) return std::nullopt;
    return split;
  }

  // The finer beams of `beam` landed on its split `whole` (see
  // lands_unhindered): each booked with its own parts of it, found without a
  // split of its own; those standing for finer ones in turn land theirs on
  // it too where that holds.
  std::vector<BeamResult> land_finer(const Beam& beam, const std::vector<int>& candidates, const SplitResult& whole) {
    std::vector<Beam> parts = named_finer(beam);
    std::vector<BeamResult> results(parts.size());
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const Beam& part = parts[i];
      BeamResult& out = results[i];
      SplitSink::count_spawned(part, out.stats);
      std::optional<SplitResult> split = split_within(part, whole);
      std::vector<BeamResult> finer;
      if (!split) out.append(trace(part));
      else if (part.finer && lands_unhindered(part, *split)) finer = land_finer(part, candidates, *split);
      else if (part.finer) finer = trace_finer(part);
      else {
        ++out.stats.landed_unsplit;
        book(part, candidates, *split, 0.0, false, predicate_stats(), PredicateStats{}, out);
      }
      out.append(finer);
    }
    return results;
  }

  // A beam left with less than one beam of the budget (see
  // TraceOptions::max_beams) is not traced: what it carries is booked as
  // truncated. Primary beams are always traced.
  bool over_budget(const Beam& beam, BeamResult& out) const {
    if (beam.generation == 0 || !(beam.budget < 1.0)) return false;
    out.ledger.truncated += beam.intensity * measure(beam, beam.base());
    ++out.stats.truncated;
    ++out.stats.over_budget;
    return true;
  }

  // The beam's quarters traced, when it has more than max_candidates
  // candidates and quartering pays; nothing (the beam is to be split whole)
  // otherwise. The quarters' candidates are found here, to decide.
  std::optional<std::vector<BeamResult>> trace_quarters(const Beam& beam, const std::vector<int>& candidates,
                                                        BeamResult& out) {
    if (int(candidates.size()) <= options_.max_candidates || beam.subdivision >= options_.max_subdivision)
      return std::nullopt;
    const PredicateStats before = predicate_stats();
    std::vector<Beam> quarters = quarter(beam);
    for (Beam& q : quarters) carry_arrival(q);
    std::vector<std::vector<int>> quarter_candidates(quarters.size());
    for (std::size_t i = 0; i < quarters.size(); ++i)
      beam_candidates(scene_.triangles, scene_.bvh, quarters[i], quarter_candidates[i]);
    out.count_predicates(before);
    if (!quartering_pays(candidates.size(), quarter_candidates)) return std::nullopt;
    std::vector<BeamResult> parts(quarters.size());
    tbb::parallel_for(std::size_t(0), quarters.size(),
                      [&](std::size_t i) { parts[i] = trace(quarters[i], quarter_candidates[i]); });
    return parts;
  }

  // The finer beams a beam stands for, named for it, sharing what is left of
  // its budget.
  std::vector<Beam> named_finer(const Beam& beam) const {
    std::vector<Beam> parts = *beam.finer;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      parts[i].id = beam.id + ".p" + std::to_string(i);
      parts[i].parent = beam.parent;
    }
    share_budget(beam, 1.0, parts);
    return parts;
  }

  // Those traced instead of it.
  std::vector<BeamResult> trace_finer(const Beam& beam) {
    const std::vector<Beam> parts = named_finer(beam);
    std::vector<BeamResult> results = trace_children(parts);
    for (std::size_t i = 0; i < parts.size(); ++i) SplitSink::count_spawned(parts[i], results[i].stats);
    return results;
  }

  std::vector<BeamResult> trace_children(const std::vector<Beam>& children) {
    std::vector<BeamResult> parts(children.size());
    tbb::parallel_for(std::size_t(0), children.size(), [&](std::size_t i) { parts[i] = trace(children[i]); });
    return parts;
  }

  static void count_split(const SplitResult& split, TraceStats& stats) {
    stats.beams = 1;
    stats.candidates = split.candidates;
    stats.fragments = split.fragments.size();
    stats.escaped_pieces = split.escaped.size();
  }

  // The flux of each part of a split before its partition is corrected: the
  // escaped pieces', and the fragments' where the beam's light lands on them
  // (see land, which may recut them). `split_total` is the measure of the
  // split's own parts, before any recut.
  struct PartFluxes {
    std::vector<Spectrum> escaped, fragments;
    std::vector<Landing> landings;
    double total = 0.0, split_total = 0.0;
  };
  PartFluxes measure_parts(const Beam& beam, SplitResult& split) const {
    PartFluxes parts;
    for (const ConvexPolygon& piece : split.escaped) {
      const double m = section_measure(beam, piece);
      parts.escaped.push_back(beam.intensity * m);
      parts.total += m;
    }
    parts.split_total = parts.total;
    const double escaped = parts.total;
    const std::vector<int> fans = cut_along_fan(beam, split.fragments);
    for (std::size_t i = 0; i < split.fragments.size(); ++i) {
      Fragment& frag = split.fragments[i];
      const double m = measure(beam, frag.polygon);
      parts.split_total += m;
      land_part(beam, frag, m, fans[i], parts);
    }
    // The true rays may move a beam's light between its fragments, and off
    // them onto its neighbours' (whose recuts take it in); where they take
    // most of it off, the fitted apex is too far from them for the recut to be
    // trusted (the partition's correction would hand the light to what is
    // left, slivers as like as not), and the beam lands as its apex has it.
    if (!beam.rays.empty() && parts.total < kRecutMinShare * parts.split_total) {
      std::vector<Landing> landed;
      landed.swap(parts.landings);
      parts.total = escaped;
      parts.fragments.clear();
      for (std::size_t i = 0; i < split.fragments.size(); ++i) {
        Fragment& frag = split.fragments[i];
        if (landed[i].as_split) frag.polygon = std::move(*landed[i].as_split);
        land_part(beam, frag, measure(beam, frag.polygon), 0, parts);
      }
    }
    return parts;
  }

  // The partial fragments of a curved beam (see land) cut along the
  // diagonals of its section's fan from corner 0 (the triangles on which its
  // ray field is affine: ray_field.h), as the splitter cuts: exactly, with
  // the pieces sharing their new vertices. Returns the fan triangle of each
  // fragment (1 for all when nothing is cut).
  static std::vector<int> cut_along_fan(const Beam& beam, std::vector<Fragment>& fragments) {
    const std::size_t n = beam.corners.size();
    if (!beam.curved || n <= 3) return std::vector<int>(fragments.size(), 1);
    std::vector<Fragment> cut;
    std::vector<int> fans;
    for (Fragment& frag : fragments) {
      if (frag.whole) {
        cut.push_back(std::move(frag));
        fans.push_back(1);
        continue;
      }
      // Fan triangle j holds what lies on the positive side of the plane
      // through the apex, corner j + 1 and corner 0, of what is left.
      ConvexPolygon rest = std::move(frag.polygon);
      for (std::size_t j = 1; j + 1 < n && !rest.empty(); ++j) {
        ConvexPolygon piece, beyond;
        if (j + 2 < n) split(rest, PointPlane{beam.apex, beam.corners[j + 1], beam.corners[0]}, &piece, &beyond);
        else piece = std::move(rest);
        normalise_against(piece, beam.apex);
        if (!piece.empty()) {
          Fragment& p = cut.emplace_back(frag);
          p.polygon = std::move(piece);
          fans.push_back(int(j));
        }
        rest = std::move(beyond);
      }
    }
    fragments = std::move(cut);
    return fans;
  }

  // Adds fragment `frag` (of measure m as split) to `parts` as it lands (see
  // land; `fan` 0: as its apex has it).
  void land_part(const Beam& beam, Fragment& frag, double m, int fan, PartFluxes& parts) const {
    const Landing& at = parts.landings.emplace_back(land(beam, frag, fan));
    if (at.recut) m = measure(beam, frag.polygon) * at.density;
    parts.fragments.push_back(beam.intensity * m);
    parts.total += m;
  }

  // The parts partition the beam, so their fluxes add up to the beam's to
  // rounding; on slivers (width w at distance |x|) rounding is 1e-16 |x| / w,
  // and down a chain of slivers it would compound. Each beam's parts are
  // therefore scaled to carry exactly what the beam carries: the factor is
  // returned, and the largest correction reported (as the audits measure it,
  // splitter.h: for a needle, relative to its width squared; that is at most
  // |scale - 1|, so it is worked out only when it may raise the maximum).
  // Recut fragments (see land) carry what the true rays bring them: their flux
  // too is scaled to add up to the beam's (the correction reported is the
  // split's own). A beam whose every part vanished as degenerate (no wider
  // than rounding) ends here: what it carried is booked as culled.
  double partition_scale(const Beam& beam, const PartFluxes& parts, SplitSink& sink) const {
    const double carried = measure(beam, beam.base());
    if (!(parts.total > 0.0)) sink.cull(beam.intensity * carried);
    const double scale = parts.total > 0.0 ? carried / parts.total : 1.0;
    const double split_scale = parts.split_total > 0.0 ? carried / parts.split_total : 1.0;
    // Near 1 only where the measures are well conditioned: with the light
    // within rounding of a surface (the degeneracy suite's light on a floor 1
    // km from the origin) the parts' measures miss the beam's by a third while
    // the exact referee finds the partition exact. Finite, and not negative, always.
    FRUSTRA_DCHECK(std::isfinite(scale) && scale >= 0.0, "a split's partition correction is not finite and non-negative");
    double& reported = sink.out.stats.max_partition_error;
    if (std::abs(split_scale - 1.0) > reported)
      reported = std::max(reported, std::abs(split_scale - 1.0) * beam_measure(beam.base(), beam.apex) /
                                        measure_scale(beam));
    return scale;
  }

  // What meets nothing escapes; a converging beam's light goes on past its focus.
  // In a medium, what escapes is what is left of it where it leaves the
  // medium's box (the fog's; a solid's interior has none, and takes it all).
  void book_escaped(const Beam& beam, const SplitResult& split, const PartFluxes& parts, double scale,
                    SplitSink& sink) const {
    const bool in_medium = attenuates(beam);
    for (std::size_t i = 0; i < parts.escaped.size(); ++i) {
      const Spectrum flux = parts.escaped[i] * scale;
      if (scatters(beam)) record_shaft(beam, split.escaped[i], -1, scale, sink);
      if (beam.converging) go_past_focus(beam, split.escaped[i], flux, sink);
      else if (!in_medium) sink.escape(flux);
      else {
        const Spectrum left = attenuated_flux(beam, split.escaped[i], flux, true);
        sink.lose(flux - left, medium_of(beam).scattered_share());
        sink.escape(left);
      }
    }
  }

  // The medium the beam travels in, and whether it takes light or scatters
  // it. A solid's interior counts once the beam entered it (has a start);
  // the fog from the light on.
  const Medium& medium_of(const Beam& beam) const { return media_[std::size_t(beam.medium + 1)]; }
  bool attenuates(const Beam& beam) const {
    return (beam.medium < 0 || beam.start) && medium_of(beam).attenuates();
  }
  bool scatters(const Beam& beam) const { return (beam.medium < 0 || beam.start) && medium_of(beam).scatters(); }
  LightPath light_path(const Beam& beam) const {
    return {beam.apex, beam.converging, beam.start ? &*beam.start : nullptr, scene_.medium_box(beam.medium)};
  }

  // The shaft the beam lights through `section` (a fragment on `triangle`, or
  // an escaped piece: -1), its intensity scaled by `scale` as its flux is.
  void record_shaft(const Beam& beam, const ConvexPolygon& section, int triangle, double scale,
                    SplitSink& sink) const {
    // Fragments come from the splitter in either winding: the shaft's sides
    // face inwards only in the beam's (exactly decided). A repeated vertex
    // would give a side no plane; a section with fewer than three distinct
    // ones has no volume.
    ConvexPolygon oriented;
    for (const Vec3& v : section.v)
      if (oriented.v.empty() || v != oriented.v.back()) oriented.v.push_back(v);
    while (oriented.v.size() > 1 && oriented.v.back() == oriented.v.front()) oriented.v.pop_back();
    if (oriented.empty()) return;
    orient_positive(oriented, beam.apex);
    Shaft& s = sink.out.shafts.emplace_back();
    s.apex = beam.apex;
    s.converging = beam.converging;
    s.section = std::move(oriented.v);
    s.triangle = triangle;
    s.near = beam.near;
    s.start = beam.start;
    s.intensity = beam.intensity * scale;
    s.axis = beam.axis;
    s.light = beam.light;
    s.medium = beam.medium;
  }

  // The light of a converging beam that meets nothing on the way to its apex
  // crosses there and goes on as a beam diverging from it, through the image of
  // the escaped piece in the apex (reversed: the image winds the other way).
  // It has no near plane: past the focus, anything in its cone can be hit,
  // the surface that focused it too. Not a new generation: no surface met it.
  void go_past_focus(const Beam& beam, const ConvexPolygon& piece, const Spectrum& flux, SplitSink& sink) const {
    const Vec3& focus = beam.apex.p;
    ConvexPolygon section;
    for (auto p = piece.v.rbegin(); p != piece.v.rend(); ++p) section.v.push_back(2.0 * focus - *p);
    clean_section(section, beam.apex);
    if (section.empty()) return sink.cull(flux);
    Beam child = beam;
    child.finer.reset();
    child.kind = BeamKind::PastFocus;
    child.converging = false;
    child.near.reset();
    child.corners = std::move(section.v);
    // Each corner's true ray is the one through its mirror image, where it
    // left the piece (a line through the focus only where the focus is
    // perfect: an astigmatic pencil's rays pass beside it).
    child.rays.clear();
    child.ray_origins.clear();
    if (!beam.rays.empty()) {
      const ConvexPolygon frame = beam.base();
      const ConvexPolygon origins = beam.ray_base();
      for (const Vec3& q : child.corners) {
        child.rays.push_back(interpolate_ray(frame, beam.rays, 2.0 * focus - q));
        child.ray_origins.push_back(interpolate(frame, origins.v, 2.0 * focus - q));
      }
    }
    if (beam.axis) child.axis = -*beam.axis;  // w from the apex now runs with the light
    const double m = measure(child, child.base()), whole = measure(beam, beam.base());
    if (!(m > 0.0) || !(whole > 0.0)) return sink.cull(flux);
    child.intensity = flux / m;
    // Through the focus the section's light is turned over with the section:
    // as from the arrival's apex mirrored in the focus.
    if (beam.arrived) {
      ArrivedLight a = *beam.arrived;
      a.apex = a.apex.at_infinity ? Apex::infinite(-a.apex.p) : Apex(2.0 * focus - a.apex.p);
      if (a.axis) a.axis = -*a.axis;
      set_arrival(child, a, m);
    }
    child.share = beam.share * m / whole;
    ++sink.out.stats.past_focus;
    sink.children.push_back(std::move(child));
  }

  // Each fragment by the surface it lands on (book_fragment), through the
  // medium the beam travels in if that attenuates (book_in_medium).
  void book_fragments(const Beam& beam, SplitResult& split, const PartFluxes& parts, double scale,
                      SplitSink& sink) {
    const bool in_medium = attenuates(beam);
    for (std::size_t i = 0; i < split.fragments.size(); ++i) {
      Fragment& frag = split.fragments[i];
      if (frag.polygon.empty()) continue;  // recut to nothing (see land)
      const Triangle& tri = scene_.triangles[frag.triangle];
      const Landing& at = parts.landings[i];
      const FragmentHit hit{beam, frag.triangle, tri, scene_.materials[tri.material], frag.front, at,
                            scale * at.density};
      const Spectrum flux = parts.fragments[i] * scale;
      if (scatters(beam)) record_shaft(beam, frag.polygon, frag.triangle, hit.scale, sink);
      if (in_medium) book_in_medium(hit, frag.polygon, flux, sink);
      else book_fragment(hit, frag.polygon, flux, 1.0, sink);
    }
  }

  // Fragments of one triangle in one beam form one footprint.
  void store_footprints(const Beam& beam, SplitSink& sink) {
    FootprintArena& arena = arenas_.local();
    for (const FootprintDraft& d : sink.drafts)
      sink.out.footprints.push_back(
          &arena.add(d.record, beam.id, d.section, d.source, d.medium_entry ? &*d.medium_entry : nullptr, d.pieces));
  }

  static void name_children(const Beam& beam, std::vector<Beam>& children) {
    for (std::size_t i = 0; i < children.size(); ++i) {
      children[i].id = beam.id + "." + std::to_string(i);
      children[i].parent = beam.id;
    }
  }

  // The children share what is left of the beam's budget, less the split it
  // spent (`spent`: 1, or 0 for a beam passed through its focus unsplit), by
  // the flux they carry.
  void share_budget(const Beam& beam, double spent, std::vector<Beam>& children) const {
    if (!std::isfinite(beam.budget)) return;
    std::vector<double> flux;
    double spawned = 0.0;
    for (const Beam& c : children) spawned += flux.emplace_back(magnitude(c.intensity) * measure(c, c.base()));
    for (std::size_t i = 0; i < children.size(); ++i)
      children[i].budget = spawned > 0.0 ? std::max(0.0, beam.budget - spent) * flux[i] / spawned : 0.0;
  }

  // Shows the split to the options' observer: what it booked and spawned.
  void notify(const Beam& beam, const std::vector<int>& candidates, const SplitResult& split, const SplitSink& sink,
              const PredicateStats& in_split, bool was_split) const {
    options_.on_split({beam, candidates, split, sink.out.ledger, sink.children, in_split, was_split});
  }

  void report_progress(double ended, bool split) {
    const std::uint64_t beams = beams_split_.fetch_add(split ? 1 : 0) + (split ? 1 : 0);
    if (!options_.progress || !(total_flux_ > 0.0)) return;
    const double done = done_.fetch_add(ended) + ended;
    options_.progress(std::min(1.0, done / total_flux_), beams);
  }

  // The beam's measure of `poly` (solid angle or cross-section, weighted by a
  // spot's falloff): its flux through `poly` is its intensity times this.
  double measure(const Beam& beam, const ConvexPolygon& poly) const {
    return falloff_measure(scene_.lights[beam.light], beam.axis, poly, beam.apex);
  }

  // The flux per unit intensity of `beam` through `poly`, a region of its
  // section: its measure, or the measure its light arrived by (Beam::arrived).
  double section_measure(const Beam& beam, const ConvexPolygon& poly) const {
    if (!beam.arrived) return measure(beam, poly);
    const ArrivedLight& a = *beam.arrived;
    return a.scale * falloff_measure(scene_.lights[beam.light], a.axis, poly, a.apex);
  }

  // Spreads a child's light over its section as `arrival` has it (see
  // Beam::arrived: a curved child of a beam from a true apex, make_child, and
  // light past a focus, go_past_focus), its scale set so that the section
  // carries the child's flux (`own`: its measure of its section); none where
  // either measure vanishes.
  void set_arrival(Beam& child, const ArrivedLight& arrival, double own) const {
    child.arrived = arrival;
    child.arrived->scale = 1.0;
    const double by_arrival = section_measure(child, child.base());
    if (by_arrival > 0.0 && own > 0.0) child.arrived->scale = own / by_arrival;
    else child.arrived.reset();
  }

  // A part of a beam's section whose light arrived unevenly (a quarter) carries
  // what arrived on it: its intensity, share and budget, set by its measure,
  // are set by that, and its scale to its own measure over the arrival's.
  void carry_arrival(Beam& part) const {
    if (!part.arrived) return;
    const double carried = section_measure(part, part.base()), own = measure(part, part.base());
    if (!(carried > 0.0) || !(own > 0.0)) return;
    const double ratio = carried / own;
    part.intensity *= ratio;
    part.share *= ratio;
    part.budget *= ratio;
    part.arrived->scale /= ratio;
  }

  // How the light of `beam` lands on `frag`; for a beam with true rays, a
  // whole fragment is recut to where they land: its triangle clipped by the
  // planes through the apex and the true rays' hits on its plane (on that
  // plane, the lines through the hits, which two beams sharing a side share),
  // carrying the flux the true rays bring it. Where something in front took
  // part of a fragment, the split's shadow lines are the apex's: the fragment
  // stays as it is, unless a smooth surface bent the beam's rays (its fit may
  // be far from them): then it is carried to where its true rays take it, by
  // the affine map of fan triangle `fan` of the section (corners 0, fan,
  // fan + 1; see cut_along_fan). `fan` 0: the apex's landing.
  Landing land(const Beam& beam, Fragment& frag, int fan) const {
    Landing at;
    if (beam.rays.empty()) return at;
    const Triangle& tri = scene_.triangles[frag.triangle];
    const Vec3 n = tri.normal();
    const ConvexPolygon section = beam.base();
    std::optional<ConvexPolygon> cone = ray_hits(section, beam.apex, beam.converging, tri.v[0], n);
    std::optional<ConvexPolygon> truth = ray_hits(beam.ray_base(), beam.rays, tri.v[0], n);
    if (!cone) return at;
    at.frame = std::move(cone);
    const bool carried = !frag.whole && beam.curved;
    if (fan == 0 || (!frag.whole && !carried) || !truth) return at;
    // What is carried maps by a fan triangle only (the map is affine on it).
    const ConvexPolygon from = carried ? ConvexPolygon{{at.frame->v[0], at.frame->v[fan], at.frame->v[fan + 1]}}
                                       : *at.frame;
    const ConvexPolygon to = carried ? ConvexPolygon{{truth->v[0], truth->v[fan], truth->v[fan + 1]}} : *truth;
    // Where the true rays cross a focus (or a focal line) before the plane and
    // the apex's do not, their hits wind the other way: the light lands on
    // them all the same, the pencil turned over.
    const double winding = glm::dot(vector_area(*truth), n) * glm::dot(vector_area(*at.frame), n);
    const double map_winding = glm::dot(vector_area(to), n) * glm::dot(vector_area(from), n);
    if (!(winding != 0.0) || !(map_winding != 0.0)) return at;
    const bool crossed = winding < 0.0;
    ConvexPolygon recut;
    if (carried) {
      // The fragment's image under the affine map of the apex's hits onto the
      // true ones, on the triangle.
      const Triangle map{{from.v[0], from.v[1], from.v[2]}};
      for (const Vec3& x : frag.polygon.v) {
        const Vec3 b = map.barycentric(x);
        recut.v.push_back(to.v[0] * b[0] + to.v[1] * b[1] + to.v[2] * b[2]);
      }
      // The image winds as the fragment does unless the map turns it over
      // (judged on the map, not on the image's first corner: a vertex of the
      // fragment's on an edge of it may map a rounding step off that edge).
      if (map_winding < 0.0) std::reverse(recut.v.begin(), recut.v.end());
      recut = within_triangle(std::move(recut), tri, beam.apex);
    } else {
      recut = ConvexPolygon{{tri.v[0], tri.v[1], tri.v[2]}};
      orient_positive(recut, beam.apex);
      const std::size_t m = truth->v.size();
      for (std::size_t k = 0; k < m && !recut.empty(); ++k) {
        const Vec3 &p = truth->v[k], &q = truth->v[(k + 1) % m];
        recut = clip(recut, crossed ? PointPlane{beam.apex, q, p} : PointPlane{beam.apex, p, q});
      }
    }
    normalise_against(recut, beam.apex);
    if (recut.empty()) {
      // The true rays miss the triangle: their light lands on its neighbours.
      at.as_split = std::move(frag.polygon);
      frag.polygon.v.clear();
      at.recut = true;
      return at;
    }
    // The apex's rays through the section (or its fan triangle) cover its
    // hits `from`; the true rays cover `to`: so much denser (or sparser) is
    // their light.
    const double m_cone = measure(beam, from), m_true = measure(beam, to);
    if (!(m_cone > 0.0) || !(m_true > 0.0)) return at;
    at.as_split = std::move(frag.polygon);
    frag.polygon = std::move(recut);
    at.frame = std::move(truth);
    at.recut = true;
    at.crossed = crossed;
    if (!beam.curved) {
      at.density = m_cone / m_true;
      return at;
    }
    // A curved beam's light spreads as its true rays take it, not as its
    // fitted apex would: the flux it brings is what the maps take back to its
    // section (fan_pieces), and its footprint shows it so.
    at.through_source = true;
    at.fan = carried ? fan : 0;
    double back_measure = 0.0;
    for (const auto& [piece, j] : fan_pieces(beam, at, frag.polygon)) {
      ConvexPolygon back;
      const Triangle map{{at.frame->v[0], at.frame->v[j], at.frame->v[j + 1]}};
      for (const Vec3& x : piece.v) {
        const Vec3 b = map.barycentric(x);
        back.v.push_back(beam.corners[0] * b[0] + beam.corners[j] * b[1] + beam.corners[j + 1] * b[2]);
      }
      back_measure += section_measure(beam, back);
    }
    const double m_apex = measure(beam, frag.polygon);
    at.density = m_apex > 0.0 ? back_measure / m_apex : 0.0;
    return at;
  }

  // A curved beam's recut fragment `poly` (see land) cut along the diagonals
  // of the fan of its landing `at.frame` from its first vertex, each piece
  // with its fan triangle j (vertices 0, j, j + 1): on each, the map back to
  // the section is one affine map. A carried piece lies in one already.
  static std::vector<std::pair<ConvexPolygon, int>> fan_pieces(const Beam& beam, const Landing& at,
                                                              const ConvexPolygon& poly) {
    const std::vector<Vec3>& f = at.frame->v;
    if (at.fan > 0) return {{poly, at.fan}};
    if (f.size() <= 3) return {{poly, 1}};
    std::vector<std::pair<ConvexPolygon, int>> out;
    ConvexPolygon rest = poly;
    for (std::size_t j = 1; j + 1 < f.size() && !rest.empty(); ++j) {
      ConvexPolygon piece, beyond;
      // The landing winds as the corners do seen from the apex, unless the
      // true rays crossed: the side of fan triangle j turns with it.
      if (j + 2 < f.size())
        split(rest, at.crossed ? PointPlane{beam.apex, f[0], f[j + 1]} : PointPlane{beam.apex, f[j + 1], f[0]}, &piece,
              &beyond);
      else piece = std::move(rest);
      normalise_against(piece, beam.apex);
      if (!piece.empty()) out.emplace_back(std::move(piece), int(j));
      rest = std::move(beyond);
    }
    return out;
  }

  // Where the light of a fragment (its polygon `piece`, carrying `flux`) goes
  // by how the surface responds (surface_optics.h): absorbed, reflected by a
  // mirror, split by glass, or deposited on a diffuse surface (as a piece of
  // the beam's footprint on the triangle: the last draft if that is on the
  // same side of it). `whole` is the fraction of its uncut fragment that the
  // piece is (see admit). A triangle with holes (an alpha mask) meets only its coverage's share of
  // the light: the rest passes on undeviated (pass_through). Its footprint
  // keeps the beam's irradiance, which the camera shows only where the mask
  // is solid: the two shares agree with the ledger on average.
  void book_fragment(const FragmentHit& hit, ConvexPolygon& piece, const Spectrum& flux, double whole,
                     SplitSink& sink) {
    const Material& mat = hit.material;
    const double c = hit.tri.coverage;
    if (c < 1.0) pass_through(hit, piece, flux * (1.0 - c), whole, sink);
    switch (surface_response(mat, hit.front)) {
      case SurfaceResponse::Absorbs:
        sink.absorb(flux * c);
        return;
      case SurfaceResponse::Mirror:
        sink.absorb(flux * c * (Spectrum(1.0) - mat.base_color));
        reflect(hit, piece, mat.base_color * c, flux, whole, 0, sink);
        return;
      case SurfaceResponse::Dielectric:
        split_by_glass(hit, piece, flux * c, whole, sink);
        return;
      case SurfaceResponse::Diffuse:
        sink.deposit(flux * c);
        draft_footprint(hit, std::move(piece), sink);
        return;
    }
  }

  // The share of a fragment's light that passes through its triangle's holes:
  // a child from the same apex, with the same rays, in the same medium, beyond
  // the triangle's plane.
  void pass_through(const FragmentHit& hit, const ConvexPolygon& piece, const Spectrum& kept, double whole,
                    SplitSink& sink) const {
    const Beam& beam = hit.beam;
    if (!admit(beam, kept, whole, sink)) return;
    RayAt ray_at;
    if (!beam.rays.empty()) ray_at = [&](const Vec3& q) -> std::optional<Vec3> { return hit.incoming(q); };
    std::optional<Beam> child = make_child(hit, BeamKind::Refracted, beam.apex, beam.converging, piece, beam.axis,
                                           kept, whole, ray_at, sink.out.stats.inside_out);
    if (child) child->medium = beam.medium;
    adopt(std::move(child), kept, sink);
  }

  void draft_footprint(const FragmentHit& hit, ConvexPolygon&& piece, SplitSink& sink) const {
    // A beam with true rays shows the light it booked: their density, times the
    // partition's scale, which hands on what the true rays took off the
    // split's fragments (see partition_scale). A footprint shown through its
    // section (a curved beam's, see Landing) takes the partition's scale only:
    // the fan triangles' maps give the rest.
    const bool through_source = hit.at.through_source;
    const double density = hit.beam.rays.empty() ? 1.0
                           : !through_source     ? hit.scale
                           : hit.at.density > 0.0 ? hit.scale / hit.at.density
                                                  : 0.0;  // a sliver that carries nothing
    if (!through_source) return footprint_draft(hit, density, 0, sink).pieces.push_back(std::move(piece));
    // Each piece within one fan triangle, on whose map the light is smooth,
    // in a footprint of that triangle's: where the true rays fold the landing
    // over (its fan triangles overlap), a point lies in pieces of two, and
    // each brings the light of its own preimage. Cut here, not kept from
    // land: in a medium the piece is a part of the fragment (attenuated_pieces).
    for (auto& [p, j] : fan_pieces(hit.beam, hit.at, piece))
      footprint_draft(hit, density, j, sink).pieces.push_back(std::move(p));
  }

  // The draft the pieces of `hit` with this density go to, shown as the apex
  // has them (`fan` 0) or through fan triangle `fan` of the section: the last
  // draft if it is for the same side of the same triangle and shows them so
  // (through a fan triangle, any of the trailing drafts for that side: a
  // fragment's pieces alternate between them), else a new one.
  FootprintDraft& footprint_draft(const FragmentHit& hit, double density, int fan, SplitSink& sink) const {
    std::vector<FootprintDraft>& drafts = sink.drafts;
    for (auto d = drafts.rbegin(); d != drafts.rend(); ++d) {
      if (d->record.triangle != hit.triangle || d->record.front != hit.front) break;
      if (d->record.density == density && d->fan == fan) return *d;
      if (fan == 0) break;
    }
    const Beam& beam = hit.beam;
    FootprintDraft& d = drafts.emplace_back();
    d.fan = fan;
    Footprint& f = d.record;
    f.triangle = hit.triangle;
    f.light = beam.light;
    f.front = hit.front;
    f.apex = beam.apex;
    f.density = density;
    f.intensity = beam.intensity;
    f.axis = beam.axis;
    f.converging = beam.converging;
    if (fan > 0) {
      f.arrived = beam.arrived;
      // The landing's fan triangle and the section's it came from, turned
      // over where the landing winds the other way seen from the apex (the
      // camera's half-open rule reads it as a positive cone): where the true
      // rays crossed a focus, or fold the landing over at this triangle.
      const std::vector<Vec3>& land = hit.at.frame->v;
      const std::size_t k[3] = {0, std::size_t(fan), std::size_t(fan) + 1};
      for (std::size_t i : k) {
        d.section.v.push_back(land[i]);
        d.source.v.push_back(beam.corners[i]);
      }
      const std::vector<Vec3>& t = d.section.v;
      if (orient3d(beam.apex, t[0], t[1], t[2]) == Sign::Negative) {
        std::reverse(d.section.v.begin(), d.section.v.end());
        std::reverse(d.source.v.begin(), d.source.v.end());
      }
    } else {
      d.section = hit.at.recut ? hit.at.section() : beam.base();
    }
    if (attenuates(beam)) {
      d.medium_entry = beam.start;
      f.extinction = medium_of(beam).extinction();
      f.in_fog = beam.medium < 0;
    }
    return d;
  }

  // What light arriving at a corner of a glass piece does there: its Fresnel
  // reflectance and its refracted ray (none: totally reflected). The cuts of
  // one fragment share their corners, and the child beams ask their corners'
  // rays again (corner_ray).
  struct CornerRay {
    Vec3 q;
    double reflectance;
    std::optional<Vec3> transmitted;
  };
  using CornerRays = std::vector<CornerRay>;

  // A glass fragment, refracted with the ior of the beam's band; light not
  // yet split into bands that meets dispersive glass is split here, one beam
  // per band from then on, each with its share of every channel (the shares
  // sum to one, so the flux is unchanged). `piece` carries `flux`.
  void split_by_glass(const FragmentHit& hit, const ConvexPolygon& piece, const Spectrum& flux, double whole,
                      SplitSink& sink) {
    if (!splits_into_bands(hit.material, hit.beam.band)) {
      CornerRays corners;
      refract(hit, piece, flux, whole, 0, sink, corners);
      return;
    }
    const double band_whole = whole / double(options_.bands.size());
    for (std::size_t k = 0; k < options_.bands.size(); ++k) {
      Beam banded = hit.beam;
      banded.band = int(k);
      banded.intensity *= options_.bands.colour[k];
      const FragmentHit band_hit{banded, hit.triangle, hit.tri, hit.material, hit.front, hit.at, hit.scale};
      CornerRays corners;
      refract(band_hit, piece, flux * options_.bands.colour[k], band_whole, 0, sink, corners);
    }
  }

  // A fragment reached through an attenuating medium (Beer-Lambert over the
  // path from where the beam's light entered it: see LightPath). On a diffuse
  // surface the footprint applies the transmittance exactly at each point;
  // the ledger and any child beams (which need one intensity) take it at the
  // centroids of pieces small enough that it varies by no more than the
  // tolerance over each. What the medium takes is booked as absorbed and
  // scattered, by the medium's albedo.
  void book_in_medium(const FragmentHit& hit, ConvexPolygon& polygon, const Spectrum& flux, SplitSink& sink) {
    const Beam& beam = hit.beam;
    std::vector<std::pair<ConvexPolygon, Spectrum>> pieces;
    attenuated_pieces(beam, polygon, false, 0, pieces);
    const std::vector<double> shares = measure_shares(beam, pieces);
    const Spectrum left = attenuated_flux(pieces, shares, flux);
    sink.lose(flux - left, medium_of(beam).scattered_share());
    if (surface_response(hit.material, hit.front) == SurfaceResponse::Diffuse) {
      book_fragment(hit, polygon, left, 1.0, sink);
      return;
    }
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      auto& [piece, t] = pieces[k];
      Beam tinted = beam;
      tinted.intensity *= t;
      const FragmentHit tinted_hit{tinted, hit.triangle, hit.tri, hit.material, hit.front, hit.at, hit.scale};
      book_fragment(tinted_hit, piece, flux * t * shares[k], shares[k], sink);
    }
  }

  // The share of a polygon's light that each of the pieces it was cut into
  // carries: their measures over their sum, so that the shares add up to one
  // however thin the polygon (a sliver's pieces measure rounding: measured
  // one by one, their fluxes need not add up to the polygon's). Equal shares
  // where every piece is degenerate.
  static const ConvexPolygon& polygon_of(const ConvexPolygon& p) { return p; }
  static const ConvexPolygon& polygon_of(const std::pair<ConvexPolygon, Spectrum>& p) { return p.first; }
  template <class Piece>
  std::vector<double> measure_shares(const Beam& beam, const std::vector<Piece>& pieces) const {
    std::vector<double> shares;
    double total = 0.0;
    for (const Piece& p : pieces) total += shares.emplace_back(std::max(measure(beam, polygon_of(p)), 0.0));
    for (double& s : shares) s = total > 0.0 ? s / total : 1.0 / double(shares.size());
    return shares;
  }

  // What is left of `flux`, the light through `pieces` (with their
  // transmittances: attenuated_pieces), each carrying its share of it
  // (measure_shares): exactly `flux` where nothing is taken.
  static Spectrum attenuated_flux(const std::vector<std::pair<ConvexPolygon, Spectrum>>& pieces,
                                  const std::vector<double>& shares, const Spectrum& flux) {
    Spectrum left(0.0);
    for (std::size_t k = 0; k < pieces.size(); ++k) left += flux * pieces[k].second * shares[k];
    return left;
  }

  // The same for light that escapes through `piece`, to the medium's edge.
  Spectrum attenuated_flux(const Beam& beam, const ConvexPolygon& piece, const Spectrum& flux, bool escaping) const {
    std::vector<std::pair<ConvexPolygon, Spectrum>> pieces;
    attenuated_pieces(beam, piece, escaping, 0, pieces);
    return attenuated_flux(pieces, measure_shares(beam, pieces), flux);
  }

  // Cuts `poly` (up to max_fragment_subdivision times) until the transmittance
  // along the beam's path inside its medium (to the polygon, or when
  // `escaping` through it to the medium's edge) varies by no more than the
  // tolerance over each piece; each piece comes with it at its centroid.
  void attenuated_pieces(const Beam& beam, const ConvexPolygon& poly, bool escaping, int depth,
                         std::vector<std::pair<ConvexPolygon, Spectrum>>& out) const {
    const LightPath path = light_path(beam);
    const Spectrum extinction = medium_of(beam).extinction();
    auto at = [&](const Vec3& p) {
      return transmittance(extinction, escaping ? path.length_through(p) : path.length_to(p));
    };
    Spectrum lo(1.0), hi(0.0);
    for (const Vec3& p : poly.v) {
      const Spectrum t = at(p);
      lo = glm::min(lo, t);
      hi = glm::max(hi, t);
    }
    const Spectrum spread = hi - lo;
    if (std::max({spread.x, spread.y, spread.z}) > options_.tolerance && depth < options_.max_fragment_subdivision) {
      for (const ConvexPolygon& sub : subdivide(poly)) attenuated_pieces(beam, sub, escaping, depth + 1, out);
      return;
    }
    out.emplace_back(poly, at(poly.centroid()));
  }

  // A glass piece (a fragment, or part of one cut for accuracy, `depth` times):
  // Fresnel split into a reflected and a refracted child. Refracted corner
  // rays do not meet in one point; the child's apex is the least-squares fit,
  // and the piece is subdivided while the fit's angular error or the spread of
  // the Fresnel factor over it exceeds the tolerance; the child keeps the true
  // refracted ray at each corner (ray_field.h). Parallel rays (an apex at
  // infinity) stay parallel through a flat interface, with one Fresnel factor:
  // exact, with nothing to fit. On a smooth triangle each corner's ray
  // refracts at its own shading normal (glass_at), and may focus to a real
  // point: a converging child. The piece carries `flux`, the fraction `whole`
  // of its uncut fragment's (see admit); `corners`, the rays at the corners
  // met so far (corner_ray); `reflected`, where a smooth piece's reflection
  // is gathered (fresnel_split).
  void refract(const FragmentHit& hit, const ConvexPolygon& piece, const Spectrum& flux, double whole, int depth,
               SplitSink& sink, CornerRays& corners, Spectrum* reflected = nullptr) {
    const Beam& beam = hit.beam;
    if (beam.apex.at_infinity && !hit.smooth()) {
      const Interface glass = glass_at(hit, piece.v[0], beam.apex.p);
      const std::optional<Vec3> t = glass.transmitted(beam.apex.p);
      if (!t) return reflect(hit, piece, Spectrum(1.0), flux, whole, depth, sink);
      return fresnel_split(hit, piece, glass.reflectance(beam.apex.p), 1.0, Apex::infinite(glm::normalize(*t)),
                           false, flux, whole, {}, sink);
    }
    std::vector<Vec3> dirs;
    double r_min = 1.0, r_max = 0.0;
    bool any_tir = false, all_tir = true;
    for (const Vec3& q : piece.v) {
      const CornerRay ray = corner_ray(hit, q, corners);
      r_min = std::min(r_min, ray.reflectance);
      r_max = std::max(r_max, ray.reflectance);
      any_tir |= !ray.transmitted;
      all_tir &= !ray.transmitted;
      if (ray.transmitted) dirs.push_back(*ray.transmitted);
    }
    // Cuts the piece, unless at the cap: false, and it is refracted whole.
    auto split_on = [&]() {
      if (depth >= options_.max_fragment_subdivision) return false;
      const std::vector<ConvexPolygon> subs = subdivide(piece);
      if (subs.empty()) return false;
      const std::vector<double> shares = measure_shares(beam, subs);
      // The cut is for the refraction: what a smooth piece's parts reflect
      // is sent on as one reflection of the piece (see fresnel_split).
      Spectrum sum(0.0);
      Spectrum* gathered = hit.smooth() && !reflected ? &sum : reflected;
      for (std::size_t k = 0; k < subs.size(); ++k)
        refract(hit, subs[k], flux * shares[k], whole * shares[k], depth + 1, sink, corners, gathered);
      if (gathered == &sum) reflect(hit, piece, Spectrum(1.0), sum, whole, options_.max_fragment_subdivision, sink);
      return true;
    };
    if (any_tir && !all_tir && split_on()) return;
    const Vec3 c = piece.centroid();
    const Vec3 dc = hit.incoming(c);
    const Interface glass = glass_at(hit, c, dc);
    const double r = glass.reflectance(dc);
    if (all_tir || (any_tir && r >= 1.0)) return reflect(hit, piece, Spectrum(1.0), flux, whole, depth, sink);
    // A thin sheet passes the light straight on: the parent's apex, and sense.
    FittedApex fit{beam.apex, beam.converging, 0.0};
    if (!glass.thin() && dirs.size() == piece.v.size()) fit = fit_rays(hit, piece.v, dirs);
    // Where a smooth piece is cut for its fit alone, its pieces may land on
    // what one beam through it finds (see refract_whole_or_cut).
    const bool fresnel_varies = r_max - r_min > options_.tolerance;
    if (fresnel_varies && split_on()) return;
    if (fit.error > options_.tolerance &&
        (hit.smooth() && options_.land_finer
             ? refract_whole_or_cut(hit, piece, flux, whole, depth, fit, sink, corners, reflected)
                      : split_on()))
      return;
    if (!std::isfinite(fit.apex.p.x + fit.apex.p.y + fit.apex.p.z) || any_tir) {
      const std::optional<Vec3> t = glass.transmitted(dc);
      fit = {fallback_apex(beam, c, t ? *t : dc), false, 0.0};
    }
    // The refraction about the centroid's shading normal carries its adjoint
    // (see shading_adjoint), as its Fresnel factor is the centroid's.
    double adjoint = 1.0;
    if (hit.smooth())
      if (const std::optional<Vec3> t = glass.transmitted(dc))
        adjoint = bounded_adjoint(beam, shading_adjoint(dc, *t, glass.facing(), glm::normalize(hit.tri.normal())));
    // A fitted apex, or one a thin sheet passes on from a parent with true
    // rays: the child carries them on.
    RayAt ray_at;
    if (!glass.thin() || !beam.rays.empty())
      ray_at = [&](const Vec3& q) { return corner_ray(hit, q, corners).transmitted; };
    fresnel_split(hit, piece, r, adjoint, fit.apex, fit.converging, flux, whole, ray_at, sink, reflected);
  }

  // A smooth glass piece whose refracted rays miss their fitted apex `fit` by
  // more than the tolerance, cut for it (unless at the cap: false): its
  // pieces are refracted as usual, but what they would send on is held, and
  // sent on as one beam through the whole piece, from `fit`, that stands for
  // them (Beam::finer) and carries exactly their light. Its split decides
  // whether they land on it or are split themselves (lands_unhindered). Where
  // a piece sends on anything but a refracted beam (totally reflected), or
  // nothing at all, they are sent on themselves, as a cut would.
  bool refract_whole_or_cut(const FragmentHit& hit, const ConvexPolygon& piece, const Spectrum& flux, double whole,
                            int depth, const FittedApex& fit, SplitSink& sink, CornerRays& corners,
                            Spectrum* reflected) {
    if (depth >= options_.max_fragment_subdivision) return false;
    const std::vector<ConvexPolygon> subs = subdivide(piece);
    if (subs.empty()) return false;
    const std::vector<double> shares = measure_shares(hit.beam, subs);
    BeamResult held;
    SplitSink pieces{held};
    Spectrum sum(0.0);
    Spectrum* gathered = reflected ? reflected : &sum;
    for (std::size_t k = 0; k < subs.size(); ++k)
      refract(hit, subs[k], flux * shares[k], whole * shares[k], depth + 1, pieces, corners, gathered);
    if (gathered == &sum) reflect(hit, piece, Spectrum(1.0), sum, whole, options_.max_fragment_subdivision, sink);
    // What the pieces booked stands; only what they spawn is held.
    sink.out.ledger += held.ledger;
    sink.ended += pieces.ended;
    std::optional<Beam> stand_in;
    bool one_each = !pieces.children.empty();
    for (const Beam& c : pieces.children) one_each &= c.kind == BeamKind::Refracted;
    if (one_each) stand_in = stand_in_for(hit, piece, fit, pieces.children, corners, held.stats.inside_out);
    if (!stand_in) {
      sink.out.stats += held.stats;
      for (Beam& c : pieces.children) sink.children.push_back(std::move(c));
      return true;
    }
    held.stats.refracted = held.stats.converging = 0;
    sink.out.stats += held.stats;
    stand_in->finer = std::make_shared<const std::vector<Beam>>(std::move(pieces.children));
    sink.spawned(*stand_in);
    sink.children.push_back(std::move(*stand_in));
    return true;
  }

  // The beam through `piece` from `fit` that carries the light of `parts`,
  // the beams its pieces spawned: their flux, their share, their adjoints'
  // mean by flux; nothing when its section is degenerate.
  std::optional<Beam> stand_in_for(const FragmentHit& hit, const ConvexPolygon& piece, const FittedApex& fit,
                                   const std::vector<Beam>& parts, CornerRays& corners,
                                   std::uint64_t& inside_out) const {
    Spectrum carried(0.0), unadjusted(0.0);
    double whole = 0.0;
    for (const Beam& p : parts) {
      const Spectrum f = p.intensity * measure(p, p.base());
      carried += f;
      unadjusted += f * (hit.beam.adjoint / p.adjoint);
      whole += p.share;
    }
    const RayAt ray_at = [&](const Vec3& q) { return corner_ray(hit, q, corners).transmitted; };
    std::optional<Beam> beam = make_child(hit, BeamKind::Refracted, fit.apex, fit.converging, piece, std::nullopt,
                                          carried, whole, ray_at, inside_out);
    if (!beam || beam->rays.size() != beam->corners.size()) return std::nullopt;
    if (magnitude(unadjusted) > 0.0) beam->adjoint *= magnitude(carried) / magnitude(unadjusted);
    return beam;
  }

  // What light arriving at q, a corner of a glass piece, does there (see
  // CornerRay): worked out once per fragment, kept in `known` (the same bits,
  // the same point).
  CornerRay corner_ray(const FragmentHit& hit, const Vec3& q, CornerRays& known) const {
    for (auto k = known.rbegin(); k != known.rend(); ++k)
      if (std::memcmp(&k->q, &q, sizeof(Vec3)) == 0) return *k;
    const Vec3 d = hit.incoming(q);
    const Interface glass = glass_at(hit, q, d);
    return known.emplace_back(CornerRay{q, glass.reflectance(d), glass.transmitted(d)});
  }

  // The apex fitted to a child's true rays `dirs` at the corners `points` of
  // its section: their lines' nearest point on a flat triangle (the rays of
  // one apex refracted: nearly concurrent). On a smooth triangle, whose rays
  // may be all but parallel (a gently curved patch, the wrong-side rule's
  // geometric normal), fit_pencil's apex where it fits far better (see
  // kPencilMargin), or their mean direction where they are parallel to the
  // tolerance and that fits better still.
  FittedApex fit_rays(const FragmentHit& hit, const std::vector<Vec3>& points, const std::vector<Vec3>& dirs) const {
    FittedApex fit = fit_virtual_apex(points, dirs);
    if (!hit.smooth()) return fit;
    const FittedApex pencil = fit_pencil(points, dirs);
    if (pencil.error * kPencilMargin < fit.error) fit = pencil;
    const FittedApex parallel = fit_parallel(points, dirs);
    const bool finite = std::isfinite(fit.apex.p.x + fit.apex.p.y + fit.apex.p.z);
    return !finite || (parallel.error < fit.error && parallel.error <= options_.tolerance) ? parallel : fit;
  }

  // The apex of a refracted child whose fit failed (its rays parallel, or some
  // of them totally reflected) at the subdivision cap: on the centroid's ray
  // `dir` traced back as far as the parent's apex lies; parallel light stays
  // parallel.
  static Apex fallback_apex(const Beam& parent, const Vec3& centroid, const Vec3& dir) {
    if (parent.apex.at_infinity) return Apex::infinite(glm::normalize(dir));
    return Apex(centroid - dir * glm::length(centroid - parent.apex.p));
  }

  // The interface a glass fragment presents at its point q to light along
  // unit d: the triangle's, or on a smooth one its shading normal's at q (by
  // the wrong-side rule, surface_optics.h).
  Interface glass_at(const FragmentHit& hit, const Vec3& q, const Vec3& d) const {
    const double ior = band_ior(hit.material, options_.bands, hit.beam.band);
    if (!hit.smooth()) return Interface(hit.material, hit.tri.normal(), hit.front, ior);
    return interface_at(hit.material, glm::normalize(hit.tri.normal()), scene_.shading_normal(hit.triangle, q),
                        hit.front, ior, d);
  }

  // The normal about which light along unit d reflects at q, a point of a
  // smooth triangle: its glass interface's or its mirror's there.
  Vec3 reflecting_normal(const FragmentHit& hit, const Vec3& q, const Vec3& d) const {
    if (hit.material.kind == MaterialKind::Glass) return glass_at(hit, q, d).facing();
    return mirror_normal(d, glm::normalize(hit.tri.normal()), scene_.shading_normal(hit.triangle, q), hit.front);
  }

  // Reflects r of a glass piece's flux and sends the rest, times the adjoint
  // of a smooth piece's shading normal, on as a refracted child from `apex`
  // (`ray_at` gives its true rays, if it has any). The
  // piece is cut for its refraction (see refract); its reflection, which
  // carries the lesser part, is not cut again. On a smooth triangle it is not
  // cut with the refraction either: with `reflected`, the reflected flux is
  // added there, for the triangle the cut began from to reflect as one beam
  // (its true rays carry its curvature; cut with the refraction, the ball's
  // internal reflections doubled its beams and those of their chains, for no
  // accuracy measured).
  void fresnel_split(const FragmentHit& hit, const ConvexPolygon& piece, double r, double adjoint, const Apex& apex,
                     bool converging, const Spectrum& flux, double whole, const RayAt& ray_at, SplitSink& sink,
                     Spectrum* reflected = nullptr) {
    if (reflected) *reflected += flux * r;
    else reflect(hit, piece, Spectrum(r), flux, whole, options_.max_fragment_subdivision, sink);
    // The glass's base colour tints what it transmits; the rest is absorbed.
    const Spectrum transmitted = flux * (1.0 - r);
    const Spectrum kept = transmitted * hit.material.base_color;
    sink.absorb(transmitted - kept);
    if (!admit(hit.beam, kept, whole, sink)) return;
    Spectrum carried = kept;
    if (adjoint != 1.0) {
      carried = kept * adjoint;
      sink.gain(carried - kept);
    }
    // Its flux over its measure; spread as it arrived, if curved (make_child).
    spawn(hit, BeamKind::Refracted, apex, converging, piece, std::nullopt, carried, whole, ray_at, sink, adjoint);
  }

  // Sends `factor` of a piece's flux on as the reflection of the beam in the
  // surface of its triangle, or books it as ended. A flat surface reflects the
  // beam exactly, as the mirror image of its apex; a smooth one each ray about
  // its own normal (reflecting_normal), the child's apex fitted to them.
  void reflect(const FragmentHit& hit, const ConvexPolygon& piece, const Spectrum& factor, const Spectrum& flux,
               double whole, int depth, SplitSink& sink) const {
    const Beam& beam = hit.beam;
    const Spectrum kept = flux * factor;
    if (!admit(beam, kept, whole, sink)) return;
    if (hit.smooth()) return reflect_smooth(hit, piece, kept, whole, depth, sink);
    const Vec3 n = hit.tri.normal();
    std::optional<Vec3> axis;
    if (beam.axis) axis = frustra::reflect(*beam.axis, n);
    // The mirror image of the apex; of an apex at infinity, the reflected direction.
    const Apex image = beam.apex.at_infinity ? Apex::infinite(frustra::reflect(beam.apex.p, glm::normalize(n)))
                                             : Apex(reflect_point(beam.apex.p, hit.tri.v[0], n));
    // The image of a fitted apex is fitted too: the true rays reflect with it.
    RayAt ray_at;
    if (!beam.rays.empty())
      ray_at = [&](const Vec3& q) -> std::optional<Vec3> { return frustra::reflect(hit.incoming(q), n); };
    spawn(hit, BeamKind::Reflected, image, beam.converging, piece, axis, kept, whole, ray_at, sink);
  }

  // The reflection of a piece of a smooth triangle, carrying `kept`: its apex
  // fitted to the reflected rays at the piece's corners, the piece subdivided
  // (up to max_fragment_subdivision times in all) while the fit misses them by
  // more than the tolerance. Spread as it arrived, as a refracted one is.
  void reflect_smooth(const FragmentHit& hit, const ConvexPolygon& piece, const Spectrum& kept, double whole,
                      int depth, SplitSink& sink) const {
    const Beam& beam = hit.beam;
    auto ray = [&](const Vec3& q) {
      const Vec3 d = hit.incoming(q);
      return frustra::reflect(d, reflecting_normal(hit, q, d));
    };
    std::vector<Vec3> dirs;
    for (const Vec3& q : piece.v) dirs.push_back(ray(q));
    const FittedApex fit = fit_rays(hit, piece.v, dirs);
    const std::vector<ConvexPolygon> subs =
        fit.error > options_.tolerance && depth < options_.max_fragment_subdivision ? subdivide(piece)
                                                                                     : std::vector<ConvexPolygon>{};
    if (!subs.empty()) {
      const std::vector<double> shares = measure_shares(beam, subs);
      for (std::size_t k = 0; k < subs.size(); ++k)
        reflect_smooth(hit, subs[k], kept * shares[k], whole * shares[k], depth + 1, sink);
      return;
    }
    // Its centroid's adjoint (see shading_adjoint), as a refraction's.
    const Vec3 c = piece.centroid(), dc = hit.incoming(c), n = reflecting_normal(hit, c, dc);
    const double adjoint =
        bounded_adjoint(beam, shading_adjoint(dc, frustra::reflect(dc, n), n, glm::normalize(hit.tri.normal())));
    const Spectrum carried = kept * adjoint;
    sink.gain(carried - kept);
    const RayAt ray_at = [&](const Vec3& q) -> std::optional<Vec3> { return ray(q); };
    spawn(hit, BeamKind::Reflected, fit.apex, fit.converging, piece, std::nullopt, carried, whole, ray_at, sink,
          adjoint);
  }

  // The factor a child's flux takes for the adjoint `a` of the shading normal
  // it leaves by (shading_adjoint): `a`, unless the product of its path's
  // adjoints would pass kShadingAdjointLimit either way, where the path's
  // stops at the limit.
  static double bounded_adjoint(const Beam& parent, double a) {
    const double path = std::clamp(parent.adjoint * a, 1.0 / kShadingAdjointLimit, kShadingAdjointLimit);
    return path / parent.adjoint;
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
  // the depth cap, 30 times the beams on the glass sphere. The flux is judged
  // without the adjoints of the shading normals it met (Beam::adjoint); that of
  // the surface it leaves is applied once it is admitted.
  bool admit(const Beam& parent, const Spectrum& kept, double whole, SplitSink& sink) const {
    if (magnitude(kept) == 0.0 ||
        magnitude(kept) < parent.share * whole * parent.adjoint * options_.min_flux * light_flux_[parent.light]) {
      sink.cull(kept);
      return false;
    }
    if (parent.generation + 1 > options_.max_depth) {
      sink.truncate(kept);
      return false;
    }
    return true;
  }

  // A child beam from `apex` (towards it when `converging`) through `section`
  // (positively oriented from the parent's apex), beyond the plane of the
  // fragment's triangle: on the parent's side of it when reflected, on the far
  // side when transmitted, carrying the flux `kept`, which is the fraction
  // `whole` of what its uncut fragment would send on (see admit). A section
  // degenerate as seen from the new apex spawns nothing: what it would carry is
  // booked as culled. `adjoint` is the surface's shading adjoint in `kept`.
  void spawn(const FragmentHit& hit, BeamKind kind, const Apex& apex, bool converging, ConvexPolygon section,
             const std::optional<Vec3>& axis, const Spectrum& kept, double whole, const RayAt& ray_at,
             SplitSink& sink, double adjoint = 1.0) const {
    std::optional<Beam> child = make_child(hit, kind, apex, converging, std::move(section), axis, kept, whole, ray_at,
                                           sink.out.stats.inside_out);
    if (child) child->adjoint *= adjoint;
    adopt(std::move(child), kept, sink);
  }

  // A child to trace, or, when none could be made, its flux `kept` culled.
  static void adopt(std::optional<Beam>&& child, const Spectrum& kept, SplitSink& sink) {
    if (!child) return sink.cull(kept);
    sink.spawned(*child);
    sink.children.push_back(std::move(*child));
  }

  // The child beam, or nothing when its section is degenerate, or its apex on
  // the wrong side of the surface it leaves (counted in `inside_out`).
  std::optional<Beam> make_child(const FragmentHit& hit, BeamKind kind, const Apex& apex, bool converging,
                                 ConvexPolygon section, const std::optional<Vec3>& axis, const Spectrum& kept,
                                 double whole, const RayAt& ray_at, std::uint64_t& inside_out) const {
    const Beam& parent = hit.beam;
    const PointPlane surface{hit.tri.v[0], hit.tri.v[1], hit.tri.v[2]};
    const bool toward_front = (kind == BeamKind::Reflected) == hit.front;
    const PointPlane near = toward_front ? surface : surface.flipped();
    // The near plane's positive side is where the child travels. A diverging
    // parent's apex lies there when the child is reflected, behind when it is
    // transmitted (a converging one's the other way); the child's apex lies
    // behind it, or in front when converging (checked below). Seen from an
    // apex on the other side of the section's plane (a mirror image, a real
    // focus) the section winds the other way.
    const bool parent_in_front = (kind == BeamKind::Reflected) != parent.converging;
    if (parent_in_front != converging) std::reverse(section.v.begin(), section.v.end());
    clean_section(section, apex);
    if (section.empty()) return std::nullopt;
    Beam child;
    child.apex = apex;
    child.converging = converging;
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
    child.near = near;
    child.start = near;
    child.curved = parent.curved || hit.smooth();
    // A diverging beam's apex must lie behind the surface it leaves, a
    // converging one's in front; any other (a light in the plane of a mirror,
    // a fit gone wrong) would turn the cone inside out.
    const Sign apex_side = near.side(apex);
    if (apex_side == Sign::Zero || (apex_side == Sign::Positive) != converging) {
      ++inside_out;
      return std::nullopt;
    }
    child.light = parent.light;
    child.band = parent.band;
    child.medium = kind == BeamKind::Refracted
                       ? medium_beyond(parent.medium, hit.tri.material, hit.material, hit.front)
                       : parent.medium;
    child.axis = axis;
    // The child carries exactly what its parent booked for it, per band.
    const double m = measure(child, child.base());
    if (!(m > 0.0)) return std::nullopt;
    child.intensity = kept / m;
    if (child.curved && !child.rays.empty() && parent.rays.empty())
      set_arrival(child, ArrivedLight{parent.apex, parent.axis}, m);
    // A piece cut for accuracy (or a band) is judged as part of what the
    // uncut fragment would have spawned (see admit).
    child.share = whole;
    child.adjoint = parent.adjoint;
    child.generation = parent.generation + 1;
    child.kind = kind;
    return child;
  }

  const Scene& scene_;
  const TraceOptions& options_;
  std::vector<Medium> media_;  // by medium index + 1: the air's first
  tbb::enumerable_thread_specific<FootprintArena> arenas_;  // where each thread stores its footprints
  std::vector<double> light_flux_;
  double total_flux_ = 0.0;
  std::atomic<double> done_{0.0};
  std::atomic<std::uint64_t> beams_split_{0};
};

}  // namespace

TraceStats& TraceStats::operator+=(const TraceStats& o) {
  beams += o.beams;
  subdivided += o.subdivided;
  candidates += o.candidates;
  fragments += o.fragments;
  escaped_pieces += o.escaped_pieces;
  reflected += o.reflected;
  refracted += o.refracted;
  culled += o.culled;
  truncated += o.truncated;
  over_budget += o.over_budget;
  inside_out += o.inside_out;
  converging += o.converging;
  past_focus += o.past_focus;
  landed_unsplit += o.landed_unsplit;
  max_generation = std::max(max_generation, o.max_generation);
  max_partition_error = std::max(max_partition_error, o.max_partition_error);
  predicate_calls += o.predicate_calls;
  filter_failures += o.filter_failures;
  predicate_zeros += o.predicate_zeros;
  seconds += o.seconds;
  return *this;
}

Bands default_bands(const Scene& scene) {
  for (const Material& m : scene.materials)
    if (m.kind == MaterialKind::Glass && m.dispersive()) return Bands::spectral(kDefaultSpectralBands);
  return Bands::rgb();
}

LightTransport trace_lights(const Scene& scene, const TraceOptions& options) {
  scene.require_finalised("trace_lights");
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
                    [&](std::size_t i) { results[i] = pass.trace(beams[i]); });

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
  out.footprints = footprint_list(std::move(all.footprints), pass.take_arenas());
  out.shafts = std::move(all.shafts);
  out.stats = all.stats;
  out.stats.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace frustra
