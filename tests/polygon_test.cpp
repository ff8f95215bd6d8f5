#include "frustra/polygon.h"
#include "predicate_state.h"

#include <CGAL/Gmpq.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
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

// The exact crossing of segment (p, q) with the plane, rounded: in rationals.
Vec3 rational_crossing(const Vec3& p, const Vec3& q, const PointPlane& plane) {
  using Q = CGAL::Gmpq;
  auto row = [](const Vec3& x, const Vec3& o) { return std::array<Q, 3>{Q(x.x) - Q(o.x), Q(x.y) - Q(o.y), Q(x.z) - Q(o.z)}; };
  const std::array<Q, 3> u = plane.a.at_infinity ? std::array<Q, 3>{Q(plane.a.p.x), Q(plane.a.p.y), Q(plane.a.p.z)}
                                                 : row(plane.b, plane.a.p);
  const std::array<Q, 3> v = row(plane.c, plane.b);
  const std::array<Q, 3> n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  auto distance = [&](const Vec3& x) {
    const auto w = row(x, plane.b);
    return n[0] * w[0] + n[1] * w[1] + n[2] * w[2];
  };
  const Q dp = distance(p), t = dp / (dp - distance(q));
  Vec3 x;
  for (int k = 0; k < 3; ++k) x[k] = CGAL::to_double(Q(p[k]) + (Q(q[k]) - Q(p[k])) * t);
  return x;
}

// Each constructed vertex of `tri` split by `plane` against the exact
// crossing of its edge: within `ulps` ulps (of its coordinates and of the
// edge's length) plus `fraction` of the edge's length. Returns how many.
int check_crossings(const ConvexPolygon& tri, const PointPlane& plane, double ulps, double fraction) {
  ConvexPolygon pos, neg;
  split(tri, plane, &pos, &neg);
  std::vector<std::pair<Vec3, double>> crossings;  // the exact crossings of the edges cut, and their lengths
  for (int i = 0; i < 3; ++i) {
    const Vec3 &u = tri.v[i], &w = tri.v[(i + 1) % 3];
    const Sign su = plane.side(u), sw = plane.side(w);
    if (su != Sign::Zero && sw != Sign::Zero && su != sw)
      crossings.push_back({rational_crossing(u, w, plane), glm::length(w - u)});
  }
  int checked = 0;
  for (const ConvexPolygon* half : {&pos, &neg})
    for (const Vec3& x : half->v) {
      if (std::find(tri.v.begin(), tri.v.end(), x) != tri.v.end()) continue;
      double best = INFINITY, allowed = 0.0;
      for (const auto& [exact, length] : crossings) {
        const Vec3 e = glm::abs(x - exact);
        const double err = std::max({e.x, e.y, e.z});
        const double coordinate = std::max({std::abs(exact.x), std::abs(exact.y), std::abs(exact.z)});
        if (err < best) best = err, allowed = ulps * 0x1p-52 * (coordinate + length) + fraction * length;
      }
      EXPECT_LE(best, allowed) << "vertex " << x.x << " " << x.y << " " << x.z;
      ++checked;
    }
  return checked;
}

// Crossings are accurate however nearly the segment lies in the plane. Edges
// within rounding of the plane (a polygon cut before by the same plane, or
// its neighbour's), long segments nearly parallel to it, far and infinite
// apexes: within the constructions' accuracy (1e-12 of the edge) of the exact
// crossing, whether doubles or double words show it. Ends nudged off a
// plane by less than 1e-22, beyond what double words show: the exact
// distances, rounded, within a few ulps.
TEST(Polygon, CrossingsOfEdgesNearlyInThePlaneAreAccurate) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), exponent(-19.0, -6.0), tiny(-40.0, -22.0);
  int checked = 0, nudged = 0;
  for (int k = 0; k < 20000; ++k) {
    const double scale = std::pow(10.0, std::floor(3.0 * (unit(rng) + 1.0)));  // 1 .. 1e5
    const Vec3 b(unit(rng), unit(rng), unit(rng)), c = b + Vec3(unit(rng), unit(rng), unit(rng)) * 0.3;
    const Apex a = k % 4 == 0 ? Apex::infinite(glm::normalize(Vec3(unit(rng), unit(rng), unit(rng))))
                              : Apex(b + Vec3(unit(rng), unit(rng), unit(rng)) * scale);
    const PointPlane plane{a, b, c};
    const Vec3 along = c - b, across = a.ray_to(b);
    const Vec3 n = glm::normalize(glm::cross(across, along));
    // Two points of the plane (rounded), pushed off it by tiny opposite amounts.
    const Vec3 m = b + along * unit(rng) + glm::normalize(across) * unit(rng);
    const Vec3 d = glm::normalize(along * unit(rng) + across * unit(rng)) * std::abs(unit(rng)) * 2.0;
    const double off = std::pow(10.0, exponent(rng));
    const Vec3 p = m + d + n * off * unit(rng), q = m - d + n * off * unit(rng);
    const Sign sp = plane.side(p), sq = plane.side(q);
    if (sp != Sign::Zero && sq != Sign::Zero && sp != sq)
      checked += check_crossings(ConvexPolygon{{p, q, m + n}}, plane, 8.0, 2e-12);

    // The plane x + y = 0 (axes permuted) through a finite or infinite apex:
    // its points are exact, and the ends are nudged off it.
    const int axis = k % 3, other = (axis + 1) % 3;
    auto on_plane = [&](double s, double along_normal) {
      Vec3 x(unit(rng), unit(rng), unit(rng));
      x[axis] = s + along_normal;
      x[other] = -s;
      return x;
    };
    const Vec3 t = on_plane(unit(rng), 0.0);
    const Apex za = k % 2 ? Apex(t * scale) : Apex::infinite(t);
    const PointPlane zplane{za, on_plane(unit(rng), 0.0), on_plane(unit(rng), 0.0)};
    const double nudge = std::pow(10.0, tiny(rng));
    const Vec3 zp = on_plane(0.0, nudge * (0.5 + std::abs(unit(rng)))), zq = on_plane(0.0, -nudge * (0.5 + std::abs(unit(rng))));
    const Vec3 zr = on_plane(0.0, 1.0);
    nudged += check_crossings(ConvexPolygon{{zp, zq, zr}}, zplane, 8.0, 0.0);
    if (HasFailure()) break;
  }
  EXPECT_GT(checked, 10000);
  EXPECT_GT(nudged, 10000);
}

// A polygon cut by a plane, then by the same plane flipped (a neighbour's cut
// along a shared edge): within an OnPlaneScope the second cut leaves it whole,
// its constructed vertices known to lie on the plane. Without the scope their
// exact sides are those of their rounding errors, and slivers fall off.
TEST(Polygon, ConstructedVerticesLieOnTheirPlanes) {
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  int slivers_without = 0, slivers_within = 0, cuts = 0;
  for (int k = 0; k < 2000; ++k) {
    const ConvexPolygon square{{{-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}}};
    const PointPlane plane{Vec3(d(rng), 3.0 + d(rng), d(rng)), {d(rng), d(rng), d(rng)}, {d(rng), d(rng), d(rng)}};
    for (const bool scoped : {false, true}) {
      std::optional<OnPlaneScope> scope;
      if (scoped) scope.emplace();
      ConvexPolygon pos, neg;
      split(square, plane, &pos, &neg);
      if (pos.empty() || neg.empty()) continue;
      cuts += scoped;
      for (const ConvexPolygon* half : {&pos, &neg}) {
        ConvexPolygon again_pos, again_neg;
        split(*half, plane.flipped(), &again_pos, &again_neg);
        // The half lies on one side of the flipped plane: nothing on the other.
        const bool sliver = !(half == &pos ? again_pos : again_neg).empty();
        (scoped ? slivers_within : slivers_without) += sliver;
      }
    }
  }
  EXPECT_GT(cuts, 1000);
  EXPECT_EQ(slivers_within, 0);
  EXPECT_GT(slivers_without, 100);  // what the scope is for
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
