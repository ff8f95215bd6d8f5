// Constructions computed from exact intermediate values, then rounded: the
// fallback of the rounded geometry's filtered constructions (see
// rounded_geometry.h), for the cases double arithmetic cannot do accurately.
#pragma once

#include "frustra/polygon.h"

namespace frustra {

// How far (as a fraction of the segment) a constructed crossing may be from
// the true one: the filtered constructions take the cheapest evaluation whose
// forward error bound shows it this accurate.
inline constexpr double kCrossingAccuracy = 1e-12;

// The point where segment (p, q) crosses `plane` (p and q strictly on opposite
// sides), when doubles cannot show it accurate: from the signed distances of
// p and q in double words when their error bound shows the crossing's
// parameter good to kCrossingAccuracy, otherwise from the exact distances,
// rounded (then within a few ulps of the true crossing however nearly the
// segment lies in the plane). The same bits for either order of p and q and
// for the plane flipped. (A segment parallel to the plane, which the caller's
// exact decisions exclude, gives p.)
Vec3 exact_crossing(Vec3 p, Vec3 q, const PointPlane& plane);

}  // namespace frustra
