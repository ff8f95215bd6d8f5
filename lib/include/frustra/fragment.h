// What splitting a beam against the scene gives (the splitter is the
// library's own; light-pass observers see its results through SplitEvent).
#pragma once

#include "frustra/export.h"

#include "frustra/polygon.h"

#include <cstddef>
#include <vector>

namespace frustra {

// The part of one triangle first seen from the beam's apex inside the beam.
struct FRUSTRA_API Fragment {
  int triangle = -1;
  ConvexPolygon polygon;  // on the triangle's plane; positively oriented, strictly convex
  bool front = true;      // the apex sees the triangle's front (normal) side
  // All of the triangle that lies inside the beam: nothing in front of it took
  // any of it (or may have: conservative), and no near plane cut it. Such a
  // fragment's edges are the triangle's and the beam's sides only.
  bool whole = false;
  // Nothing in front took any of it (or may have): a whole fragment, or one
  // cut only by the near plane.
  bool unhidden = false;
};

// A beam's exact partition: its fragments, mutually non-overlapping, and the
// escaped pieces that meet nothing.
struct FRUSTRA_API SplitResult {
  std::vector<Fragment> fragments;
  std::vector<ConvexPolygon> escaped;  // on the plane of the beam's corners; likewise
  std::size_t candidates = 0;          // triangles the acceleration structure returned
};

}  // namespace frustra
