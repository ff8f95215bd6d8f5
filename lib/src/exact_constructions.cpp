#include "exact_constructions.h"

#include <CGAL/Mpzf.h>

namespace frustra {

Vec3 exact_crossing(const Vec3& p, const Vec3& q, const PointPlane& plane) {
  // The signed distances of p and q to the plane (times |n|) are polynomials
  // in the input doubles, evaluated exactly in CGAL's Mpzf (a multiprecision
  // float without division). Rounded, each is off by half an ulp; they have
  // opposite signs, so dp - dq does not cancel and the crossing's parameter is
  // good to a few ulps.
  using Z = CGAL::Mpzf;
  struct V {
    Z x, y, z;
  };
  auto v = [](const Vec3& a) -> V { return V{Z(a.x), Z(a.y), Z(a.z)}; };
  auto sub = [](const V& a, const V& b) -> V { return V{a.x - b.x, a.y - b.y, a.z - b.z}; };
  auto cross = [](const V& a, const V& b) -> V {
    return V{a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
  };
  auto dot = [](const V& a, const V& b) -> Z { return a.x * b.x + a.y * b.y + a.z * b.z; };
  const V b = v(plane.b), c = v(plane.c);
  const V n = cross(plane.a.at_infinity ? v(plane.a.p) : sub(b, v(plane.a.p)), sub(c, b));
  const double dp = CGAL::to_double(dot(n, sub(v(p), b))), dq = CGAL::to_double(dot(n, sub(v(q), b)));
  if (!(dp != dq)) return p;  // not a crossing: the caller's sides were not exact
  const double t = dp / (dp - dq);
  if (!(t > 0.0)) return p;
  if (!(t < 1.0)) return q;
  return p + (q - p) * t;
}

}  // namespace frustra
