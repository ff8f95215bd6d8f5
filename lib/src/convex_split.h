// Splitting a convex polygon by a plane, and making it strictly convex as seen
// from an apex: written once for any geometry policy G (rounded_geometry.h,
// exact_geometry.h). polygon.h documents the contracts.
#pragma once

#include "frustra/predicates.h"

#include <cstddef>
#include <vector>

namespace frustra {

template <class G>
void split_polygon(const typename G::Polygon& poly, const typename G::Plane& plane,
                   typename G::Polygon* positive, typename G::Polygon* negative) {
  const std::size_t n = poly.v.size();
  if (positive) positive->v.clear();
  if (negative) negative->v.clear();
  if (n == 0) return;
  std::vector<Sign> side(n);
  bool any_pos = false, any_neg = false;
  for (std::size_t i = 0; i < n; ++i) {
    side[i] = G::side(plane, poly.v[i]);
    any_pos |= side[i] == Sign::Positive;
    any_neg |= side[i] == Sign::Negative;
  }
  // Wholly on one side (vertices on the plane do not cut it).
  if (!any_neg) {
    if (positive) *positive = poly;
    return;
  }
  if (!any_pos) {
    if (negative) *negative = poly;
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    const auto& p = poly.v[i];
    if (side[i] != Sign::Negative && positive) positive->v.push_back(p);
    if (side[i] != Sign::Positive && negative) negative->v.push_back(p);
    if ((side[i] == Sign::Positive && side[j] == Sign::Negative) ||
        (side[i] == Sign::Negative && side[j] == Sign::Positive)) {
      const auto x = G::crossing(p, poly.v[j], plane);
      if (positive) positive->v.push_back(x);
      if (negative) negative->v.push_back(x);
    }
  }
}

template <class G>
void normalise_polygon(typename G::Polygon& poly, const typename G::Apex& apex) {
  auto& v = poly.v;
  // Removing a vertex can make its neighbours' corner degenerate in turn, so
  // sweep until a pass removes nothing.
  for (bool changed = true; changed && v.size() >= 3;) {
    changed = false;
    for (std::size_t i = 0; i < v.size() && v.size() >= 3;) {
      const auto& prev = v[(i + v.size() - 1) % v.size()];
      const auto& next = v[(i + 1) % v.size()];
      if (G::same(v[i], prev) || G::orient(apex, prev, v[i], next) != Sign::Positive) {
        v.erase(v.begin() + std::ptrdiff_t(i));
        changed = true;
      } else {
        ++i;
      }
    }
  }
  if (v.size() < 3) v.clear();
}

// Whether every point lies on the closed negative side of `plane`.
template <class G, class Points>
bool all_on_closed_negative_side(const typename G::Plane& plane, const Points& points) {
  for (const auto& x : points)
    if (G::side(plane, x) == Sign::Positive) return false;
  return true;
}

// Whether the cones from `apex` through the positively oriented, strictly
// convex polygons p and q share no interior direction. For cones in one open
// half-space (a beam's), by the separating axis theorem in the central
// projection, exactly when a side plane of one has all of the other on its
// closed outer side.
template <class G>
bool cones_apart(const typename G::Polygon& p, const typename G::Polygon& q, const typename G::Apex& apex) {
  for (const auto* s : {&p, &q}) {
    const auto& other = s == &p ? q : p;
    for (std::size_t i = 0; i < s->v.size(); ++i)
      if (all_on_closed_negative_side<G>(G::plane(apex, s->v[i], s->v[(i + 1) % s->v.size()]), other.v)) return true;
  }
  return false;
}

}  // namespace frustra
