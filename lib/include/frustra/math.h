// Vector types and the few numeric helpers every part of frustra shares.
#pragma once

#include "frustra/export.h"

#include <glm/vec3.hpp>
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include <cmath>
#include <numbers>

namespace frustra {

using Vec3 = glm::dvec3;
using Mat4 = glm::dmat4;

inline constexpr double kPi = std::numbers::pi;

// Lexicographic order on points: used to make constructions canonical, so that
// two computations of "the same" point (an edge seen from either triangle) give
// the same bits.
inline bool lex_less(const Vec3& a, const Vec3& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}

// An orthonormal frame (u, v) around unit axis a (Duff et al. 2017, "Building
// an Orthonormal Basis, Revisited").
inline void orthonormal_frame(const Vec3& a, Vec3& u, Vec3& v) {
  const double s = std::copysign(1.0, a.z);
  const double p = -1.0 / (s + a.z);
  const double q = a.x * a.y * p;
  u = {1.0 + s * a.x * a.x * p, s * q, -s * a.x};
  v = {q, s + a.y * a.y * p, -a.y};
}

// Axis-aligned box.
struct FRUSTRA_API Bounds3 {
  Vec3 lo{1e300, 1e300, 1e300};
  Vec3 hi{-1e300, -1e300, -1e300};
  void extend(const Vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void extend(const Bounds3& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  bool empty() const { return lo.x > hi.x; }
  Vec3 centre() const { return (lo + hi) * 0.5; }
  Vec3 corner(int i) const {
    return {(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z};
  }
};

}  // namespace frustra
