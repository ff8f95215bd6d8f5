#include "frustra/camera.h"

#include <algorithm>
#include <cmath>

namespace frustra {

int image_height(const Camera& camera, int width) {
  return std::max(1, int(std::lround(width / camera.aspect)));
}

ImagePlane::ImagePlane(const Camera& camera, int width, int height) : camera_(&camera), width_(width), height_(height) {
  // A perspective image spans [-aspect, aspect] x [-1, 1] times tan(yfov / 2)
  // at unit distance.
  half_y_ = camera.orthographic ? camera.ymag : std::tan(0.5 * camera.yfov);
  half_x_ = camera.orthographic ? camera.xmag : half_y_ * camera.aspect;
}

Ray ImagePlane::ray(double x, double y) const {
  // A perspective camera's u in its order of old: its rays keep their bits.
  const double u = camera_->orthographic ? (2.0 * x / width_ - 1.0) * half_x_
                                         : (2.0 * x / width_ - 1.0) * half_y_ * camera_->aspect;
  const double v = (1.0 - 2.0 * y / height_) * half_y_;
  if (camera_->orthographic) return {camera_->position + camera_->right * u + camera_->up * v, camera_->forward};
  return {camera_->position, camera_->forward + camera_->right * u + camera_->up * v};
}

glm::dvec2 ImagePlane::point(const Vec3& x) const {
  const Vec3 d = x - camera_->position;
  const double scale = camera_->orthographic ? 1.0 : glm::dot(d, camera_->forward);
  const double u = glm::dot(d, camera_->right) / scale, v = glm::dot(d, camera_->up) / scale;
  return {(u / half_x_ + 1.0) * 0.5 * width_, (1.0 - v / half_y_) * 0.5 * height_};
}

Apex ImagePlane::eye() const {
  return camera_->orthographic ? Apex::infinite(camera_->forward) : Apex(camera_->position);
}

Ray camera_ray(const Camera& camera, int width, int height, double x, double y) {
  return ImagePlane(camera, width, height).ray(x, y);
}

}  // namespace frustra
