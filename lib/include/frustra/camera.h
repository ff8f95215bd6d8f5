// glTF's cameras: the pinhole (perspective) camera looks along -Z of its
// node, +Y up, `yfov` spanning the full image height; the orthographic one
// sends parallel rays along -Z from its node's XY plane, over [-xmag, xmag] x
// [-ymag, ymag] of it.
#pragma once

#include "frustra/export.h"

#include "frustra/apex.h"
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
  // The ray through the image point (x, y): from the eye, or (orthographic)
  // from its point of the camera's plane along the view direction.
  Ray ray(double x, double y) const;
  // Where x appears: the inverse of ray(). x must lie in front of the camera.
  glm::dvec2 point(const Vec3& x) const;
  // The eye: the camera's position, or (orthographic) its view direction at infinity.
  Apex eye() const;
  // How far in front of the camera x lies (positive in front).
  double depth(const Vec3& x) const { return glm::dot(x - camera_->position, camera_->forward); }

 private:
  const Camera* camera_;
  // The image's half extents on the plane at unit distance (perspective) or
  // on the camera's plane (orthographic).
  double width_, height_, half_x_, half_y_;
};

// The ray through the image point (x, y) of a width x height image.
FRUSTRA_API Ray camera_ray(const Camera& camera, int width, int height, double x, double y);

// Image height for a width, from the camera's aspect ratio (at least 1).
FRUSTRA_API int image_height(const Camera& camera, int width);

}  // namespace frustra
