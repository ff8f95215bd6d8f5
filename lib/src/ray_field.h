// The true rays of a beam whose apex is only fitted.
//
// Rays refracted at a flat interface do not meet in one point: a point source
// seen through it is astigmatic, and however small a fragment is cut, a cone
// from one apex spreads its light isotropically where the true rays spread it
// more one way than the other. So a refracted beam keeps, beside its fitted
// apex (which bounds it for the splitter), the true direction of the light at
// each corner. Between the corners the rays are interpolated linearly over the
// fan from the first corner: two beams that share a side share the rays along
// it, so their light tiles where it lands, with neither gap nor overlap.
#pragma once

#include "frustra/apex.h"
#include "frustra/math.h"
#include "frustra/polygon.h"

#include <optional>
#include <span>

namespace frustra {

// Where the rays from `origins[i]` along `dirs[i]` meet the plane through
// `point` with normal `normal`, in the same order: the polygon they cut out of
// it. Nothing when a ray is parallel to the plane or meets it behind its origin.
std::optional<ConvexPolygon> ray_hits(const ConvexPolygon& origins, std::span<const Vec3> dirs, const Vec3& point,
                                      const Vec3& normal);

// The same for the rays of a cone from `apex` through the origins (towards
// it, when `converging`: see Beam::converging).
std::optional<ConvexPolygon> ray_hits(const ConvexPolygon& origins, const Apex& apex, bool converging,
                                      const Vec3& point, const Vec3& normal);

// The unit direction of the light at x, a point on (or, by rounding, next to)
// the polygon `frame` whose vertex i carries the ray direction dirs[i]:
// barycentric interpolation over the fan triangle of the frame that holds x.
// On an edge of the frame it depends on that edge's two rays only.
Vec3 interpolate_ray(const ConvexPolygon& frame, std::span<const Vec3> dirs, const Vec3& x);

// The same interpolation of any values at the frame's vertices (points, say),
// not normalised.
Vec3 interpolate(const ConvexPolygon& frame, std::span<const Vec3> values, const Vec3& x);

// The triangle of the fan of `frame` from its first vertex that holds x, or
// for a point just outside (rounding) the nearest: its vertices' indices into `frame`
// and x's barycentric coordinates in it. Nothing when every one is degenerate.
struct FanTriangle {
  std::size_t a = 0, b = 0, c = 0;
  double wa = 0.0, wb = 0.0, wc = 0.0;
};
std::optional<FanTriangle> fan_triangle(std::span<const Vec3> frame, const Vec3& x);

}  // namespace frustra
