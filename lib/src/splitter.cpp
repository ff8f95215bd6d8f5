// The splitter's entry point: the algorithm (splitter_algorithm.h) with the
// geometry policy of the kernel in force. Rounded geometry is instantiated
// here; exact geometry in splitter_exact.cpp, the translation unit that pays for
// CGAL's lazy exact kernel.
#include "splitter.h"

#include "frustra/bvh.h"
#include "frustra/kernel.h"

#include "rounded_geometry.h"
#include "predicate_state.h"
#include "splitter_algorithm.h"

#include <algorithm>
#include <cmath>

namespace frustra {

void beam_candidates(std::span<const Triangle> triangles, const Bvh& bvh, const Beam& beam,
                     std::vector<int>& out) {
  bvh.query_cone(triangles, beam.apex, beam.base(), beam.near ? &*beam.near : nullptr, beam.converging, out);
}

SplitResult split_beam(std::span<const Triangle> triangles, std::span<const int> candidates,
                       const Beam& beam) {
  if (active_kernel() == Kernel::Exact) return split_beam_exact(triangles, candidates, beam);
  splitting::Parts<RoundedGeometry> parts;
  {
    const OnPlaneScope constructions;  // the split's crossings lie on their planes
    parts = splitting::split<RoundedGeometry>(triangles, candidates, beam);
  }
  SplitResult result;
  result.candidates = candidates.size();
  result.escaped = std::move(parts.escaped);
  for (auto& f : parts.fragments) result.fragments.push_back({f.triangle, std::move(f.polygon), f.front, f.whole, f.unhidden});
  return result;
}

}  // namespace frustra

namespace frustra {
namespace {

std::vector<const ConvexPolygon*> parts_of(const SplitResult& split) {
  std::vector<const ConvexPolygon*> all;
  for (const Fragment& f : split.fragments) all.push_back(&f.polygon);
  for (const ConvexPolygon& e : split.escaped) all.push_back(&e);
  return all;
}

}  // namespace

// What a split's measures are compared with: the beam's measure, or for a
// needle the square of its width across (in radians about a finite apex, in
// metres across parallel rays). Rounding moves a part's vertices by a fraction
// of their distance, so a part's measure is off by about that times the
// part's length: relative to a needle's own tiny measure that is large however
// exact the split's decisions were, relative to its extent it is not.
double measure_scale(const Beam& beam) {
  double extent = 0.0;
  for (std::size_t i = 0; i < beam.sides(); ++i)
    for (std::size_t j = i + 1; j < beam.sides(); ++j) {
      const Vec3 a = beam.apex.ray_to(beam.corners[i]), b = beam.apex.ray_to(beam.corners[j]);
      extent = std::max(extent, beam.apex.at_infinity
                                    ? glm::length(glm::cross(beam.corners[j] - beam.corners[i], beam.apex.p))
                                    : std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0)));
    }
  return std::max(beam_measure(beam.base(), beam.apex), extent * extent);
}

double max_overlap(const SplitResult& split, const Beam& beam) {
  const KernelScope referee(Kernel::Filtered);
  const double whole = measure_scale(beam);
  const std::vector<const ConvexPolygon*> all = parts_of(split);
  double worst = 0.0;
  for (std::size_t i = 0; i < all.size(); ++i)
    for (std::size_t j = i + 1; j < all.size(); ++j) {
      const ConvexPolygon &p = *all[i], &q = *all[j];
      if (cones_apart<RoundedGeometry>(p, q, beam.apex)) continue;
      // The part of p inside q's cone.
      ConvexPolygon shared = p;
      for (std::size_t k = 0; k < q.v.size() && !shared.empty(); ++k)
        shared = clip(shared, {beam.apex, q.v[k], q.v[(k + 1) % q.v.size()]});
      if (!shared.empty()) worst = std::max(worst, beam_measure(shared, beam.apex) / whole);
    }
  return worst;
}

double partition_error(const SplitResult& split, const Beam& beam) {
  double parts = 0.0;
  for (const ConvexPolygon* p : parts_of(split)) parts += beam_measure(*p, beam.apex);
  return std::abs(parts - beam_measure(beam.base(), beam.apex)) / measure_scale(beam);
}

}  // namespace frustra
