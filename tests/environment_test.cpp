// Environment maps (environment.h): the orientation, median cut's lights
// against the map's own irradiance, and the map behind the scene; bad maps.
#include "frustra/environment.h"
#include "frustra/errors.h"
#include "frustra/film.h"
#include "frustra/image_io.h"
#include "frustra/renderer.h"
#include "frustra/staging.h"
#include "frustra/tracer.h"
#include "support/reference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace frustra {
namespace {

using testing::data_dir;

Film uniform(int w, int h, const Spectrum& l) {
  Film f(w, h);
  for (Spectrum& p : f.pixels) p = l;
  return f;
}

TEST(Environment, OrientationIsMitsubasYUpLatitudeLongitude) {
  auto near = [](const Vec3& a, const Vec3& b) { return glm::length(a - b) < 1e-15; };
  EXPECT_TRUE(near(EnvironmentMap::direction(0.5, 0.5), {0, 0, 1}));   // the centre: +Z
  EXPECT_TRUE(near(EnvironmentMap::direction(0.0, 0.5), {0, 0, -1}));  // the edges: -Z
  EXPECT_TRUE(near(EnvironmentMap::direction(0.25, 0.5), {1, 0, 0}));
  EXPECT_TRUE(near(EnvironmentMap::direction(0.75, 0.5), {-1, 0, 0}));
  EXPECT_TRUE(near(EnvironmentMap::direction(0.3, 0.0), {0, 1, 0}));  // the top row: up
  // Looked up at a pixel's centre, the map gives that pixel.
  Film f(8, 4);
  for (std::size_t i = 0; i < f.pixels.size(); ++i) f.pixels[i] = Spectrum(double(i), 1.0, 2.0);
  const EnvironmentMap map(f, "ramp");
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 8; ++i)
      EXPECT_NEAR(map.radiance(EnvironmentMap::direction((i + 0.5) / 8, (j + 0.5) / 4)).x, double(j * 8 + i), 1e-12);
}

// Every pixel's light goes to exactly one sun: the suns' irradiances sum to
// the map's sum of radiance times solid angle, per band.
TEST(Environment, MedianCutSunsCarryTheMapsIrradiance) {
  const Spectrum l(0.5, 1.0, 2.0);
  const EnvironmentMap map(uniform(64, 32, l), "uniform");
  double omega = 0.0;
  for (int j = 0; j < 32; ++j) omega += 64 * map.pixel_solid_angle(j);
  EXPECT_NEAR(omega, 4.0 * kPi, 4.0 * kPi * 1e-3);  // the midpoint rule of the sphere
  for (int count : {1, 2, 7, 64, 200}) {
    const std::vector<Light> suns = map.median_cut(count);
    EXPECT_EQ(int(suns.size()), count);
    Spectrum total(0.0);
    for (const Light& s : suns) {
      EXPECT_EQ(s.kind, LightKind::Directional);
      EXPECT_NEAR(glm::length(s.direction), 1.0, 1e-15);
      total += s.intensity;
    }
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(total[c], l[c] * omega, 1e-12 * l[c] * omega) << count;
  }
  // The cut halves energy: 64 suns of a uniform map carry equal shares to
  // within the pixels a cut cannot split.
  const std::vector<Light> suns = map.median_cut(64);
  for (const Light& s : suns) EXPECT_NEAR(s.intensity.y / (l.y * omega), 1.0 / 64, 0.35 / 64);
}

TEST(Environment, OneBrightPixelIsOneSunAlongIt) {
  Film f(64, 32);
  f.at(41, 9) = Spectrum(1000.0, 900.0, 800.0);
  const EnvironmentMap map(f, "one pixel");
  const std::vector<Light> suns = map.median_cut(64);
  ASSERT_EQ(suns.size(), 1u);
  EXPECT_NEAR(glm::length(suns[0].direction + EnvironmentMap::direction(41.5 / 64, 9.5 / 32)), 0.0, 1e-12);
  EXPECT_NEAR(suns[0].intensity.x, 1000.0 * map.pixel_solid_angle(9), 1e-12);
}

// A white floor under a sky of uniform radiance L over the upper hemisphere:
// the exact irradiance is pi L. The light pass deposits exactly the suns'
// cosine-weighted sum; median cut's 64 suns come within 2% of pi L.
TEST(Environment, UniformSkyLightsAFloorAsTheHemisphereDoes) {
  Film f(64, 32);
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 64; ++i) f.at(i, j) = Spectrum(1.0);
  const std::string path = (std::filesystem::temp_directory_path() / "frustra_uniform_sky.exr").string();
  write_exr(path, f);
  Scene s;
  testing::add_quad(s, {-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}, testing::add_material(s, Spectrum(1.0)));
  StagingOptions o;
  o.environment = path;
  const Staging st = stage_scene(s, o);
  EXPECT_FALSE(st.default_light_added);
  ASSERT_EQ(s.lights.size(), 64u);
  ASSERT_TRUE(s.environment);
  double expected = 0.0;
  for (const Light& l : s.lights) expected += l.intensity.x * std::max(0.0, -l.direction.y);
  TraceOptions t;
  t.bands = Bands::rgb();
  const LightTransport transport = trace_lights(s, t);
  const FootprintIndex index(transport.footprints, s.triangles);
  const double e = index.irradiance(s, 0, Vec3(-0.2, 0.0, 0.3), true).x;
  EXPECT_NEAR(e, expected, 1e-12 * expected);
  EXPECT_NEAR(e, kPi, 0.02 * kPi);
  std::filesystem::remove(path);
}

// The camera sees the map where no surface is: a black quad in front of a
// uniform sky shows the sky's radiance around it, nothing where it covers
// the pixel, and the sky's share of the pixel along its edges.
TEST(Environment, TheCameraSeesTheMapBehindTheScene) {
  Scene s;
  const int black = testing::add_material(s, Spectrum(0.0));
  testing::add_quad(s, {-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0}, black);
  testing::add_camera(s, {0, 0, 3}, {0, 0, 0}, 0.6, 1.0);
  testing::add_directional_light(s, {0, 0, -1}, Spectrum(1.0));
  s.environment = std::make_shared<const EnvironmentMap>(uniform(16, 8, Spectrum(0.25, 0.5, 0.75)), "sky");
  s.finalise();
  const Film film = testing::render_scene(s, 40, 16);
  EXPECT_NEAR(film.at(0, 0).z, 0.75, 1e-12);
  EXPECT_NEAR(film.at(39, 20).y, 0.5, 1e-12);
  EXPECT_EQ(film.at(20, 20).z, 0.0);
  // Each pixel is the sky times the share of it the quad leaves.
  double sky_share = 0.0;
  for (const Spectrum& p : film.pixels) {
    EXPECT_NEAR(p.y, 2.0 * p.x, 1e-12);
    sky_share += p.y / 0.5;
  }
  // The quad's share of the image: its angular size over the view's.
  const double side = 1.0 / (2.0 * 3.0 * std::tan(0.3));
  EXPECT_NEAR(1.0 - sky_share / double(film.pixels.size()), side * side, 0.01 * side * side);
}

TEST(Environment, BadMapsAreErrorsNamingTheFile) {
  Film nan(4, 2);
  nan.at(3, 1) = Spectrum(1.0, std::nan(""), 0.0);
  try {
    EnvironmentMap map(nan, "nan.exr");
    ADD_FAILURE();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("nan.exr: pixel (3, 1) of the environment map is negative or not finite"),
              std::string::npos);
  }
  Scene s;
  testing::add_quad(s, {-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}, testing::add_material(s, Spectrum(1.0)));
  StagingOptions o;
  o.environment = data_dir() + "/env/does_not_exist.exr";
  EXPECT_THROW(stage_scene(s, o), IoError);
  o.environment = data_dir() + "/loader/emissive_texture.gltf";  // not an image
  EXPECT_THROW(stage_scene(s, o), IoError);
  const std::string black = (std::filesystem::temp_directory_path() / "frustra_black_sky.exr").string();
  write_exr(black, Film(8, 4));
  o.environment = black;
  EXPECT_THROW(stage_scene(s, o), SceneError);
  std::filesystem::remove(black);
}

// The committed sky (data/env/sky_32x16.hdr, Radiance RGBE) reads as written:
// a sky of (0.25, 0.3, 0.4), a sun patch of 200 and a ground of 0.05.
TEST(Environment, RadianceHdrFilesAreRead) {
  const Film f = read_hdr_image(data_dir() + "/env/sky_32x16.hdr");
  ASSERT_EQ(f.width, 32);
  ASSERT_EQ(f.height, 16);
  EXPECT_NEAR(f.at(3, 2).z, 0.4, 0.4 / 128);  // RGBE keeps 8 bits of mantissa
  EXPECT_NEAR(f.at(20, 4).x, 200.0, 1.0);
  EXPECT_NEAR(f.at(9, 12).y, 0.05, 0.05 / 128);
}

}  // namespace
}  // namespace frustra
