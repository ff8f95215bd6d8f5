// The geometry policy of the Double and Filtered kernels (see kernel.h): points
// are doubles, decisions go through predicates.h (which follows the kernel),
// and new vertices are rounded. The algorithms written against a geometry
// policy (convex_split.h, splitter_algorithm.h) see only this interface; the
// Exact kernel's policy (exact_geometry.h) provides the same one.
#pragma once

#include "frustra/kernel.h"
#include "frustra/polygon.h"
#include "frustra/predicates.h"

#include "exact_constructions.h"
#include "floating_point.h"
#include "predicate_state.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace frustra {

struct RoundedGeometry {
  using Point = Vec3;
  using Apex = frustra::Apex;
  using Plane = PointPlane;
  using Polygon = ConvexPolygon;

  static Point point(const Vec3& p) { return p; }
  static Apex apex(const frustra::Apex& a) { return a; }
  static ConvexPolygon rounded(Polygon p) { return p; }
  static Vec3 rounded(const Point& p) { return p; }
  // Direction of the ray from the apex through p (not normalised).
  static Vec3 ray(const Apex& a, const Point& p) { return a.ray_to(p); }

  static Plane plane(const Apex& a, const Point& b, const Point& c) { return {a, b, c}; }
  static Plane flipped(const Plane& p) { return p.flipped(); }
  static Sign side(const Plane& plane, const Point& p) { return plane.side(p); }
  static Sign orient(const Apex& a, const Point& b, const Point& c, const Point& d) {
    return orient3d(a, b, c, d);
  }
  // Orientation of the projections of a, b, c onto coordinates (u, w).
  static Sign orient2d(const Point& a, const Point& b, const Point& c, int u, int w) {
    return frustra::orient2d(a[u], a[w], b[u], b[w], c[u], c[w]);
  }
  static bool same(const Point& a, const Point& b) { return a == b; }

  // The point where segment (p, q) crosses `plane`, p and q strictly on
  // opposite sides (an exact decision already taken). Built the same way
  // whichever order p and q come in, and for the plane and its flip (a
  // neighbouring beam's side): p, q and the plane's b, c are sorted first, so
  // that polygons cut by one plane get the same bits.
  //
  // A filtered construction: in doubles when a forward error bound shows the
  // crossing's parameter along the segment accurate to kCrossingAccuracy,
  // otherwise in double words or from exact distances (exact_constructions.h).
  // The double path takes the plane's normal as (u - a) x (w - u), with u, w
  // the sorted b, c, and measures distances from u: the same plane as
  // (b - a) x (c - a), but well conditioned when b and c are close and far
  // from a (the side of a thin beam seen from a distant virtual apex). What is
  // left ill conditioned is a segment nearly parallel to the plane (nearly
  // coplanar triangles cutting each other, or an edge cut before by the same
  // plane), and that goes on to double words or exact distances.
  static Point crossing(Point p, Point q, const Plane& plane) {
    if (lex_less(q, p)) std::swap(p, q);
    const bool swapped = lex_less(plane.c, plane.b);
    const Vec3 u = swapped ? plane.c : plane.b, w = swapped ? plane.b : plane.c;
    // Through an apex at infinity the plane contains the travel direction.
    const Vec3 A = plane.a.at_infinity ? plane.a.p : u - plane.a.p, B = w - u;
    const Vec3 n = glm::cross(A, B);
    const Vec3 dp_ = p - u, dq_ = q - u;
    const double dp = glm::dot(n, dp_), dq = glm::dot(n, dq_);
    // |error of n_i| <= 5 eps N_i, with N the cross product's permanent (A and
    // B rounded, two products, one difference), and the dot product adds
    // 4 eps per term; 10 eps covers both with room.
    const Vec3 N(std::abs(A.y * B.z) + std::abs(A.z * B.y), std::abs(A.z * B.x) + std::abs(A.x * B.z),
                 std::abs(A.x * B.y) + std::abs(A.y * B.x));
    const double error = 10.0 * kUnitRoundoff * (glm::dot(N, glm::abs(dp_)) + glm::dot(N, glm::abs(dq_)));
    const double gap = dp - dq;  // |dp| + |dq| when the rounded signs agree with the exact ones
    // (The Double kernel is plain doubles throughout, constructions included.)
    Vec3 x;
    if ((!(error <= kCrossingAccuracy * std::abs(gap)) || !std::isfinite(gap)) && active_kernel() != Kernel::Double) {
      x = exact_crossing(p, q, plane);
    } else {
      const double t = dp / gap;
      // The exact decision says the crossing lies strictly inside the segment;
      // keep the rounded parameter inside too.
      x = !(t > 0.0) ? p : !(t < 1.0) ? q : p + (q - p) * t;
    }
    // A point of the segment's interior lies on the plane (predicates.h); an
    // end the parameter was clamped to keeps its own side.
    if (x != p && x != q) remember_on_plane(plane.a, plane.b, plane.c, x);
    return x;
  }
};

}  // namespace frustra
