#include "frustra/renderer.h"

#include "frustra/camera.h"
#include "frustra/optics.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstdint>
#include <cmath>
#include <optional>

namespace frustra {
namespace {

// Camera rays follow mirrors and glass up to this many bounces, and drop
// branches whose weight falls below kMinCameraWeight; what lies beyond is black.
constexpr int kMaxCameraBounces = 16;
constexpr double kMinCameraWeight = 1e-4;

// Which surface a triangle is part of, for edge sampling: its material and its
// plane to float precision, so that a flat floor of many triangles is one
// surface and the facets of a curved mesh (flat-shaded) are not.
std::uint64_t surface_key(const Triangle& tri) {
  const Vec3 n = glm::normalize(tri.normal());
  const float plane[4] = {float(n.x), float(n.y), float(n.z), float(glm::dot(n, tri.v[0]))};
  std::uint64_t h = std::uint64_t(tri.material) * 0x9e3779b97f4a7c15ull + 1;
  for (float f : plane) h = (h ^ std::bit_cast<std::uint32_t>(f)) * 0x100000001b3ull;
  return h;
}

// Radiance reaching the camera along `ray`: light -> (mirror | glass)* ->
// diffuse surface -> (mirror | glass)* -> camera. Glass splits the ray into
// its Fresnel-weighted reflection and refraction; inside an attenuating solid
// (`medium`) each segment is weighted by its Beer-Lambert transmittance.
// `signature` gathers what the ray met: the surfaces it hit and the light it
// found (FootprintIndex::irradiance).
Spectrum radiance(const Scene& scene, const FootprintIndex& footprints, Ray ray, Spectrum weight,
                  int bounces, int from, const Material* medium, std::uint64_t& signature) {
  for (; bounces <= kMaxCameraBounces && std::max({weight.x, weight.y, weight.z}) >= kMinCameraWeight;
       ++bounces) {
    const RayHit hit = scene.bvh.intersect(scene.triangles, ray, 0.0, 1e300, from);
    if (!hit) return Spectrum(0.0);
    signature = signature * 0x100000001b3ull + surface_key(scene.triangles[hit.triangle]);
    if (medium) weight *= transmittance(medium->extinction(), hit.t * glm::length(ray.dir));
    const Triangle& tri = scene.triangles[hit.triangle];
    const Material& mat = scene.materials[tri.material];
    const bool glass = mat.kind == MaterialKind::Glass;
    if (!hit.front && !mat.double_sided && !glass) return Spectrum(0.0);
    const Vec3 x = ray.origin + ray.dir * hit.t;
    const Vec3 n = tri.normal();
    if (mat.kind == MaterialKind::Mirror) {
      weight *= mat.base_color;
      ray = {x, reflect(ray.dir, n)};
      from = hit.triangle;
      continue;
    }
    if (glass) {
      const Vec3 d = glm::normalize(ray.dir);
      const Vec3 facing = glm::normalize(hit.front ? n : -n);
      const double cos_i = -glm::dot(d, facing);
      if (mat.thin_walled) {
        const double r = fresnel_thin_sheet(cos_i, mat.ior);
        const Spectrum reflected =
            radiance(scene, footprints, {x, reflect(d, n)}, weight * r, bounces + 1, hit.triangle, medium, signature);
        return reflected + radiance(scene, footprints, {x, d}, weight * (1.0 - r), bounces + 1, hit.triangle, medium, signature);
      }
      const double n1 = hit.front ? 1.0 : mat.ior, n2 = hit.front ? mat.ior : 1.0;
      const double r = fresnel_dielectric(cos_i, n1, n2);
      const std::optional<Vec3> t = refract(d, facing, n1, n2);
      const Spectrum reflected =
          radiance(scene, footprints, {x, reflect(d, n)}, weight * r, bounces + 1, hit.triangle, medium, signature);
      if (!t) return reflected;
      // Refraction through the front enters the solid, through the back leaves it.
      const Material* beyond = hit.front && mat.attenuates() ? &mat : nullptr;
      return reflected + radiance(scene, footprints, {x, *t}, weight * (1.0 - r), bounces + 1, hit.triangle, beyond, signature);
    }
    Spectrum l = mat.emission;
    if (mat.kind == MaterialKind::Diffuse)
      l += scene.albedo(hit.triangle, x) / kPi * footprints.irradiance(scene, hit.triangle, x, hit.front, &signature);
    return weight * l;
  }
  return Spectrum(0.0);
}

}  // namespace

void sample_grid(int spp, int& nx, int& ny) {
  nx = std::max(1, int(std::lround(std::sqrt(double(std::max(1, spp))))));
  ny = std::max(1, int(std::lround(double(std::max(1, spp)) / nx)));
}

Film render_camera(const Scene& scene, const FootprintIndex& footprints,
                   const RenderOptions& options, CameraStats* stats) {
  const Camera& camera = scene.camera(options.camera);
  const int width = options.width, height = image_height(camera, width);
  std::optional<tbb::global_control> threads;
  if (options.threads > 0)
    threads.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(options.threads));
  int nx, ny, ex, ey;
  sample_grid(options.spp, nx, ny);
  sample_grid(std::max(options.edge_spp, options.spp), ex, ey);
  const bool refine = ex * ey > nx * ny;
  Film film(width, height);
  std::atomic<int> rows_done{0};
  std::atomic<std::uint64_t> refined{0};
  tbb::parallel_for(0, height, [&](int j) {
    const KernelScope kernel(options.kernel);  // per thread, and this is a task on any
    // The mean of pixel (i, j)'s samples on an sx by sy grid; `same` tells
    // whether they all met the same surfaces and the same light.
    auto pixel = [&](int i, int sx_count, int sy_count, bool& same) {
      Spectrum sum(0.0);
      std::uint64_t first = 0;
      same = true;
      for (int sy = 0; sy < sy_count; ++sy)
        for (int sx = 0; sx < sx_count; ++sx) {
          const double x = i + (sx + 0.5) / sx_count, y = j + (sy + 0.5) / sy_count;
          std::uint64_t signature = 0;
          sum += radiance(scene, footprints, camera_ray(camera, width, height, x, y), Spectrum(1.0), 0, -1,
                          nullptr, signature);
          if (sx == 0 && sy == 0) first = signature;
          same = same && signature == first;
        }
      return sum / double(sx_count * sy_count);
    };
    std::uint64_t row_refined = 0;
    for (int i = 0; i < width; ++i) {
      bool same;
      film.at(i, j) = pixel(i, nx, ny, same);
      if (refine && !same) {
        film.at(i, j) = pixel(i, ex, ey, same);
        ++row_refined;
      }
    }
    refined += row_refined;
    const int done = ++rows_done;
    if (options.progress) options.progress(double(done) / height);
  });
  if (stats) {
    stats->refined_pixels = refined;
    stats->edge_grid = refine ? ex * ey : 0;
    stats->samples = std::uint64_t(width) * height * nx * ny + refined * std::uint64_t(ex * ey);
  }
  return film;
}

}  // namespace frustra
