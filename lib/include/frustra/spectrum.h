// Light per channel, and the wavelength bands that dispersion splits it into.
//
// Every quantity of light is carried in the three linear-sRGB channels. Where
// the ior depends on wavelength (KHR_materials_dispersion), a beam is split into
// one beam per wavelength band, refracted with that band's ior; each band
// carries its colour, the share of every channel that light of its wavelengths
// adds to the image: the CIE 1931 2-degree colour-matching functions integrated
// over the band and converted XYZ -> linear sRGB (D65), normalised so that the
// colours of all bands sum to (1, 1, 1). Light that is never dispersed thus
// renders the same in every mode, and white light through a prism fans out
// into spectral colours that add back up to white.
#pragma once

#include "frustra/export.h"

#include <cmath>

#include "frustra/math.h"

#include <vector>

namespace frustra {

using Spectrum = glm::dvec3;

inline double sum(const Spectrum& s) { return s.x + s.y + s.z; }
// No channel NaN or infinite.
inline bool finite(const Spectrum& s) { return std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.z); }

struct FRUSTRA_API Bands {
  std::vector<double> wavelength;  // nm: where each band's ior is taken
  std::vector<Spectrum> colour;    // its share of each channel

  std::size_t size() const { return wavelength.size(); }
  // Three bands at 650, 550 and 450 nm carrying the r, g and b channels.
  static Bands rgb();
  // n equal bands over 380-780 nm (n >= 3).
  static Bands spectral(int n);
};

// The CIE 1931 2-degree colour-matching functions at wavelength lambda (nm),
// by the multi-lobe fit of Wyman, Sloan and Shirley ("Simple Analytic
// Approximations to the CIE XYZ Color Matching Functions", JCGT 2013).
FRUSTRA_API Vec3 cie_xyz(double lambda_nm);

// CIE XYZ to linear sRGB (D65 white).
FRUSTRA_API Spectrum xyz_to_linear_srgb(const Vec3& xyz);

inline constexpr double kVisibleMin = 380.0, kVisibleMax = 780.0;  // nm

}  // namespace frustra
