#include "exact_constructions.h"

#include "double_word.h"
#include "exact_sum.h"

#include <CGAL/Mpzf.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace frustra {

namespace {

// The crossing's point from the signed distances dp, dq of p and q (opposite
// signs, both rounded from values good to a fraction of an ulp of dp - dq).
Vec3 crossing_at(const Vec3& p, const Vec3& q, double dp, double dq) {
  if (!(dp != dq)) return p;  // not a crossing: the caller's sides were not exact
  const double t = dp / (dp - dq);
  if (!(t > 0.0)) return p;
  if (!(t < 1.0)) return q;
  return p + (q - p) * t;
}

// The same from the exact distances in CGAL's Mpzf (a multiprecision float
// without division), for coordinates beyond the exact sum's range. Each
// rounded distance is off by half an ulp; they have opposite signs, so
// dp - dq does not cancel and the crossing's parameter is good to a few ulps.
Vec3 mpzf_crossing(const Vec3& p, const Vec3& q, const Apex& a, const Vec3& b, const Vec3& c) {
  using Z = CGAL::Mpzf;
  struct V {
    Z x, y, z;
  };
  auto v = [](const Vec3& x) -> V { return V{Z(x.x), Z(x.y), Z(x.z)}; };
  auto sub = [](const V& x, const V& y) -> V { return V{x.x - y.x, x.y - y.y, x.z - y.z}; };
  auto cross = [](const V& x, const V& y) -> V {
    return V{x.y * y.z - x.z * y.y, x.z * y.x - x.x * y.z, x.x * y.y - x.y * y.x};
  };
  auto dot = [](const V& x, const V& y) -> Z { return x.x * y.x + x.y * y.y + x.z * y.z; };
  const V vb = v(b), vc = v(c);
  const V n = cross(a.at_infinity ? v(a.p) : sub(vb, v(a.p)), sub(vc, vb));
  return crossing_at(p, q, CGAL::to_double(dot(n, sub(v(p), vb))), CGAL::to_double(dot(n, sub(v(q), vb))));
}

}  // namespace

Vec3 exact_crossing(Vec3 p, Vec3 q, const PointPlane& plane) {
  // The signed distances (times |n|) are the determinants det(b - a, c - b,
  // x - b) (for an apex at infinity det(t, c - b, x - b)), whose entries are
  // exact as double words. In double-word arithmetic they are good to 64u^2
  // of their permanents, which settles the common case doubles cannot: an
  // edge that lies in the plane up to rounding (cut before by the same plane,
  // or by a neighbour's), whose ends are some 1e-16 of the permanent from it.
  // Closer than about 1e-18 (ends exactly on a coordinate plane, nudged), the
  // distances are summed exactly and rounded. The inputs are put in a
  // canonical order first, so that the same segment and plane, either way
  // round, give the same bits.
  if (lex_less(q, p)) std::swap(p, q);
  const bool swapped = lex_less(plane.c, plane.b);
  const Vec3& b = swapped ? plane.c : plane.b;
  const Vec3& c = swapped ? plane.b : plane.c;
  using namespace double_word;
  double hp[9], lp[9];
  for (int k = 0; k < 3; ++k) {
    if (plane.a.at_infinity)
      hp[k] = plane.a.p[k], lp[k] = 0.0;
    else
      two_sum(b[k], -plane.a.p[k], hp[k], lp[k]);
    two_sum(c[k], -b[k], hp[3 + k], lp[3 + k]);
  }
  double hq[9], lq[9];
  std::copy_n(hp, 6, hq);
  std::copy_n(lp, 6, lq);
  for (int k = 0; k < 3; ++k) {
    two_sum(p[k], -b[k], hp[6 + k], lp[6 + k]);
    two_sum(q[k], -b[k], hq[6 + k], lq[6 + k]);
  }
  if (!in_det3_range(hp, lp) || !in_det3_range(hq, lq)) return mpzf_crossing(p, q, plane.a, b, c);
  const Det3 dp = det3(hp, lp), dq = det3(hq, lq);
  if (dp.valid() && dq.valid() &&
      dp.error_bound() + dq.error_bound() <= kCrossingAccuracy * std::abs(dp.value.hi - dq.value.hi))
    return crossing_at(p, q, dp.value.hi, dq.value.hi);
  return crossing_at(p, q, exact_det3(hp, lp).rounded(), exact_det3(hq, lq).rounded());
}

}  // namespace frustra
