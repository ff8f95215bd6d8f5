// A flat scene triangle in world space.
#pragma once

#include "frustra/export.h"

#include "frustra/math.h"

#include <glm/vec2.hpp>

namespace frustra {

// A triangle in world space. The front side is the one its normal
// (v1 - v0) x (v2 - v0) points to (counter-clockwise seen from the front).
struct FRUSTRA_API Triangle {
  Vec3 v[3];
  int material = 0;
  int mesh = -1;       // glTF mesh index, for messages
  int primitive = -1;  // primitive index within the mesh
  glm::dvec2 uv[3]{};  // texture coordinates (those its material's texture uses)
  Vec3 normal() const { return glm::cross(v[1] - v[0], v[2] - v[0]); }
  Bounds3 bounds() const {
    Bounds3 b;
    for (const Vec3& p : v) b.extend(p);
    return b;
  }
};

}  // namespace frustra
