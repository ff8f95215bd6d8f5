// The predicates on double points. A static floating-point filter (Shewchuk's
// error bounds for orient2d/orient3d, "Adaptive Precision Floating-Point
// Arithmetic and Fast Robust Geometric Predicates", 1997) answers the easy cases
// inline; whatever it cannot certify is decided exactly, in steps of rising
// cost: coincident points; 128-bit integers when the points' differences are
// exact doubles on a grid; double-word arithmetic with a certified bound (most
// failures that are not zero); an exact fixed-point sum of the expanded
// determinant; and CGAL's exact predicate for coordinates beyond that sum's
// range. The filter's failures are counted: they mark the degenerate and
// near-degenerate configurations of a scene. Under the Double kernel (see
// kernel.h) the rounded determinant's sign is taken as it is.
#include "frustra/predicates.h"

#include "frustra/kernel.h"

#include "double_word.h"
#include "floating_point.h"
#include "predicate_state.h"
#include "exact_sum.h"
#include "on_plane_memo.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mpzf.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <optional>

namespace frustra {
namespace {

using double_word::two_sum;

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

// Shewchuk's "epsilon": half an ulp of 1.0.
constexpr double kEps = kUnitRoundoff;
constexpr double kO3dBound = (7.0 + 56.0 * kEps) * kEps;
constexpr double kO2dBound = (3.0 + 16.0 * kEps) * kEps;
// Below this magnitude products may underflow and the bound is void.
constexpr double kUnderflowGuard = 1e-250;
// Within an OnPlaneScope, how near a plane (|det| over the permanent) a point
// the filter has certified may lie and still be looked for among the points
// constructed on it: a crossing is built to kCrossingAccuracy (1e-12) of its
// segment, so its determinant can exceed the filter's bound.
constexpr double kOnPlaneBand = 0x1p-30;

Sign from_cgal(CGAL::Sign s) {
  return s == CGAL::POSITIVE ? Sign::Positive : s == CGAL::NEGATIVE ? Sign::Negative : Sign::Zero;
}

// Everything a predicate reads or counts on its thread, in one block so that a
// call looks it up once. Initial-exec TLS: a predicate is called billions of
// times, and the general-dynamic model a shared library uses by default costs
// a call to __tls_get_addr each time.
struct ThreadState {
  Kernel kernel = Kernel::Filtered;
  PredicateStats stats;
  OnPlaneMemo* on_plane = nullptr;  // within an OnPlaneScope
};
[[gnu::tls_model("initial-exec")]] thread_local ThreadState state;
// The memo an OnPlaneScope uses, one per thread, kept for the next split.
thread_local OnPlaneMemo on_plane_memo;

// Whether d is a point this thread's split constructed on the plane (a, b, c)
// (OnPlaneScope, predicates.h).
bool constructed_on(const ThreadState& st, const Apex& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return st.on_plane && st.on_plane->contains(a, b, c, d);
}

Sign counted(ThreadState& st, Sign s) {
  if (s == Sign::Zero) ++st.stats.zero_results;
  return s;
}

// The sign of a rounded value, as the Double kernel takes it (NaN: zero).
Sign naive_sign(ThreadState& st, double x) {
  return counted(st, x > 0.0 ? Sign::Positive : x < 0.0 ? Sign::Negative : Sign::Zero);
}

// A 3x3 determinant expanded along one row as Shewchuk's orient3d expands
// it, from rounded differences: det = sum r_k (p_k - q_k), p_k and q_k the
// rounded products of its minors, and its permanent sum |r_k| (|p_k| + |q_k|)
// for the filter's bound. The permanent is taken only after the Double
// kernel has returned: computed before, it costs that kernel 5%.
struct Expansion {
  double r[3], p[3], q[3];
  double det() const { return (r[0] * (p[0] - q[0]) + r[1] * (p[1] - q[1])) + r[2] * (p[2] - q[2]); }
  double permanent() const {
    return (std::abs(r[0]) * (std::abs(p[0]) + std::abs(q[0])) +
            std::abs(r[1]) * (std::abs(p[1]) + std::abs(q[1]))) +
           std::abs(r[2]) * (std::abs(p[2]) + std::abs(q[2]));
  }
};

// orient3d(a, b, c, d) = sign det(b - a, c - a, d - a) = -sign det(a - d, b - d, c - d):
// the latter, expanded along its last column.
Expansion orientation_expansion(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double adx = a.x - d.x, ady = a.y - d.y, adz = a.z - d.z;
  const double bdx = b.x - d.x, bdy = b.y - d.y, bdz = b.z - d.z;
  const double cdx = c.x - d.x, cdy = c.y - d.y, cdz = c.z - d.z;
  return {{adz, bdz, cdz}, {bdx * cdy, cdx * ady, adx * bdy}, {cdx * bdy, adx * cdy, bdx * ady}};
}

// det(t, c - b, d - b) expanded along t, for an apex at infinity (travelling
// along t): orient3d's operations on rows that are rounded differences or
// exact (t), so the same static bound certifies it.
Expansion orientation_expansion_at_infinity(const Vec3& t, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double ux = c.x - b.x, uy = c.y - b.y, uz = c.z - b.z;
  const double vx = d.x - b.x, vy = d.y - b.y, vz = d.z - b.z;
  return {{t.x, t.y, t.z}, {uy * vz, uz * vx, ux * vy}, {uz * vy, ux * vz, uy * vx}};
}

// Whether Shewchuk's static bound on orient3d's expansion (from its
// permanent) certifies the sign of the rounded determinant. Not for NaN and
// infinities (they fail the comparison), nor when products may have
// underflowed. One test for both signs: the callers branch on the sign anyway.
bool certified(double det, double permanent) {
  return std::abs(det) > kO3dBound * permanent && permanent > kUnderflowGuard;
}

Sign sign_of(double x) { return x > 0.0 ? Sign::Positive : Sign::Negative; }

}  // namespace

// The exact stage's fast path. Degenerate scenes are degenerate because their
// coordinates are simple (a grid, a few binary digits), and exactly there the
// filter fails: the determinant is exactly zero. When the entries of a 3x3
// determinant are exact doubles that are all multiples of 2^(e - 40), 2^e
// bounding the largest, they are integers below 2^40 in that unit and the
// determinant is computed exactly in 128-bit integers (each term is below
// 2^121). Otherwise (nullopt) the exact sum below decides.
std::optional<Sign> grid_det3_sign(const double (&m)[9]) {
  double largest = 0.0;
  for (double x : m) largest = std::max(largest, std::abs(x));
  if (largest == 0.0) return Sign::Zero;
  const int e = int(std::bit_cast<std::uint64_t>(largest) >> 52) - 1022;  // largest < 2^e
  if (e < -900 || e > 900) return std::nullopt;  // subnormal or near overflow
  const double unit = std::bit_cast<double>(std::uint64_t(1023 + 40 - e) << 52);  // 2^(40 - e), exact
  __int128 v[9];
  for (int i = 0; i < 9; ++i) {
    const double x = m[i] * unit;  // a power of two: exact
    const auto n = static_cast<std::int64_t>(x);
    if (double(n) != x) return std::nullopt;  // bits below the unit
    v[i] = n;
  }
  const __int128 det = v[0] * (v[4] * v[8] - v[5] * v[7]) - v[1] * (v[3] * v[8] - v[5] * v[6]) +
                       v[2] * (v[3] * v[7] - v[4] * v[6]);
  return det > 0 ? Sign::Positive : det < 0 ? Sign::Negative : Sign::Zero;
}

// The exact stage's middle step, for the filter's failures that are not zero
// (most of them, once the zeros on shared vertices are taken out): det(rows)
// in double-word arithmetic with its error bound (double_word.h). Nullopt
// when not certain: the exact sum decides.
std::optional<Sign> double_word_det3_sign(const double (&hi)[9], const double (&lo)[9]) {
  const double_word::Det3 d = double_word::det3(hi, lo);
  if (!d.valid()) return std::nullopt;
  if (d.value.hi > d.error_bound()) return Sign::Positive;
  if (-d.value.hi > d.error_bound()) return Sign::Negative;
  return std::nullopt;
}

// The exact sign of det(rows), each entry the exact sum hi + lo of two
// doubles: the double-word step, then the exact sum (exact_sum.h). Entries
// beyond 2^-300 .. 2^250 (nullopt): CGAL decides.
std::optional<Sign> expansion_det3_sign(const double (&hi)[9], const double (&lo)[9]) {
  if (!double_word::in_det3_range(hi, lo)) return std::nullopt;
  if (const auto s = double_word_det3_sign(hi, lo)) return s;
  return exact_det3(hi, lo).sign();
}

// The exact sign of det(rows p - o, q - o, r - o): the differences are exact
// as two doubles each (TwoSum); when they are exact as one (nearby points,
// Sterbenz) the grid may decide first. Nullopt out of the exact sum's range.
std::optional<Sign> exact_orient_sign(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& o) {
  double hi[9], lo[9];
  bool single = true;
  const Vec3* rows[3] = {&p, &q, &r};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) {
      two_sum((*rows[i])[k], -o[k], hi[3 * i + k], lo[3 * i + k]);
      single &= lo[3 * i + k] == 0.0;
    }
  if (single)
    if (const auto s = grid_det3_sign(hi)) return s;
  return expansion_det3_sign(hi, lo);
}

PredicateStats& predicate_stats() { return state.stats; }

Kernel active_kernel() { return state.kernel; }

OnPlaneScope::OnPlaneScope() {
  if (state.kernel != Kernel::Filtered) return;
  on_plane_memo.clear();
  state.on_plane = &on_plane_memo;
}
OnPlaneScope::~OnPlaneScope() {
  if (state.on_plane) state.on_plane->trim();
  state.on_plane = nullptr;
}

void remember_on_plane(const Apex& a, const Vec3& b, const Vec3& c, const Vec3& x) {
  if (state.on_plane) state.on_plane->insert(a, b, c, x);
}

KernelScope::KernelScope(Kernel kernel) : previous_(state.kernel) { state.kernel = kernel; }
KernelScope::~KernelScope() { state.kernel = previous_; }

namespace {

// What the filter could not certify, decided exactly. Out of line and cold:
// inlined, its buffers would give every filtered call a large stack frame.
[[gnu::noinline, gnu::cold]] Sign orient3d_beyond_filter(ThreadState& st, const Vec3& a, const Vec3& b,
                                                         const Vec3& c, const Vec3& d) {
  ++st.stats.filter_failures;
  // Most exact zeros are a plane tested at one of its own points, or at one
  // constructed on it.
  if (a == d || b == d || c == d || a == b || b == c || a == c) return counted(st, Sign::Zero);
  if (constructed_on(st, Apex(a), b, c, d)) return counted(st, Sign::Zero);
  if (const auto s = exact_orient_sign(a, b, c, d)) return counted(st, -*s);
  return counted(st, from_cgal(CGAL::orientation(K::Point_3(a.x, a.y, a.z), K::Point_3(b.x, b.y, b.z),
                                             K::Point_3(c.x, c.y, c.z), K::Point_3(d.x, d.y, d.z))));
}

}  // namespace

Sign orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  ThreadState& st = state;
  ++st.stats.calls;
  const Expansion e = orientation_expansion(a, b, c, d);
  const double det = -e.det();
  if (st.kernel == Kernel::Double) return naive_sign(st, det);
  const double permanent = e.permanent();
  if (certified(det, permanent)) {
    if (std::abs(det) < kOnPlaneBand * permanent && constructed_on(st, Apex(a), b, c, d))
      return counted(st, Sign::Zero);
    return sign_of(det);
  }
  return orient3d_beyond_filter(st, a, b, c, d);
}

namespace {

// det(t, c - b, d - b) in the number type NT, from the doubles given.
template <class NT>
NT det_at_infinity(const Vec3& t, const Vec3& b, const Vec3& c, const Vec3& d) {
  const NT ux = NT(c.x) - NT(b.x), uy = NT(c.y) - NT(b.y), uz = NT(c.z) - NT(b.z);
  const NT vx = NT(d.x) - NT(b.x), vy = NT(d.y) - NT(b.y), vz = NT(d.z) - NT(b.z);
  return NT(t.x) * (uy * vz - uz * vy) + NT(t.y) * (uz * vx - ux * vz) + NT(t.z) * (ux * vy - uy * vx);
}

// What the filter could not certify for an apex at infinity (travelling
// along t), decided exactly; out of line and cold, as above.
[[gnu::noinline, gnu::cold]] Sign orient3d_at_infinity_beyond_filter(ThreadState& st, const Vec3& t, const Vec3& b,
                                                                     const Vec3& c, const Vec3& d) {
  ++st.stats.filter_failures;
  if (b == c || b == d || c == d) return counted(st, Sign::Zero);
  if (constructed_on(st, Apex::infinite(t), b, c, d)) return counted(st, Sign::Zero);
  double hi[9] = {t.x, t.y, t.z}, lo[9] = {};
  bool single = true;
  for (int k = 0; k < 3; ++k) {
    two_sum(c[k], -b[k], hi[3 + k], lo[3 + k]);
    two_sum(d[k], -b[k], hi[6 + k], lo[6 + k]);
    single &= lo[3 + k] == 0.0 && lo[6 + k] == 0.0;
  }
  if (single)
    if (const auto s = grid_det3_sign(hi)) return counted(st, *s);
  if (const auto s = expansion_det3_sign(hi, lo)) return counted(st, *s);
  return counted(st, from_cgal(CGAL::sign(det_at_infinity<CGAL::Mpzf>(t, b, c, d))));
}

}  // namespace

Sign orient3d(const Apex& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  if (!a.at_infinity) return orient3d(a.p, b, c, d);
  ThreadState& st = state;
  ++st.stats.calls;
  const Expansion e = orientation_expansion_at_infinity(a.p, b, c, d);
  const double det = e.det();
  if (st.kernel == Kernel::Double) return naive_sign(st, det);
  const double permanent = e.permanent();
  if (certified(det, permanent)) {
    if (std::abs(det) < kOnPlaneBand * permanent && constructed_on(st, a, b, c, d))
      return counted(st, Sign::Zero);
    return sign_of(det);
  }
  return orient3d_at_infinity_beyond_filter(st, a.p, b, c, d);
}

namespace {

// det(b - a, c - a, x - a) in the number type NT, from the doubles given.
template <class NT>
NT height(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& x) {
  const NT ux = NT(b.x) - NT(a.x), uy = NT(b.y) - NT(a.y), uz = NT(b.z) - NT(a.z);
  const NT vx = NT(c.x) - NT(a.x), vy = NT(c.y) - NT(a.y), vz = NT(c.z) - NT(a.z);
  const NT wx = NT(x.x) - NT(a.x), wy = NT(x.y) - NT(a.y), wz = NT(x.z) - NT(a.z);
  return wx * (uy * vz - uz * vy) + wy * (uz * vx - ux * vz) + wz * (ux * vy - uy * vx);
}

// det(b - a, c - a, q - p) exactly, as the difference of the two heights;
// cold, as above.
[[gnu::noinline, gnu::cold]] Sign compare_heights_beyond_filter(ThreadState& st, const Vec3& a, const Vec3& b,
                                                                const Vec3& c, const Vec3& p, const Vec3& q) {
  ++st.stats.filter_failures;
  return counted(st, from_cgal(CGAL::sign(height<CGAL::Mpzf>(a, b, c, q) - height<CGAL::Mpzf>(a, b, c, p))));
}

}  // namespace

Sign compare_heights(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p, const Vec3& q) {
  ThreadState& st = state;
  ++st.stats.calls;
  // det(q - p, b - a, c - a), the same by an even permutation of the rows:
  // three rounded differences, as orient3d's, so its bound certifies it.
  const Expansion e = orientation_expansion_at_infinity(q - p, a, b, c);
  const double det = e.det();
  if (st.kernel == Kernel::Double) return naive_sign(st, det);
  if (certified(det, e.permanent())) return sign_of(det);
  return compare_heights_beyond_filter(st, a, b, c, p, q);
}

namespace {

// With heights H of the plane (a, b, c) and G of (d, e, f), the crossing is
// x = p + (q - p) G(p) / (G(p) - G(q)), so H(x) = (G(p) H(q) - G(q) H(p)) /
// (G(p) - G(q)): the sign of the numerator times the denominator's.
Sign sign_at_crossing_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& e,
                            const Vec3& f, const Vec3& p, const Vec3& q) {
  using NT = CGAL::Mpzf;
  const NT hp = height<NT>(a, b, c, p), hq = height<NT>(a, b, c, q);
  const NT gp = height<NT>(d, e, f, p), gq = height<NT>(d, e, f, q);
  return from_cgal(CGAL::sign(gp * hq - gq * hp) * CGAL::sign(gp - gq));
}

// A height in doubles, with a bound on its error: orient3d's rows, so
// Shewchuk's bound on the permanent (doubled: it bounds the error itself here,
// not a certified sign), and as much again as underflow may lose.
struct BoundedHeight {
  double value, error;
};
BoundedHeight bounded_height(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& x) {
  const Expansion e = orientation_expansion(a, b, c, x);
  return {-e.det(), 2.0 * kO3dBound * e.permanent() + kUnderflowGuard};
}

}  // namespace

Sign orient3d_at_crossing(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& e, const Vec3& f,
                          const Vec3& p, const Vec3& q) {
  ThreadState& st = state;
  ++st.stats.calls;
  const BoundedHeight hp = bounded_height(a, b, c, p), hq = bounded_height(a, b, c, q);
  const BoundedHeight gp = bounded_height(d, e, f, p), gq = bounded_height(d, e, f, q);
  const double num = gp.value * hq.value - gq.value * hp.value, den = gp.value - gq.value;
  if (st.kernel == Kernel::Double) return naive_sign(st, num * den);
  // Each product's error from its factors' and from rounding (three roundings
  // to the numerator, two to the denominator), with a margin for the bounds'
  // own rounding.
  const double num_error =
      (std::abs(gp.value) * hq.error + (std::abs(hq.value) + hq.error) * gp.error + std::abs(gq.value) * hp.error +
       (std::abs(hp.value) + hp.error) * gq.error + 3.0 * kEps * (std::abs(gp.value * hq.value) + std::abs(gq.value * hp.value))) *
      (1.0 + 16.0 * kEps) + kUnderflowGuard;
  const double den_error = (gp.error + gq.error + 2.0 * kEps * (std::abs(gp.value) + std::abs(gq.value))) * (1.0 + 16.0 * kEps);
  if (std::isfinite(num_error) && std::isfinite(den_error) && std::abs(num) > num_error && std::abs(den) > den_error)
    return sign_of(num) == sign_of(den) ? Sign::Positive : Sign::Negative;
  ++st.stats.filter_failures;
  return counted(st, sign_at_crossing_exact(a, b, c, d, e, f, p, q));
}

double crossing_offset_bound(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p, const Vec3& q) {
  // t - 1 = G(q) / (G(p) - G(q)) for the plane's height G.
  const BoundedHeight gp = bounded_height(a, b, c, p), gq = bounded_height(a, b, c, q);
  const double apart = std::abs(gp.value - gq.value) * (1.0 - 2.0 * kEps) - gp.error - gq.error;
  const double bound = (std::abs(gq.value) + gq.error) / apart * (1.0 + 4.0 * kEps);
  return apart > 0.0 && std::isfinite(bound) ? bound : std::numeric_limits<double>::infinity();
}

PreparedOrientation prepare_orientation(const Apex& a, const Vec3& b, const Vec3& c) {
  const Vec3 u = a.at_infinity ? a.p : b - a.p;
  const Vec3 v = c - b;
  PreparedOrientation p;
  const double xy = u.x * v.y, yx = u.y * v.x, yz = u.y * v.z, zy = u.z * v.y, zx = u.z * v.x, xz = u.x * v.z;
  p.minors = {yz - zy, zx - xz, xy - yx};
  p.magnitudes = {std::abs(yz) + std::abs(zy), std::abs(zx) + std::abs(xz), std::abs(xy) + std::abs(yx)};
  return p;
}

Sign orient3d(const PreparedOrientation& p, const Apex& a, const Vec3& b, const Vec3& c, const Vec3& x) {
  ThreadState& st = state;
  // det(u, v, x - b), the same as det(u, v, x - a) (u = b - a): x is usually
  // near the edge (b, c) and far from the apex, and a short row keeps the
  // bound as small as orient3d's own.
  const Vec3 w = x - b;
  const double det = (w.x * p.minors.x + w.y * p.minors.y) + w.z * p.minors.z;
  if (st.kernel == Kernel::Double) return ++st.stats.calls, naive_sign(st, det);
  const double permanent =
      (std::abs(w.x) * p.magnitudes.x + std::abs(w.y) * p.magnitudes.y) + std::abs(w.z) * p.magnitudes.z;
  if (certified(det, permanent)) return ++st.stats.calls, sign_of(det);
  return orient3d(a, b, c, x);  // counts the call, and decides
}

// A component of the normal prepare_orientation rounds, u_i v_j - u_j v_i
// with u and v rounded differences (or u = t exact), is within 4 eps of its
// two products' magnitudes (each carries the rounding of two differences and
// of itself, the subtraction one more); 5 eps leaves room for the rounding of
// the magnitude itself.
constexpr double kMinorBound = 5.0 * kEps;

PlaneTest::PlaneTest(const Apex& a, const Vec3& b, const Vec3& c)
    : a_(a), b_(b), c_(c), prepared_(prepare_orientation(a, b, c)) {
  const Vec3 u = a.at_infinity ? a.p : b - a.p, v = c - b;
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    const double m = prepared_.minors[k], bound = kMinorBound * prepared_.magnitudes[k];
    // A difference is zero exactly when its ends are equal: then both of the
    // component's products are, and it is exactly zero: either corner will do.
    const bool zero = (u[i] == 0.0 || v[j] == 0.0) && (u[j] == 0.0 || v[i] == 0.0);
    const bool certain = prepared_.magnitudes[k] > kUnderflowGuard && std::abs(m) > bound;
    if (zero) continue;
    if (!certain) doubt_ |= 1u << k;
    else if (m > 0.0) high_ |= 1u << k;
  }
}

Sign PlaneTest::highest_side(const Bounds3& box) const {
  Sign highest = Sign::Negative;
  // The greatest corner with every subset of the axes in doubt flipped, the
  // empty one last (usually the only one).
  for (unsigned flip = doubt_;; flip = (flip - 1) & doubt_) {
    const unsigned bits = high_ ^ flip;
    const Vec3 x(bits & 1u ? box.hi.x : box.lo.x, bits & 2u ? box.hi.y : box.lo.y, bits & 4u ? box.hi.z : box.lo.z);
    const Sign s = side(x);
    if (s == Sign::Positive) return s;
    if (s == Sign::Zero) highest = s;
    if (flip == 0) return highest;
  }
}

Sign orient2d(double ax, double ay, double bx, double by, double cx, double cy) {
  ThreadState& st = state;
  ++st.stats.calls;
  const double detleft = (ax - cx) * (by - cy);
  const double detright = (ay - cy) * (bx - cx);
  const double det = detleft - detright;
  if (st.kernel == Kernel::Double) return naive_sign(st, det);
  const double bound = kO2dBound * (std::abs(detleft) + std::abs(detright));
  if (std::isfinite(det) && std::abs(detleft) + std::abs(detright) > kUnderflowGuard) {
    if (det > bound) return Sign::Positive;
    if (-det > bound) return Sign::Negative;
  }
  ++st.stats.filter_failures;
  return counted(st, from_cgal(
      CGAL::orientation(K::Point_2(ax, ay), K::Point_2(bx, by), K::Point_2(cx, cy))));
}

bool collinear(const Vec3& a, const Vec3& b, const Vec3& c) {
  ThreadState& st = state;
  ++st.stats.calls;
  if (st.kernel == Kernel::Double) return glm::cross(b - a, c - a) == Vec3(0.0);
  return CGAL::collinear(K::Point_3(a.x, a.y, a.z), K::Point_3(b.x, b.y, b.z),
                         K::Point_3(c.x, c.y, c.z));
}

}  // namespace frustra
