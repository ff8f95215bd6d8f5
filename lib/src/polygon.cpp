#include "frustra/polygon.h"

#include <algorithm>
#include <cmath>

namespace frustra {
namespace {

// The point where segment (p, q) crosses `plane`, built the same way whichever
// order p and q come in: sort them, then interpolate by the signed distances of
// the plane's double normal. Rounded, as every construction here is; the
// decision that the edge crosses was exact.
Vec3 crossing(Vec3 p, Vec3 q, const PointPlane& plane) {
  if (lex_less(q, p)) std::swap(p, q);
  // A plane through an apex at infinity contains the travel direction t; it is
  // measured from the lesser of b and c, so that the plane and its flip (a
  // neighbouring beam's side) give negated distances, bit for bit.
  Vec3 o = plane.a.p, n;
  if (plane.a.at_infinity) {
    const bool swapped = lex_less(plane.c, plane.b);
    o = swapped ? plane.c : plane.b;
    n = glm::cross(plane.a.p, (swapped ? plane.b : plane.c) - o);
    if (swapped) n = -n;
  } else {
    n = glm::cross(plane.b - o, plane.c - o);
  }
  const double dp = glm::dot(n, p - o);
  const double dq = glm::dot(n, q - o);
  const double t = dp / (dp - dq);
  // The exact decision says the crossing lies strictly inside the segment; keep
  // the rounded parameter inside too.
  if (!(t > 0.0)) return p;
  if (!(t < 1.0)) return q;
  return p + (q - p) * t;
}

}  // namespace

Bounds3 ConvexPolygon::bounds() const {
  Bounds3 b;
  for (const Vec3& p : v) b.extend(p);
  return b;
}

Vec3 ConvexPolygon::centroid() const {
  Vec3 c(0.0);
  for (const Vec3& p : v) c += p;
  return v.empty() ? c : c / double(v.size());
}

void split(const ConvexPolygon& poly, const PointPlane& plane, ConvexPolygon* positive,
           ConvexPolygon* negative) {
  const std::size_t n = poly.v.size();
  if (positive) positive->v.clear();
  if (negative) negative->v.clear();
  if (n == 0) return;
  std::vector<Sign> side(n);
  bool any_pos = false, any_neg = false;
  for (std::size_t i = 0; i < n; ++i) {
    side[i] = plane.side(poly.v[i]);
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
    const Vec3& p = poly.v[i];
    if (side[i] != Sign::Negative && positive) positive->v.push_back(p);
    if (side[i] != Sign::Positive && negative) negative->v.push_back(p);
    if ((side[i] == Sign::Positive && side[j] == Sign::Negative) ||
        (side[i] == Sign::Negative && side[j] == Sign::Positive)) {
      const Vec3 x = crossing(p, poly.v[j], plane);
      if (positive) positive->v.push_back(x);
      if (negative) negative->v.push_back(x);
    }
  }
}

ConvexPolygon clip(const ConvexPolygon& poly, const PointPlane& plane) {
  ConvexPolygon out;
  split(poly, plane, &out, nullptr);
  return out;
}

void normalise_against(ConvexPolygon& poly, const Apex& apex) {
  auto& v = poly.v;
  // Removing a vertex can make its neighbours' corner degenerate in turn, so
  // sweep until a pass removes nothing.
  for (bool changed = true; changed && v.size() >= 3;) {
    changed = false;
    for (std::size_t i = 0; i < v.size() && v.size() >= 3;) {
      const Vec3& prev = v[(i + v.size() - 1) % v.size()];
      const Vec3& next = v[(i + 1) % v.size()];
      if (v[i] == prev || orient3d(apex, prev, v[i], next) != Sign::Positive) {
        v.erase(v.begin() + std::ptrdiff_t(i));
        changed = true;
      } else {
        ++i;
      }
    }
  }
  if (v.size() < 3) v.clear();
}

void orient_positive(ConvexPolygon& poly, const Apex& apex) {
  for (std::size_t i = 1; i + 1 < poly.v.size(); ++i) {
    const Sign s = orient3d(apex, poly.v[0], poly.v[i], poly.v[i + 1]);
    if (s == Sign::Zero) continue;
    if (s == Sign::Negative) std::reverse(poly.v.begin(), poly.v.end());
    return;
  }
}

bool cone_contains(const ConvexPolygon& poly, const Apex& apex, const Vec3& x) {
  const std::size_t n = poly.v.size();
  for (std::size_t i = 0; i < n; ++i)
    if (orient3d(apex, poly.v[i], poly.v[(i + 1) % n], x) == Sign::Negative) return false;
  return n >= 3;
}

bool cone_contains_half_open(const ConvexPolygon& poly, const Apex& apex, const Vec3& x) {
  const std::size_t n = poly.v.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& a = poly.v[i];
    const Vec3& b = poly.v[(i + 1) % n];
    const Sign s = orient3d(apex, a, b, x);
    if (s == Sign::Negative || (s == Sign::Zero && !lex_less(a, b))) return false;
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

double solid_angle(const ConvexPolygon& poly, const Vec3& apex) {
  double s = 0.0;
  for (std::size_t i = 1; i + 1 < poly.v.size(); ++i)
    s += solid_angle(apex, poly.v[0], poly.v[i], poly.v[i + 1]);
  return s;
}

namespace {

// Twice the vector area of the polygon (the sum of its fan's cross products).
Vec3 twice_vector_area(const ConvexPolygon& poly) {
  Vec3 s(0.0);
  for (std::size_t i = 1; i + 1 < poly.v.size(); ++i)
    s += glm::cross(poly.v[i] - poly.v[0], poly.v[i + 1] - poly.v[0]);
  return s;
}

}  // namespace

double beam_measure(const ConvexPolygon& poly, const Apex& apex) {
  if (!apex.at_infinity) return solid_angle(poly, apex.p);
  return 0.5 * std::abs(glm::dot(twice_vector_area(poly), apex.p));
}

double area(const ConvexPolygon& poly) { return 0.5 * glm::length(twice_vector_area(poly)); }

}  // namespace frustra
