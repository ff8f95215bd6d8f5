// The camera pass: what the camera sees of the light the light pass deposited.
#pragma once

#include "frustra/export.h"

#include "frustra/film.h"
#include "frustra/footprints.h"
#include "frustra/kernel.h"
#include "frustra/scene.h"
#include "frustra/shafts.h"
#include "frustra/spectrum.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace frustra {

struct FRUSTRA_API RenderOptions {
  int width = 640;
  // Samples per pixel, on a regular grid of strata (deterministic: the same
  // input gives the same image). Rounded to nx * ny with nx = round(sqrt(spp)).
  int spp = 16;
  // A pixel whose samples did not all meet the same surfaces and the same
  // light (an edge of a shadow, a caustic, an object) is sampled again on a
  // grid of this many; smooth pixels keep `spp`. Not above spp: off.
  int edge_spp = 64;
  // What the camera sees directly of diffuse surfaces without texture is
  // integrated exactly over each pixel (direct_view.h); samples are taken only
  // where it sees mirrors, glass or textures. False: every pixel by samples.
  // In fog (Scene::fog) every pixel is sampled: the transmittance to the eye
  // varies over a pixel.
  bool exact_direct_view = true;
  // The camera sees diffuse surfaces in mirrors and through glass too
  // (light -> (mirror | glass)* -> diffuse -> (mirror | glass)* -> camera).
  // False: only directly, mirrors and glass black: the light paths of a
  // particle tracer's reference restricted to L S* D E (shared/refs).
  bool specular_view = true;
  // The wavelength bands in which camera rays through dispersive glass are
  // followed: the light pass's (TraceOptions::bands). None: default_bands, as
  // the light pass's default.
  std::optional<Bands> bands;
  std::string camera;  // empty: the first camera
  int threads = 0;     // 0: all cores
  Kernel kernel = Kernel::Filtered;  // for the footprint lookups (see kernel.h)
  std::function<void(double)> progress;  // fraction of rows done, from any thread
};

// What a camera pass did: samples taken, pixels sampled again as edges (each
// with edge_grid samples: edge_spp rounded to its grid, 0 when off), and
// pixels integrated exactly, with no samples.
struct FRUSTRA_API CameraStats {
  std::uint64_t samples = 0;
  std::uint64_t refined_pixels = 0;
  std::uint64_t exact_pixels = 0;
  int edge_grid = 0;
};

// The strata actually used for `spp`.
FRUSTRA_API void sample_grid(int spp, int& nx, int& ny);

FRUSTRA_API Film render_camera(const Scene& scene, const FootprintIndex& footprints,
                   const RenderOptions& options, CameraStats* stats = nullptr);
// The same, adding what scattering media send towards the camera from the
// light pass's shafts (single scattering, shafts.h); `shafts` must have been
// built for `scene`.
FRUSTRA_API Film render_camera(const Scene& scene, const FootprintIndex& footprints, const ShaftIndex& shafts,
                               const RenderOptions& options, CameraStats* stats = nullptr);

}  // namespace frustra
