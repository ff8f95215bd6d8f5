#include "frustra/renderer.h"

#include "frustra/camera.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <optional>

namespace frustra {
namespace {

// Camera rays follow mirrors up to this many bounces; what lies beyond is black.
constexpr int kMaxCameraBounces = 16;

// Radiance reaching the camera along `ray`: light -> (mirror)* -> diffuse
// surface -> (mirror)* -> camera.
Spectrum radiance(const Scene& scene, const FootprintIndex& footprints, Ray ray) {
  Spectrum throughput(1.0);
  int from = -1;  // the triangle the ray leaves
  for (int bounce = 0; bounce <= kMaxCameraBounces; ++bounce) {
    const RayHit hit = scene.bvh.intersect(scene.triangles, ray, 0.0, 1e300, from);
    if (!hit) return Spectrum(0.0);
    const Triangle& tri = scene.triangles[hit.triangle];
    const Material& mat = scene.materials[tri.material];
    if (!hit.front && !mat.double_sided) return Spectrum(0.0);
    const Vec3 x = ray.origin + ray.dir * hit.t;
    if (mat.kind == MaterialKind::Mirror) {
      const Vec3 n = tri.normal();
      throughput *= mat.base_color;
      ray = {x, ray.dir - n * (2.0 * glm::dot(ray.dir, n) / glm::dot(n, n))};
      from = hit.triangle;
      continue;
    }
    Spectrum l = mat.emission;
    if (mat.kind == MaterialKind::Diffuse)
      l += mat.base_color / kPi * footprints.irradiance(scene, hit.triangle, x, hit.front);
    return throughput * l;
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
    for (int i = 0; i < width; ++i) {
      Spectrum sum(0.0);
      for (int sy = 0; sy < ny; ++sy)
        for (int sx = 0; sx < nx; ++sx) {
          const double x = i + (sx + 0.5) / nx, y = j + (sy + 0.5) / ny;
          sum += radiance(scene, footprints, camera_ray(camera, width, height, x, y));
        }
      film.at(i, j) = sum / double(nx * ny);
    }
    const int done = ++rows_done;
    if (options.progress) options.progress(double(done) / height);
  });
  return film;
}

}  // namespace frustra
