// Constructions computed exactly from double inputs and rounded once: the
// fallback of the rounded geometry's filtered constructions (see
// rounded_geometry.h), for the cases double arithmetic cannot do accurately.
#pragma once

#include "frustra/polygon.h"

namespace frustra {

// The point where segment (p, q) crosses `plane` (p and q strictly on opposite
// sides), computed in exact rational arithmetic, each coordinate then rounded
// to the nearest double. (A segment parallel to the plane, which the caller's
// exact decisions exclude, gives p.)
Vec3 exact_crossing(const Vec3& p, const Vec3& q, const PointPlane& plane);

}  // namespace frustra
