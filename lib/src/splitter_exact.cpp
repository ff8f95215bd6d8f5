// The splitter with exact constructions (the Exact kernel), and the exact
// partition referee. The only translation unit that instantiates CGAL's lazy
// exact kernel.
#include "frustra/splitter.h"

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
    if (!poly.empty()) result.fragments.push_back({f.triangle, std::move(poly), f.front});
  }
  for (const auto& e : parts.escaped) {
    ConvexPolygon poly = G::rounded(e);
    normalise_against(poly, beam.apex);
    if (!poly.empty()) result.escaped.push_back(std::move(poly));
  }
  return result;
}

namespace {

using G = ExactGeometry;

// Whether one of p's cone planes has all of q on its closed outer side. Parts
// are positively oriented and strictly convex, and their cones lie in one open
// half-space (the beam's), so by the separating axis theorem (in the central
// projection) two of them share no interior direction exactly when this holds
// one way or the other.
bool separated_by(const G::Polygon& p, const G::Polygon& q, const G::Apex& apex) {
  for (std::size_t i = 0; i < p.v.size(); ++i) {
    const G::Plane plane = G::plane(apex, p.v[i], p.v[(i + 1) % p.v.size()]);
    bool outside = true;
    for (const G::Point& x : q.v) outside = outside && G::side(plane, x) != Sign::Positive;
    if (outside) return true;
  }
  return false;
}

}  // namespace

std::optional<std::string> exact_partition_defect(std::span<const Triangle> triangles,
                                                  std::span<const int> candidates, const Beam& beam) {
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
      if (!separated_by(*all[i], *all[j], apex) && !separated_by(*all[j], *all[i], apex))
        return "parts " + std::to_string(i) + " and " + std::to_string(j) + " overlap";
  }
  return std::nullopt;
}

}  // namespace frustra
