#include "frustra/footprints.h"

#include "frustra/scene.h"

#include <algorithm>
#include <cmath>

namespace frustra {
namespace {

// The footprint's box, widened so that rounding in its constructed vertices can
// never make the box reject a point the exact tests below would accept. It only
// prunes; the decision is the exact one.
bool near_box(const Bounds3& b, const Vec3& x) {
  // The box of a footprint on an axis-aligned plane is flat, while the camera's
  // hit point lies off that plane by rounding: pad every axis by the largest.
  const Vec3 ext = b.hi - b.lo;
  const double scale = std::max({ext.x, ext.y, ext.z, glm::length(b.hi), glm::length(b.lo)});
  const Vec3 pad(scale * 1e-9);
  return x.x >= b.lo.x - pad.x && x.x <= b.hi.x + pad.x && x.y >= b.lo.y - pad.y &&
         x.y <= b.hi.y + pad.y && x.z >= b.lo.z - pad.z && x.z <= b.hi.z + pad.z;
}

}  // namespace

FootprintIndex::FootprintIndex(const std::vector<Footprint>& footprints,
                               std::size_t triangle_count)
    : footprints_(&footprints), by_triangle_(triangle_count) {
  for (std::size_t i = 0; i < footprints.size(); ++i)
    by_triangle_[footprints[i].triangle].push_back(std::uint32_t(i));
}

Spectrum FootprintIndex::irradiance(const Scene& scene, int tri, const Vec3& x, bool front) const {
  Spectrum e(0.0);
  if (!footprints_ || tri < 0 || std::size_t(tri) >= by_triangle_.size()) return e;
  const Vec3 n = scene.triangles[tri].normal();
  const double n_len = glm::length(n);
  for (std::uint32_t i : by_triangle_[tri]) {
    const Footprint& f = (*footprints_)[i];
    if (f.front != front || !near_box(f.bounds, x)) continue;
    if (!cone_contains_half_open(f.beam_section, f.apex, x)) continue;
    bool inside = false;
    for (const ConvexPolygon& piece : f.pieces)
      if ((inside = cone_contains(piece, f.apex, x))) break;
    if (!inside) continue;
    const Vec3 d = x - f.apex;
    const double r2 = glm::dot(d, d);
    const double r = std::sqrt(r2);
    const double cos_theta = std::abs(glm::dot(n, d)) / (n_len * r);
    const double fall = scene.lights[f.light].falloff(d / r);
    e += f.intensity * (fall * cos_theta / r2);
  }
  return e;
}

}  // namespace frustra
