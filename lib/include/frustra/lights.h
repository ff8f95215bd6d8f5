// Light sources as the light pass sees them: the primary beams that tile a
// light's emission exactly, and the flux a light sends through a polygon.
#pragma once

#include "frustra/export.h"

#include "frustra/beam.h"
#include "frustra/polygon.h"
#include "frustra/scene.h"

#include <optional>
#include <vector>

namespace frustra {

// Primary beams of a light. Together they cover every direction the light
// emits into (the sphere for a point light, a polygonal cone circumscribing the
// outer cone for a spot light), and neighbouring beams share their side planes
// exactly, so no direction is lost or counted twice. A directional light gets
// one prism (apex at infinity) whose section covers `scene_bounds` as seen
// along the light; none when the scene is empty.
FRUSTRA_API std::vector<Beam> primary_beams(const Light& light, int light_index, const Bounds3& scene_bounds = {});

// Integral of the spot falloff of `light` about `axis` over the directions
// from `apex` through `poly`; without an axis, the beam's measure of the
// polygon (see beam_measure). The flux of a beam through the polygon is its
// intensity times this.
FRUSTRA_API double falloff_measure(const Light& light, const std::optional<Vec3>& axis, const ConvexPolygon& poly,
                       const Apex& apex);

}  // namespace frustra
