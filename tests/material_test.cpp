// Materials as authored (glTF core and the KHR extensions read): the emissive
// texture and its strength, KHR_texture_transform, metalness, roughness and
// transmission read from textures by their means, nearly smooth specular
// surfaces rendered smooth, and glass tinting what it transmits by its base
// colour; each against a hand-computed value, and what is not honoured warned
// of by name.
#include "frustra/camera.h"
#include "frustra/film.h"
#include "frustra/gltf_loader.h"
#include "frustra/renderer.h"
#include "frustra/staging.h"
#include "frustra/tracer.h"
#include "support/reference.h"

#include <gtest/gtest.h>

#include <cmath>

namespace frustra {
namespace {

using testing::data_dir;

bool any_warning(const Scene& s, const std::string& text) {
  for (const std::string& w : s.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

// The quad of data/loader/emissive_texture.gltf spans [-1, 1]^2 at z = 0 with
// uv (0, 0) at its top left; its 2 x 2 texels (sampled NEAREST) are red, green
// / (0, 0, 128), (128, 255, 64) in sRGB; emissiveFactor (1, 0.5, 0.25) and
// emissiveStrength 2; black base colour, so the camera sees the emission only.
Spectrum texel(int column, int row) {
  const double half = srgb_to_linear(128.0 / 255.0), q = srgb_to_linear(64.0 / 255.0);
  const Spectrum texels[2][2] = {{{1, 0, 0}, {0, 1, 0}}, {{0, 0, half}, {half, 1, q}}};
  return texels[row][column];
}

Film render_file(const std::string& file, Scene& scene) {
  scene = load_gltf(data_dir() + "/loader/" + file);
  stage_scene(scene, {});
  return testing::render_scene(scene, 64, 16);
}

// A file of data/loader/ under the default sun's irradiance straight down.
Scene load_under_overhead_sun(const std::string& file) {
  Scene s = load_gltf(data_dir() + "/loader/" + file);
  StagingOptions sun;
  sun.suns.push_back({Vec3(0, 1, 0), std::nullopt});
  stage_scene(s, sun);
  return s;
}

// The pixel where the camera sees the quad's point (x, y, 0).
Spectrum pixel_at(const Scene& s, const Film& film, double x, double y) {
  const ImagePlane plane(s.camera(), film.width, film.height);
  const glm::dvec2 p = plane.point(Vec3(x, y, 0.0));
  return film.at(int(p.x), int(p.y));
}

TEST(Materials, EmissiveTextureTimesFactorAndStrength) {
  Scene s;
  const Film film = render_file("emissive_texture.gltf", s);
  const Spectrum factor = Spectrum(1.0, 0.5, 0.25) * 2.0;
  // Quadrant centres: u = (x + 1) / 2, v = (1 - y) / 2.
  for (int row = 0; row < 2; ++row)
    for (int column = 0; column < 2; ++column) {
      const Spectrum expected = factor * texel(column, row);
      const Spectrum seen = pixel_at(s, film, column ? 0.5 : -0.5, row ? -0.5 : 0.5);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(seen[c], expected[c], 1e-12) << row << column << c;
    }
}

// offset (0.5, 0.25), rotation pi/2, scale (0.5, 2): uv' = offset + R S uv
// with R = [cos sin; -sin cos] (the extension's matrix), so u' = 0.5 + 2 v and
// v' = 0.25 - 0.5 u.
TEST(Materials, TextureTransformMapsCoordinatesAsTheExtensionSays) {
  Scene s;
  const Film film = render_file("texture_transform.gltf", s);
  const TextureRef& ref = s.materials[0].emissive_texture;
  ASSERT_TRUE(ref);
  const glm::dvec2 uv = ref.map({0.3, 0.1});
  EXPECT_NEAR(uv.x, 0.5 + 2.0 * 0.1, 1e-15);
  EXPECT_NEAR(uv.y, 0.25 - 0.5 * 0.3, 1e-15);
  // At the quad's point (x, y): u = (x + 1) / 2, v = (1 - y) / 2; the points
  // are chosen so that their mapped coordinates fall inside one texel, at
  // least half a pixel's reach from its edges, and meet every texel.
  auto expected_at = [&](double x, double y) {
    const glm::dvec2 m = ref.map({(x + 1.0) / 2.0, (1.0 - y) / 2.0});
    const auto wrap = [](double t) { return t - std::floor(t); };
    return texel(wrap(m.x) < 0.5 ? 0 : 1, wrap(m.y) < 0.5 ? 0 : 1) * Spectrum(2.0, 1.0, 0.5);
  };
  for (const auto& [x, y] : {std::pair{-0.5, 0.4}, {0.5, 0.7}, {-0.2, -0.4}, {0.6, -0.2}, {0.2, 0.1}}) {
    const Spectrum seen = pixel_at(s, film, x, y), want = expected_at(x, y);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(seen[c], want[c], 1e-12) << x << ", " << y;
  }
}

TEST(Materials, TexturedMetalnessRoughnessAndTransmissionAreReadByTheirMeans) {
  const Scene s = load_gltf(data_dir() + "/loader/textured_materials.gltf");
  ASSERT_EQ(s.materials.size(), 6u);
  // Mean metalness 1, roughness 10/255 (nearly smooth): a mirror, both warned of.
  EXPECT_EQ(s.materials[0].kind, MaterialKind::Mirror);
  EXPECT_TRUE(any_warning(s, "('metal_by_texture'): metallicRoughnessTexture is read by its mean (metalness 1, "
                             "roughness 0.03922): the material is metal everywhere"));
  EXPECT_TRUE(any_warning(s, "('metal_by_texture'): roughness 0.03922 is rendered perfectly smooth"));
  // Metalness 0.4 x 1: not metal; rough: diffuse.
  EXPECT_EQ(s.materials[1].kind, MaterialKind::Diffuse);
  EXPECT_TRUE(any_warning(s, "('partly_metal'): metallicRoughnessTexture is read by its mean (metalness 1"));
  EXPECT_TRUE(any_warning(s, "the material is not metal everywhere"));
  // Transmission 1 x mean 175/255 >= 0.5: glass, tinted by its base colour.
  EXPECT_EQ(s.materials[2].kind, MaterialKind::Glass);
  EXPECT_EQ(s.materials[2].base_color, Spectrum(0.8, 0.5, 0.2));
  EXPECT_TRUE(any_warning(s, "('glass_by_texture'): transmissionTexture is read by its mean (0.6863)"));
  EXPECT_EQ(s.materials[3].kind, MaterialKind::Mirror);
  EXPECT_TRUE(any_warning(s, "('nearly_smooth_mirror'): roughness 0.05 is rendered perfectly smooth"));
  EXPECT_EQ(s.materials[4].kind, MaterialKind::Diffuse);
  EXPECT_TRUE(any_warning(s, "('rough_mirror'): rough or partial metal/glass (roughness 0.2"));
  EXPECT_TRUE(any_warning(s, "('masked'): normalTexture is ignored"));
  EXPECT_TRUE(any_warning(s, "('masked'): occlusionTexture is ignored"));
}

// A thin glass sheet over a white floor in sunlight straight down: under it
// the floor gets (1 - R) times the glass's base colour, R the thin sheet's
// reflectance at normal incidence (2 r / (1 + r), r = ((n - 1) / (n + 1))^2);
// the tint's complement is absorbed, and the ledger balances.
TEST(Materials, GlassTintsWhatItTransmitsByItsBaseColour) {
  Scene s;
  const int floor = testing::add_material(s, Spectrum(1.0));
  const int glass = testing::add_material(s, Spectrum(0.8, 0.5, 0.2), MaterialKind::Glass);
  testing::add_quad(s, {-2, 0, -2}, {-2, 0, 2}, {2, 0, 2}, {2, 0, -2}, floor);
  testing::add_quad(s, {-1, 1, -1}, {-1, 1, 1}, {1, 1, 1}, {1, 1, -1}, glass);
  testing::add_directional_light(s, {0, -1, 0}, Spectrum(1.0));
  s.finalise();
  TraceOptions t;
  t.bands = Bands::rgb();
  const LightTransport transport = trace_lights(s, t);
  const LedgerEntry e = transport.ledger.total();
  EXPECT_NEAR(sum(e.emitted), sum(e.deposited) + sum(e.escaped) + sum(e.absorbed) + sum(e.culled) + sum(e.truncated),
              1e-12 * sum(e.emitted));
  const FootprintIndex index(transport.footprints, s.triangles);
  const double r = 0.04, reflectance = 2.0 * r / (1.0 + r);
  const Spectrum under = index.irradiance(s, 0, Vec3(-0.3, 0.0, 0.2), true);
  const Spectrum outside = index.irradiance(s, 0, Vec3(-1.5, 0.0, 1.5), true);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(outside[c], 1.0, 1e-12);
    EXPECT_NEAR(under[c], (1.0 - reflectance) * s.materials[glass].base_color[c], 1e-12) << c;
  }
  // Absorbed: the tint's complement of the transmitted light over the sheet's 4 m^2.
  const Spectrum absorbed = (Spectrum(1.0) - s.materials[glass].base_color) * (4.0 * (1.0 - reflectance));
  EXPECT_NEAR(sum(e.absorbed), sum(absorbed), 1e-12 * sum(absorbed));
}

// data/loader/masked_quad.gltf: a white quad at y = 1 over a white floor,
// alphaMode MASK with an alpha texture solid where z < 0 (v < 0.5) and a hole
// elsewhere; sun straight down. Each of the quad's triangles meets its
// coverage's share of the light (1/4 and 3/4 of their areas are solid) and
// passes the rest to the floor, uniformly; the camera sees the quad where the
// mask is solid and the floor through its holes.
TEST(Materials, AlphaMaskPassesTheHolesShareOfTheLight) {
  Scene s = load_under_overhead_sun("masked_quad.gltf");
  ASSERT_EQ(s.triangles.size(), 4u);
  ASSERT_TRUE(s.materials[0].masked);
  // Triangle 0 covers uv with v >= u, triangle 1 v <= u.
  EXPECT_NEAR(s.triangles[0].coverage, 0.25, 1.0 / 16);
  EXPECT_NEAR(s.triangles[1].coverage, 0.75, 1.0 / 16);
  EXPECT_EQ(s.triangles[2].coverage, 1.0);
  TraceOptions t;
  t.bands = Bands::rgb();
  const LightTransport transport = trace_lights(s, t);
  const LedgerEntry e = transport.ledger.total();
  EXPECT_LE(e.rel_imbalance(), 1e-12);
  EXPECT_NEAR(e.deposited.x, kPi * 36.0, 1e-9 * kPi * 36.0);  // all of it lands, on the quad or the floor
  const FootprintIndex index(transport.footprints, s.triangles);
  auto floor_at = [&](double x, double z) {
    const Vec3 p(x, 0.0, z);
    for (int k = 2; k < 4; ++k) {
      const Vec3 b = s.triangles[k].barycentric(p);
      if (b.x > 0 && b.y > 0 && b.z > 0) return index.irradiance(s, k, p, true).x;
    }
    return -1.0;
  };
  EXPECT_NEAR(floor_at(-0.5, 0.5), kPi * (1.0 - s.triangles[0].coverage), 1e-12);
  EXPECT_NEAR(floor_at(0.5, -0.5), kPi * (1.0 - s.triangles[1].coverage), 1e-12);
  EXPECT_NEAR(floor_at(2.0, 2.5), kPi, 1e-12);
  // The quad's own footprint keeps the sun's irradiance, seen where it is solid.
  EXPECT_NEAR(index.irradiance(s, 0, Vec3(-0.6, 1.0, -0.2), true).x, kPi, 1e-12);

  RenderOptions r;
  r.width = 128;
  r.bands = Bands::rgb();
  const Film film = render_camera(s, index, r);
  const ImagePlane plane(s.camera(), film.width, film.height);
  auto seen = [&](const Vec3& p) {
    const glm::dvec2 q = plane.point(p);
    return film.at(int(q.x), int(q.y)).x;
  };
  EXPECT_NEAR(seen({0.3, 1.0, -0.5}), 1.0, 1e-12);                               // solid: the quad
  EXPECT_NEAR(seen({-0.5, 1.0, 0.5}), 1.0 - s.triangles[0].coverage, 1e-12);     // a hole: the floor
  EXPECT_NEAR(seen({0.7, 1.0, 0.3}), 1.0 - s.triangles[1].coverage, 1e-12);
}

// data/loader/vertex_colors.gltf: a quad whose corners are coloured red,
// green, blue and white (COLOR_0, normalized bytes) times a base colour of
// (1, 0.5, 1), in sunlight straight down: the camera sees the colours
// interpolated across each triangle, times the base colour.
TEST(Materials, VertexColoursMultiplyTheBaseColour) {
  Scene s = load_under_overhead_sun("vertex_colors.gltf");
  ASSERT_EQ(s.triangles.size(), 2u);
  EXPECT_TRUE(s.materials[std::size_t(s.triangles[0].material)].vertex_colored);
  const Film film = testing::render_scene(s, 96, 16);
  const ImagePlane plane(s.camera(), film.width, film.height);
  const Spectrum corner[4] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  const Vec3 at[4] = {{-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}};
  // Points inside each triangle by their barycentric coordinates; the image
  // is a box filter over the pixel, exact for a linear colour.
  const int tri[2][3] = {{0, 1, 2}, {0, 2, 3}};
  for (int k = 0; k < 2; ++k)
    for (const Vec3& b : {Vec3(0.2, 0.3, 0.5), Vec3(0.6, 0.2, 0.2), Vec3(1.0 / 3.0)}) {
      const int* v = tri[k];
      const Vec3 p = at[v[0]] * b.x + at[v[1]] * b.y + at[v[2]] * b.z;
      const glm::dvec2 q = plane.point(p);
      // The pixel's centre's colour: the image plane maps the floor affinely.
      const Vec3 centre = plane.ray(std::floor(q.x) + 0.5, std::floor(q.y) + 0.5).dir;
      const Vec3 x = s.camera().position + centre * (-s.camera().position.y / centre.y);
      const Vec3 bc = s.triangles[std::size_t(k)].barycentric(x);
      const Spectrum want = (corner[v[0]] * bc.x + corner[v[1]] * bc.y + corner[v[2]] * bc.z) * Spectrum(1, 0.5, 1);
      const Spectrum seen = film.at(int(q.x), int(q.y));
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(seen[c], want[c], 1e-9) << p.x << ", " << p.z;
    }
}

}  // namespace
}  // namespace frustra
