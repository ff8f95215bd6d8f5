// The geometry policy of the Double and Filtered kernels (see kernel.h): points
// are doubles, decisions go through predicates.h (which follows the kernel),
// and new vertices are rounded. The algorithms written against a geometry
// policy (convex_split.h, splitter_algorithm.h) see only this interface; the
// Exact kernel's policy (exact_geometry.h) provides the same one.
#pragma once

#include "frustra/polygon.h"
#include "frustra/predicates.h"

#include <algorithm>
#include <array>

namespace frustra {

struct RoundedGeometry {
  using Point = Vec3;
  using Apex = frustra::Apex;
  using Plane = PointPlane;
  using Polygon = ConvexPolygon;

  static Point point(const Vec3& p) { return p; }
  static Apex apex(const frustra::Apex& a) { return a; }
  static ConvexPolygon rounded(Polygon p) { return p; }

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
  // that polygons cut by one plane get the same bits. Rounded.
  //
  // The plane's normal is taken as (u - a) x (w - u), with u, w the sorted b, c,
  // and distances are measured from u (the sign of n does not
  // matter): the same plane as (b - a) x (c - a), but
  // well conditioned when b and c are close and far from a (the side of a thin
  // beam seen from a distant virtual apex), where the cross product of two
  // nearly parallel long vectors would lose every digit.
  static Point crossing(Point p, Point q, const Plane& plane) {
    if (lex_less(q, p)) std::swap(p, q);
    const bool swapped = lex_less(plane.c, plane.b);
    const Vec3 u = swapped ? plane.c : plane.b, w = swapped ? plane.b : plane.c;
    // Through an apex at infinity the plane contains the travel direction.
    const Vec3 n = glm::cross(plane.a.at_infinity ? plane.a.p : u - plane.a.p, w - u);
    const double dp = glm::dot(n, p - u);
    const double dq = glm::dot(n, q - u);
    const double t = dp / (dp - dq);
    // The exact decision says the crossing lies strictly inside the segment;
    // keep the rounded parameter inside too.
    if (!(t > 0.0)) return p;
    if (!(t < 1.0)) return q;
    return p + (q - p) * t;
  }
};

}  // namespace frustra
