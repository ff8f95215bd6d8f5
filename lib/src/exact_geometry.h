// The geometry policy of the Exact kernel (see kernel.h and rounded_geometry.h
// for the interface): points in CGAL's Epeck, whose coordinates are lazy exact
// numbers, so that the splitter's new vertices are the true intersections and
// every later decision on them is exact too. Predicates are counted like the
// double ones: a call whose interval approximation cannot certify the sign goes
// on to exact arithmetic and is a filter failure.
//
// Include only from the translation units that instantiate the exact splitter:
// CGAL's lazy kernel is heavy to compile.
#pragma once

#include "frustra/apex.h"
#include "frustra/polygon.h"
#include "frustra/predicates.h"
#include "floating_point.h"
#include "predicate_state.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace frustra {

struct ExactGeometry {
  using K = CGAL::Epeck;
  using Point = K::Point_3;
  struct Apex {
    Point p;          // a finite apex
    K::Vector_3 t;    // the travel direction of an apex at infinity
    bool at_infinity = false;
  };
  struct Plane {
    Apex a;
    Point b, c;
  };
  struct Polygon {
    std::vector<Point> v;
    bool empty() const { return v.size() < 3; }
  };

  static Point point(const Vec3& p) { return Point(p.x, p.y, p.z); }
  static Apex apex(const frustra::Apex& a) {
    Apex e;
    if (a.at_infinity) e.t = K::Vector_3(a.p.x, a.p.y, a.p.z);
    else e.p = point(a.p);
    e.at_infinity = a.at_infinity;
    return e;
  }
  // A coordinate to the nearest double, or near enough: its interval
  // approximation when that is tight, the exact value otherwise. (Lazy numbers
  // built through nearly parallel planes have wide intervals, whose midpoint
  // can be far from the value.)
  static double rounded(const K::FT& x) {
    const std::pair<double, double> i = CGAL::to_interval(x);
    if (i.second - i.first <= 4.0 * kDoubleEpsilon * std::max(std::abs(i.first), std::abs(i.second)))
      return 0.5 * (i.first + i.second);
    return CGAL::to_double(x.exact());
  }
  static Vec3 rounded(const Point& p) { return {rounded(p.x()), rounded(p.y()), rounded(p.z())}; }
  static Vec3 ray(const Apex& a, const Point& p) {
    return a.at_infinity ? Vec3(rounded(a.t.x()), rounded(a.t.y()), rounded(a.t.z()))
                         : rounded(p) - rounded(a.p);
  }
  static ConvexPolygon rounded(const Polygon& poly) {
    ConvexPolygon out;
    for (const Point& p : poly.v) out.v.push_back(rounded(p));
    return out;
  }

  static Plane plane(const Apex& a, const Point& b, const Point& c) { return {a, b, c}; }
  static Plane flipped(const Plane& p) { return {p.a, p.c, p.b}; }
  static Sign side(const Plane& plane, const Point& p) { return orient(plane.a, plane.b, plane.c, p); }
  static bool same(const Point& a, const Point& b) { return a == b; }

  static Sign orient(const Apex& a, const Point& b, const Point& c, const Point& d) {
    ++predicate_stats().calls;
    using I = CGAL::Interval_nt<false>;
    {
      CGAL::Protect_FPU_rounding<true> rounding;
      const auto bi = CGAL::approx(b), ci = CGAL::approx(c), di = CGAL::approx(d);
      const I ux = ci.x() - bi.x(), uy = ci.y() - bi.y(), uz = ci.z() - bi.z();
      const I vx = di.x() - bi.x(), vy = di.y() - bi.y(), vz = di.z() - bi.z();
      I tx, ty, tz;
      if (a.at_infinity) {
        const auto ti = CGAL::approx(a.t);
        tx = ti.x(), ty = ti.y(), tz = ti.z();
      } else {
        // orient3d is sign det(b - a, c - a, d - a) = sign det(b - a, c - b, d - b):
        // the form at infinity with t = b - a.
        const auto ai = CGAL::approx(a.p);
        tx = bi.x() - ai.x(), ty = bi.y() - ai.y(), tz = bi.z() - ai.z();
      }
      const I det = tx * (uy * vz - uz * vy) + ty * (uz * vx - ux * vz) + tz * (ux * vy - uy * vx);
      if (det.inf() > 0.0) return Sign::Positive;
      if (det.sup() < 0.0) return Sign::Negative;
    }
    ++predicate_stats().filter_failures;
    const CGAL::Orientation o = a.at_infinity ? CGAL::orientation(a.t, c - b, d - b)
                                              : CGAL::orientation(a.p, b, c, d);
    return counted(o);
  }

  // Orientation of the projections of a, b, c onto coordinates (u, w).
  static Sign orient2d(const Point& a, const Point& b, const Point& c, int u, int w) {
    ++predicate_stats().calls;
    using I = CGAL::Interval_nt<false>;
    {
      CGAL::Protect_FPU_rounding<true> rounding;
      const auto ai = CGAL::approx(a), bi = CGAL::approx(b), ci = CGAL::approx(c);
      const I det = (ai[u] - ci[u]) * (bi[w] - ci[w]) - (ai[w] - ci[w]) * (bi[u] - ci[u]);
      if (det.inf() > 0.0) return Sign::Positive;
      if (det.sup() < 0.0) return Sign::Negative;
    }
    ++predicate_stats().filter_failures;
    return counted(CGAL::orientation(K::Point_2(a[u], a[w]), K::Point_2(b[u], b[w]), K::Point_2(c[u], c[w])));
  }

  // Where segment (p, q) crosses `plane`, exactly (p and q strictly on
  // opposite sides).
  static Point crossing(const Point& p, const Point& q, const Plane& plane) {
    K::Vector_3 n;
    Point o;
    if (plane.a.at_infinity) {
      o = plane.b;
      n = CGAL::cross_product(plane.a.t, plane.c - plane.b);
    } else {
      o = plane.a.p;
      n = CGAL::cross_product(plane.b - o, plane.c - o);
    }
    const K::FT dp = n * (p - o), dq = n * (q - o);
    return p + (q - p) * (dp / (dp - dq));
  }

 private:
  static Sign counted(CGAL::Orientation o) {
    if (o == CGAL::ZERO) ++predicate_stats().zero_results;
    return o == CGAL::POSITIVE ? Sign::Positive : o == CGAL::NEGATIVE ? Sign::Negative : Sign::Zero;
  }
};

}  // namespace frustra
