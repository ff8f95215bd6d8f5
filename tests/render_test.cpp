#include "frustra/errors.h"
#include "frustra/gltf_loader.h"
#include "frustra/image_io.h"
#include "frustra/renderer.h"
#include "frustra/tracer.h"
#include "support/reference.h"
#include "support/scene_builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace frustra {
namespace {

using testing::add_camera;
using testing::add_material;
using testing::add_point_light;
using testing::add_quad;
using testing::data_dir;

using testing::render_scene;

// Test 1 of issue 2: the diffuse floor under a point light against the exact
// (analytic) image, by the rule of shared/README.md over the mask.
TEST(Render, PlanePointMatchesAnalyticReference) {
  const auto run = testing::render_against_reference(
      "s1_plane_point", data_dir() + "/refs/s1_plane_point_analytic.exr");
  const FilmDifference& d = run.difference;
  testing::print_difference("plane_point (analytic)", d, 0.0);
  EXPECT_GT(d.pixels, 50000u);
  EXPECT_LE(d.rel_rmse, 0.005);
  EXPECT_LE(std::abs(d.rel_bias), 0.001);
}

// The floor [-2, 2]^2 as 2 triangles, or as 500 with shared edges and
// T-junctions: a 10 x 10 grid of cells, 50 of them cut into four sub-cells.
Scene floor_scene(bool fine) {
  Scene s;
  const int white = add_material(s, Spectrum(0.8));
  if (!fine) {
    add_quad(s, {-2, 0, -2}, {-2, 0, 2}, {2, 0, 2}, {2, 0, -2}, white);
  } else {
    auto coord = [](int i) { return -2.0 + 0.4 * i; };
    for (int i = 0; i < 10; ++i)
      for (int k = 0; k < 10; ++k) {
        const double x0 = coord(i), x1 = coord(i + 1), z0 = coord(k), z1 = coord(k + 1);
        if ((i + 2 * k) % 4 < 2) {  // 50 cells cut in four
          const double xm = 0.5 * (x0 + x1), zm = 0.5 * (z0 + z1);
          for (auto [a0, a1] : {std::pair{x0, xm}, {xm, x1}})
            for (auto [b0, b1] : {std::pair{z0, zm}, {zm, z1}})
              add_quad(s, {a0, 0, b0}, {a0, 0, b1}, {a1, 0, b1}, {a1, 0, b0}, white);
        } else {
          add_quad(s, {x0, 0, z0}, {x0, 0, z1}, {x1, 0, z1}, {x1, 0, z0}, white);
        }
      }
  }
  add_point_light(s, {0.3, 1.1, 0.2}, Spectrum(3.0, 2.0, 1.0));
  add_camera(s, {0.0, 2.5, 3.5}, {0.0, 0.0, 0.0}, 0.8, 4.0 / 3.0);
  s.finalise();
  return s;
}

TEST(Render, NoCracksBetweenSharedEdgesAndTJunctions) {
  const Scene coarse = floor_scene(false), fine = floor_scene(true);
  ASSERT_EQ(coarse.triangles.size(), 2u);
  ASSERT_EQ(fine.triangles.size(), 500u);
  const LightTransport a = trace_lights(coarse), b = trace_lights(fine);
  const Spectrum da = a.ledger.total().deposited, db = b.ledger.total().deposited;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(db[c], da[c], 1e-12 * da[c]);
  EXPECT_GT(b.stats.subdivided, 0u);  // the fine floor is split over more, smaller beams

  const Film fa = render_scene(coarse, 96, 9), fb = render_scene(fine, 96, 9);
  ASSERT_EQ(fa.pixels.size(), fb.pixels.size());
  std::size_t lit = 0;
  for (std::size_t i = 0; i < fa.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      ASSERT_NEAR(fb.pixels[i][c], fa.pixels[i][c], 1e-9 * fa.pixels[i][c]) << "pixel " << i;
      lit += fa.pixels[i][c] > 0.0;
    }
  EXPECT_GT(lit, fa.pixels.size());  // most pixels see the floor
}

// The same input gives the same image, whatever the number of threads.
TEST(Render, DeterministicAcrossThreadCounts) {
  const Scene s = floor_scene(true);
  TraceOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const LightTransport a = trace_lights(s, one), b = trace_lights(s, two);
  ASSERT_EQ(a.footprints.size(), b.footprints.size());
  EXPECT_EQ(a.ledger.total().deposited, b.ledger.total().deposited);
  const FootprintIndex ia(a.footprints, s.triangles), ib(b.footprints, s.triangles);
  RenderOptions ro;
  ro.width = 48;
  ro.threads = 1;
  const Film fa = render_camera(s, ia, ro);
  ro.threads = 2;
  const Film fb = render_camera(s, ib, ro);
  EXPECT_EQ(fa.pixels, fb.pixels);
}

// Outputs are written whole or not at all: a failed write leaves the old file.
TEST(Render, FailedWriteKeepsTheOldFile) {
  const std::string dir = ::testing::TempDir() + "/frustra_atomic";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/image.exr";
  Film film(4, 3);
  film.at(1, 2) = Spectrum(0.5, 0.25, 2.0);
  write_exr(path, film);
  const Film back = read_exr(path);
  EXPECT_EQ(back.pixels, film.pixels);
  // A directory in the way of the rename: the write fails, the directory stays.
  std::filesystem::create_directories(dir + "/busy.exr/x");
  EXPECT_THROW(write_exr(dir + "/busy.exr", film), IoError);
  EXPECT_TRUE(std::filesystem::is_directory(dir + "/busy.exr/x"));
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace frustra
