// Convex polygons in 3D and their splitting by planes through three points.
//
// Fragments, escaped parts and footprints are all convex polygons. A polygon is
// split by a plane given as three stored points, so that the side of every vertex
// is an exact orient3d decision, taken once per split and kept: the two halves
// share the constructed vertices bit for bit, and never disagree about them.
#pragma once

#include "frustra/export.h"

#include "frustra/math.h"
#include "frustra/predicates.h"

#include <cstdint>
#include <span>
#include <vector>

namespace frustra {

// A plane through three points, oriented by (b - a) x (c - a). Only its points
// are stored: every side test is orient3d on them. The first may be an apex at
// infinity: then it is the plane through b and c along the travel direction
// (a side plane of a prism beam).
struct FRUSTRA_API PointPlane {
  Apex a;
  Vec3 b, c;
  Sign side(const Vec3& p) const { return orient3d(a, b, c, p); }
  // The side an apex lies on, for a plane through three finite points (an
  // apex at infinity lies on the side its light comes from).
  Sign side(const Apex& p) const { return orient3d(a.p, b, c, p); }
  PointPlane flipped() const { return {a, c, b}; }
};

// A convex polygon's vertices held elsewhere: the pieces of a footprint lie in
// the light pass's output storage (footprints.h), and are read through this.
struct FRUSTRA_API PolygonView {
  std::span<const Vec3> v;

  bool empty() const { return v.size() < 3; }
  Bounds3 bounds() const;
  Vec3 centroid() const;
};

struct FRUSTRA_API ConvexPolygon {
  std::vector<Vec3> v;

  bool empty() const { return v.size() < 3; }
  Bounds3 bounds() const { return PolygonView(*this).bounds(); }
  Vec3 centroid() const { return PolygonView(*this).centroid(); }
  // The read-only functions below take views; a polygon is one of its own.
  operator PolygonView() const { return {v}; }
};

// Polygons stored back to back: their vertices, and where each one's end.
// A view; the storage is the footprint's.
class FRUSTRA_API PolygonList {
 public:
  PolygonList() = default;
  PolygonList(const Vec3* vertices, const std::uint32_t* ends, std::uint32_t count)
      : vertices_(vertices), ends_(ends), count_(count) {}

  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  PolygonView operator[](std::size_t k) const {
    const std::uint32_t begin = k == 0 ? 0 : ends_[k - 1];
    return {std::span(vertices_ + begin, ends_[k] - begin)};
  }

  class iterator {
   public:
    using value_type = PolygonView;
    using difference_type = std::ptrdiff_t;
    iterator() = default;
    iterator(const PolygonList* list, std::size_t k) : list_(list), k_(k) {}
    PolygonView operator*() const { return (*list_)[k_]; }
    iterator& operator++() { return ++k_, *this; }
    iterator operator++(int) { iterator old = *this; ++k_; return old; }
    bool operator==(const iterator& o) const { return k_ == o.k_; }
   private:
    const PolygonList* list_ = nullptr;
    std::size_t k_ = 0;
  };
  iterator begin() const { return {this, 0}; }
  iterator end() const { return {this, count_}; }

 private:
  const Vec3* vertices_ = nullptr;
  const std::uint32_t* ends_ = nullptr;  // ends_[k]: one past the last vertex of polygon k
  std::uint32_t count_ = 0;
};

// Splits `poly` by `plane` into the part on the positive side (with the plane's
// zero set) and the part on the negative side. Either output may be empty.
// Vertices on the plane go to both halves. New vertices are constructed
// canonically (the same edge and plane give the same bits whichever way round
// they are passed), so neighbouring polygons cut by one plane stay watertight.
FRUSTRA_API void split(const ConvexPolygon& poly, const PointPlane& plane, ConvexPolygon* positive,
           ConvexPolygon* negative);

// Keeps the part of `poly` on the positive side of `plane`.
FRUSTRA_API ConvexPolygon clip(const ConvexPolygon& poly, const PointPlane& plane);

// Makes a positively oriented polygon (see orient_positive) strictly convex as
// seen from `apex`: drops repeated vertices and every vertex where the boundary
// does not turn strictly left (collinear, or reflex by a rounding-sized step
// between two constructed points that stand for one point). Empties it when
// fewer than three vertices remain. Exact: after it, every side plane
// (apex, v[i], v[i+1]) has the whole polygon on its positive side, so the cone
// tests below are sound.
FRUSTRA_API void normalise_against(ConvexPolygon& poly, const Apex& apex);

// Reverses the polygon if needed so that, seen from `apex`, its cone is the
// intersection of the positive sides of the planes (apex, v[i], v[i+1]).
// Decided on the first non-degenerate corner: use it on input polygons, whose
// corners are exact, and keep the orientation through splits.
FRUSTRA_API void orient_positive(ConvexPolygon& poly, const Apex& apex);

// Whether the ray from `apex` through x passes through the polygon (positively
// oriented and strictly convex), boundary included. Exact. `planes`, if given,
// are the polygon's edge planes (apex, v[i], v[i + 1]) prepared for many tests.
FRUSTRA_API bool cone_contains(PolygonView poly, const Apex& apex, const Vec3& x,
                   const PreparedOrientation* planes = nullptr);

// The same with a half-open rule, for polygons that tile the directions about
// `apex` (the sections of beams): a point exactly on a side plane belongs to the
// polygon that owns that side, and of two polygons sharing a side exactly one
// does, because the side's vertices come in opposite orders in the two. Exact.
FRUSTRA_API bool cone_contains_half_open(PolygonView poly, const Apex& apex, const Vec3& x,
                             const PreparedOrientation* planes = nullptr);

// Cuts a convex polygon into smaller convex pieces that tile it: a polygon
// into the fan of triangles from its first vertex, a triangle into four through
// its edges' midpoints (computed symmetrically, so a shared edge is cut at the
// same point from both sides).
FRUSTRA_API std::vector<ConvexPolygon> subdivide(const ConvexPolygon& poly);

// Solid angle subtended by the polygon at `apex` (steradians, >= 0), by the
// formula of Van Oosterom and Strackee (1983) over a fan of triangles.
FRUSTRA_API double solid_angle(PolygonView poly, const Vec3& apex);
FRUSTRA_API double solid_angle(const Vec3& apex, const Vec3& a, const Vec3& b, const Vec3& c);

// The measure of the directions of the beam from `apex` through the polygon:
// its solid angle for a finite apex, its area across the rays (m^2, the area
// projected along the travel direction) for an apex at infinity. A beam's flux
// through the polygon is its intensity per unit of this measure times it.
FRUSTRA_API double beam_measure(PolygonView poly, const Apex& apex);

// Area of the polygon (m^2), and its vector area (normal to it, by its winding).
FRUSTRA_API double area(PolygonView poly);
FRUSTRA_API Vec3 vector_area(PolygonView poly);

}  // namespace frustra
