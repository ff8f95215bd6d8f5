// Splitting a beam against the scene: the heart of frustra.
//
// The result partitions the beam exactly: convex fragments of triangles, each
// the part of its triangle first seen from the apex inside the beam, mutually
// non-overlapping, and the escaped part of the beam that meets nothing. Every
// topological decision (sides of planes, depth order, emptiness) is an exact
// predicate on stored points; only the new vertices are rounded.
#pragma once

#include "frustra/beam.h"
#include "frustra/polygon.h"
#include "frustra/triangle.h"

#include <span>
#include <vector>

namespace frustra {

class Bvh;

struct Fragment {
  int triangle = -1;
  ConvexPolygon polygon;  // on the triangle's plane; positively oriented, strictly convex
  bool front = true;      // the apex sees the triangle's front (normal) side
};

struct SplitResult {
  std::vector<Fragment> fragments;
  std::vector<ConvexPolygon> escaped;  // on the plane of the beam's corners; likewise
  std::size_t candidates = 0;          // triangles the acceleration structure returned
};

// Candidate triangles of a beam: those whose boxes touch its cone.
void beam_candidates(std::span<const Triangle> triangles, const Bvh& bvh, const Beam& beam,
                     std::vector<int>& out);

// Splits `beam` against the candidate triangles `candidates` of `triangles`.
SplitResult split_beam(std::span<const Triangle> triangles, std::span<const int> candidates,
                       const Beam& beam);

}  // namespace frustra
