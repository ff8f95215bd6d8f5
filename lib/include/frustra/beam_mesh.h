// Beams as closed polyhedra, for looking at the beam tree (frustra-debug).
//
// A beam is shown as the union of one convex shell per part of its split: the
// piece of its cone between where the beam starts and the part. It starts at
// its apex (a light: the shell is a pyramid), at its near plane (the mirror or
// glass face it left), or, for a directional light's prism, at its base. A
// fragment ends the shell; an escaped piece is carried on to a given length
// from the start. Constructions only: nothing here decides anything.
#pragma once

#include "frustra/export.h"

#include "frustra/beam.h"
#include "frustra/polygon.h"

#include <optional>
#include <vector>

namespace frustra {

struct FRUSTRA_API Shell {
  std::vector<Vec3> vertices;
  // Each face lists vertex indices counter-clockwise seen from outside; the
  // vertices are shared, so that every edge is used by exactly two faces.
  std::vector<std::vector<int>> faces;
  double volume() const;  // by the divergence theorem; > 0 when outward
};

// The shell of `beam` through `part` (convex, positively oriented from the
// apex); `escaped`: carried on to `escape_length` from the start. None when the
// shell would be flat (a part lying on the beam's start, to within 1e-9 of the
// shell's size) or no bigger than the rounding of its coordinates.
FRUSTRA_API std::optional<Shell> beam_shell(const Beam& beam, const ConvexPolygon& part, bool escaped, double escape_length);

}  // namespace frustra
