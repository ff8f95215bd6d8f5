// Footprints: the light that landed on diffuse surfaces, kept exactly.
//
// A footprint is one beam's visible part of one receiver triangle: convex
// pieces with the beam's apex and intensity, so that the irradiance at any of
// their points is E = I f(w) cos(theta) / r^2 exactly, with no light map and no
// resolution. The index answers "what irradiance reaches this point of this
// triangle" for the camera pass.
#pragma once

#include "frustra/beam.h"
#include "frustra/polygon.h"
#include "frustra/spectrum.h"

#include <cstdint>
#include <vector>

namespace frustra {

struct Scene;

struct Footprint {
  int triangle = -1;
  int light = 0;
  std::int64_t beam = 0;
  bool front = true;                  // which side of the triangle the light reached
  Vec3 apex;
  ConvexPolygon beam_section;         // the beam's corners, for the half-open rule
  Spectrum intensity{0.0};            // W/sr before the light's falloff
  std::vector<ConvexPolygon> pieces;  // convex, on the triangle, inside positive
  Bounds3 bounds;
};

class FootprintIndex {
 public:
  FootprintIndex() = default;
  FootprintIndex(const std::vector<Footprint>& footprints, std::size_t triangle_count);

  // Irradiance (W/m^2 per band) at point x of triangle `tri`, on its front or
  // back side. A point on the common side of two beams counts in exactly one
  // (the beam that owns that side, decided by an exact predicate); within one
  // beam, the pieces on a triangle are tested as closed sets and counted once.
  Spectrum irradiance(const Scene& scene, int tri, const Vec3& x, bool front) const;

 private:
  const std::vector<Footprint>* footprints_ = nullptr;
  std::vector<std::vector<std::uint32_t>> by_triangle_;
};

}  // namespace frustra
