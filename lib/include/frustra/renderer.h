// The camera pass: what the camera sees of the light the light pass deposited.
#pragma once

#include "frustra/film.h"
#include "frustra/footprints.h"
#include "frustra/kernel.h"
#include "frustra/scene.h"

#include <functional>
#include <string>

namespace frustra {

struct RenderOptions {
  int width = 640;
  // Samples per pixel, on a regular grid of strata (deterministic: the same
  // input gives the same image). Rounded to nx * ny with nx = round(sqrt(spp)).
  int spp = 16;
  std::string camera;  // empty: the first camera
  int threads = 0;     // 0: all cores
  Kernel kernel = Kernel::Filtered;  // for the footprint lookups (see kernel.h)
  std::function<void(double)> progress;  // fraction of rows done, from any thread
};

// The strata actually used for `spp`.
void sample_grid(int spp, int& nx, int& ny);

Film render_camera(const Scene& scene, const FootprintIndex& footprints,
                   const RenderOptions& options);

}  // namespace frustra
