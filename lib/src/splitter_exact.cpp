// The splitter with exact constructions (the Exact kernel), and the exact
// partition referee. The only translation unit that instantiates CGAL's lazy
// exact kernel.
#include "splitter.h"

#include "exact_geometry.h"
#include "splitter_algorithm.h"

#include <string>

namespace frustra {

SplitResult split_beam_exact(std::span<const Triangle> triangles, std::span<const int> candidates,
                             const Beam& beam) {
  using G = ExactGeometry;
  splitting::Parts<G> parts = splitting::split<G>(triangles, candidates, beam);
  // Rounding the exact vertices can turn a nearly straight corner the wrong way:
  // normalised again, the rounded parts keep the contract of split_beam.
  SplitResult result;
  result.candidates = candidates.size();
  for (const auto& f : parts.fragments) {
    ConvexPolygon poly = G::rounded(f.polygon);
    normalise_against(poly, beam.apex);
    if (!poly.empty()) result.fragments.push_back({f.triangle, std::move(poly), f.front, f.whole, f.unhidden});
  }
  for (const auto& e : parts.escaped) {
    ConvexPolygon poly = G::rounded(e);
    normalise_against(poly, beam.apex);
    if (!poly.empty()) result.escaped.push_back(std::move(poly));
  }
  return result;
}

std::optional<std::string> exact_partition_defect(std::span<const Triangle> triangles,
                                                  std::span<const int> candidates, const Beam& beam) {
  using G = ExactGeometry;
  splitting::Parts<G> parts = splitting::split<G>(triangles, candidates, beam);
  std::vector<const G::Polygon*> all;
  for (const auto& f : parts.fragments) all.push_back(&f.polygon);
  for (const auto& e : parts.escaped) all.push_back(&e);
  const G::Apex apex = G::apex(beam.apex);
  std::vector<G::Plane> sides;
  for (std::size_t i = 0; i < beam.sides(); ++i)
    sides.push_back(G::plane(apex, G::point(beam.corners[i]), G::point(beam.corners[(i + 1) % beam.sides()])));
  for (std::size_t i = 0; i < all.size(); ++i) {
    for (const G::Plane& side : sides)
      for (const G::Point& x : all[i]->v)
        if (G::side(side, x) == Sign::Negative) return "part " + std::to_string(i) + " leaves the beam";
    for (std::size_t j = i + 1; j < all.size(); ++j)
      if (!cones_apart<G>(*all[i], *all[j], apex))
        return "parts " + std::to_string(i) + " and " + std::to_string(j) + " overlap";
  }
  return std::nullopt;
}

}  // namespace frustra
