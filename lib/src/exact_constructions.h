// Constructions computed from exact intermediate values, then rounded: the
// fallback of the rounded geometry's filtered constructions (see
// rounded_geometry.h), for the cases double arithmetic cannot do accurately.
#pragma once

#include "frustra/polygon.h"

namespace frustra {

// The point where segment (p, q) crosses `plane` (p and q strictly on opposite
// sides), from signed distances of p and q good to a fraction of an ulp of
// their difference: within a few ulps of the true crossing however nearly
// parallel the segment is to the plane. The same bits for either order of p
// and q and for the plane flipped. (A segment parallel to the plane, which the
// caller's exact decisions exclude, gives p.)
Vec3 exact_crossing(Vec3 p, Vec3 q, const PointPlane& plane);

}  // namespace frustra
