#include "frustra/scene.h"

#include "frustra/errors.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace frustra {
namespace {

// glTF's spot falloff (KHR_lights_punctual, "Inner and Outer Cone Angles"):
// f(c) = clamp((c - cos_outer) / max(1e-3, cos_inner - cos_outer), 0, 1)^2,
// with c the cosine of the angle from the axis. The 1e-3 is glTF's own guard.
constexpr double kMinConeCosineGap = 1e-3;

}  // namespace

std::array<double, 2> Light::falloff_bends() const {
  const double co = std::cos(outer_cone), ci = std::cos(inner_cone);
  return {co, co + std::max(kMinConeCosineGap, ci - co)};
}

double Light::falloff(const Vec3& unit_dir, const Vec3& axis) const {
  if (kind != LightKind::Spot) return 1.0;
  const double co = std::cos(outer_cone), ci = std::cos(inner_cone);
  const double scale = 1.0 / std::max(kMinConeCosineGap, ci - co);
  const double t = std::clamp((glm::dot(unit_dir, axis) - co) * scale, 0.0, 1.0);
  return t * t;
}

void Scene::require_finalised(const char* pass) const {
  if (!finalised())
    throw std::logic_error(std::string(pass) + ": the scene " + (source.empty() ? "" : "'" + source + "' ") +
                           "is not finalised (call Scene::finalise() once its triangles are final)");
}

Spectrum Light::flux() const {
  switch (kind) {
    case LightKind::Point:
      return intensity * (4.0 * kPi);
    case LightKind::Spot: {
      // 2 pi times the integral of f over c in [cos_outer, 1].
      const double co = std::cos(outer_cone), ci = std::cos(inner_cone);
      const double s = std::max(kMinConeCosineGap, ci - co);
      const double cs = std::min(1.0, co + s);
      const double h = (cs - co) * (cs - co) * (cs - co) / (3.0 * s * s) + (1.0 - cs);
      return intensity * (2.0 * kPi * h);
    }
    case LightKind::Directional:
      break;
  }
  return Spectrum(0.0);  // a directional light's flux depends on the area it covers
}

Camera Camera::looking_at(std::string name, const Vec3& eye, const Vec3& target, double yfov, double aspect) {
  Camera c;
  c.name = c.node_name = std::move(name);
  c.position = eye;
  c.forward = glm::normalize(target - eye);
  Vec3 right = glm::cross(c.forward, Vec3(0, 1, 0));
  if (right == Vec3(0.0)) right = glm::cross(c.forward, Vec3(0, 0, 1));
  c.right = glm::normalize(right);
  c.up = glm::cross(c.right, c.forward);
  c.yfov = yfov;
  c.aspect = aspect;
  return c;
}

void Scene::finalise() { bvh.build(triangles); }

Vec3 Scene::interpolated_normal(int tri, const Vec3& x) const {
  const Triangle& t = triangles[tri];
  const std::array<Vec3, 3>& n = vertex_normals[std::size_t(t.shading)];
  const Vec3 b = t.barycentric(x);
  return n[0] * b[0] + n[1] * b[1] + n[2] * b[2];
}

Vec3 Scene::shading_normal(int tri, const Vec3& x) const {
  const Triangle& t = triangles[tri];
  if (t.shading < 0) return glm::normalize(t.normal());
  return glm::normalize(interpolated_normal(tri, x));
}

namespace {

// Triangle t's texture coordinates at its point x.
glm::dvec2 uv_at(const Triangle& t, const Vec3& x) {
  const Vec3 b = t.barycentric(x);
  return t.uv[0] * b[0] + t.uv[1] * b[1] + t.uv[2] * b[2];
}

// `factor` times `ref`'s texel at point x of triangle t.
Spectrum textured(const std::vector<Texture>& textures, const Triangle& t, const Vec3& x, const Spectrum& factor,
                  const TextureRef& ref) {
  if (!ref) return factor;
  return factor * textures[std::size_t(ref.texture)].sample(ref.map(uv_at(t, x)));
}

}  // namespace

Medium Material::interior() const {
  const Spectrum t = extinction();
  Medium m;
  m.g = scatter_anisotropy;
  for (int c = 0; c < 3; ++c) {
    m.sigma_s[c] = std::isfinite(t[c]) ? scatter_albedo[c] * t[c] : 0.0;
    m.sigma_a[c] = scatter_albedo[c] == 0.0 ? t[c] : t[c] - m.sigma_s[c];
  }
  return m;
}

Medium Scene::medium(int medium) const {
  if (medium >= 0) return materials[medium].interior();
  return fog ? fog->medium : Medium{};
}

std::vector<Medium> Scene::media() const {
  std::vector<Medium> out;
  for (int m = -1; m < int(materials.size()); ++m) out.push_back(medium(m));
  return out;
}

const Bounds3* Scene::medium_box(int medium) const { return medium < 0 && fog ? &fog->box : nullptr; }

Spectrum Scene::albedo(int tri, const Vec3& x) const {
  const Triangle& t = triangles[tri];
  const Material& m = materials[t.material];
  Spectrum a = textured(textures, t, x, m.base_color, m.base_color_texture);
  if (t.colors >= 0) {
    const std::array<Spectrum, 3>& c = vertex_colors[std::size_t(t.colors)];
    const Vec3 b = t.barycentric(x);
    a *= c[0] * b[0] + c[1] * b[1] + c[2] * b[2];
  }
  return a;
}

bool Scene::opaque_at(int tri, const Vec3& x) const {
  const Triangle& t = triangles[tri];
  const Material& m = materials[t.material];
  if (!m.masked) return true;
  double a = m.alpha;
  if (m.alpha_texture)
    a *= textures[std::size_t(m.alpha_texture.texture)].sample_alpha(m.alpha_texture.map(uv_at(t, x)));
  return a >= m.alpha_cutoff;
}

Spectrum Scene::emission(int tri, const Vec3& x) const {
  const Triangle& t = triangles[tri];
  const Material& m = materials[t.material];
  return textured(textures, t, x, m.emission, m.emissive_texture);
}

const Camera& Scene::camera(const std::string& name) const {
  if (cameras.empty()) throw SceneError(source + ": the scene has no camera to render from");
  if (name.empty()) return cameras.front();
  for (const Camera& c : cameras)
    if (c.name == name || c.node_name == name) return c;
  std::string known;
  for (const Camera& c : cameras) known += (known.empty() ? "" : ", ") + ("'" + c.name + "'");
  throw SceneError(source + ": no camera named '" + name + "' (cameras: " + known + ")");
}

}  // namespace frustra
