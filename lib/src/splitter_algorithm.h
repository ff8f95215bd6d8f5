// Visibility inside a beam without a global depth sort, written once for any
// geometry policy G (rounded_geometry.h, exact_geometry.h).
//
// A point of triangle B inside the beam is visible unless some triangle A in
// front of it covers it. For one pair (A, B) the depth order over their overlap
// is decided from the input triangles by exact side-of-plane tests, where "the
// light's side" of a plane is the apex's, or for a converging beam (whose light
// travels towards its apex) the other:
//   - A and B coplanar: a tie, broken by triangle index (the lower one is seen);
//   - A wholly on the light's side of B's plane, or B wholly beyond A's plane: A
//     is in front, so B loses the cone of A;
//   - the opposite cases: B is in front, A does not affect it;
//   - both straddle the other's plane (interpenetrating or cyclic overlaps): B's
//     piece is split by A's plane, the near half kept and the far half losing A.
// Because each pair is judged on its own, cycles of overlap need no special
// case, and the order in which A's are applied does not matter. The escaped part
// is the beam's base minus every candidate's cone.
#pragma once

#include "frustra/beam.h"
#include "frustra/triangle.h"

#include "convex_split.h"

#include <algorithm>
#include <array>
#include <optional>
#include <span>
#include <vector>

namespace frustra::splitting {

template <class G>
struct Parts {
  struct Piece {
    int triangle;
    typename G::Polygon polygon;
    bool front;
    bool whole;     // see Fragment::whole
    bool unhidden;  // see Fragment::unhidden
  };
  std::vector<Piece> fragments;
  std::vector<typename G::Polygon> escaped;
};

// A candidate triangle prepared for one beam.
template <class G>
struct Candidate {
  using Point = typename G::Point;
  int index;
  const Triangle* tri;
  std::array<Point, 3> v;  // the triangle's corners in G
  // The part that can be hit: the triangle itself, or the part of it beyond
  // the beam's near plane. Positively oriented; it hides what lies behind it.
  typename G::Polygon occluder;
  std::vector<typename G::Plane> cone;  // side planes of the occluder's cone, inside positive
  Sign light_side;                      // side of the triangle's plane the light comes from
  typename G::Polygon clipped;          // the occluder clipped to the beam
  bool cut_by_near = false;             // part of the triangle lies behind the near plane

  // The triangle's plane, oriented so that the light's side is positive.
  typename G::Plane plane_towards_light() const {
    const typename G::Plane plane = G::plane(G::apex(Apex(tri->v[0])), v[1], v[2]);
    return light_side == Sign::Negative ? G::flipped(plane) : plane;
  }
};

// How the vertices of `t` lie relative to `c`'s plane, the light's side positive.
struct SideCount {
  bool pos = false, neg = false;
};
template <class G>
SideCount sides_of(const Candidate<G>& c, const Candidate<G>& t) {
  const typename G::Plane plane = c.plane_towards_light();
  SideCount s;
  for (const auto& p : t.v) {
    const Sign x = G::side(plane, p);
    s.pos |= x == Sign::Positive;
    s.neg |= x == Sign::Negative;
  }
  return s;
}

// Removes the cone of `occluder` from `piece`; the parts outside it are appended
// to `out`.
template <class G>
void subtract_cone(const typename G::Polygon& piece, const Candidate<G>& occluder, const typename G::Apex& apex,
                   std::vector<typename G::Polygon>& out) {
  typename G::Polygon inside = piece, in_part, out_part;
  for (const auto& plane : occluder.cone) {
    split_polygon<G>(inside, plane, &in_part, &out_part);
    normalise_polygon<G>(out_part, apex);
    if (!out_part.empty()) out.push_back(std::move(out_part));
    normalise_polygon<G>(in_part, apex);
    if (in_part.empty()) return;
    inside = std::move(in_part);
  }
}

enum class Order { Disjoint, AInFront, BInFront, Split };

// Whether one of a's cone planes has all of b on its closed outer side: then
// the two cones share no interior direction (neighbours across an edge, seen
// from the apex). Exact, on input points.
template <class G>
bool cones_disjoint(const Candidate<G>& a, const Candidate<G>& b) {
  for (const auto& plane : a.cone)
    if (all_on_closed_negative_side<G>(plane, b.occluder.v)) return true;
  return false;
}

// Two coplanar triangles overlap in their interiors unless an edge line of one
// separates them (the separating axis theorem for convex polygons), tested in
// the coordinate plane onto which their plane projects one to one.
template <class G>
bool coplanar_disjoint(const Candidate<G>& a, const Candidate<G>& b) {
  const Vec3 n = glm::abs(a.tri->normal());
  const int drop = n.x >= n.y && n.x >= n.z ? 0 : (n.y >= n.z ? 1 : 2);
  const int u = (drop + 1) % 3, w = (drop + 2) % 3;
  auto separated_by = [&](const Candidate<G>& s, const Candidate<G>& t) {
    for (int i = 0; i < 3; ++i) {
      const auto &p = s.v[i], &q = s.v[(i + 1) % 3], &r = s.v[(i + 2) % 3];
      const Sign own = G::orient2d(p, q, r, u, w);
      bool all_out = true;
      for (const auto& x : t.v) {
        const Sign sx = G::orient2d(p, q, x, u, w);
        all_out = all_out && (sx == Sign::Zero || sx == -own);
      }
      if (all_out) return true;
    }
    return false;
  };
  return separated_by(a, b) || separated_by(b, a);
}

// Depth order of candidates a and b over their common part, from their input
// triangles alone (so every piece of b gets the same answer). Not from the
// occluders: a near plane clips those at constructed points, which would make
// two coplanar triangles seem to straddle each other. Pairs that cannot overlap
// are told apart first: splitting by a plane they merely touch would only cut
// slivers.
template <class G>
Order depth_order(const Candidate<G>& a, const Candidate<G>& b) {
  if (cones_disjoint(a, b) || cones_disjoint(b, a)) return Order::Disjoint;
  const SideCount a_vs_b = sides_of(b, a);
  if (!a_vs_b.pos && !a_vs_b.neg) {
    if (coplanar_disjoint(a, b)) return Order::Disjoint;
    return a.index < b.index ? Order::AInFront : Order::BInFront;
  }
  if (!a_vs_b.neg) return Order::AInFront;
  if (!a_vs_b.pos) return Order::BInFront;
  const SideCount b_vs_a = sides_of(a, b);
  if (!b_vs_a.pos) return Order::AInFront;
  if (!b_vs_a.neg) return Order::BInFront;
  return Order::Split;
}

// Where b and a cut each other (Order::Split): the plane through the apex and
// the line in which a's plane meets b's triangle, oriented so that its positive
// side is where b is in front of a. Splitting b's pieces by it rather than by
// a's plane gives the same halves in exact arithmetic (within b's plane the two
// planes meet in that line), but it is not nearly parallel to b when a and b
// are nearly coplanar: then a's plane would cut b's rounded pieces at points
// that rounding moves by its own size over the angle between the planes, and
// the two triangles' cuts would not meet. The line's points are constructed on
// b's input edges. Of the two planes the better conditioned is used (a choice
// between two exact answers, so a measured one): a's plane meets b's at the
// angle between their normals; the cut is as good as its two points are far
// apart on b, times the angle at which it meets b's plane. None when a's plane
// is the better, or the points cannot be found (b touches a's plane at a point).
template <class G>
std::optional<typename G::Plane> mutual_cut(const Candidate<G>& b, const Candidate<G>& a, const typename G::Apex& apex) {
  const typename G::Plane towards = a.plane_towards_light();
  std::array<Sign, 3> side;
  for (int i = 0; i < 3; ++i) side[i] = G::side(towards, b.v[i]);
  std::vector<typename G::Point> line;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    if (side[i] == Sign::Zero) line.push_back(b.v[i]);
    else if (side[j] != Sign::Zero && side[i] != side[j]) line.push_back(G::crossing(b.v[i], b.v[j], towards));
  }
  if (line.size() < 2 || G::same(line[0], line[1])) return std::nullopt;
  {
    const Vec3 na = glm::normalize(a.tri->normal()), nb = glm::normalize(b.tri->normal());
    const Vec3 l0 = G::rounded(line[0]), l1 = G::rounded(line[1]);
    const Vec3 along = l1 - l0;
    const Vec3 ray = G::ray(apex, line[0]);
    const Vec3 ns = glm::cross(ray, along);
    const double diameter = std::max({glm::length(b.tri->v[1] - b.tri->v[0]), glm::length(b.tri->v[2] - b.tri->v[1]),
                                      glm::length(b.tri->v[0] - b.tri->v[2])});
    const double by_plane = glm::length(glm::cross(na, nb));
    const double by_cut = glm::length(along) / diameter * glm::length(glm::cross(glm::normalize(ns), nb));
    if (!(by_cut > by_plane)) return std::nullopt;
  }
  const typename G::Plane cut = G::plane(apex, line[0], line[1]);
  // A vertex of b in front of a's plane tells the orientation.
  for (int i = 0; i < 3; ++i) {
    if (side[i] != Sign::Positive) continue;
    const Sign s = G::side(cut, b.v[i]);
    if (s != Sign::Zero) return s == Sign::Positive ? cut : G::flipped(cut);
  }
  return std::nullopt;
}

// Whether `piece` and the cone of `a` can overlap: false when the piece lies
// wholly outside one of the cone's planes.
template <class G>
bool may_overlap(const typename G::Polygon& piece, const Candidate<G>& a) {
  for (const auto& plane : a.cone) {
    bool all_out = true;
    for (const auto& p : piece.v) {
      if (G::side(plane, p) != Sign::Negative) {
        all_out = false;
        break;
      }
    }
    if (all_out) return false;
  }
  return true;
}

// Splits `beam` against the candidates `candidate_ids` of `triangles`.
template <class G>
Parts<G> split(std::span<const Triangle> triangles, std::span<const int> candidate_ids, const Beam& beam) {
  using Polygon = typename G::Polygon;
  using Plane = typename G::Plane;
  Parts<G> result;
  const typename G::Apex apex = G::apex(beam.apex);
  std::optional<Plane> near;
  if (beam.near) near = G::plane(G::apex(beam.near->a), G::point(beam.near->b), G::point(beam.near->c));
  Polygon base;
  for (const Vec3& p : beam.corners) base.v.push_back(G::point(p));
  std::vector<Plane> sides;
  for (std::size_t i = 0; i < base.v.size(); ++i) sides.push_back(G::plane(apex, base.v[i], base.v[(i + 1) % base.v.size()]));

  std::vector<Candidate<G>> cands;
  cands.reserve(candidate_ids.size());
  for (int index : candidate_ids) {
    const Triangle& t = triangles[index];
    const std::array<typename G::Point, 3> v{G::point(t.v[0]), G::point(t.v[1]), G::point(t.v[2])};
    // Seen edge-on from the apex (the apex in its plane): it covers no solid
    // angle and hides nothing.
    const Sign s = G::orient(apex, v[0], v[1], v[2]);
    if (s == Sign::Zero) continue;
    // orient3d(v0, v1, v2, apex) is an odd permutation of s.
    Candidate<G> c{index, &t, v, {}, {}, beam.converging ? s : -s, {}, false};
    c.occluder.v.assign(v.begin(), v.end());
    if (s == Sign::Negative) std::swap(c.occluder.v[1], c.occluder.v[2]);  // positively oriented
    if (near) {
      // Only what lies strictly beyond the near plane: a triangle on it (the
      // mirror itself, its coplanar neighbours) or behind it takes no part.
      const Sign s0 = G::side(*near, v[0]), s1 = G::side(*near, v[1]), s2 = G::side(*near, v[2]);
      if (s0 != Sign::Positive && s1 != Sign::Positive && s2 != Sign::Positive) continue;
      if (s0 == Sign::Negative || s1 == Sign::Negative || s2 == Sign::Negative) {
        Polygon beyond;
        split_polygon<G>(c.occluder, *near, &beyond, nullptr);
        c.cut_by_near = true;
        c.occluder = std::move(beyond);
        normalise_polygon<G>(c.occluder, apex);
        if (c.occluder.empty()) continue;
      }
    }
    const std::size_t n = c.occluder.v.size();
    for (std::size_t i = 0; i < n; ++i) c.cone.push_back(G::plane(apex, c.occluder.v[i], c.occluder.v[(i + 1) % n]));
    c.clipped = c.occluder;
    Polygon inside;
    for (std::size_t i = 0; i < sides.size() && !c.clipped.empty(); ++i) {
      split_polygon<G>(c.clipped, sides[i], &inside, nullptr);
      c.clipped = std::move(inside);
    }
    normalise_polygon<G>(c.clipped, apex);
    cands.push_back(std::move(c));
  }

  // Escaped part: the beam's base minus every candidate's cone.
  std::vector<Polygon> pieces{base}, next;
  normalise_polygon<G>(pieces[0], apex);
  for (const Candidate<G>& a : cands) {
    if (a.clipped.empty()) continue;
    next.clear();
    for (const Polygon& piece : pieces) {
      if (may_overlap(piece, a)) subtract_cone(piece, a, apex, next);
      else next.push_back(piece);
    }
    pieces.swap(next);
  }
  result.escaped = std::move(pieces);

  // Visible fragments.
  Polygon near_half, far_half;
  for (const Candidate<G>& b : cands) {
    if (b.clipped.empty()) continue;
    pieces.assign(1, b.clipped);
    bool hidden_in_part = false;  // something in front took (or may have taken) part of it
    for (const Candidate<G>& a : cands) {
      if (&a == &b || a.clipped.empty() || pieces.empty()) continue;
      const Order order = depth_order(a, b);
      if (order == Order::BInFront || order == Order::Disjoint) continue;
      std::optional<Plane> cut;
      if (order == Order::Split) cut = mutual_cut(b, a, apex);
      next.clear();
      for (const Polygon& piece : pieces) {
        if (!may_overlap(piece, a)) {
          next.push_back(piece);
          continue;
        }
        hidden_in_part = true;
        if (order == Order::AInFront) {
          subtract_cone(piece, a, apex, next);
          continue;
        }
        // The near half is in front of a, the far half loses a's cone.
        split_polygon<G>(piece, cut ? *cut : a.plane_towards_light(), &near_half, &far_half);
        normalise_polygon<G>(near_half, apex);
        normalise_polygon<G>(far_half, apex);
        if (!near_half.empty()) next.push_back(near_half);
        if (!far_half.empty()) subtract_cone(far_half, a, apex, next);
      }
      pieces.swap(next);
    }
    const bool front = b.light_side == Sign::Positive;
    const bool whole = !hidden_in_part && !b.cut_by_near;
    for (Polygon& piece : pieces)
      result.fragments.push_back({b.index, std::move(piece), front, whole, !hidden_in_part});
  }
  return result;
}

}  // namespace frustra::splitting
