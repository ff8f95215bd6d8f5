#include "frustra/errors.h"
#include "frustra/gltf_loader.h"
#include "frustra/image_io.h"
#include "frustra/renderer.h"
#include "frustra/tracer.h"
#include "support/reference.h"
#include "support/scene_builder.h"

#include <gtest/gtest.h>

#include <algorithm>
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
// (analytic) image, by the rule of shared/README.md over the mask. Asked:
// 0.5%. The floor is integrated exactly over each pixel; what is left (8e-5,
// measured) is the analytic image's own: it is box-filtered by 8x8 samples.
TEST(Render, PlanePointMatchesAnalyticReference) {
  const auto run = testing::render_against_reference(
      "s1_plane_point", data_dir() + "/refs/s1_plane_point_analytic.exr");
  const FilmDifference& d = run.difference;
  testing::print_difference("plane_point (analytic)", d, 0.0);
  EXPECT_GT(d.pixels, 50000u);
  EXPECT_LE(d.rel_rmse, 3e-4);
  EXPECT_LE(std::abs(d.rel_bias), 1e-4);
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
  for (std::size_t i = 0; i < fa.pixels.size(); ++i) {
    for (int c = 0; c < 3; ++c)
      ASSERT_NEAR(fb.pixels[i][c], fa.pixels[i][c], 1e-9 * fa.pixels[i][c]) << "pixel " << i;
    lit += fa.pixels[i].x > 0.0 && fa.pixels[i].y > 0.0 && fa.pixels[i].z > 0.0;
  }
  EXPECT_GT(lit, fa.pixels.size() / 2);  // most pixels see the lit floor
}

// A scene whose triangles changed after (or without) finalise() has no BVH
// over them: the passes refuse it rather than let every beam escape.
TEST(Render, UnfinalisedSceneIsAnError) {
  Scene s = floor_scene(false);
  const FootprintList nothing;
  const FootprintIndex none(nothing, s.triangles);
  EXPECT_NO_THROW(trace_lights(s));
  add_quad(s, {-1, 1, -1}, {-1, 1, 1}, {1, 1, 1}, {1, 1, -1});
  EXPECT_FALSE(s.finalised());
  EXPECT_THROW(trace_lights(s), std::logic_error);
  EXPECT_THROW(render_camera(s, none, RenderOptions{}), std::logic_error);
  EXPECT_THROW(trace_lights(Scene{}), std::logic_error);
  s.finalise();
  EXPECT_NO_THROW(trace_lights(s));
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

// The same bits through glass (a deep tree, quartered and refracted beams
// processed in whatever order TBB steals them) on 1, 2 and 3 threads: the
// ledger, the footprints in order, and the image.
TEST(Render, SameBitsOnAnyThreadCountThroughGlass) {
  const Scene s = load_gltf(data_dir() + "/refs/s2_glass_sphere.gltf");
  std::vector<LightTransport> runs;
  std::vector<Film> films;
  for (const int threads : {1, 2, 3}) {
    TraceOptions trace;
    trace.threads = threads;
    runs.push_back(trace_lights(s, trace));
    const FootprintIndex index(runs.back().footprints, s.triangles);
    RenderOptions ro;
    ro.width = 64;
    ro.threads = threads;
    films.push_back(render_camera(s, index, ro));
  }
  for (std::size_t k = 1; k < runs.size(); ++k) {
    EXPECT_EQ(runs[k].ledger.total().deposited, runs[0].ledger.total().deposited);
    EXPECT_EQ(runs[k].ledger.total().escaped, runs[0].ledger.total().escaped);
    EXPECT_EQ(runs[k].ledger.total().culled, runs[0].ledger.total().culled);
    ASSERT_EQ(runs[k].footprints.size(), runs[0].footprints.size());
    for (std::size_t i = 0; i < runs[0].footprints.size(); ++i) {
      ASSERT_EQ(runs[k].footprints[i].beam, runs[0].footprints[i].beam);
      ASSERT_EQ(runs[k].footprints[i].intensity, runs[0].footprints[i].intensity);
      // Stored in whichever thread's arena booked them, read back alike.
      const PolygonList &pk = runs[k].footprints[i].pieces, &p0 = runs[0].footprints[i].pieces;
      ASSERT_EQ(pk.size(), p0.size());
      for (std::size_t j = 0; j < p0.size(); ++j)
        ASSERT_TRUE(std::equal(pk[j].v.begin(), pk[j].v.end(), p0[j].v.begin(), p0[j].v.end())) << i << " " << j;
    }
    EXPECT_EQ(films[k].pixels, films[0].pixels);
  }
  EXPECT_GT(runs[0].stats.refracted, 10000u);
}

// Sunlight straight down past a straight edge (an occluder above and behind a
// camera that looks straight down) casts a shadow whose edge crosses one
// column of pixels, each covering a 1/16 m square of floor; `edge` is its x.
Scene shadow_edge_scene(double& edge) {
  Scene s;
  const int white = add_material(s, Spectrum(0.5));
  s.triangles.push_back({{{-10, 0, -10}, {-10, 0, 20}, {20, 0, -10}}, white});  // one triangle in view
  edge = 0.3 + 0.01 * kPi;
  add_quad(s, {-10, 2, -10}, {-10, 2, 10}, {edge, 2, 10}, {edge, 2, -10}, white);
  testing::add_directional_light(s, {0, -1, 0}, Spectrum(2.0));
  Camera c;
  c.name = "down";
  c.position = {0, 1, 0};
  c.forward = {0, -1, 0};
  c.right = {1, 0, 0};
  c.up = {0, 0, -1};
  c.yfov = kPi / 2;  // the view spans x and z in [-1, 1] on the floor
  c.aspect = 1.0;
  s.cameras.push_back(c);
  s.finalise();
  return s;
}

// The lit fraction of pixel column i (of 32) of that scene.
double lit_fraction(int i, double edge) {
  const double x0 = -1.0 + i / 16.0;
  return std::clamp((x0 + 1.0 / 16.0 - edge) * 16.0, 0.0, 1.0);
}

// That scene rendered 32 pixels wide with 4 samples per pixel.
Film render_shadow_edge(int edge_spp, bool exact_direct_view, CameraStats& stats, double& edge) {
  const Scene s = shadow_edge_scene(edge);
  const LightTransport t = trace_lights(s);
  const FootprintIndex index(t.footprints, s.triangles);
  RenderOptions ro;
  ro.width = 32;
  ro.spp = 4;
  ro.edge_spp = edge_spp;
  ro.exact_direct_view = exact_direct_view;
  return render_camera(s, index, ro, &stats);
}

constexpr double kShadowEdgeLit = 0.5 / kPi * 2.0;  // albedo / pi * E

// Edge sampling, with every pixel sampled: only the column the shadow's edge
// crosses is sampled again, to within a 16x16 grid's resolution of its exact
// lit fraction; every other pixel is exact, lit or not.
TEST(Render, EdgeSamplingRefinesOnlyTheShadowEdge) {
  const double lit = kShadowEdgeLit;
  for (const int edge_spp : {1, 256}) {
    CameraStats stats;
    double edge;
    const Film film = render_shadow_edge(edge_spp, false, stats, edge);
    EXPECT_EQ(stats.refined_pixels, edge_spp > 1 ? 32u : 0u);
    EXPECT_EQ(stats.exact_pixels, 0u);
    EXPECT_EQ(stats.samples, 32u * 32 * 4 + stats.refined_pixels * 256);
    for (int j = 0; j < 32; ++j)
      for (int i = 0; i < 32; ++i) {
        const double fraction = lit_fraction(i, edge);
        const double got = film.at(i, j).x;
        if (fraction == 0.0 || fraction == 1.0)
          ASSERT_NEAR(got, lit * fraction, 1e-12 * lit) << i << "," << j;
        else if (edge_spp > 1)
          ASSERT_NEAR(got, lit * fraction, lit / 32.0) << i << "," << j;
        else
          ASSERT_GT(std::abs(got - lit * fraction), lit / 32.0) << i << "," << j;  // 2x2 is too coarse here
      }
  }
}

// A smooth mesh is one surface to edge sampling: its triangles' edges are no
// edges of the image (its shading normals are continuous across them), so a
// smooth mirror ball against a black sky is sampled again only where its
// outline crosses a pixel; the same mesh flat-shaded, at every facet's edge.
TEST(Render, EdgeSamplingSeesASmoothMeshAsOneSurface) {
  constexpr int kWidth = 48;
  constexpr double kDistance = 4.0, kRadius = 1.0, kFov = 0.6;
  // Pixels whose centre lies within 1.5 pixels of the true sphere's outline
  // (a circle about the image's centre): the mesh's outline lies inside it by
  // far less than a pixel.
  const double outline = std::tan(std::asin(kRadius / kDistance)) / std::tan(kFov / 2.0) * kWidth / 2.0;
  std::uint64_t near_outline = 0;
  for (int j = 0; j < kWidth; ++j)
    for (int i = 0; i < kWidth; ++i)
      near_outline += std::abs(std::hypot(i + 0.5 - kWidth / 2.0, j + 0.5 - kWidth / 2.0) - outline) < 1.5;
  std::uint64_t refined[2];
  for (const bool smooth : {false, true}) {
    Scene s;
    testing::add_sphere(s, {0, 0, 0}, kRadius, 3, add_material(s, Spectrum(0.9), MaterialKind::Mirror), smooth);
    testing::add_camera(s, {0, 0, kDistance}, {0, 0, 0}, kFov, 1.0);
    s.finalise();
    const LightTransport t = trace_lights(s);  // no light: the sky is black
    RenderOptions ro;
    ro.width = kWidth;
    ro.spp = 4;
    ro.edge_spp = 16;
    CameraStats stats;
    render_camera(s, FootprintIndex(t.footprints, s.triangles), ro, &stats);
    refined[smooth] = stats.refined_pixels;
  }
  EXPECT_LE(refined[true], near_outline);
  EXPECT_GT(refined[false], 2 * near_outline) << refined[true];  // the facets' edges cover the ball
}

// The exact direct view: the same scene with no samples at all, and the
// shadow's edge column at its exact lit fraction (to rounding), whatever the
// sample counts asked for.
TEST(Render, ExactDirectViewResolvesTheShadowEdge) {
  const double lit = kShadowEdgeLit;
  CameraStats stats;
  double edge;
  const Film film = render_shadow_edge(256, true, stats, edge);
  EXPECT_EQ(stats.samples, 0u);
  EXPECT_EQ(stats.exact_pixels, 32u * 32);
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 32; ++i)
      ASSERT_NEAR(film.at(i, j).x, lit * lit_fraction(i, edge), 1e-12 * lit) << i << "," << j;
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

// The mirror-shadow scene (a floor, a box and a tilted mirror) `width` pixels
// wide, with the given camera options.
Film mirror_shadow(int width, int spp, int edge_spp, bool exact, bool specular, CameraStats* stats = nullptr) {
  static const Scene s = load_gltf(data_dir() + "/refs/s3_mirror_shadow.gltf");
  static const LightTransport t = trace_lights(s);
  static const FootprintIndex index(t.footprints, s.triangles);
  RenderOptions ro;
  ro.width = width;
  ro.spp = spp;
  ro.edge_spp = edge_spp;
  ro.exact_direct_view = exact;
  ro.specular_view = specular;
  return render_camera(s, index, ro, stats);
}

double rel_rmse(const Film& a, const Film& b) {
  return compare(a, b, std::vector<unsigned char>(b.pixels.size(), 1)).rel_rmse;
}

// Pixels that see the floor and the mirror together are the exact integral
// over the floor's part plus the samples' mean over the mirror's, weighted by
// its area: against a densely sampled image, closer than sampling alone gets.
TEST(Render, ExactDirectViewAgreesWithDenseSampling) {
  const Film dense = mirror_shadow(80, 1024, 16384, false, true);
  CameraStats stats;
  const Film exact = mirror_shadow(80, 16, 64, true, true, &stats);
  const Film sampled = mirror_shadow(80, 16, 64, false, true);
  const double e_exact = rel_rmse(exact, dense), e_sampled = rel_rmse(sampled, dense);
  std::printf("against 1024/16384 samples: exact view %.5f, sampled %.5f; %llu of %zu pixels exact\n", e_exact,
              e_sampled, (unsigned long long)stats.exact_pixels, exact.pixels.size());
  // Measured: 0.0017 and 0.0122 (the dense image's own error included).
  EXPECT_LT(e_exact, 0.004);
  EXPECT_LT(e_exact, 0.25 * e_sampled);
  EXPECT_GT(stats.exact_pixels, exact.pixels.size() / 2);
  EXPECT_LT(stats.exact_pixels, exact.pixels.size());  // and some see the mirror
}

// Without the view through mirrors: the pixels that see only the floor are
// the same bits, the ones that see only the mirror are black, and the rest
// lie between.
TEST(Render, DirectPathsOnlyBlackenWhatMirrorsShow) {
  CameraStats stats;
  const Film all = mirror_shadow(80, 16, 64, true, true, &stats);
  const Film direct = mirror_shadow(80, 16, 64, true, false);
  const Film direct_sampled = mirror_shadow(80, 16, 64, false, false);
  std::size_t same = 0, black = 0, darker = 0;
  for (std::size_t i = 0; i < all.pixels.size(); ++i) {
    const Spectrum &a = all.pixels[i], &d = direct.pixels[i];
    same += a == d;
    black += d == Spectrum(0.0) && a != Spectrum(0.0);
    darker += a != d && d != Spectrum(0.0);
    for (int c = 0; c < 3; ++c) EXPECT_LE(d[c], a[c] * (1 + 1e-12)) << i;
  }
  EXPECT_GE(same, stats.exact_pixels);
  EXPECT_GT(black, 100u);
  EXPECT_GT(darker, 10u);  // the mirror's outline
  EXPECT_LT(rel_rmse(direct, direct_sampled), 0.02);
}

}  // namespace
}  // namespace frustra
