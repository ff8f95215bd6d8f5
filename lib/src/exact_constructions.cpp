#include "exact_constructions.h"

#include <CGAL/Exact_rational.h>

namespace frustra {

Vec3 exact_crossing(const Vec3& p, const Vec3& q, const PointPlane& plane) {
  using Q = CGAL::Exact_rational;
  struct V {
    Q x, y, z;
  };
  auto v = [](const Vec3& a) -> V { return V{Q(a.x), Q(a.y), Q(a.z)}; };
  auto sub = [](const V& a, const V& b) -> V { return V{a.x - b.x, a.y - b.y, a.z - b.z}; };
  auto cross = [](const V& a, const V& b) -> V {
    return V{a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
  };
  // Explicit result types: Exact_rational may be an expression template, which
  // must not outlive the temporaries it refers to.
  auto dot = [](const V& a, const V& b) -> Q { return a.x * b.x + a.y * b.y + a.z * b.z; };
  const V b = v(plane.b), c = v(plane.c), P = v(p), D = sub(v(q), P);
  const V n = cross(plane.a.at_infinity ? v(plane.a.p) : sub(b, v(plane.a.p)), sub(c, b));
  const Q along = dot(n, D);
  if (CGAL::sign(along) == CGAL::ZERO) return p;  // not a crossing: the caller's sides were not exact
  const Q t = dot(n, sub(b, P)) / along;
  return {CGAL::to_double(P.x + D.x * t), CGAL::to_double(P.y + D.y * t), CGAL::to_double(P.z + D.z * t)};
}

}  // namespace frustra
