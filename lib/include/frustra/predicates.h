// Exact geometric predicates: every topological decision in frustra goes through
// here. frustra's own cascade evaluates them (predicates.cpp): a static
// floating-point filter (Shewchuk's bounds) answers when it can certify the
// sign; what it cannot is decided exactly, in steps of rising cost: 128-bit
// integers on a grid, double-word arithmetic with a certified bound, an exact
// fixed-point sum, CGAL's Mpzf for an apex at infinity, and CGAL's exact
// predicate last. The answer is exact for the double inputs given; ZERO is a
// real case for the caller to handle, never rounding noise.
#pragma once

#include "frustra/export.h"

#include "frustra/apex.h"
#include "frustra/kernel.h"
#include "frustra/math.h"

#include <cstdint>

namespace frustra {

enum class Sign : int { Negative = -1, Zero = 0, Positive = 1 };

inline Sign operator-(Sign s) { return static_cast<Sign>(-static_cast<int>(s)); }

// Sign of the orientation of (a, b, c, d): Positive when d lies on the side of
// the plane through a, b, c towards which (b - a) x (c - a) points.
FRUSTRA_API Sign orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

// The same with a homogeneous first point: for an apex at infinity (light
// travelling along t) it is the limit of orient3d(x - s t, b, c, d) as s grows,
// sign det(t, c - b, d - b); for a finite apex, orient3d above. And with the
// apex last, for the side of a plane it lies on (an odd permutation).
FRUSTRA_API Sign orient3d(const Apex& a, const Vec3& b, const Vec3& c, const Vec3& d);
inline Sign orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Apex& d) {
  return -orient3d(d, a, b, c);
}

// Sign of q's height above the plane through a, b, c (along (b - a) x (c - a))
// less p's, det(b - a, c - a, q - p): Positive when q lies farther that way.
FRUSTRA_API Sign compare_heights(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p, const Vec3& q);

// orient3d(a, b, c, x) at the point x where the line from p through q meets
// the plane through d, e, f; Zero also where it is parallel to that plane.
FRUSTRA_API Sign orient3d_at_crossing(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& e,
                                      const Vec3& f, const Vec3& p, const Vec3& q);

// A bound on |t - 1|, where p + t (q - p) is the point at which the line from
// p through q meets the plane through a, b, c: how far, as a share of q - p,
// that point may lie from q (a point rounded onto the plane lies within
// rounding of it). Infinity where no bound can be certified (the line all
// but parallel to the plane).
FRUSTRA_API double crossing_offset_bound(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p, const Vec3& q);

// One plane's side tests, prepared: the same sign as orient3d(a, b, c, x) for
// many x, cheaper. The determinant is det(b - a, c - b, x - b) (for an apex at
// infinity det(t, c - b, x - b)): equal to orient3d's, and its rows are
// differences of the inputs too, so Shewchuk's bound certifies it as it does
// orient3d's. The first two rows and their 2x2 minors are rounded once; each
// query rounds x's row and takes a dot product. The edge c - b as a row keeps
// the bound small for a polygon's short edges, where orient3d's rows
// (c - a, the long way round) cancel and its filter fails, and x - b keeps it
// small for points near the edge seen from a far apex. What the bound cannot
// certify goes to orient3d.
struct FRUSTRA_API PreparedOrientation {
  Vec3 minors{0.0};      // the rounded 2x2 minors, ie the plane's normal
  Vec3 magnitudes{0.0};  // sums of their products' absolute values, for the bound
};
FRUSTRA_API PreparedOrientation prepare_orientation(const Apex& a, const Vec3& b, const Vec3& c);
// The points must be the ones `prepared` was made from.
FRUSTRA_API Sign orient3d(const PreparedOrientation& prepared, const Apex& a, const Vec3& b, const Vec3& c,
              const Vec3& x);

// One plane's side tests, for points and for axis-aligned boxes, on its
// prepared orientation. A box's side is the sign of orient3d(a, b, c, x) at
// the point x of the box where it is greatest (Negative: all of the box is on
// the negative side; not Positive: none of it is on the positive side). The
// orientation is affine in x, so it is greatest at the corner that is high
// along the axes where the plane's normal points up and low where it points
// down: one side test per box instead of eight. Where the rounded normal
// leaves the sign of a component in doubt, both corners along that axis are
// tested, so the answer is exact whatever the rounding.
class FRUSTRA_API PlaneTest {
 public:
  PlaneTest(const Apex& a, const Vec3& b, const Vec3& c);
  Sign side(const Vec3& x) const { return orient3d(prepared_, a_, b_, c_, x); }
  Sign highest_side(const Bounds3& box) const;

 private:
  Apex a_;
  Vec3 b_, c_;
  PreparedOrientation prepared_;
  std::uint8_t high_ = 0;   // bit k: the greatest corner is high along axis k
  std::uint8_t doubt_ = 0;  // bit k: the normal's sign along k is in doubt
};

// Orientation of (a, b, c) in the plane, on the coordinates (u, v) = (axis0, axis1).
FRUSTRA_API Sign orient2d(double ax, double ay, double bx, double by, double cx, double cy);

// Whether a, b, c are collinear (exactly).
FRUSTRA_API bool collinear(const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace frustra
