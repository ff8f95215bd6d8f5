#include "frustra/spectrum.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace frustra {
namespace {

// A Gaussian with different widths below and above its centre.
double lobe(double x, double mu, double below, double above) {
  const double t = (x - mu) / (x < mu ? below : above);
  return std::exp(-0.5 * t * t);
}

// The colour of light spread evenly over [lo, hi] nm, in linear sRGB, by the
// midpoint rule at 1 nm or finer.
Spectrum band_colour(double lo, double hi) {
  const int steps = std::max(1, int(std::ceil(hi - lo)));
  Vec3 xyz(0.0);
  for (int i = 0; i < steps; ++i) xyz += cie_xyz(lo + (hi - lo) * (i + 0.5) / steps) * ((hi - lo) / steps);
  return xyz_to_linear_srgb(xyz);
}

// Scales each channel so that the colours sum to (1, 1, 1).
void normalise(Bands& b) {
  Spectrum total(0.0);
  for (const Spectrum& c : b.colour) total += c;
  for (Spectrum& c : b.colour) c /= total;
}

}  // namespace

Vec3 cie_xyz(double l) {
  return {1.056 * lobe(l, 599.8, 37.9, 31.0) + 0.362 * lobe(l, 442.0, 16.0, 26.7) -
              0.065 * lobe(l, 501.1, 20.4, 26.2),
          0.821 * lobe(l, 568.8, 46.9, 40.5) + 0.286 * lobe(l, 530.9, 16.3, 31.1),
          1.217 * lobe(l, 437.0, 11.8, 36.0) + 0.681 * lobe(l, 459.0, 26.0, 13.8)};
}

Spectrum xyz_to_linear_srgb(const Vec3& c) {
  return {3.2404542 * c.x - 1.5371385 * c.y - 0.4985314 * c.z,
          -0.9692660 * c.x + 1.8760108 * c.y + 0.0415560 * c.z,
          0.0556434 * c.x - 0.2040259 * c.y + 1.0572252 * c.z};
}

Bands Bands::rgb() {
  return {{650.0, 550.0, 450.0}, {Spectrum(1, 0, 0), Spectrum(0, 1, 0), Spectrum(0, 0, 1)}};
}

Bands Bands::spectral(int n) {
  if (n < 3) throw std::invalid_argument("spectral rendering needs at least 3 bands, not " + std::to_string(n));
  Bands b;
  const double width = (kVisibleMax - kVisibleMin) / n;
  for (int i = 0; i < n; ++i) {
    const double lo = kVisibleMin + width * i;
    b.wavelength.push_back(lo + 0.5 * width);
    b.colour.push_back(band_colour(lo, lo + width));
  }
  normalise(b);
  return b;
}

}  // namespace frustra
