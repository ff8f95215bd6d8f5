#include "frustra/polygon.h"

#include "convex_split.h"
#include "dcheck.h"
#include "predicate_state.h"
#include "rounded_geometry.h"

#include <algorithm>
#include <cmath>

namespace frustra {

Bounds3 PolygonView::bounds() const {
  Bounds3 b;
  for (const Vec3& p : v) b.extend(p);
  return b;
}

Vec3 PolygonView::centroid() const {
  Vec3 c(0.0);
  for (const Vec3& p : v) c += p;
  return v.empty() ? c : c / double(v.size());
}

void split(const ConvexPolygon& poly, const PointPlane& plane, ConvexPolygon* positive,
           ConvexPolygon* negative) {
  split_polygon<RoundedGeometry>(poly, plane, positive, negative);
}

ConvexPolygon clip(const ConvexPolygon& poly, const PointPlane& plane) {
  ConvexPolygon out;
  split(poly, plane, &out, nullptr);
  return out;
}

void normalise_against(ConvexPolygon& poly, const Apex& apex) {
  normalise_polygon<RoundedGeometry>(poly, apex);
  if constexpr (kDchecks) {
    const UncountedPredicates uncounted;
    const std::size_t n = poly.v.size();
    for (std::size_t i = 0; i < n; ++i)
      FRUSTRA_DCHECK(orient3d(apex, poly.v[i], poly.v[(i + 1) % n], poly.v[(i + 2) % n]) == Sign::Positive ||
                         active_kernel() == Kernel::Double,
                     "a normalised polygon is not strictly convex");
  }
}

void orient_positive(ConvexPolygon& poly, const Apex& apex) {
  for (std::size_t i = 1; i + 1 < poly.v.size(); ++i) {
    const Sign s = orient3d(apex, poly.v[0], poly.v[i], poly.v[i + 1]);
    if (s == Sign::Zero) continue;
    if (s == Sign::Negative) std::reverse(poly.v.begin(), poly.v.end());
    return;
  }
}

namespace {
Sign edge_side(PolygonView poly, std::size_t i, const Apex& apex, const Vec3& x,
               const PreparedOrientation* planes) {
  const Vec3& a = poly.v[i];
  const Vec3& b = poly.v[(i + 1) % poly.v.size()];
  return planes ? orient3d(planes[i], apex, a, b, x) : orient3d(apex, a, b, x);
}
}  // namespace

bool cone_contains(PolygonView poly, const Apex& apex, const Vec3& x,
                   const PreparedOrientation* planes) {
  for (std::size_t i = 0; i < poly.v.size(); ++i)
    if (edge_side(poly, i, apex, x, planes) == Sign::Negative) return false;
  return poly.v.size() >= 3;
}

bool cone_contains_half_open(PolygonView poly, const Apex& apex, const Vec3& x,
                             const PreparedOrientation* planes) {
  const std::size_t n = poly.v.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Sign s = edge_side(poly, i, apex, x, planes);
    if (s == Sign::Negative || (s == Sign::Zero && !lex_less(poly.v[i], poly.v[(i + 1) % n]))) return false;
  }
  return n >= 3;
}

std::vector<ConvexPolygon> subdivide(const ConvexPolygon& poly) {
  std::vector<ConvexPolygon> out;
  const auto& v = poly.v;
  if (v.size() > 3) {
    for (std::size_t i = 1; i + 1 < v.size(); ++i) out.push_back({{v[0], v[i], v[i + 1]}});
    return out;
  }
  if (v.size() < 3) return out;
  // IEEE addition commutes, so (a + b) / 2 is the same from either side.
  const Vec3 ab = (v[0] + v[1]) * 0.5, bc = (v[1] + v[2]) * 0.5, ca = (v[2] + v[0]) * 0.5;
  out.push_back({{v[0], ab, ca}});
  out.push_back({{ab, v[1], bc}});
  out.push_back({{ca, bc, v[2]}});
  out.push_back({{ab, bc, ca}});
  return out;
}

double solid_angle(const Vec3& apex, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 r1 = a - apex, r2 = b - apex, r3 = c - apex;
  const double l1 = glm::length(r1), l2 = glm::length(r2), l3 = glm::length(r3);
  // r1 . (r2 x r3) = r1 . ((b - a) x (c - a)): the edge form avoids the
  // cancellation of nearly parallel long vectors for small, distant polygons.
  const double num = glm::dot(r1, glm::cross(b - a, c - a));
  const double den = l1 * l2 * l3 + glm::dot(r1, r2) * l3 + glm::dot(r1, r3) * l2 +
                     glm::dot(r2, r3) * l1;
  return std::abs(2.0 * std::atan2(num, den));
}

double solid_angle(PolygonView poly, const Vec3& apex) {
  double s = 0.0;
  for (std::size_t i = 1; i + 1 < poly.v.size(); ++i)
    s += solid_angle(apex, poly.v[0], poly.v[i], poly.v[i + 1]);
  return s;
}

Vec3 vector_area(PolygonView poly) {
  Vec3 s(0.0);
  for (std::size_t i = 1; i + 1 < poly.v.size(); ++i)
    s += glm::cross(poly.v[i] - poly.v[0], poly.v[i + 1] - poly.v[0]);
  return 0.5 * s;
}

double beam_measure(PolygonView poly, const Apex& apex) {
  if (!apex.at_infinity) return solid_angle(poly, apex.p);
  return std::abs(glm::dot(vector_area(poly), apex.p));
}

double area(PolygonView poly) { return glm::length(vector_area(poly)); }

}  // namespace frustra
