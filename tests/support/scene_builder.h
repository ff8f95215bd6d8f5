// Building small scenes in code for tests and benchmarks.
#pragma once

#include "frustra/scene.h"

#include <array>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace frustra::testing {

// A numbered name ("m0", "light1", ...). Built by appending: gcc 12 warns
// falsely (-Wrestrict, its bug 105651) on "literal" + std::string.
inline std::string numbered(std::string prefix, std::size_t n) {
  prefix += std::to_string(n);
  return prefix;
}

// Appends the two triangles of the quad a, b, c, d (counter-clockwise seen from
// the front) with material `material`.
inline void add_quad(Scene& s, Vec3 a, Vec3 b, Vec3 c, Vec3 d, int material = 0) {
  s.triangles.push_back({{a, b, c}, material});
  s.triangles.push_back({{a, c, d}, material});
}

inline int add_material(Scene& s, Spectrum albedo, MaterialKind kind = MaterialKind::Diffuse,
                        bool double_sided = false) {
  Material m;
  m.name = numbered("m", s.materials.size());
  m.base_color = albedo;
  m.kind = kind;
  m.double_sided = double_sided;
  s.materials.push_back(m);
  return int(s.materials.size()) - 1;
}

inline void add_point_light(Scene& s, Vec3 position, Spectrum intensity) {
  Light l;
  l.name = numbered("light", s.lights.size());
  l.position = position;
  l.intensity = intensity;
  s.lights.push_back(l);
}

// A directional light travelling along `direction` (normalised here) with
// irradiance `irradiance` (W/m^2 per band) across its rays.
inline void add_directional_light(Scene& s, Vec3 direction, Spectrum irradiance) {
  Light l;
  l.name = numbered("sun", s.lights.size());
  l.kind = LightKind::Directional;
  l.direction = glm::normalize(direction);
  l.intensity = irradiance;
  s.lights.push_back(l);
}

// Appends triangle a, b, c wound so that its normal points away from `inside`
// (for the faces of a closed solid).
inline void add_outward(Scene& s, Vec3 a, Vec3 b, Vec3 c, Vec3 inside, int material) {
  if (glm::dot(glm::cross(b - a, c - a), a - inside) < 0.0) std::swap(b, c);
  s.triangles.push_back({{a, b, c}, material});
}

// An icosphere: the icosahedron's faces subdivided `subdivisions` times (20
// 4^k triangles), its vertices on the sphere, wound outwards. Shared edges
// share their vertices bit for bit. With `smooth`, each vertex carries the
// sphere's normal there: the tessellation of the true sphere a smooth export
// stands for.
inline void add_sphere(Scene& s, Vec3 centre, double radius, int subdivisions, int material, bool smooth) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> v{{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                      {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (Vec3& p : v) p = glm::normalize(p);
  std::vector<std::array<int, 3>> faces{{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                        {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                        {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                        {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int k = 0; k < subdivisions; ++k) {
    std::map<std::pair<int, int>, int> middle;
    auto mid = [&](int a, int b) {
      const std::pair<int, int> key{std::min(a, b), std::max(a, b)};
      const auto it = middle.find(key);
      if (it != middle.end()) return it->second;
      v.push_back(glm::normalize(v[std::size_t(a)] + v[std::size_t(b)]));
      return middle[key] = int(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& f : faces) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    faces = std::move(next);
  }
  for (const auto& f : faces) {
    Triangle tri{{centre + v[std::size_t(f[0])] * radius, centre + v[std::size_t(f[1])] * radius,
                  centre + v[std::size_t(f[2])] * radius},
                 material};
    if (glm::dot(tri.normal(), tri.v[0] - centre) < 0.0) std::swap(tri.v[1], tri.v[2]);
    if (smooth) {
      tri.shading = int(s.vertex_normals.size());
      s.vertex_normals.push_back({glm::normalize(tri.v[0] - centre), glm::normalize(tri.v[1] - centre),
                                  glm::normalize(tri.v[2] - centre)});
    }
    s.triangles.push_back(tri);
  }
}

// A camera at `eye` looking at `target` with +Y up.
inline void add_camera(Scene& s, Vec3 eye, Vec3 target, double yfov, double aspect) {
  s.cameras.push_back(Camera::looking_at(numbered("camera", s.cameras.size()), eye, target, yfov, aspect));
}

// The directory of the project's data/ (set by CMake).
inline std::string data_dir() { return FRUSTRA_DATA_DIR; }

}  // namespace frustra::testing
