#include "frustra/polygon.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace frustra {
namespace {

TEST(Polygon, SolidAngleOfCubeFace) {
  const ConvexPolygon face{{{1, -1, -1}, {1, 1, -1}, {1, 1, 1}, {1, -1, 1}}};
  EXPECT_NEAR(solid_angle(face, Vec3(0.0)), 4.0 * kPi / 6.0, 1e-14);
}

TEST(Polygon, SolidAngleOfRectangleMatchesClosedForm) {
  // Rectangle [0, a] x [0, b] at distance h below the apex, corner at the foot:
  // omega = atan(a b / (h sqrt(h^2 + a^2 + b^2))).
  const double a = 0.7, b = 1.3, h = 0.9;
  const ConvexPolygon r{{{0, -h, 0}, {a, -h, 0}, {a, -h, b}, {0, -h, b}}};
  EXPECT_NEAR(solid_angle(r, Vec3(0.0)), std::atan(a * b / (h * std::sqrt(h * h + a * a + b * b))), 1e-15);
}

// Splitting partitions: the two halves' areas and solid angles add up to the
// whole, and the halves lie on their own sides.
TEST(Polygon, SplitPartitions) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> d(-2, 2);
  const Vec3 apex(0.1, 3.0, -0.2);
  for (int k = 0; k < 2000; ++k) {
    ConvexPolygon sq{{{-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}}};
    const PointPlane plane{apex, {d(rng), d(rng), d(rng)}, {d(rng), d(rng), d(rng)}};
    ConvexPolygon pos, neg;
    split(sq, plane, &pos, &neg);
    EXPECT_NEAR(area(pos) + area(neg), 4.0, 1e-13);
    EXPECT_NEAR(solid_angle(pos, apex) + solid_angle(neg, apex), solid_angle(sq, apex), 1e-13);
    // Input vertices go to their exact side; constructed ones are rounded, so
    // they lie on the plane only to within rounding.
    auto is_input = [&](const Vec3& p) { return std::find(sq.v.begin(), sq.v.end(), p) != sq.v.end(); };
    const Vec3 n = glm::normalize(glm::cross(plane.b - plane.a.p, plane.c - plane.a.p));
    for (const ConvexPolygon* half : {&pos, &neg})
      for (const Vec3& p : half->v) {
        if (is_input(p)) {
          ASSERT_NE(plane.side(p), half == &pos ? Sign::Negative : Sign::Positive);
        } else {
          ASSERT_LE(std::abs(glm::dot(n, p - plane.a.p)), 1e-14);
        }
      }
  }
}

// Two polygons sharing an edge, cut by one plane, construct the same crossing
// point bit for bit (whatever the order of the edge's ends).
TEST(Polygon, CrossingsAreCanonical) {
  const Vec3 a(0.1, 0.0, 0.3), b(0.7, 0.0, -0.9);
  const ConvexPolygon left{{a, b, {-1.0, 0.0, -0.5}}}, right{{b, a, {1.5, 0.0, 0.2}}};
  const PointPlane plane{Vec3(0.2, 1.0, 0.1), {0.0, -1.0, -0.5}, {0.9, -1.0, 0.1}};
  const ConvexPolygon l = clip(left, plane), r = clip(right, plane);
  int shared = 0;
  for (const Vec3& p : l.v)
    for (const Vec3& q : r.v) shared += p == q;
  EXPECT_GE(shared, 1);
}

TEST(Polygon, VerticesOnThePlaneGoToBothSides) {
  const ConvexPolygon tri{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}};
  const PointPlane plane{Vec3(0, 0, 0), {0, 0, 1}, {1, 1, 0}};  // contains vertex 0 only
  ConvexPolygon pos, neg;
  split(tri, plane, &pos, &neg);
  EXPECT_EQ(pos.v.size(), 3u);
  EXPECT_EQ(neg.v.size(), 3u);
  EXPECT_NEAR(area(pos) + area(neg), 0.5, 1e-16);
}

TEST(Polygon, HalfOpenRuleCountsSharedSidesOnce) {
  // Two cones sharing the side through (0, 0, 1) and (1, 0, 1) seen from the origin.
  const Vec3 apex(0.0);
  ConvexPolygon a{{{0, 0, 1}, {1, 0, 1}, {0.5, 1, 1}}}, b{{{1, 0, 1}, {0, 0, 1}, {0.5, -1, 1}}};
  orient_positive(a, apex);
  orient_positive(b, apex);
  const Vec3 on_side(0.25, 0.0, 0.5), in_a(0.4, 0.2, 1.0), in_b(0.4, -0.2, 1.0);
  EXPECT_NE(cone_contains_half_open(a, apex, on_side), cone_contains_half_open(b, apex, on_side));
  EXPECT_TRUE(cone_contains(a, apex, on_side));
  EXPECT_TRUE(cone_contains(b, apex, on_side));
  EXPECT_TRUE(cone_contains_half_open(a, apex, in_a));
  EXPECT_FALSE(cone_contains_half_open(b, apex, in_a));
  EXPECT_TRUE(cone_contains_half_open(b, apex, in_b));
}

}  // namespace
}  // namespace frustra
