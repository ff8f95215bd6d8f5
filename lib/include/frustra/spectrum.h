// Light per wavelength band. frustra's first bands are the three linear-sRGB
// channels, each carried as an independent band.
#pragma once

#include "frustra/math.h"

namespace frustra {

using Spectrum = glm::dvec3;

inline double sum(const Spectrum& s) { return s.x + s.y + s.z; }
inline constexpr int kBandCount = 3;

}  // namespace frustra
