// The light pass: primary beams of every light are split against the scene,
// depth first; each fragment's light is deposited as a footprint (diffuse),
// sent on as reflected and refracted child beams (mirror, glass) or absorbed,
// and every ending is booked in the ledger.
#pragma once

#include "frustra/export.h"

#include "frustra/footprints.h"
#include "frustra/kernel.h"
#include "frustra/ledger.h"
#include "frustra/scene.h"
#include "frustra/shafts.h"
#include "frustra/spectrum.h"
#include "frustra/beam.h"
#include "frustra/fragment.h"

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace frustra {

struct FRUSTRA_API TraceOptions {
  // A beam whose flux falls below this fraction of its light's flux is culled
  // (booked as culled in the ledger). It is what ends the beam tree in glass,
  // where every interface cuts a beam into fragments. Beams cut up for
  // accuracy or to bound work are judged as the uncut beam (see Beam::share).
  double min_flux = 1e-7;
  // Beams of a greater generation (bounces) than this are not traced (booked
  // as truncated): mirror loops end here.
  int max_depth = 64;
  // Refraction: a glass fragment is subdivided (up to max_fragment_subdivision
  // times) while its refracted corner rays miss their fitted apex by more than
  // this angle (radians: a relative error of position, 1 mm at 1 m), or its
  // Fresnel factor, or a medium's transmittance, varies over it by more than
  // this. The misfit is measured in absolute terms because a refracted pencil
  // is astigmatic: its misfit relative to its own width does not shrink as it
  // is cut, while the absolute misfit does.
  double tolerance = 1e-3;
  int max_fragment_subdivision = 1;
  // A smooth glass piece cut for its rays' fit is sent on as one beam that
  // stands for its pieces (Beam::finer); where that beam lands wholly on
  // surfaces nothing hides, the pieces land on its split without splits of
  // their own (the same light, fewer beams). False: they are split themselves.
  bool land_finer = true;
  // The wavelength bands a beam is split into where it meets dispersive glass.
  Bands bands = Bands::rgb();
  // A beam with more candidate triangles than this is quartered (up to
  // max_subdivision times) before it is split, where that makes the splits
  // cheaper (see the light pass's quartering_pays): it keeps the per-beam work
  // bounded so that cost follows the visible fragments, not the scene size.
  int max_candidates = 24;
  int max_subdivision = 10;
  // The beam budget: at most this many beams split per light (0: no limit),
  // so that a scene whose tree would be huge (thick glass, where internal
  // reflections fragment on every facet) ends in bounded time. Each beam may
  // spend its light's budget in proportion to its flux: it is handed down the
  // tree, each split taking one, its children sharing the rest by the flux
  // they carry (its quarters by their part of it). A spawned beam left with
  // less than one is not traced: its flux is booked as truncated and counted
  // in TraceStats::over_budget. Deterministic (the same cut on any number of
  // threads); a part of the tree that needs more than its share is cut even
  // where others need less, so the beams split stay below the budget.
  std::uint64_t max_beams = 0;
  int threads = 0;  // 0: all cores
  // Trace only part `shard` of `shards` deterministic parts: the primary beams
  // whose index i has i % shards == shard (their ids stay those of the whole
  // pass). Each light's emitted flux is then what its traced primary beams
  // carry, and culling is judged against the whole light, so the parts of a
  // sharded pass add up to the whole one (see frustra-merge).
  int shard = 0, shards = 1;
  // How predicates decide and the splitter constructs (see kernel.h).
  Kernel kernel = Kernel::Filtered;
  // Called after each beam is split, from any thread, with the fraction of
  // the emitted flux whose path has ended and the number of beams split so
  // far (in glass, light travels on for many beams before any of it ends).
  std::function<void(double fraction, std::uint64_t beams)> progress;
  // Called after each beam is split and booked, from any thread: for checks
  // (bench/robustness) and tools that show the beam tree (frustra-debug).
  std::function<void(const struct SplitEvent&)> on_split;
};

// What the light pass did with one beam.
struct FRUSTRA_API SplitEvent {
  const Beam& beam;
  std::span<const int> candidates;  // the triangles it was split against
  const SplitResult& split;         // its fragments and escaped part
  // What the split booked itself (its light, band by band): deposited,
  // escaped, absorbed, and culled or truncated children; what it passed on is
  // in `children`.
  const LedgerEntry& booked;
  std::span<const Beam> children;   // the reflected and refracted beams it spawned
  PredicateStats predicates;        // the predicate calls of the split, and its exact fallbacks
  // Whether `split` was found by splitting the beam against its candidates
  // (what TraceStats::beams counts): not for light passing its focus unhindered,
  // nor for finer beams landed on the split of the beam that stood for them
  // (Beam::finer; that beam's split is shown too, booking nothing itself).
  bool was_split = true;
};

// The most the adjoints of shading normals (shading_adjoint) may multiply, or
// divide, the flux of a path of light: a bound, not an accuracy. Along a
// smooth mesh that stands for a smooth surface a path's adjoints stay near 1
// where it carries light (the 1,280-face glass ball: 12% of them beyond 0.8-1.2,
// at grazing incidence); normals that lean all but into their triangle's plane,
// or a degenerate beam whose rays run along the surface, drive one towards
// infinity, and the light pass would make light from nothing.
inline constexpr double kShadingAdjointLimit = 10.0;

// Bands for a scene when none are asked for: kDefaultSpectralBands spectral
// bands (12.5 nm each, fine enough that a prism's spectrum shows little
// banding) when some glass is dispersive, the three rgb bands otherwise.
inline constexpr int kDefaultSpectralBands = 32;
FRUSTRA_API Bands default_bands(const Scene& scene);

struct FRUSTRA_API TraceStats {
  std::uint64_t beams = 0;        // beams split (leaves of the subdivision)
  std::uint64_t subdivided = 0;   // beams quartered
  std::uint64_t candidates = 0;   // candidate triangles over all splits
  std::uint64_t fragments = 0;
  std::uint64_t escaped_pieces = 0;
  std::uint64_t reflected = 0;           // reflected child beams (mirrors, glass)
  std::uint64_t refracted = 0;           // refracted child beams
  std::uint64_t culled = 0;              // beams below the flux threshold
  std::uint64_t truncated = 0;           // beams beyond the depth cap, or over the budget
  std::uint64_t over_budget = 0;         // of those, beams not traced for the beam budget
  // Children not spawned (their flux culled) because their apex was on the
  // wrong side of the surface they leave (behind it for a diverging beam, in
  // front for a converging one) or in its plane: a light in the plane of a
  // mirror, or a fitted apex gone wrong.
  std::uint64_t inside_out = 0;
  std::uint64_t converging = 0;  // of the children, those focused to a real point (smooth surfaces)
  std::uint64_t past_focus = 0;  // beams of light going on past such a focus
  // Finer beams landed on the split of the beam that stood for them, without
  // one of their own (see Beam::finer): booked, not split.
  std::uint64_t landed_unsplit = 0;
  int max_generation = 0;                // deepest beam traced
  // Largest |parts / beam - 1| corrected in a split, relative to the beam's
  // measure or for a needle its width squared (see measure_scale).
  double max_partition_error = 0.0;
  // Predicate calls, those the floating-point filter could not certify (they
  // went on to exact arithmetic: where the scene's degeneracies are), and
  // those whose exact answer was zero (exact degeneracies).
  std::uint64_t predicate_calls = 0;
  std::uint64_t filter_failures = 0;
  std::uint64_t predicate_zeros = 0;
  double seconds = 0.0;

  // Counts add, maxima take the larger: the statistics of two passes (or of
  // two parts of one) as one.
  TraceStats& operator+=(const TraceStats& o);
};

struct FRUSTRA_API LightTransport {
  FootprintList footprints;
  // The volumes lit inside scattering media (the fog, scattering solids), in
  // the pass's order: what the camera pass sees scattered (shafts.h).
  std::vector<Shaft> shafts;
  Ledger ledger;
  TraceStats stats;
};

FRUSTRA_API LightTransport trace_lights(const Scene& scene, const TraceOptions& options = {});

}  // namespace frustra
