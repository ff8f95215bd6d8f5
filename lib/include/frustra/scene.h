// The scene: flat triangles with materials, punctual lights and cameras, as
// loaded from glTF (see gltf_loader.h). Immutable once built; the light and
// camera passes only read it, so they can run in parallel.
#pragma once

#include "frustra/export.h"

#include "frustra/bvh.h"
#include "frustra/math.h"
#include "frustra/medium.h"
#include "frustra/spectrum.h"
#include "frustra/texture.h"
#include "frustra/triangle.h"

#include <memory>
#include <optional>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace frustra {

class EnvironmentMap;

enum class MaterialKind { Diffuse, Mirror, Glass };

struct FRUSTRA_API Material {
  std::string name;
  MaterialKind kind = MaterialKind::Diffuse;
  // Albedo (diffuse), reflectance (mirror) or the tint of transmitted light
  // at each crossing of the surface (glass, as KHR_materials_transmission says).
  Spectrum base_color{1.0};
  TextureRef base_color_texture;  // diffuse only: albedo = base_color * texel
  Spectrum emission{0.0};         // emitted radiance seen by the camera, W/(m^2 sr)
  TextureRef emissive_texture;    // emission = emission * texel
  // glTF's alphaMode MASK (and BLEND, read as MASK): the surface is there
  // where alpha (baseColorFactor's times its texture's) is at least the
  // cutoff, a hole elsewhere. The camera sees the mask per sample; the light
  // pass passes each triangle's hole share of its light on (Triangle::coverage).
  bool masked = false;
  bool vertex_colored = false;  // its triangles' COLOR_0 multiplies base_color
  double alpha = 1.0;
  double alpha_cutoff = 0.5;
  TextureRef alpha_texture;
  double ior = 1.5;         // at the d line (587.6 nm) when dispersive
  double dispersion = 0.0;  // KHR_materials_dispersion: 20 / Abbe number; 0 = none
  bool double_sided = false;
  bool thin_walled = true;  // glass without KHR_materials_volume

  // KHR_materials_volume attenuation inside a solid: per channel, the fraction
  // of light left after a path of length d is attenuation_color^(d / distance).
  Spectrum attenuation_color{1.0};
  double attenuation_distance = std::numeric_limits<double>::infinity();

  // The draft KHR_materials_volume_scatter: of the light the solid takes,
  // the share it scatters (multiscatterColor, read as the single-scattering
  // albedo) and the phase function's anisotropy (scatterAnisotropy).
  Spectrum scatter_albedo{0.0};
  double scatter_anisotropy = 0.0;

  bool attenuates() const {
    return std::isfinite(attenuation_distance) && attenuation_color != Spectrum(1.0);
  }
  // Extinction coefficients, 1/m (infinite for a channel of colour 0).
  Spectrum extinction() const {
    if (!attenuates()) return Spectrum(0.0);
    Spectrum k;
    for (int c = 0; c < 3; ++c) k[c] = -std::log(attenuation_color[c]) / attenuation_distance;
    return k;
  }
  // The medium inside the solid: its extinction split by the scattering albedo.
  Medium interior() const;
  bool dispersive() const { return dispersion > 0.0; }
  // The ior at wavelength lambda (nm), by KHR_materials_dispersion's formula:
  // n = max(n_d + (n_d - 1) / V (523655 / lambda^2 - 1.5168), 1), V = 20 / D.
  double ior_at(double lambda_nm) const {
    if (!dispersive()) return ior;
    const double abbe = 20.0 / dispersion;
    return std::max(ior + (ior - 1.0) / abbe * (523655.0 / (lambda_nm * lambda_nm) - 1.5168), 1.0);
  }
};

enum class LightKind { Point, Spot, Directional };

struct FRUSTRA_API Light {
  std::string name;
  LightKind kind = LightKind::Point;
  Vec3 position{0.0};
  Vec3 direction{0.0, 0.0, -1.0};  // spot axis or directional travel direction (unit)
  // Radiant intensity (point, spot; W/sr per band) or irradiance (directional; W/m^2).
  Spectrum intensity{0.0};
  double inner_cone = 0.0;  // radians, spot only
  double outer_cone = kPi / 4.0;

  // Spot falloff factor in [0, 1] for a unit direction leaving the light, by
  // glTF's formula (smooth between the inner and the outer cone). 1 for points.
  double falloff(const Vec3& unit_dir) const { return falloff(unit_dir, direction); }
  // The same about another axis: the spot axis as a mirror image sees it.
  double falloff(const Vec3& unit_dir, const Vec3& axis) const;
  // The cosines (to the axis) where a spot's falloff bends: the outer cone,
  // where it starts from 0, and where it reaches 1. Smooth between them.
  std::array<double, 2> falloff_bends() const;
  // Radiant flux, W per band.
  Spectrum flux() const;
};

struct FRUSTRA_API Camera {
  std::string name;       // the glTF camera's name, or its node's when it has none
  std::string node_name;  // the node that holds it
  Vec3 position{0.0};
  Vec3 right{1, 0, 0}, up{0, 1, 0}, forward{0, 0, -1};  // orthonormal, world space
  double yfov = kPi / 4.0;
  double aspect = 4.0 / 3.0;
  // glTF's orthographic camera: parallel rays along `forward` from the plane
  // through `position`, the image spanning [-xmag, xmag] x [-ymag, ymag] of it
  // (aspect = xmag / ymag; yfov unused).
  bool orthographic = false;
  double xmag = 1.0, ymag = 1.0;

  // A camera at `eye` aimed at `target` (a different point), +Y up (+Z up
  // when it looks straight up or down).
  static Camera looking_at(std::string name, const Vec3& eye, const Vec3& target, double yfov, double aspect);
};

struct FRUSTRA_API Scene {
  std::string source;  // file name, for messages
  std::vector<Triangle> triangles;
  std::vector<Material> materials;
  std::vector<Light> lights;
  std::vector<Camera> cameras;
  std::vector<Texture> textures;
  // The unit vertex normals of smooth triangles (Triangle::shading), in world
  // space, on the side of each triangle's front.
  std::vector<std::array<Vec3, 3>> vertex_normals;
  // The vertex colours (COLOR_0) of triangles that have them (Triangle::colors).
  std::vector<std::array<Spectrum, 3>> vertex_colors;
  // The environment the lights were cut from (environment.h), seen by camera
  // rays that leave the scene; none: they see black.
  std::shared_ptr<const EnvironmentMap> environment;
  // The fog filling a box of the air (medium.h); none: the air is clear.
  std::optional<Fog> fog;
  std::size_t degenerate_triangles = 0;  // zero-area triangles left out
  std::vector<std::string> warnings;     // what was ignored or assumed while loading
  Bvh bvh;

  // Builds the acceleration structure; call once the triangles are final.
  // The passes refuse a scene that is not finalised (std::logic_error).
  void finalise();
  bool finalised() const { return bvh.built_for(triangles); }
  // Throws std::logic_error naming `pass` unless finalised.
  void require_finalised(const char* pass) const;
  Bounds3 bounds() const { return bvh.bounds(); }
  // The unit shading normal of triangle `tri` at its point x, on the side of
  // its front: its vertex normals interpolated (barycentric, renormalised), or
  // its geometric normal when it is flat.
  Vec3 shading_normal(int tri, const Vec3& x) const;
  // For a smooth triangle, the same before it is renormalised: linear in x.
  Vec3 interpolated_normal(int tri, const Vec3& x) const;
  // The albedo of triangle `tri` at its point x: base colour times texture
  // times its vertex colours interpolated.
  Spectrum albedo(int tri, const Vec3& x) const;
  // The radiance triangle `tri` emits at its point x: emission times texture.
  Spectrum emission(int tri, const Vec3& x) const;
  // Whether triangle `tri` is there at its point x: not a hole of its
  // material's alpha mask.
  bool opaque_at(int tri, const Vec3& x) const;
  // The medium light travels through with medium index `medium` (a glass
  // material's, see Beam::medium; -1: the air, foggy or clear), and the box it
  // fills (null: unbounded, a solid's interior entered through its surface).
  Medium medium(int medium) const;
  const Bounds3* medium_box(int medium) const;
  // Every medium by its index + 1 (the air's first), for the passes' lookups.
  std::vector<Medium> media() const;
  // The camera whose name or node name is `name`, or the first one; throws
  // SceneError when there is none.
  const Camera& camera(const std::string& name = {}) const;
};

}  // namespace frustra
