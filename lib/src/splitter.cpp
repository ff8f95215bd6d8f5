// Visibility inside a beam without a global depth sort.
//
// A point of triangle B inside the beam is visible unless some triangle A in
// front of it covers it. For one pair (A, B) the depth order over their overlap
// is decided from the input triangles by exact side-of-plane tests:
//   - A and B coplanar: a tie, broken by triangle index (the lower one is seen);
//   - A wholly on the apex side of B's plane, or B wholly beyond A's plane: A is
//     in front, so B loses the cone of A;
//   - the opposite cases: B is in front, A does not affect it;
//   - both straddle the other's plane (interpenetrating or cyclic overlaps): B's
//     piece is split by A's plane, the near half kept and the far half losing A.
// Because each pair is judged on its own, cycles of overlap need no special
// case, and the order in which A's are applied does not matter. The escaped part
// is the beam's base minus every candidate's cone.
#include "frustra/splitter.h"

#include "frustra/bvh.h"

#include <array>

namespace frustra {
namespace {

// A candidate triangle prepared for one beam.
struct Candidate {
  int index;
  const Triangle* tri;
  // The part that can be hit: the triangle itself, or the part of it beyond
  // the beam's near plane. Positively oriented; it hides what lies behind it.
  ConvexPolygon occluder;
  std::vector<PointPlane> cone;  // side planes of the occluder's cone, inside positive
  Sign apex_side;                // side of the triangle's plane the apex is on
  ConvexPolygon clipped;         // the occluder clipped to the beam
};

// Side of p relative to the triangle's plane, measured so that Positive is the
// apex's side.
Sign side_towards_apex(const Candidate& c, const Vec3& p) {
  const Sign s = orient3d(c.tri->v[0], c.tri->v[1], c.tri->v[2], p);
  return c.apex_side == Sign::Positive ? s : -s;
}

// How the vertices of `t` lie relative to `c`'s plane, apex side positive.
struct SideCount {
  bool pos = false, neg = false;
};
SideCount sides_of(const Candidate& c, const Triangle& t) {
  SideCount s;
  for (const Vec3& p : t.v) {
    const Sign x = side_towards_apex(c, p);
    s.pos |= x == Sign::Positive;
    s.neg |= x == Sign::Negative;
  }
  return s;
}

// Removes the cone of `occluder` from `piece`; the parts outside it are appended
// to `out`.
void subtract_cone(const ConvexPolygon& piece, const Candidate& occluder, const Apex& apex,
                   std::vector<ConvexPolygon>& out) {
  ConvexPolygon inside = piece, in_part, out_part;
  for (const PointPlane& plane : occluder.cone) {
    split(inside, plane, &in_part, &out_part);
    normalise_against(out_part, apex);
    if (!out_part.empty()) out.push_back(std::move(out_part));
    normalise_against(in_part, apex);
    if (in_part.empty()) return;
    inside = std::move(in_part);
  }
}

enum class Order { Disjoint, AInFront, BInFront, Split };

// Whether one of a's cone planes has all of b on its closed outer side: then
// the two cones share no interior direction (neighbours across an edge, seen
// from the apex). Exact, on input points.
bool cones_disjoint(const Candidate& a, const Candidate& b) {
  for (const PointPlane& plane : a.cone) {
    bool outside = true;
    for (const Vec3& p : b.occluder.v) outside = outside && plane.side(p) != Sign::Positive;
    if (outside) return true;
  }
  return false;
}

// Two coplanar triangles overlap in their interiors unless an edge line of one
// separates them (the separating axis theorem for convex polygons), tested in
// the coordinate plane onto which their plane projects one to one.
bool coplanar_disjoint(const Triangle& a, const Triangle& b) {
  const Vec3 n = glm::abs(a.normal());
  const int drop = n.x >= n.y && n.x >= n.z ? 0 : (n.y >= n.z ? 1 : 2);
  const int u = (drop + 1) % 3, w = (drop + 2) % 3;
  auto separated_by = [&](const Triangle& s, const Triangle& t) {
    for (int i = 0; i < 3; ++i) {
      const Vec3 &p = s.v[i], &q = s.v[(i + 1) % 3], &r = s.v[(i + 2) % 3];
      const Sign own = orient2d(p[u], p[w], q[u], q[w], r[u], r[w]);
      bool all_out = true;
      for (const Vec3& x : t.v) {
        const Sign sx = orient2d(p[u], p[w], q[u], q[w], x[u], x[w]);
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
// occluders: a near plane clips those at rounded points, which would make two
// coplanar triangles seem to straddle each other. Pairs that cannot overlap
// are told apart first: splitting by a plane they merely touch would only cut
// rounding-sized slivers.
Order depth_order(const Candidate& a, const Candidate& b) {
  if (cones_disjoint(a, b) || cones_disjoint(b, a)) return Order::Disjoint;
  const SideCount a_vs_b = sides_of(b, *a.tri);
  if (!a_vs_b.pos && !a_vs_b.neg) {
    if (coplanar_disjoint(*a.tri, *b.tri)) return Order::Disjoint;
    return a.index < b.index ? Order::AInFront : Order::BInFront;
  }
  if (!a_vs_b.neg) return Order::AInFront;
  if (!a_vs_b.pos) return Order::BInFront;
  const SideCount b_vs_a = sides_of(a, *b.tri);
  if (!b_vs_a.pos) return Order::AInFront;
  if (!b_vs_a.neg) return Order::BInFront;
  return Order::Split;
}

// Whether `piece` and the cone of `a` can overlap: false when the piece lies
// wholly outside one of the cone's planes.
bool may_overlap(const ConvexPolygon& piece, const Candidate& a) {
  for (const PointPlane& plane : a.cone) {
    bool all_out = true;
    for (const Vec3& p : piece.v) {
      if (plane.side(p) != Sign::Negative) {
        all_out = false;
        break;
      }
    }
    if (all_out) return false;
  }
  return true;
}

}  // namespace

void beam_candidates(std::span<const Triangle> triangles, const Bvh& bvh, const Beam& beam,
                     std::vector<int>& out) {
  bvh.query_cone(triangles, beam.apex, beam.base(), beam.near ? &*beam.near : nullptr, out);
}

SplitResult split_beam(std::span<const Triangle> triangles, std::span<const int> candidate_ids,
                       const Beam& beam) {
  SplitResult result;
  result.candidates = candidate_ids.size();
  const Apex& apex = beam.apex;

  std::vector<Candidate> cands;
  cands.reserve(candidate_ids.size());
  for (int index : candidate_ids) {
    const Triangle& t = triangles[index];
    // Seen edge-on from the apex (the apex in its plane): it covers no solid
    // angle and hides nothing.
    const Sign s = orient3d(apex, t.v[0], t.v[1], t.v[2]);
    if (s == Sign::Zero) continue;
    // orient3d(v0, v1, v2, apex) is an odd permutation of s.
    Candidate c{index, &t, {}, {}, -s, {}};
    c.occluder.v.assign(t.v, t.v + 3);
    if (s == Sign::Negative) std::swap(c.occluder.v[1], c.occluder.v[2]);  // positively oriented
    if (beam.near) {
      // Only what lies strictly beyond the near plane: a triangle on it (the
      // mirror itself, its coplanar neighbours) or behind it takes no part.
      const Sign s0 = beam.near->side(t.v[0]), s1 = beam.near->side(t.v[1]), s2 = beam.near->side(t.v[2]);
      if (s0 != Sign::Positive && s1 != Sign::Positive && s2 != Sign::Positive) continue;
      if (s0 == Sign::Negative || s1 == Sign::Negative || s2 == Sign::Negative) {
        c.occluder = clip(c.occluder, *beam.near);
        normalise_against(c.occluder, apex);
        if (c.occluder.empty()) continue;
      }
    }
    const std::size_t n = c.occluder.v.size();
    for (std::size_t i = 0; i < n; ++i) c.cone.push_back({apex, c.occluder.v[i], c.occluder.v[(i + 1) % n]});
    c.clipped = c.occluder;
    for (std::size_t i = 0; i < beam.sides() && !c.clipped.empty(); ++i)
      c.clipped = clip(c.clipped, beam.side(i));
    normalise_against(c.clipped, apex);
    cands.push_back(std::move(c));
  }

  // Escaped part: the beam's base minus every candidate's cone.
  std::vector<ConvexPolygon> pieces{beam.base()}, next;
  normalise_against(pieces[0], apex);
  for (const Candidate& a : cands) {
    if (a.clipped.empty()) continue;
    next.clear();
    for (const ConvexPolygon& piece : pieces) {
      if (may_overlap(piece, a)) subtract_cone(piece, a, apex, next);
      else next.push_back(piece);
    }
    pieces.swap(next);
  }
  result.escaped = std::move(pieces);

  // Visible fragments.
  ConvexPolygon near_half, far_half;
  for (const Candidate& b : cands) {
    if (b.clipped.empty()) continue;
    pieces.assign(1, b.clipped);
    for (const Candidate& a : cands) {
      if (&a == &b || a.clipped.empty() || pieces.empty()) continue;
      const Order order = depth_order(a, b);
      if (order == Order::BInFront || order == Order::Disjoint) continue;
      next.clear();
      for (const ConvexPolygon& piece : pieces) {
        if (!may_overlap(piece, a)) {
          next.push_back(piece);
          continue;
        }
        if (order == Order::AInFront) {
          subtract_cone(piece, a, apex, next);
          continue;
        }
        // Split by a's plane, oriented so that the apex side is positive.
        PointPlane plane{a.tri->v[0], a.tri->v[1], a.tri->v[2]};
        if (a.apex_side == Sign::Negative) plane = plane.flipped();
        split(piece, plane, &near_half, &far_half);
        normalise_against(near_half, apex);
        normalise_against(far_half, apex);
        if (!near_half.empty()) next.push_back(near_half);
        if (!far_half.empty()) subtract_cone(far_half, a, apex, next);
      }
      pieces.swap(next);
    }
    const bool front = b.apex_side == Sign::Positive;
    for (ConvexPolygon& piece : pieces)
      result.fragments.push_back({b.index, std::move(piece), front});
  }
  return result;
}

}  // namespace frustra
