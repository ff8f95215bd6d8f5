// Building small scenes in code for tests and benchmarks.
#pragma once

#include "frustra/scene.h"

#include <string>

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

// A camera at `eye` looking at `target` with +Y up.
inline void add_camera(Scene& s, Vec3 eye, Vec3 target, double yfov, double aspect) {
  Camera c;
  c.name = numbered("camera", s.cameras.size());
  c.position = eye;
  c.forward = glm::normalize(target - eye);
  c.right = glm::normalize(glm::cross(c.forward, Vec3(0, 1, 0)));
  c.up = glm::cross(c.right, c.forward);
  c.yfov = yfov;
  c.aspect = aspect;
  s.cameras.push_back(c);
}

// The directory of the project's data/ (set by CMake).
inline std::string data_dir() { return FRUSTRA_DATA_DIR; }

}  // namespace frustra::testing
