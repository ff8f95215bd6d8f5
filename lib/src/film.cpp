#include "frustra/film.h"

#include <cmath>
#include <stdexcept>

namespace frustra {

FilmDifference compare(const Film& ours, const Film& reference,
                       const std::vector<unsigned char>& mask) {
  if (ours.width != reference.width || ours.height != reference.height ||
      mask.size() != reference.pixels.size())
    throw std::invalid_argument("compare: images and mask differ in size");
  double sq = 0.0, sum_ours = 0.0, sum_ref = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (!mask[i]) continue;
    for (int c = 0; c < 3; ++c) {
      const double d = ours.pixels[i][c] - reference.pixels[i][c];
      sq += d * d;
      sum_ours += ours.pixels[i][c];
      sum_ref += reference.pixels[i][c];
    }
    ++n;
  }
  FilmDifference out;
  out.pixels = n;
  if (n == 0 || sum_ref == 0.0) return out;
  const double count = 3.0 * double(n);
  const double mean_ref = sum_ref / count;
  out.rel_rmse = std::sqrt(sq / count) / mean_ref;
  out.rel_bias = (sum_ours / count - mean_ref) / mean_ref;
  return out;
}

}  // namespace frustra
