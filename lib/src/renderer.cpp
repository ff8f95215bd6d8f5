#include "frustra/renderer.h"

#include "frustra/environment.h"

#include "frustra/camera.h"
#include "frustra/medium.h"
#include "direct_view.h"
#include "frustra/tracer.h"
#include "surface_optics.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstdint>
#include <cmath>
#include <limits>
#include <optional>

namespace frustra {
namespace {

// Camera rays follow mirrors and glass up to this many bounces, and drop
// branches whose weight falls below kMinCameraWeight; what lies beyond is black.
constexpr int kMaxCameraBounces = 16;
constexpr double kMinCameraWeight = 1e-4;
// Holes of alpha masks a camera ray passes through (layers of leaves) before
// it counts as blocked.
constexpr int kMaxHoles = 64;
// The camera pass works in square tiles of this many pixels a side: the
// direct view's beams (direct_view.h), and a unit of parallel work.
constexpr int kTile = 8;
// A pixel's sky (the area no fragment covers, where the camera sees the
// environment) below this fraction is the rounding of its fragments' areas,
// not sky: the pixel stays exact.
constexpr double kMinSkyFraction = 1e-9;

// Which surface a triangle is part of, for edge sampling: its material and its
// plane to float precision, so that a flat floor of many triangles is one
// surface and the facets of a curved mesh (flat-shaded) are not; a smooth
// mesh's triangles are one surface (its mesh primitive's), as its shading
// normals are continuous across their edges.
std::uint64_t surface_key(const Triangle& tri) {
  std::uint64_t h = std::uint64_t(tri.material) * 0x9e3779b97f4a7c15ull + 1;
  if (tri.shading >= 0) {
    for (int id : {tri.mesh, tri.primitive}) h = (h ^ std::uint64_t(std::uint32_t(id))) * 0x100000001b3ull;
    return ~h;
  }
  const Vec3 n = glm::normalize(tri.normal());
  const float plane[4] = {float(n.x), float(n.y), float(n.z), float(glm::dot(n, tri.v[0]))};
  for (float f : plane) h = (h ^ std::bit_cast<std::uint32_t>(f)) * 0x100000001b3ull;
  return h;
}

// A camera ray on its way back towards the light: where it goes, what it
// carries back, what it is in.
struct CameraRay {
  Ray ray;
  Spectrum weight{1.0};
  int bounces = 0;
  int from = -1;    // the triangle it leaves, not to be hit again
  int medium = -1;  // the material whose volume it travels through; -1 in air
  int band = -1;    // the wavelength band it follows once dispersed; -1 before
};

// Radiance reaching the camera along camera rays: light -> (mirror | glass)*
// -> diffuse surface -> (mirror | glass)* -> camera. What a surface does to a
// ray is what it does to the light pass's beams (surface_optics.h): glass
// splits the ray into its Fresnel-weighted reflection and refraction, with
// the ior of the ray's band; a ray meeting dispersive glass is followed band
// by band from there, each carrying its band's colour, so that a prism seen
// through itself shows its colours. Inside an attenuating medium (a solid, the
// fog) each segment is weighted by its Beer-Lambert transmittance, and in a
// scattering one gathers the light the shafts it crosses scatter back along it.
class CameraPaths {
 public:
  CameraPaths(const Scene& scene, const FootprintIndex& footprints, const ShaftIndex& shafts, const Bands& bands)
      : scene_(scene), footprints_(footprints), shafts_(shafts), bands_(bands), media_(scene.media()) {}

  // `signature` gathers what the ray met: the surfaces it hit and the light it
  // found (FootprintIndex::irradiance). `first`, if given, gets the ray's
  // first hit; without `through_specular`, a ray whose first hit is a mirror
  // or glass brings nothing (RenderOptions::specular_view).
  Spectrum radiance(CameraRay r, std::uint64_t& signature, RayHit* first = nullptr,
                    bool through_specular = true) const {
    Spectrum scattered(0.0);  // what the media along the way scattered towards the camera
    const Spectrum seen = surface_radiance(r, signature, first, through_specular, scattered);
    return seen + scattered;
  }

 private:
  // The radiance of what the ray meets; what the media it crosses on the way
  // scatter towards the camera is added to `scattered`.
  Spectrum surface_radiance(CameraRay& r, std::uint64_t& signature, RayHit* first, bool through_specular,
                            Spectrum& scattered) const {
    int holes = 0;
    for (; r.bounces <= kMaxCameraBounces && std::max({r.weight.x, r.weight.y, r.weight.z}) >= kMinCameraWeight;
         ++r.bounces) {
      const RayHit hit = scene_.bvh.intersect(scene_.triangles, r.ray, 0.0, 1e300, r.from);
      if (first) *first = hit, first = nullptr;
      cross_medium(r, hit ? hit.t : std::numeric_limits<double>::infinity(), scattered);
      if (!hit) return scene_.environment ? r.weight * scene_.environment->radiance(r.ray.dir) : Spectrum(0.0);
      const Triangle& tri = scene_.triangles[hit.triangle];
      const Material& mat = scene_.materials[tri.material];
      if (mat.masked && !scene_.opaque_at(hit.triangle, r.ray.origin + r.ray.dir * hit.t)) {
        // A hole of an alpha mask: on through it, not a bounce.
        signature = signature * 0x100000001b3ull + ~surface_key(tri);
        if (++holes > kMaxHoles) return Spectrum(0.0);
        r.ray.origin += r.ray.dir * hit.t;
        r.from = hit.triangle;
        --r.bounces;
        continue;
      }
      if (r.bounces == 0 && !through_specular && mat.kind != MaterialKind::Diffuse)
        return Spectrum(0.0);  // black, and alike all over
      signature = signature * 0x100000001b3ull + surface_key(tri);
      const Vec3 x = r.ray.origin + r.ray.dir * hit.t;
      switch (surface_response(mat, hit.front)) {
        case SurfaceResponse::Absorbs:
          return Spectrum(0.0);
        case SurfaceResponse::Mirror: {
          r.weight *= mat.base_color;
          const Vec3 n = tri.shading < 0 ? tri.normal()
                                         : mirror_normal(glm::normalize(r.ray.dir), glm::normalize(tri.normal()),
                                                         scene_.shading_normal(hit.triangle, x), hit.front);
          r.ray = {x, reflect(r.ray.dir, n)};
          r.from = hit.triangle;
          continue;
        }
        case SurfaceResponse::Dielectric:
          return through_glass(r, hit, x, signature, scattered);
        case SurfaceResponse::Diffuse:
          return r.weight * (scene_.emission(hit.triangle, x) + scene_.albedo(hit.triangle, x) / kPi *
                                                footprints_.irradiance(scene_, hit.triangle, x, hit.front,
                                                                       &signature));
      }
    }
    return Spectrum(0.0);
  }

  // The ray's segment from its origin to t in its medium: the light scattered
  // back along it gathered (weighted by what the ray carries), and the ray's
  // weight attenuated by the segment's transmittance.
  void cross_medium(CameraRay& r, double t, Spectrum& scattered) const {
    const Medium& medium = media_[std::size_t(r.medium + 1)];
    if (!medium.attenuates()) return;
    if (medium.scatters() && !shafts_.empty()) scattered += r.weight * shafts_.inscattered(r.ray, 0.0, t, r.medium);
    const Bounds3* box = scene_.medium_box(r.medium);
    const double length =
        box ? clip_to_box(*box, r.ray.origin, r.ray.dir, 0.0, t).length() * glm::length(r.ray.dir) : t * glm::length(r.ray.dir);
    r.weight *= transmittance(medium.extinction(), length);
  }

  Spectrum through_glass(const CameraRay& r, const RayHit& hit, const Vec3& x, std::uint64_t& signature,
                         Spectrum& scattered) const {
    const Triangle& tri = scene_.triangles[hit.triangle];
    const Material& mat = scene_.materials[tri.material];
    if (splits_into_bands(mat, r.band)) {
      Spectrum l(0.0);
      for (std::size_t k = 0; k < bands_.size(); ++k) {
        CameraRay banded = r;
        banded.band = int(k);
        banded.weight *= bands_.colour[k];
        l += through_glass(banded, hit, x, signature, scattered);
      }
      return l;
    }
    const Vec3 d = glm::normalize(r.ray.dir);
    const double ior = band_ior(mat, bands_, r.band);
    const Interface glass = tri.shading < 0 ? Interface(mat, tri.normal(), hit.front, ior)
                                            : interface_at(mat, glm::normalize(tri.normal()),
                                                           scene_.shading_normal(hit.triangle, x), hit.front, ior, d);
    const Vec3 n = tri.shading < 0 ? tri.normal() : glass.facing();
    const double f = glass.reflectance(d);
    CameraRay next = r;
    next.bounces = r.bounces + 1;
    next.from = hit.triangle;
    next.ray = {x, reflect(d, n)};
    next.weight = r.weight * f;
    CameraRay reflection = next;
    const Spectrum reflected = surface_radiance(reflection, signature, nullptr, true, scattered);
    const std::optional<Vec3> t = glass.transmitted(d);
    if (!t) return reflected;
    next.ray = {x, *t};
    next.weight = r.weight * mat.base_color * (1.0 - f);
    next.medium = medium_beyond(r.medium, tri.material, mat, hit.front);
    return reflected + surface_radiance(next, signature, nullptr, true, scattered);
  }

  const Scene& scene_;
  const FootprintIndex& footprints_;
  const ShaftIndex& shafts_;
  const Bands& bands_;
  std::vector<Medium> media_;  // by medium index + 1: the air's first
};

}  // namespace

void sample_grid(int spp, int& nx, int& ny) {
  nx = std::max(1, int(std::lround(std::sqrt(double(std::max(1, spp))))));
  ny = std::max(1, int(std::lround(double(std::max(1, spp)) / nx)));
}

Film render_camera(const Scene& scene, const FootprintIndex& footprints,
                   const RenderOptions& options, CameraStats* stats) {
  return render_camera(scene, footprints, ShaftIndex{}, options, stats);
}

Film render_camera(const Scene& scene, const FootprintIndex& footprints, const ShaftIndex& shafts,
                   const RenderOptions& options, CameraStats* stats) {
  scene.require_finalised("render_camera");
  const Camera& camera = scene.camera(options.camera);
  const int width = options.width, height = image_height(camera, width);
  const ImagePlane image(camera, width, height);
  std::optional<tbb::global_control> threads;
  if (options.threads > 0)
    threads.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(options.threads));
  int nx, ny, ex, ey;
  sample_grid(options.spp, nx, ny);
  sample_grid(std::max(options.edge_spp, options.spp), ex, ey);
  const bool refine = ex * ey > nx * ny;
  Film film(width, height);
  const Bands bands = options.bands ? *options.bands : default_bands(scene);
  const CameraPaths paths(scene, footprints, shafts, bands);
  // Fog between the camera and what it sees varies over each pixel: no
  // pixel is then integrated exactly, all are sampled.
  const bool exact_direct_view = options.exact_direct_view && !scene.medium(-1).attenuates();
  const int tiles_x = (width + kTile - 1) / kTile, tiles_y = (height + kTile - 1) / kTile;
  std::atomic<int> tiles_done{0};
  std::atomic<std::uint64_t> refined{0}, exact{0}, samples{0};
  tbb::parallel_for(0, tiles_x * tiles_y, [&](int tile) {
    const KernelScope kernel(options.kernel);  // per thread, and this is a task on any
    const int x0 = tile % tiles_x * kTile, y0 = tile / tiles_x * kTile;
    const int x1 = std::min(width, x0 + kTile), y1 = std::min(height, y0 + kTile);
    std::vector<DirectPixel> direct(std::size_t(x1 - x0) * (y1 - y0));
    if (exact_direct_view)
      integrate_direct_view(scene, footprints, camera, width, height, x0, y0, x1, y1, direct);
    else
      for (DirectPixel& d : direct) d.rest = 1.0;
    // The mean radiance of pixel (i, j)'s samples on an sx by sy grid that
    // land on what the direct view left to samples (all of them without it);
    // `same` tells whether those all met the same surfaces and the same light.
    std::uint64_t tile_samples = 0;
    auto sample = [&](int i, int j, int sx_count, int sy_count, int& counted, bool& same) {
      Spectrum sum(0.0);
      std::uint64_t first_signature = 0;
      counted = 0;
      same = true;
      for (int sy = 0; sy < sy_count; ++sy)
        for (int sx = 0; sx < sx_count; ++sx) {
          const double x = i + (sx + 0.5) / sx_count, y = j + (sy + 0.5) / sy_count;
          std::uint64_t signature = 0;
          RayHit first;
          const Spectrum l = paths.radiance({image.ray(x, y)}, signature, &first, options.specular_view);
          if (exact_direct_view &&
              (!first ? !scene.environment
                      : integrated_exactly(scene.materials[scene.triangles[first.triangle].material], first.front)))
            continue;
          sum += l;
          if (counted++ == 0) first_signature = signature;
          same = same && signature == first_signature;
        }
      tile_samples += std::uint64_t(sx_count) * sy_count;
      return counted > 0 ? sum / double(counted) : sum;
    };
    std::uint64_t tile_refined = 0, tile_exact = 0;
    for (int j = y0; j < y1; ++j)
      for (int i = x0; i < x1; ++i) {
        DirectPixel& d = direct[std::size_t(j - y0) * (x1 - x0) + (i - x0)];
        // What no surface covers sees the environment: left to samples too.
        const double sky = exact_direct_view && scene.environment ? 1.0 - d.covered : 0.0;
        if (sky > kMinSkyFraction) d.rest += sky;
        if (!(d.rest > 0.0)) {
          film.at(i, j) = d.exact;
          ++tile_exact;
          continue;
        }
        int counted;
        bool same;
        Spectrum rest = sample(i, j, nx, ny, counted, same);
        if (refine && (!same || counted == 0)) {
          rest = sample(i, j, ex, ey, counted, same);
          ++tile_refined;
        }
        if (counted == 0) {
          // A sliver of the pixel every sample missed: the ray through its
          // largest part's centroid stands for it (or, for a sliver of sky,
          // the environment along the ray through the pixel's centre).
          std::uint64_t signature = 0;
          rest = d.rest_largest > 0.0 ? paths.radiance({image.ray(d.rest_point.x, d.rest_point.y)}, signature,
                                                       nullptr, options.specular_view)
                                      : scene.environment->radiance(image.ray(i + 0.5, j + 0.5).dir);
          ++tile_samples;
        }
        film.at(i, j) = d.exact + rest * d.rest;
      }
    refined += tile_refined;
    exact += tile_exact;
    samples += tile_samples;
    const int done = ++tiles_done;
    if (options.progress) options.progress(double(done) / (tiles_x * tiles_y));
  });
  if (stats) {
    stats->refined_pixels = refined;
    stats->exact_pixels = exact;
    stats->edge_grid = refine ? ex * ey : 0;
    stats->samples = samples;
  }
  return film;
}

}  // namespace frustra
