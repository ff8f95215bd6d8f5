// The film: a width x height grid of linear-sRGB radiance, row 0 at the top.
#pragma once

#include "frustra/export.h"

#include "frustra/spectrum.h"

#include <vector>

namespace frustra {

struct FRUSTRA_API Film {
  int width = 0, height = 0;
  std::vector<Spectrum> pixels;

  Film() = default;
  Film(int w, int h) : width(w), height(h), pixels(std::size_t(w) * h, Spectrum(0.0)) {}
  Spectrum& at(int x, int y) { return pixels[std::size_t(y) * width + x]; }
  const Spectrum& at(int x, int y) const { return pixels[std::size_t(y) * width + x]; }
};

// The comparison rule of shared/README.md, over the pixels where mask != 0 and
// all three channels: rel_rmse = sqrt(mean((a - b)^2)) / mean(b) and
// rel_bias = (mean(a) - mean(b)) / mean(b).
struct FRUSTRA_API FilmDifference {
  double rel_rmse = 0.0;
  double rel_bias = 0.0;
  std::size_t pixels = 0;
};
FRUSTRA_API FilmDifference compare(const Film& ours, const Film& reference, const std::vector<unsigned char>& mask);

}  // namespace frustra
