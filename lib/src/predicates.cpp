// The predicates on double points. A static floating-point filter (Shewchuk's
// error bounds for orient2d/orient3d, "Adaptive Precision Floating-Point
// Arithmetic and Fast Robust Geometric Predicates", 1997) answers the easy cases
// inline; whatever it cannot certify goes to CGAL's Epick predicate, which is
// exact. The filter failures are counted: they mark the degenerate and
// near-degenerate configurations of a scene. Under the Double kernel (see
// kernel.h) the rounded determinant's sign is taken as it is.
#include "frustra/predicates.h"

#include "frustra/kernel.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Exact_rational.h>
#include <CGAL/Interval_nt.h>

#include <cmath>

namespace frustra {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

// Half an ulp of 1.0, Shewchuk's "epsilon".
constexpr double kEps = 1.1102230246251565e-16;
constexpr double kO3dBound = (7.0 + 56.0 * kEps) * kEps;
constexpr double kO2dBound = (3.0 + 16.0 * kEps) * kEps;
// Below this magnitude products may underflow and the bound is void.
constexpr double kUnderflowGuard = 1e-250;

Sign from_cgal(CGAL::Sign s) {
  return s == CGAL::POSITIVE ? Sign::Positive : s == CGAL::NEGATIVE ? Sign::Negative : Sign::Zero;
}

Sign counted(Sign s) {
  if (s == Sign::Zero) ++predicate_stats().zero_results;
  return s;
}

// The sign of a rounded value, as the Double kernel takes it (NaN: zero).
Sign naive_sign(double x) { return counted(x > 0.0 ? Sign::Positive : x < 0.0 ? Sign::Negative : Sign::Zero); }

bool naive() { return active_kernel() == Kernel::Double; }

}  // namespace

PredicateStats& predicate_stats() {
  thread_local PredicateStats stats;
  return stats;
}

Sign orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  ++predicate_stats().calls;
  // CGAL's orientation(a, b, c, d) = sign det(b - a, c - a, d - a) = -sign det(a - d, b - d, c - d).
  const double adx = a.x - d.x, ady = a.y - d.y, adz = a.z - d.z;
  const double bdx = b.x - d.x, bdy = b.y - d.y, bdz = b.z - d.z;
  const double cdx = c.x - d.x, cdy = c.y - d.y, cdz = c.z - d.z;
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  const double det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
  const double permanent = (std::abs(bdxcdy) + std::abs(cdxbdy)) * std::abs(adz) +
                           (std::abs(cdxady) + std::abs(adxcdy)) * std::abs(bdz) +
                           (std::abs(adxbdy) + std::abs(bdxady)) * std::abs(cdz);
  if (naive()) return naive_sign(-det);
  const double bound = kO3dBound * permanent;
  if (std::isfinite(det) && permanent > kUnderflowGuard) {
    if (det > bound) return Sign::Negative;
    if (-det > bound) return Sign::Positive;
  }
  ++predicate_stats().filter_failures;
  return counted(from_cgal(CGAL::orientation(K::Point_3(a.x, a.y, a.z), K::Point_3(b.x, b.y, b.z),
                                             K::Point_3(c.x, c.y, c.z), K::Point_3(d.x, d.y, d.z))));
}

namespace {

// det(t, c - b, d - b) in the number type NT, from the doubles given.
template <class NT>
NT det_at_infinity(const Vec3& t, const Vec3& b, const Vec3& c, const Vec3& d) {
  const NT ux = NT(c.x) - NT(b.x), uy = NT(c.y) - NT(b.y), uz = NT(c.z) - NT(b.z);
  const NT vx = NT(d.x) - NT(b.x), vy = NT(d.y) - NT(b.y), vz = NT(d.z) - NT(b.z);
  return NT(t.x) * (uy * vz - uz * vy) + NT(t.y) * (uz * vx - ux * vz) + NT(t.z) * (ux * vy - uy * vx);
}

}  // namespace

Sign orient3d(const Apex& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  if (!a.at_infinity) return orient3d(a.p, b, c, d);
  ++predicate_stats().calls;
  if (naive()) return naive_sign(det_at_infinity<double>(a.p, b, c, d));
  {
    // Interval arithmetic certifies the sign in all but near-degenerate cases.
    CGAL::Protect_FPU_rounding<true> rounding;
    const CGAL::Interval_nt<false> det = det_at_infinity<CGAL::Interval_nt<false>>(a.p, b, c, d);
    if (det.inf() > 0.0) return Sign::Positive;
    if (det.sup() < 0.0) return Sign::Negative;
  }
  ++predicate_stats().filter_failures;
  const CGAL::Exact_rational det = det_at_infinity<CGAL::Exact_rational>(a.p, b, c, d);
  return counted(from_cgal(CGAL::sign(det)));
}

Sign orient2d(double ax, double ay, double bx, double by, double cx, double cy) {
  ++predicate_stats().calls;
  const double detleft = (ax - cx) * (by - cy);
  const double detright = (ay - cy) * (bx - cx);
  const double det = detleft - detright;
  if (naive()) return naive_sign(det);
  const double bound = kO2dBound * (std::abs(detleft) + std::abs(detright));
  if (std::isfinite(det) && std::abs(detleft) + std::abs(detright) > kUnderflowGuard) {
    if (det > bound) return Sign::Positive;
    if (-det > bound) return Sign::Negative;
  }
  ++predicate_stats().filter_failures;
  return counted(from_cgal(
      CGAL::orientation(K::Point_2(ax, ay), K::Point_2(bx, by), K::Point_2(cx, cy))));
}

bool collinear(const Vec3& a, const Vec3& b, const Vec3& c) {
  ++predicate_stats().calls;
  if (naive()) return glm::cross(b - a, c - a) == Vec3(0.0);
  return CGAL::collinear(K::Point_3(a.x, a.y, a.z), K::Point_3(b.x, b.y, b.z),
                         K::Point_3(c.x, c.y, c.z));
}

}  // namespace frustra
