#include "frustra/renderer.h"

#include "frustra/camera.h"
#include "frustra/optics.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <optional>

namespace frustra {
namespace {

// Camera rays follow mirrors and glass up to this many bounces, and drop
// branches whose weight falls below kMinCameraWeight; what lies beyond is black.
constexpr int kMaxCameraBounces = 16;
constexpr double kMinCameraWeight = 1e-4;

// Radiance reaching the camera along `ray`: light -> (mirror | glass)* ->
// diffuse surface -> (mirror | glass)* -> camera. Glass splits the ray into
// its Fresnel-weighted reflection and refraction; inside an attenuating solid
// (`medium`) each segment is weighted by its Beer-Lambert transmittance.
Spectrum radiance(const Scene& scene, const FootprintIndex& footprints, Ray ray, Spectrum weight,
                  int bounces, int from, const Material* medium) {
  for (; bounces <= kMaxCameraBounces && std::max({weight.x, weight.y, weight.z}) >= kMinCameraWeight;
       ++bounces) {
    const RayHit hit = scene.bvh.intersect(scene.triangles, ray, 0.0, 1e300, from);
    if (!hit) return Spectrum(0.0);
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
            radiance(scene, footprints, {x, reflect(d, n)}, weight * r, bounces + 1, hit.triangle, medium);
        return reflected + radiance(scene, footprints, {x, d}, weight * (1.0 - r), bounces + 1, hit.triangle, medium);
      }
      const double n1 = hit.front ? 1.0 : mat.ior, n2 = hit.front ? mat.ior : 1.0;
      const double r = fresnel_dielectric(cos_i, n1, n2);
      const std::optional<Vec3> t = refract(d, facing, n1, n2);
      const Spectrum reflected =
          radiance(scene, footprints, {x, reflect(d, n)}, weight * r, bounces + 1, hit.triangle, medium);
      if (!t) return reflected;
      // Refraction through the front enters the solid, through the back leaves it.
      const Material* beyond = hit.front && mat.attenuates() ? &mat : nullptr;
      return reflected + radiance(scene, footprints, {x, *t}, weight * (1.0 - r), bounces + 1, hit.triangle, beyond);
    }
    Spectrum l = mat.emission;
    if (mat.kind == MaterialKind::Diffuse)
      l += scene.albedo(hit.triangle, x) / kPi * footprints.irradiance(scene, hit.triangle, x, hit.front);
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
                   const RenderOptions& options) {
  const Camera& camera = scene.camera(options.camera);
  const int width = options.width, height = image_height(camera, width);
  std::optional<tbb::global_control> threads;
  if (options.threads > 0)
    threads.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(options.threads));
  int nx, ny;
  sample_grid(options.spp, nx, ny);
  Film film(width, height);
  std::atomic<int> rows_done{0};
  tbb::parallel_for(0, height, [&](int j) {
    const KernelScope kernel(options.kernel);  // per thread, and this is a task on any
    for (int i = 0; i < width; ++i) {
      Spectrum sum(0.0);
      for (int sy = 0; sy < ny; ++sy)
        for (int sx = 0; sx < nx; ++sx) {
          const double x = i + (sx + 0.5) / nx, y = j + (sy + 0.5) / ny;
          sum += radiance(scene, footprints, camera_ray(camera, width, height, x, y), Spectrum(1.0), 0, -1, nullptr);
        }
      film.at(i, j) = sum / double(nx * ny);
    }
    const int done = ++rows_done;
    if (options.progress) options.progress(double(done) / height);
  });
  return film;
}

}  // namespace frustra
