// Decoding fuzz input bytes into geometry on a coarse grid (half units in
// [-2, 2]), so that coplanar, collinear and coincident configurations are the
// common case. Past the end of the input every byte reads as 0.
#pragma once

#include "frustra/math.h"

#include <cstddef>
#include <cstdint>

namespace frustra::fuzz {

struct GridBytes {
  const std::uint8_t* p;
  std::size_t n, i = 0;
  int next() { return i < n ? p[i++] : 0; }
  double coord() { return (next() % 9 - 4) * 0.5; }
  Vec3 point(double lift = 0.0) { return {coord(), coord() + lift, coord()}; }
};

}  // namespace frustra::fuzz
