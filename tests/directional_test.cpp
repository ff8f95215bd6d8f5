// Directional lights: prism beams with the apex at infinity. Parallel light is
// where frustra is exact without any fitting (mirrors and flat refractions keep
// it parallel), so these checks are analytic to rounding.
#include "frustra/camera.h"
#include "frustra/lights.h"
#include "surface_optics.h"
#include "frustra/renderer.h"
#include "frustra/tracer.h"
#include "support/reference.h"
#include "support/scene_builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace frustra {
namespace {

using testing::add_camera;
using testing::add_directional_light;
using testing::add_material;
using testing::add_outward;
using testing::add_quad;

// The prism covers the scene's box as seen along the light, and no more than
// the box's outline (plus its documented margin).
TEST(Directional, PrismCoversTheSceneOutline) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> d(-1, 1);
  Bounds3 box;
  box.extend(Vec3(-1.0, -0.5, -2.0));
  box.extend(Vec3(3.0, 1.5, 0.5));
  for (int trial = 0; trial < 50; ++trial) {
    Light l;
    l.kind = LightKind::Directional;
    l.direction = glm::normalize(Vec3(d(rng), d(rng), d(rng)));
    l.intensity = Spectrum(2.0);
    const std::vector<Beam> beams = primary_beams(l, 0, box);
    ASSERT_EQ(beams.size(), 1u);
    const Beam& b = beams[0];
    ASSERT_TRUE(b.apex.at_infinity);
    for (int c = 0; c < 8; ++c) EXPECT_TRUE(cone_contains(b.base(), b.apex, box.corner(c))) << trial;
    // The outline of a box is the sum of its three faces' projections.
    const Vec3 e = box.hi - box.lo, w = glm::abs(l.direction);
    const double outline = e.y * e.z * w.x + e.x * e.z * w.y + e.x * e.y * w.z;
    EXPECT_NEAR(beam_measure(b.base(), b.apex), outline, 1e-7 * outline) << trial;
  }
  Light axis;
  axis.kind = LightKind::Directional;
  axis.direction = {0, -1, 0};
  EXPECT_TRUE(primary_beams(axis, 0, Bounds3{}).empty());  // nothing to light
}

// Sunlight on a floor with a square occluder: the shadow is the occluder's
// parallel projection, and every watt is where the geometry puts it.
TEST(Directional, ExactParallelShadow) {
  Scene s;
  const int white = add_material(s, Spectrum(0.8));
  const double half = 0.3, ho = 0.5, E = 3.0;
  add_quad(s, {-2, 0, -2}, {-2, 0, 2}, {2, 0, 2}, {2, 0, -2}, white);
  add_quad(s, {-half, ho, -half}, {-half, ho, half}, {half, ho, half}, {half, ho, -half}, white);
  const Vec3 dir = glm::normalize(Vec3(0.3, -1.0, 0.2));
  add_directional_light(s, dir, Spectrum(E));
  s.finalise();
  const LightTransport t = trace_lights(s);
  const double cos_t = -dir.y;
  double floor_flux = 0.0, occluder_flux = 0.0, leaked = 0.0;
  for (const Footprint& f : t.footprints) {
    ASSERT_TRUE(f.apex.at_infinity);
    for (const PolygonView p : f.pieces) {
      (f.triangle < 2 ? floor_flux : occluder_flux) += E * cos_t * area(p);
      if (f.triangle >= 2) continue;
      // Lit floor pieces lie outside the shadow square (the occluder moved
      // along the light onto the floor), touching it at most. Rounding may
      // leave slivers of width 1e-16 along the occluder's inner diagonal,
      // where a constructed vertex is not exactly on the cutting plane.
      const Vec3 shift = dir * (ho / cos_t);
      const Vec3 c = p.centroid();
      if (std::abs(c.x - shift.x) < half * (1 - 1e-9) && std::abs(c.z - shift.z) < half * (1 - 1e-9))
        leaked += area(p);
    }
  }
  EXPECT_LE(leaked, 1e-15);
  const double occluder = 4 * half * half;
  EXPECT_NEAR(occluder_flux, E * cos_t * occluder, 1e-12 * occluder_flux);
  EXPECT_NEAR(floor_flux, E * cos_t * (16.0 - occluder), 1e-12 * floor_flux);
  const LedgerEntry e = t.ledger.total();
  EXPECT_NEAR(sum(e.deposited), 3.0 * E * cos_t * 16.0, 1e-12 * sum(e.deposited));
  EXPECT_LE(e.rel_imbalance(), 1e-12);
  EXPECT_GT(sum(e.escaped), 0.0);  // the box's outline is wider than the floor's
}

// The camera sees L = albedo / pi * E cos(theta) everywhere on a sunlit floor:
// exactly in every pixel wholly on it, and that times the part it covers in the
// pixels on its far edge (the sky beyond is black).
TEST(Directional, SunlitFloorRadiance) {
  Scene s;
  const int white = add_material(s, Spectrum(0.5, 0.8, 0.25));
  add_quad(s, {-4, 0, -4}, {-4, 0, 4}, {4, 0, 4}, {4, 0, -4}, white);
  const Vec3 dir = glm::normalize(Vec3(-0.5, -1.0, 0.4));
  add_directional_light(s, dir, Spectrum(2.0));
  add_camera(s, {0, 2, 3}, {0, 0, 0}, 0.8, 4.0 / 3.0);
  s.finalise();
  const Film film = testing::render_scene(s, 64, 4);
  const Spectrum want = Spectrum(0.5, 0.8, 0.25) / kPi * 2.0 * -dir.y;
  // Whether the ray through image point (x, y) meets the floor.
  auto on_floor = [&](double x, double y) {
    const Ray r = camera_ray(s.cameras[0], film.width, film.height, x, y);
    if (!(r.dir.y < 0.0)) return false;
    const Vec3 p = r.origin - r.dir * (r.origin.y / r.dir.y);
    return std::abs(p.x) <= 4.0 && std::abs(p.z) <= 4.0;
  };
  int whole = 0, partial = 0;
  for (int j = 0; j < film.height; ++j)
    for (int i = 0; i < film.width; ++i) {
      const Spectrum& px = film.at(i, j);
      const int corners = on_floor(i, j) + on_floor(i + 1, j) + on_floor(i, j + 1) + on_floor(i + 1, j + 1);
      if (corners == 4) {
        ++whole;
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(px[c], want[c], 1e-12 * want[c]) << i << "," << j;
      } else if (corners > 0) {
        ++partial;
        for (int c = 0; c < 3; ++c) {
          EXPECT_GT(px[c], 0.0) << i << "," << j;
          EXPECT_LT(px[c], want[c]) << i << "," << j;
        }
      } else {
        EXPECT_EQ(px, Spectrum(0.0)) << i << "," << j;
      }
    }
  EXPECT_GT(whole, 64 * 48 / 3);
  EXPECT_GT(partial, 0);
}

// Total internal reflection: sunlight falls straight down into a right-angle
// glass prism (ior 1.5, critical angle 41.8 degrees) and meets its hypotenuse at
// 45 degrees, so all of it turns sideways and leaves through the vertical face.
// Every inner path meets the hypotenuse at 45 degrees again, so the floor under
// the prism gets nothing, and the wall beside it gets E A T^2 / (1 - R^2)
// (T = 1 - R, R = 0.04 at normal incidence): the slab's series, exactly.
TEST(Directional, RightAnglePrismReflectsTotally) {
  Scene s;
  const int white = add_material(s, Spectrum(0.8));
  const int glass = add_material(s, Spectrum(1.0), MaterialKind::Glass);
  s.materials[glass].ior = 1.5;
  s.materials[glass].thin_walled = false;
  add_quad(s, {-1.5, -0.5, -1}, {-1.5, -0.5, 1}, {1.5, -0.5, 1}, {1.5, -0.5, -1}, white);  // floor
  add_quad(s, {2, -0.5, -1}, {2, -0.5, 1}, {2, 1.5, 1}, {2, 1.5, -1}, white);  // wall, facing -x
  // Cross-section: top (0,1)-(1,1), vertical face x = 1, hypotenuse (0,1)-(1,0).
  const Vec3 inside(2.0 / 3.0, 2.0 / 3.0, 0.0);
  const Vec3 a0(0, 1, -0.5), b0(1, 1, -0.5), c0(1, 0, -0.5), a1(0, 1, 0.5), b1(1, 1, 0.5), c1(1, 0, 0.5);
  for (auto [p, q, r] : {std::array{a0, b0, b1}, {a0, b1, a1}, {b0, c0, c1}, {b0, c1, b1}, {a0, c0, c1},
                         {a0, c1, a1}, {a0, b0, c0}, {a1, b1, c1}})
    add_outward(s, p, q, r, inside, glass);
  const double E = 1.0;
  add_directional_light(s, {0, -1, 0}, Spectrum(E));
  s.finalise();
  TraceOptions opt;
  opt.min_flux = 0.0;
  opt.max_depth = 40;  // 0.04^(2 * 7) is far below rounding
  const LightTransport t = trace_lights(s, opt);
  const double r = 0.04, top_area = 1.0;
  double floor = 0.0, wall = 0.0;
  for (const Footprint& f : t.footprints) {
    const Vec3 n = glm::normalize(s.triangles[f.triangle].normal());
    for (const PolygonView p : f.pieces) {
      const double flux = f.intensity.x * std::abs(glm::dot(n, f.apex.p)) * area(p);
      (f.triangle < 2 ? floor : wall) += flux;
      if (f.triangle < 2) {
        const Vec3 c = p.centroid();
        EXPECT_FALSE(c.x > 1e-9 && c.x < 1 - 1e-9 && std::abs(c.z) < 0.5 - 1e-9)
            << "light under the prism at " << c.x << ", " << c.z;
      }
    }
  }
  EXPECT_NEAR(floor, E * (6.0 - 1.0), 1e-12);
  EXPECT_NEAR(wall, E * top_area * (1 - r) * (1 - r) / (1 - r * r), 1e-12);
  EXPECT_LE(t.ledger.total().rel_imbalance(), 1e-12);
  EXPECT_GT(t.stats.refracted, 0u);
}

// A flat glass surface of 7,200 triangles over a floor, in sunlight: the
// primary beam is quartered many times against it, and the fragments its
// quarters cut from the surface must carry their light on, however small
// (judged as part of the unquartered beam). The floor under the surface is
// then lit evenly, E (1 - R) cos, with no holes.
TEST(Directional, FinelyTessellatedWaterLeavesNoHoles) {
  Scene s;
  const int white = add_material(s, Spectrum(0.8));
  add_quad(s, {-1.5, 0, -1.5}, {-1.5, 0, 1.5}, {1.5, 0, 1.5}, {1.5, 0, -1.5}, white);
  const int water = add_material(s, Spectrum(1.0), MaterialKind::Glass);
  s.materials[water].ior = 1.33;
  s.materials[water].thin_walled = false;
  // A wide deck around it makes the light's flux large against each water
  // triangle's, so that slivers of quarters fall under the threshold.
  add_quad(s, {-5, 0.6, -5}, {-5, 0.6, -1.5}, {5, 0.6, -1.5}, {5, 0.6, -5}, white);
  add_quad(s, {-5, 0.6, 1.5}, {-5, 0.6, 5}, {5, 0.6, 5}, {5, 0.6, 1.5}, white);
  const int n = 60;
  auto at = [&](int i) { return -1.5 + 3.0 * i / n; };
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k)
      add_quad(s, {at(i), 0.6, at(k)}, {at(i), 0.6, at(k + 1)}, {at(i + 1), 0.6, at(k + 1)}, {at(i + 1), 0.6, at(k)},
               water);
  const Vec3 sun = glm::normalize(Vec3(0.3, -1.0, 0.2));
  add_directional_light(s, sun, Spectrum(1.0));
  s.finalise();
  const LightTransport t = trace_lights(s);
  EXPECT_GT(t.stats.subdivided, 100u);
  const FootprintIndex index(t.footprints, s.triangles);
  const double cos_i = -sun.y, r = fresnel_dielectric(cos_i, 1.0, 1.33);
  // Parallel light keeps its flux per cross-section through a flat interface:
  // on the floor, E (1 - R) times the incident cosine.
  const double want = (1 - r) * cos_i;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  for (int k = 0; k < 4000; ++k) {
    const Vec3 x(u(rng), 0.0, u(rng));
    const int tri = x.z >= x.x ? 0 : 1;  // the floor's two triangles (the deck's are 2-5)
    ASSERT_NEAR(index.irradiance(s, tri, x, true).x, want, 1e-9) << "at " << x.x << ", " << x.z;
  }
}

// A dense closed mesh far smaller than the scene (a 6,000-triangle ball on a
// 4 m floor) lies wholly inside one quarter of the sun's beam for several
// quarterings in a row: its candidates do not thin out from one level to the
// next, but the other quarters do, and a few levels down the ball straddles
// the quarters. Quartering must go on until the splits are small (a split of
// all 6,000 costs 36M pair tests: the 78k-triangle assets that never finished
// had splits of 31k), and the light must land as without any quartering.
TEST(Directional, DenseMeshInOneQuarterIsQuarteredDown) {
  Scene s;
  const int white = add_material(s, Spectrum(0.8));
  add_quad(s, {-2, 0, -2}, {-2, 0, 2}, {2, 0, 2}, {2, 0, -2}, white);
  const int rings = 40, segments = 80;  // 6,240 triangles
  const Vec3 centre(0.37, 0.0502, 0.21);
  const double r = 0.05;
  auto at = [&](int i, int j) {
    const double th = kPi * i / rings, ph = 2 * kPi * j / segments;
    return centre + r * Vec3(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
  };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      if (i > 0) add_outward(s, at(i, j), at(i, j + 1), at(i + 1, j + 1), centre, white);
      if (i + 1 < rings) add_outward(s, at(i, j), at(i + 1, j + 1), at(i + 1, j), centre, white);
    }
  const Vec3 dir = glm::normalize(Vec3(0.3, -1.0, 0.2));
  const double E = 3.0, cos_t = -dir.y;
  add_directional_light(s, dir, Spectrum(E));
  s.finalise();
  ASSERT_GT(s.triangles.size(), 6000u);
  std::size_t largest = 0;
  TraceOptions options;
  options.on_split = [&](const SplitEvent& e) { largest = std::max(largest, e.candidates.size()); };
  options.threads = 1;
  const LightTransport t = trace_lights(s, options);
  EXPECT_LE(largest, 1024u);  // the tracer's kQuarteringPaysAbove
  EXPECT_GT(t.stats.subdivided, 20u);
  // Everything within the floor's outline lands on the floor or the ball.
  const LedgerEntry e = t.ledger.total();
  EXPECT_NEAR(sum(e.deposited), 3.0 * E * cos_t * 16.0, 1e-12 * sum(e.deposited));
  EXPECT_LE(sum(e.absorbed), 1e-12 * sum(e.deposited));
  EXPECT_LE(e.rel_imbalance(), 1e-12);
}

}  // namespace
}  // namespace frustra
