// The pinhole camera of glTF: looks along -Z of its node, +Y up, `yfov` spanning
// the full image height.
#pragma once

#include "frustra/export.h"

#include "frustra/bvh.h"
#include "frustra/scene.h"

#include <glm/vec2.hpp>

namespace frustra {

// A camera's image plane for a width x height image, in pixel coordinates with
// (0, 0) the top-left corner of the image: rays through its points, and where
// points of the scene appear on it.
class FRUSTRA_API ImagePlane {
 public:
  ImagePlane(const Camera& camera, int width, int height);
  // The ray through the image point (x, y).
  Ray ray(double x, double y) const;
  // Where x appears: the inverse of ray(). x must lie in front of the camera.
  glm::dvec2 point(const Vec3& x) const;

 private:
  const Camera* camera_;
  double width_, height_, tan_half_;
};

// The ray through the image point (x, y) of a width x height image.
FRUSTRA_API Ray camera_ray(const Camera& camera, int width, int height, double x, double y);

// Image height for a width, from the camera's aspect ratio (at least 1).
FRUSTRA_API int image_height(const Camera& camera, int width);

}  // namespace frustra
