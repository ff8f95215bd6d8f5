// Textures on diffuse receivers: sampling rules, and a checkerboard floor whose
// radiance at known texels is albedo / pi * E exactly.
#include "frustra/camera.h"
#include "frustra/errors.h"
#include "frustra/gltf_loader.h"
#include "frustra/renderer.h"
#include "frustra/texture.h"
#include "frustra/tracer.h"
#include "support/reference.h"
#include "support/scene_builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace frustra {
namespace {

using testing::data_dir;

// A 2 x 2 texture with distinct texels: 0 1 / 2 3 (times 0.1).
Texture two_by_two(Wrap wrap, bool nearest) {
  Texture t;
  t.width = t.height = 2;
  for (int i = 0; i < 4; ++i) t.texels.push_back(Spectrum(0.1 * i));
  t.wrap_s = t.wrap_t = wrap;
  t.nearest = nearest;
  return t;
}

TEST(Texture, NearestPicksTheTexelUnderUv) {
  const Texture t = two_by_two(Wrap::Repeat, true);
  EXPECT_DOUBLE_EQ(t.sample({0.25, 0.25}).x, 0.0);
  EXPECT_DOUBLE_EQ(t.sample({0.75, 0.25}).x, 0.1);  // u runs right
  EXPECT_DOUBLE_EQ(t.sample({0.25, 0.75}).x, 0.2);  // v runs down
  EXPECT_DOUBLE_EQ(t.sample({1.75, -0.25}).x, 0.3);  // repeat
  const Texture c = two_by_two(Wrap::ClampToEdge, true);
  EXPECT_DOUBLE_EQ(c.sample({5.0, -3.0}).x, 0.1);
  const Texture m = two_by_two(Wrap::MirroredRepeat, true);
  EXPECT_DOUBLE_EQ(m.sample({1.25, 0.25}).x, 0.1);  // mirrored: [1, 1.5) shows texel 1 again
  EXPECT_DOUBLE_EQ(m.sample({1.75, 0.25}).x, 0.0);
  EXPECT_EQ(t.sample({std::nan(""), 1e300}).x, t.sample({std::nan(""), 1e300}).x);  // no crash, defined
}

TEST(Texture, BilinearBetweenTexelCentres) {
  const Texture t = two_by_two(Wrap::ClampToEdge, false);
  EXPECT_NEAR(t.sample({0.25, 0.25}).x, 0.0, 1e-15);   // a texel centre
  EXPECT_NEAR(t.sample({0.5, 0.25}).x, 0.05, 1e-15);   // halfway along u
  EXPECT_NEAR(t.sample({0.5, 0.5}).x, 0.15, 1e-15);    // the middle of all four
  EXPECT_NEAR(t.sample({0.0, 0.25}).x, 0.0, 1e-15);    // clamped at the edge
  const Texture r = two_by_two(Wrap::Repeat, false);
  EXPECT_NEAR(r.sample({0.0, 0.25}).x, 0.05, 1e-15);   // wraps to texel 1
}

TEST(Texture, SrgbDecoding) {
  EXPECT_EQ(srgb_to_linear(0.0), 0.0);
  EXPECT_DOUBLE_EQ(srgb_to_linear(1.0), 1.0);
  EXPECT_NEAR(srgb_to_linear(128 / 255.0), 0.21586050011389926, 1e-15);
  EXPECT_NEAR(srgb_to_linear(10 / 255.0), 10 / 255.0 / 12.92, 1e-17);  // the linear toe
}

// Issue 3: the checkerboard floor of data/loader/checker.gltf (NEAREST, REPEAT,
// 0.5 m checks) under 2 W/m^2 straight down. Every pixel whose four corners see
// one texel has radiance 0.9 texel / pi * 2, exactly.
TEST(Texture, CheckerboardFloorRadianceAtKnownTexels) {
  LoadOptions lo;
  lo.light_units = LightUnits::Radiometric;
  const Scene scene = load_gltf(data_dir() + "/loader/checker.gltf", lo);
  ASSERT_EQ(scene.textures.size(), 1u);
  const Film film = testing::render_scene(scene, 48, 4);
  const Camera& cam = scene.camera();
  const double white = 1.0, blue[3] = {srgb_to_linear(64 / 255.0), srgb_to_linear(128 / 255.0),
                                       srgb_to_linear(192 / 255.0)};
  // The check under a floor point: uv = (x + 2, z + 2), 2 texels per unit.
  auto check_of = [](const Vec3& p) { return std::array<int, 2>{int(std::floor((p.x + 2) * 2)), int(std::floor((p.z + 2) * 2))}; };
  int checked_white = 0, checked_blue = 0;
  for (int j = 0; j < film.height; ++j)
    for (int i = 0; i < film.width; ++i) {
      std::array<int, 2> first{};
      bool same = true;
      for (int c = 0; c < 4; ++c) {
        const Ray r = camera_ray(cam, film.width, film.height, i + (c & 1), j + (c >> 1));
        const Vec3 p = r.origin + r.dir * (-r.origin.y / r.dir.y);
        const auto k = check_of(p);
        if (c == 0) first = k;
        same &= k == first && std::abs(p.x) < 2 && std::abs(p.z) < 2;
      }
      if (!same) continue;
      const bool is_white = (first[0] + first[1]) % 2 == 0;
      for (int ch = 0; ch < 3; ++ch) {
        const double want = 0.9 * (is_white ? white : blue[ch]) / kPi * 2.0;
        ASSERT_NEAR(film.at(i, j)[ch], want, 1e-12 * want) << "pixel " << i << ", " << j;
      }
      ++(is_white ? checked_white : checked_blue);
    }
  EXPECT_GT(checked_white, 200);
  EXPECT_GT(checked_blue, 200);
}

std::string checker_json() {
  std::ifstream in(data_dir() + "/loader/checker.gltf");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void expect_load_error(const std::string& json, const std::string& text) {
  try {
    (void)load_gltf_from_memory(json, "checker.gltf", ".");
    FAIL() << "no error; expected: " << text;
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("checker.gltf"), std::string::npos) << e.what();
  }
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(Texture, BadTexturesAreErrorsThatNameTheElement) {
  const std::string good = checker_json();
  expect_load_error(replaced(good, "\"TEXCOORD_0\"", "\"TEXCOORD_7\""),
                    "meshes[0].primitives[0]: its material's textures use TEXCOORD_0");
  expect_load_error(replaced(good, "\"baseColorTexture\": {\n     \"index\": 0", "\"baseColorTexture\": {\n     \"index\": 5"),
                    "materials[0].baseColorTexture: texture 5 does not exist (1 textures)");
  expect_load_error(replaced(good, "data:image/png;base64,iVBOR", "data:image/png;base64,AAAAR"),
                    "images[0]: cannot decode the image");
  expect_load_error(replaced(good, "\"wrapS\": 10497", "\"wrapS\": 12345"),
                    "samplers[0]: wrapS 12345 is not a glTF wrap mode");
}

}  // namespace
}  // namespace frustra
