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
#include "support/scene_builder.h"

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
  TraceOptions t;
  t.bands = Bands::rgb();
  const LightTransport transport = trace_lights(scene, t);
  const FootprintIndex index(transport.footprints, scene.triangles);
  RenderOptions r;
  r.width = 64;
  r.bands = Bands::rgb();
  return render_camera(scene, index, r);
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
  EXPECT_TRUE(any_warning(s, "('masked'): alphaMode MASK is not honoured yet"));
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

}  // namespace
}  // namespace frustra
