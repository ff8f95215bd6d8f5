#include "frustra/predicates.h"

#include "double_word.h"  // internal: the exact stage's arithmetic
#include "predicate_state.h"
#include "exact_sum.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Exact_rational.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace frustra {
namespace {

// Kettner et al., "Classroom examples of robustness problems in geometric
// computations" (2008): p = (0.5 + i u, 0.5 + j u) against the line through
// (12, 12) and (24, 24). Exactly, orient2d = 12 (p.y - p.x), so the sign is
// sign(j - i); naive double evaluation gets a large share of these wrong.
TEST(Predicates, Orient2dClassroomExample) {
  const double u = std::ldexp(1.0, -53);
  int naive_wrong = 0;
  for (int i = 0; i < 256; ++i)
    for (int j = 0; j < 256; ++j) {
      const double px = 0.5 + i * u, py = 0.5 + j * u;
      const Sign expected = j > i ? Sign::Positive : j < i ? Sign::Negative : Sign::Zero;
      ASSERT_EQ(orient2d(px, py, 12, 12, 24, 24), expected) << i << " " << j;
      const double naive = (12 - px) * (24 - py) - (12 - py) * (24 - px);
      const Sign ns = naive > 0 ? Sign::Positive : naive < 0 ? Sign::Negative : Sign::Zero;
      naive_wrong += ns != expected;
    }
  EXPECT_GT(naive_wrong, 1000);  // why the predicates exist
}

// The same in 3D: orient3d((px, py, 0), (12, 12, 0), (24, 24, 0), (0, 0, 1))
// equals orient2d of the first three.
TEST(Predicates, Orient3dClassroomExample) {
  const double u = std::ldexp(1.0, -53);
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j) {
      const Vec3 p(0.5 + i * u, 0.5 + j * u, 0.0);
      const Sign expected = j > i ? Sign::Positive : j < i ? Sign::Negative : Sign::Zero;
      ASSERT_EQ(orient3d(p, {12, 12, 0}, {24, 24, 0}, {0, 0, 1}), expected) << i << " " << j;
    }
}

TEST(Predicates, Orient3dConventionAndAntisymmetry) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_EQ(orient3d(a, b, c, {0, 0, 1}), Sign::Positive);  // along (b - a) x (c - a)
  EXPECT_EQ(orient3d(a, b, c, {0, 0, -1}), Sign::Negative);
  EXPECT_EQ(orient3d(a, b, c, {0.3, 0.7, 0}), Sign::Zero);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> d(-1, 1);
  for (int k = 0; k < 10000; ++k) {
    const Vec3 p(d(rng), d(rng), d(rng)), q(d(rng), d(rng), d(rng)), r(d(rng), d(rng), d(rng)),
        s(d(rng), d(rng), d(rng));
    const Sign o = orient3d(p, q, r, s);
    ASSERT_EQ(orient3d(q, p, r, s), -o);
    ASSERT_EQ(orient3d(p, q, s, r), -o);
    ASSERT_EQ(orient3d(q, r, s, p), -o);  // a 4-cycle is odd
  }
}

// Points exactly coplanar in binary (dyadic combinations of dyadic points far
// from the origin) must give exactly zero, and the filter must hand them on.
TEST(Predicates, ExactlyCoplanarIsZero) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> n(-1000, 1000);
  const std::uint64_t failures_before = predicate_stats().filter_failures;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 o(1e3 + n(rng) / 64.0, 2e3 + n(rng) / 64.0, 3e3 + n(rng) / 64.0);
    const Vec3 e1(n(rng) / 8.0, n(rng) / 8.0, n(rng) / 8.0), e2(n(rng) / 8.0, n(rng) / 8.0, n(rng) / 8.0);
    const double s = n(rng) / 16.0, t = n(rng) / 16.0;
    ASSERT_EQ(orient3d(o, o + e1, o + e2, o + e1 * s + e2 * t), Sign::Zero);
  }
  EXPECT_GE(predicate_stats().filter_failures - failures_before, 1900u);
}

// The exact stage against CGAL's exact predicate, on near-coplanar points whose
// differences are exact doubles but not on one coarse grid (constructed
// vertices), and with one far point whose differences are not exact doubles:
// the exact sum decides these, and must agree every time.
TEST(Predicates, ExactStageAgreesWithCgal) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> scale(-30, 30);
  const std::uint64_t failures_before = predicate_stats().filter_failures;
  auto cgal = [](const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    const CGAL::Orientation o = CGAL::orientation(K::Point_3(a.x, a.y, a.z), K::Point_3(b.x, b.y, b.z),
                                                  K::Point_3(c.x, c.y, c.z), K::Point_3(d.x, d.y, d.z));
    return o == CGAL::POSITIVE ? Sign::Positive : o == CGAL::NEGATIVE ? Sign::Negative : Sign::Zero;
  };
  int zeros = 0;
  for (int k = 0; k < 20000; ++k) {
    const double unit = std::ldexp(1.0, scale(rng));
    const Vec3 a(u(rng) * unit, u(rng) * unit, u(rng) * unit);
    const Vec3 e1(u(rng), u(rng), u(rng)), e2(u(rng), u(rng), u(rng));
    // Nearly on the plane of a, a + e1, a + e2 (rounded there), or exactly on it.
    const double s = u(rng), t = u(rng);
    const Vec3 b = a + e1 * (unit * 1e-3), c = a + e2 * (unit * 1e-3);
    Vec3 d = a + (b - a) * s + (c - a) * t;
    if (k % 4 == 0) d = b + (b - a);  // exactly collinear with a and b: coplanar
    if (k % 4 >= 2) {
      // A far point (a beam's apex seen from a fragment): its differences to
      // the others are not exact doubles. On a grid of 2^-20 the near ones
      // make d = c + (c - b) exact, so k % 4 == 2 is exactly coplanar.
      const Vec3 p = a * 1e6 + Vec3(u(rng), u(rng), u(rng));
      auto grid = [&](const Vec3& v) { return glm::round(v * 0x1p20) * 0x1p-20; };
      const Vec3 bg = grid(b), cg = grid(c);
      d = k % 4 == 2 ? cg + (cg - bg) : d;
      const Sign expected = cgal(p, bg, cg, d);
      ASSERT_EQ(orient3d(p, bg, cg, d), expected) << k;
      zeros += expected == Sign::Zero;
      continue;
    }
    const Sign expected = cgal(a, b, c, d);
    ASSERT_EQ(orient3d(a, b, c, d), expected) << k;
    zeros += expected == Sign::Zero;
  }
  // Half are exact zeros; of the rest, the rounding of d leaves some within
  // the filter's bound.
  EXPECT_GE(predicate_stats().filter_failures - failures_before, 10000u);
  EXPECT_GE(zeros, 9000);
  // One ulp off a line (b, c, d on a grid, d = c + (c - b)), seen from a far
  // point: determinants within the filter's bound and not zero, which the
  // double-word step decides.
  const std::uint64_t before = predicate_stats().filter_failures;
  int nonzero = 0;
  for (int k = 0; k < 4000; ++k) {
    const double unit = std::ldexp(1.0, scale(rng) / 3 + 5);
    auto grid = [&](const Vec3& v) { return glm::round(v * 0x1p20) * 0x1p-20; };
    const Vec3 b = grid(Vec3(u(rng), u(rng), u(rng)) * unit), c = grid(Vec3(u(rng), u(rng), u(rng)) * unit);
    Vec3 d = c + (c - b);
    d[k % 3] = std::nextafter(d[k % 3], k % 2 ? 1e300 : -1e300);
    const Vec3 p = b * 1e6 + Vec3(u(rng), u(rng), u(rng)) * unit;
    const Sign expected = cgal(p, b, c, d);
    ASSERT_EQ(orient3d(p, b, c, d), expected) << k;
    nonzero += expected != Sign::Zero;
  }
  EXPECT_GE(nonzero, 3900);
  EXPECT_GE(predicate_stats().filter_failures - before, 2000u);
}

// The double-word determinant and the exact sum give the same bits with a
// fused multiply-add as with Dekker's split product (both exact), so a render
// does not depend on the machine: checked on entries like the exact stage's
// (differences as double words, near-cancelling rows) and on random ones.
TEST(Predicates, ExactStageIsTheSameWithAndWithoutFma) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> scale(-60, 60);
  int differ = 0;
  for (int k = 0; k < 20000; ++k) {
    double hi[9], lo[9];
    const Vec3 o(u(rng) * 1e6, u(rng), u(rng) * 1e-3);
    for (int i = 0; i < 9; ++i) {
      const double x = u(rng) * std::ldexp(1.0, scale(rng) / 4);
      if (k % 2) {
        double_word::two_sum(x, -o[i % 3], hi[i], lo[i]);  // a difference, exact as hi + lo
      } else {
        hi[i] = x;
        lo[i] = 0.0;
      }
    }
    if (k % 3 == 0)  // a third row near the sum of the first two: cancellation
      for (int i = 6; i < 9; ++i) hi[i] = hi[i - 6] + hi[i - 3];
    if (!double_word::in_det3_range(hi, lo)) continue;
    const double_word::Det3 a = double_word::det3_with<true>(hi, lo), b = double_word::det3_with<false>(hi, lo);
    differ += a.value.hi != b.value.hi || a.value.lo != b.value.lo || a.permanent != b.permanent;
    differ += exact_det3_with<true>(hi, lo).rounded() != exact_det3_with<false>(hi, lo).rounded();
    double x1, y1, x2, y2;
    double_word::two_product<true>(hi[0], hi[4], x1, y1);
    double_word::two_product<false>(hi[0], hi[4], x2, y2);
    differ += x1 != x2 || y1 != y2;
  }
  EXPECT_EQ(differ, 0);
}

// An apex at infinity is the limit of far finite apexes: upstream along the
// light, far enough that the sign has settled (checked at two distances).
TEST(Predicates, ApexAtInfinityIsTheLimitOfFarApexes) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  int compared = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 t = glm::normalize(Vec3(u(rng), u(rng), u(rng)));
    const Vec3 b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng)), d(u(rng), u(rng), u(rng));
    const Vec3 x(u(rng), u(rng), u(rng));
    const Sign far = orient3d(x - t * 1e6, b, c, d), farther = orient3d(x - t * 1e8, b, c, d);
    if (far != farther) continue;  // nearly degenerate: the limit is not reached yet
    ++compared;
    ASSERT_EQ(orient3d(Apex::infinite(t), b, c, d), far) << k;
    ASSERT_EQ(orient3d(b, c, d, Apex::infinite(t)), orient3d(b, c, d, x - t * 1e6)) << k;
  }
  EXPECT_GT(compared, 1900);
}

// A plane that contains the travel direction exactly gives zero, however the
// coordinates round: the rational fallback decides it.
TEST(Predicates, ApexAtInfinityIsExactOnDegenerateInput) {
  std::mt19937_64 rng(23);
  std::uniform_int_distribution<int> n(-1000, 1000);
  for (int k = 0; k < 500; ++k) {
    const Vec3 t(n(rng) / 7.0, n(rng) / 3.0, n(rng) / 11.0);  // not dyadic
    const Vec3 b(1e3 + n(rng) / 64.0, n(rng) / 64.0, n(rng) / 64.0);
    const Vec3 e(n(rng) / 8.0, n(rng) / 8.0, n(rng) / 8.0);
    // d - b = 2 (c - b): collinear with the edge, so the plane through b, c
    // along t contains d whatever t is.
    const Vec3 c = b + e, d = b + e * 2.0;
    ASSERT_EQ(orient3d(Apex::infinite(t), b, c, d), Sign::Zero) << k;
    ASSERT_NE(orient3d(Apex::infinite(t), b, c, d + Vec3(0, 0, 1e-9)), Sign::Zero) << k;
  }
}

// A prepared plane gives orient3d's sign on every input, including the ones
// its filter must pass on: points on and rounding-near the plane, planes
// through nearly coincident points, far apexes and apexes at infinity; and it
// certifies the short-edge planes that orient3d's own filter cannot.
TEST(Predicates, PreparedOrientationAgreesWithOrient3d) {
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto point = [&] { return Vec3(u(rng), u(rng), u(rng)); };
  int zeros = 0;
  for (int k = 0; k < 20000; ++k) {
    const int kind = k % 4;
    const Apex a = kind == 3 ? Apex::infinite(point()) : Apex(point() * (kind == 2 ? 1e6 : 3.0));
    const Vec3 b = point();
    // A short edge (nearly coincident points) half the time.
    const Vec3 c = k % 2 ? b + point() * std::ldexp(1.0, -40) : point();
    const PreparedOrientation p = prepare_orientation(a, b, c);
    for (int j = 0; j < 8; ++j) {
      Vec3 x = point();
      if (j >= 4) x = b + (c - b) * double(j - 3);  // on the edge's line: on the plane, or rounding-near
      const Sign expected = orient3d(a, b, c, x);
      zeros += expected == Sign::Zero;
      ASSERT_EQ(orient3d(p, a, b, c, x), expected) << k << " " << j;
    }
  }
  EXPECT_GT(zeros, 1000);  // the degenerate cases were exercised

  // A 2^-40 edge and a point 0.5 m from it, 1e-7 m off its plane: orient3d's
  // rows (from that point) cancel, the prepared rows do not.
  const Apex a(Vec3(0.3, 1.1, -0.2));
  const Vec3 b(0.25, 0.0, 0.5), c = b + Vec3(std::ldexp(1.0, -40), 0.0, 0.0);
  const Vec3 x = b + glm::normalize(b - a.p) * 0.5 + glm::normalize(glm::cross(b - a.p, c - b)) * 1e-7;
  const PreparedOrientation p = prepare_orientation(a, b, c);
  const PredicateStats before = predicate_stats();
  EXPECT_EQ(orient3d(p, a, b, c, x), Sign::Positive);
  EXPECT_EQ(orient3d(a, b, c, x), Sign::Positive);
  const PredicateStats after = predicate_stats();
  EXPECT_EQ(after.calls - before.calls, 2u);
  EXPECT_EQ(after.filter_failures - before.filter_failures, 1u);  // only orient3d's own
}

// A plane's side over a box is the greatest of orient3d at the box's eight
// corners: PlaneTest finds it at one corner, chosen by the rounded normal,
// and must agree with all eight even where that rounding has a component's
// sign wrong. Planes through three nearly collinear points (their normal is
// all rounding error along some axes), boxes that are segments through a
// point on the plane along one axis (its side is then that component's sign
// alone), random boxes, and apexes at infinity and far away.
TEST(Predicates, PlaneTestFindsTheHighestCornerOfABox) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto point = [&] { return Vec3(u(rng), u(rng), u(rng)); };
  auto brute_force = [](const Apex& a, const Vec3& b, const Vec3& c, const Bounds3& box) {
    Sign highest = Sign::Negative;
    for (int i = 0; i < 8; ++i) highest = std::max(highest, orient3d(a, b, c, box.corner(i)));
    return highest;
  };
  int wrong_rounded_sign = 0, zeros = 0, positives = 0, negatives = 0;
  for (int k = 0; k < 30000; ++k) {
    const int kind = k % 3;
    const Vec3 p = point(), d = point();
    // b - a and c - b nearly parallel: c continues a's line through b, off it
    // by the rounding of its construction only.
    const Vec3 b = p + d, c = b + d * 3.0;
    const Apex a = kind == 0 ? Apex(p) : kind == 1 ? Apex::infinite(d) : Apex(p + d * -1e6);
    const PlaneTest test(a, b, c);
    if (kind == 0) {
      // The exact normal (b - a) x (c - a) component by component, against the rounded one's.
      const PreparedOrientation prepared = prepare_orientation(a, b, c);
      for (int axis = 0; axis < 3; ++axis) {
        const int i = (axis + 1) % 3, j = (axis + 2) % 3;
        const Sign exact = orient2d(p[i], p[j], b[i], b[j], c[i], c[j]);
        const double m = prepared.minors[axis];
        wrong_rounded_sign += exact != (m > 0 ? Sign::Positive : m < 0 ? Sign::Negative : Sign::Zero);
      }
    }
    // A segment along one axis through b (on the plane), and a random box.
    Bounds3 segment;
    Vec3 lo = b, hi = b;
    lo[k % 3] -= 0.25;
    hi[k % 3] += 0.25;
    segment.extend(lo);
    segment.extend(hi);
    Bounds3 random;
    random.extend(point());
    random.extend(point());
    for (const Bounds3& box : {segment, random}) {
      const Sign expected = brute_force(a, b, c, box);
      zeros += expected == Sign::Zero;
      positives += expected == Sign::Positive;
      negatives += expected == Sign::Negative;
      ASSERT_EQ(test.highest_side(box), expected) << k;
    }
    ASSERT_EQ(test.side(lo), orient3d(a, b, c, lo)) << k;
  }
  // The hazard was live: rounded normals with a component's sign wrong.
  EXPECT_GT(wrong_rounded_sign, 100);
  EXPECT_GT(negatives, 1000);
  EXPECT_GT(positives, 1000);

  // Axis-aligned planes: the normal's other components are exactly zero, and
  // a box touching the plane with a face is on it, not beyond.
  const PlaneTest floor(Apex(Vec3(0, 0, 0)), Vec3(1, 0, 0), Vec3(0, 1, 0));  // normal +z
  Bounds3 below, touching;
  below.extend(Vec3(-1, -1, -2));
  below.extend(Vec3(1, 1, -1));
  touching.extend(Vec3(-1, -1, -1));
  touching.extend(Vec3(1, 1, 0));
  EXPECT_EQ(floor.highest_side(below), Sign::Negative);
  EXPECT_EQ(floor.highest_side(touching), Sign::Zero);
  EXPECT_GT(zeros, 0);
}

// Exact references for the two predicates of converging cones: heights as
// rational determinants, and the crossing point constructed in rationals.
using Rational = CGAL::Exact_rational;
struct RationalPoint {
  Rational x, y, z;
};
RationalPoint rational(const Vec3& v) { return {v.x, v.y, v.z}; }
Rational rational_height(const RationalPoint& a, const RationalPoint& b, const RationalPoint& c,
                         const RationalPoint& x) {
  const Rational ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z, vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
  const Rational wx = x.x - a.x, wy = x.y - a.y, wz = x.z - a.z;
  return wx * (uy * vz - uz * vy) + wy * (uz * vx - ux * vz) + wz * (ux * vy - uy * vx);
}
Sign sign_of_rational(const Rational& r) { return r > 0 ? Sign::Positive : r < 0 ? Sign::Negative : Sign::Zero; }

Sign reference_crossing(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& e, const Vec3& f,
                        const Vec3& p, const Vec3& q) {
  const RationalPoint rp = rational(p), rq = rational(q), rd = rational(d), re = rational(e), rf = rational(f);
  const Rational gp = rational_height(rd, re, rf, rp), gq = rational_height(rd, re, rf, rq);
  if (gp == gq) return Sign::Zero;
  const Rational t = gp / (gp - gq);
  const RationalPoint x{rp.x + t * (rq.x - rp.x), rp.y + t * (rq.y - rp.y), rp.z + t * (rq.z - rp.z)};
  return sign_of_rational(rational_height(rational(a), rational(b), rational(c), x));
}

// compare_heights and orient3d_at_crossing against exact rationals: random
// points, points within rounding of a tie (the filter cannot decide: the
// exact stage does), and exact ties on a grid.
TEST(Predicates, HeightsAndCrossingsAreExact) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto point = [&] { return Vec3(u(rng), u(rng), u(rng)); };
  auto grid = [&] { return glm::round(point() * 8.0); };
  const std::uint64_t failures_before = predicate_stats().filter_failures;
  int zeros = 0;
  for (int k = 0; k < 6000; ++k) {
    const int kind = k % 3;
    Vec3 a = point(), b = point(), c = point(), p = point(), q = point();
    if (kind == 1) q = p + (b - a) * u(rng) + (c - a) * u(rng);  // level with p, but for rounding
    if (kind == 2) {
      a = grid(), b = grid(), c = grid(), p = grid();
      q = p + (b - a) * 2.0 - (c - a);  // exactly level
    }
    const Sign expected = sign_of_rational(
        rational_height(rational(a), rational(b), rational(c), rational(q)) -
        rational_height(rational(a), rational(b), rational(c), rational(p)));
    ASSERT_EQ(compare_heights(a, b, c, p, q), expected) << k;
    zeros += expected == Sign::Zero;
  }
  EXPECT_GE(zeros, 2000);
  int crossing_zeros = 0;
  for (int k = 0; k < 6000; ++k) {
    const int kind = k % 3;
    Vec3 a = point(), b = point(), c = point(), d = point(), e = point(), f = point(), p = point(), q = point();
    if (kind == 1) {
      // The line through p and q crosses the plane (d, e, f) about at x0, a
      // point within rounding of the plane (a, b, c).
      const Vec3 x0 = a + (b - a) * u(rng) + (c - a) * u(rng), dir = point();
      p = x0 + dir * (0.5 + u(rng) * 0.25);
      q = x0 - dir * (0.5 + u(rng) * 0.25);
      d = x0, e = x0 + point(), f = x0 + point();
    }
    if (kind == 2) {
      // On a grid: the plane x = 1 crossed by a line symmetric about z = 0 meets
      // z = 0 there exactly, or misses it by a grid step.
      a = {0, 0, 0}, b = {1, 0, 0}, c = {0, 1, 0};
      d = {1, 0, 0}, e = {1, 1, 0}, f = {1, 0, 1};
      const double off = double(k % 2);
      p = Vec3(1.0 - 3.0, u(rng) * 4.0, -3.0);
      q = Vec3(1.0 + 3.0, std::round(u(rng) * 4.0), 3.0 + off);
    }
    const Sign expected = reference_crossing(a, b, c, d, e, f, p, q);
    ASSERT_EQ(orient3d_at_crossing(a, b, c, d, e, f, p, q), expected) << k;
    crossing_zeros += expected == Sign::Zero;
  }
  EXPECT_GE(crossing_zeros, 900);
  EXPECT_GE(predicate_stats().filter_failures - failures_before, 3000u);
}

// crossing_offset_bound against the exact crossing: q rounded onto the plane
// (as a split's corners are), from a near p and from a far one; the bound
// holds, and is small (a few rounding steps), and infinite only for a line
// in the plane.
TEST(Predicates, CrossingOffsetBoundHolds) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto point = [&] { return Vec3(u(rng), u(rng), u(rng)); };
  double largest = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const Vec3 a = point(), b = point(), c = point();
    const Vec3 q = a + (b - a) * u(rng) + (c - a) * u(rng);  // on the plane, but for rounding
    const Vec3 p = q + point() * (k % 2 ? 1.0 : 1e4);
    const double bound = crossing_offset_bound(a, b, c, p, q);
    const RationalPoint ra = rational(a), rb = rational(b), rc = rational(c), rp = rational(p), rq = rational(q);
    const Rational gp = rational_height(ra, rb, rc, rp), gq = rational_height(ra, rb, rc, rq);
    if (gp == gq) continue;
    const Rational off = gq / (gp - gq);  // t - 1
    ASSERT_LE(CGAL::abs(off), Rational(bound)) << k;
    largest = std::max(largest, bound);
  }
  EXPECT_LT(largest, 1e-9);
  EXPECT_TRUE(std::isinf(crossing_offset_bound({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {1, 1, 0})));
}

TEST(Predicates, Collinear) {
  EXPECT_TRUE(collinear({0, 0, 0}, {1, 1, 1}, {3, 3, 3}));
  EXPECT_FALSE(collinear({0, 0, 0}, {1, 1, 1}, {3, 3, 3.0000000000001}));
  EXPECT_TRUE(collinear({0, 0, 0}, {0, 0, 0}, {1, 2, 3}));
}

}  // namespace
}  // namespace frustra
