// A flat scene triangle in world space, with the vertex normals of a smooth
// surface where its mesh has them.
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
  // Index into Scene::vertex_normals of its shading normals, or -1 when it is
  // flat (its geometric normal everywhere).
  int shading = -1;
  // The share of its area that is surface, not a hole of its material's
  // alpha mask (1 unmasked): the share of the light reaching it that meets
  // it; the rest passes on undeviated.
  double coverage = 1.0;
  // Index into Scene::vertex_colors of its vertex colours (COLOR_0), or -1.
  int colors = -1;
  Vec3 normal() const { return glm::cross(v[1] - v[0], v[2] - v[0]); }
  // Barycentric coordinates of x, a point of its plane, by sub-areas:
  // x = b0 v0 + b1 v1 + b2 v2 with b0 + b1 + b2 = 1.
  Vec3 barycentric(const Vec3& x) const {
    const Vec3 n = normal();
    const double nn = glm::dot(n, n);
    const double b1 = glm::dot(glm::cross(x - v[0], v[2] - v[0]), n) / nn;
    const double b2 = glm::dot(glm::cross(v[1] - v[0], x - v[0]), n) / nn;
    return {1.0 - b1 - b2, b1, b2};
  }
  Bounds3 bounds() const {
    Bounds3 b;
    for (const Vec3& p : v) b.extend(p);
    return b;
  }
};

}  // namespace frustra
