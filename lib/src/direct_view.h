// The camera's direct view of diffuse surfaces, integrated exactly per pixel.
//
// A tile of pixels is a beam from the eye, split by the splitter like a beam
// of light: its visible fragments, exact and mutually non-overlapping. On a
// diffuse surface without texture the radiance is emission plus albedo / pi
// times the irradiance of the footprints there, each footprint's smooth on
// its pieces. So a pixel's box-filtered mean over those fragments is a sum of
// integrals over convex polygons (piece, cut to the fragment's cone, then to
// the pixel's square in the image plane), each at most a pixel across, where
// Dunavant's degree-5 rule (seven points a triangle) integrates the smooth
// irradiance to the sixth power of the pixel's angular size. No samples: no noise,
// and every shadow edge and caustic seen directly is resolved exactly.
//
// What a tile sees of mirrors, glass and textured surfaces is not integrated:
// its area in each pixel is recorded, for the camera's samples to estimate.
#pragma once

#include "frustra/footprints.h"
#include "frustra/scene.h"

#include <glm/vec2.hpp>

#include <span>

namespace frustra {

struct DirectPixel {
  // The integral of the radiance over the exactly integrated part of the
  // pixel, in units of the pixel's area: the pixel's value if that is all of it.
  Spectrum exact{0.0};
  // The area of the pixel (a fraction of it) seen on surfaces left to samples.
  double rest = 0.0;
  // The area of the pixel that sees any surface (only counted when the scene
  // has an environment, which the rest of the pixel sees).
  double covered = 0.0;
  // The centroid of the largest such part (pixel coordinates), for a pixel
  // whose samples all miss the rest.
  double rest_largest = 0.0;
  glm::dvec2 rest_point{0.0};
};

// Whether the camera's view of this side of a surface of this material is
// integrated exactly (diffuse without texture, or a side it does not see at
// all), rather than left to samples.
bool integrated_exactly(const Material& material, bool front);

// The pixels [x0, x1) x [y0, y1) of a width x height image from `camera`,
// row-major into `out` (of (x1 - x0) * (y1 - y0) entries). Deterministic: the
// same whatever the thread or the order tiles are done in.
void integrate_direct_view(const Scene& scene, const FootprintIndex& footprints, const Camera& camera,
                           int width, int height, int x0, int y0, int x1, int y1,
                           std::span<DirectPixel> out);

}  // namespace frustra
