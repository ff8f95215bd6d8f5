#include "frustra/footprints.h"
#include "frustra/gltf_loader.h"
#include "frustra/image_io.h"
#include "surface_optics.h"
#include "ray_field.h"
#include "frustra/renderer.h"
#include "frustra/tracer.h"
#include "support/reference.h"
#include "support/scene_builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace frustra {
namespace {

using testing::add_material;
using testing::add_point_light;
using testing::add_quad;
using testing::render_against_reference;

TEST(Optics, FresnelKnownValues) {
  // Normal incidence: ((n1 - n2) / (n1 + n2))^2.
  EXPECT_NEAR(fresnel_dielectric(1.0, 1.0, 1.5), 0.04, 1e-15);
  EXPECT_NEAR(fresnel_dielectric(1.0, 1.5, 1.0), 0.04, 1e-15);
  // Brewster's angle: the p-polarised part vanishes, R = rs^2 / 2.
  const double tb = std::atan(1.5), ci = std::cos(tb), ct = std::cos(kPi / 2 - tb);
  const double rs = (ci - 1.5 * ct) / (ci + 1.5 * ct);
  EXPECT_NEAR(fresnel_dielectric(ci, 1.0, 1.5), 0.5 * rs * rs, 1e-15);
  // Past the critical angle (41.81 degrees from glass into air): total reflection.
  EXPECT_EQ(fresnel_dielectric(std::cos(0.74), 1.5, 1.0), 1.0);
  EXPECT_FALSE(refract({std::sin(0.74), -std::cos(0.74), 0}, {0, 1, 0}, 1.5, 1.0));
  EXPECT_LT(fresnel_dielectric(std::cos(0.72), 1.5, 1.0), 1.0);
  // Snell's law.
  const Vec3 t = *refract({std::sin(0.5), -std::cos(0.5), 0}, {0, 1, 0}, 1.0, 1.5);
  EXPECT_NEAR(1.5 * t.x, std::sin(0.5), 1e-15);
  // A thin sheet transmits (1 - R)^2 / (1 - R^2) = (1 - R) / (1 + R).
  EXPECT_NEAR(1.0 - fresnel_thin_sheet(1.0, 1.5), 0.96 / 1.04, 1e-15);
}

TEST(Optics, VirtualApexOfAPlanarInterface) {
  // Paraxial rays from a point at height h refract into glass as if from h n.
  const Vec3 src(0.0, 1.0, 0.0);
  std::vector<Vec3> points, dirs;
  for (Vec3 q : {Vec3(-1e-3, 0, -1e-3), Vec3(1e-3, 0, -1e-3), Vec3(0, 0, 1e-3)}) {
    points.push_back(q);
    dirs.push_back(*refract(glm::normalize(q - src), {0, 1, 0}, 1.0, 1.5));
  }
  const FittedApex fit = fit_virtual_apex(points, dirs);
  EXPECT_NEAR(fit.apex.p.y, 1.5, 1e-5);
  EXPECT_FALSE(fit.converging);
  EXPECT_LT(fit.error, 1e-6);
}

TEST(Optics, PencilFitRecoversAPointAndFitsNearlyParallelRays) {
  const std::vector<Vec3> points{{-1e-2, 0, -1e-2}, {1e-2, 0, -5e-3}, {2e-3, 0, 1e-2}};
  // Rays through one point, leaving it or on their way to it: found exactly.
  for (const double y : {0.3, -0.3, 2e3, -2e3}) {
    const Vec3 p(0.05, y, -0.02);
    std::vector<Vec3> dirs;
    for (const Vec3& q : points) dirs.push_back(glm::normalize(y > 0 ? q - p : p - q));
    const FittedApex fit = fit_pencil(points, dirs);
    EXPECT_EQ(fit.converging, y < 0) << y;
    EXPECT_NEAR(glm::length(fit.apex.p - p), 0.0, 1e-9 * std::abs(y)) << y;
    EXPECT_LT(fit.error, 1e-12) << y;
  }
  // Parallel rays: an apex at infinity, or one so far that it is one.
  const std::vector<Vec3> parallel(3, glm::normalize(Vec3(0.1, -1, 0.2)));
  const FittedApex par = fit_pencil(points, parallel);
  EXPECT_LT(par.error, 1e-12);
  // A saddle-shaped pencil, all but parallel, as a gently rippled surface
  // refracts the sun: curvatures kx and kz across the rays. The lines'
  // nearest point fits it badly (it lies near the surface); the pencil's
  // apex misses no ray by much more than the astigmatism, |kx - kz| / 2 over
  // the pencil's half-width.
  const double kx = 0.01, kz = -0.012;
  std::vector<Vec3> saddle;
  for (const Vec3& q : points) saddle.push_back(glm::normalize(Vec3(kx * q.x, -1.0, kz * q.z)));
  const FittedApex lines = fit_virtual_apex(points, saddle), pencil = fit_pencil(points, saddle);
  std::printf("saddle: lines' nearest point misses by %.3g, the pencil's apex by %.3g\n", lines.error, pencil.error);
  EXPECT_LT(pencil.error, 0.5 * std::abs(kx - kz) * 1.5e-2);
  EXPECT_LT(pencil.error, 0.2 * lines.error);  // measured: 1.5e-4 and 1.25e-3
}

// A small glass slab (or thin sheet) far under a point light, so every ray
// meets it within 1e-4 rad of normal incidence: the floor below loses exactly
// the slab's flux times 1 - (1 - R)^2 / (1 - R^2), all inner bounces summed.
double floor_loss(MaterialKind kind, bool solid, double& slab_flux) {
  auto make = [&](bool with_slab) {
    Scene s;
    const int white = add_material(s, Spectrum(0.8));
    add_quad(s, {-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}, white);
    if (with_slab) {
      const int g = add_material(s, Spectrum(1.0), kind);
      s.materials[g].thin_walled = !solid;
      const double a = 1e-3, top = 0.2, bottom = 0.2 - 1e-6;  // thin: rays drift ~1e-10 sideways
      add_quad(s, {-a, top, -a}, {-a, top, a}, {a, top, a}, {a, top, -a}, g);
      // The two interfaces of the slab. (Its 1e-6 rim adds nothing but slivers:
      // with it the test holds too, but traces 850k beams.)
      if (solid) add_quad(s, {-a, bottom, -a}, {a, bottom, -a}, {a, bottom, a}, {-a, bottom, a}, g);
      const ConvexPolygon face{{{-a, top, -a}, {-a, top, a}, {a, top, a}, {a, top, -a}}};
      slab_flux = solid_angle(face, {0, 20, 0});
    }
    add_point_light(s, {0, 20, 0}, Spectrum(1.0));
    s.finalise();
    TraceOptions opt;
    opt.min_flux = 0.0;
    opt.max_depth = 10;  // R^10 ~ 1e-14: the bounces left out do not show
    const LightTransport t = trace_lights(s, opt);
    EXPECT_LE(t.ledger.total().rel_imbalance(), 1e-12);
    return t.ledger.total().deposited.x;
  };
  const double without = make(false), with = make(true);
  return (without - with) / slab_flux;
}

TEST(Glass, SlabAtNormalIncidenceSumsItsInnerBounces) {
  const double r = 0.04, passes = (1 - r) * (1 - r) / (1 - r * r);
  double flux;
  EXPECT_NEAR(floor_loss(MaterialKind::Glass, true, flux), 1.0 - passes, 1e-6);
}

TEST(Glass, ThinSheetTransmitsUndeviated) {
  const double r = 0.04, passes = (1 - r) * (1 - r) / (1 - r * r);
  double flux;
  EXPECT_NEAR(floor_loss(MaterialKind::Glass, false, flux), 1.0 - passes, 1e-6);
}

TEST(RayField, RaysAlongASharedEdgeDependOnThatEdgeOnly) {
  // Two triangles share the edge a-b; their third rays differ wildly. On the
  // edge both give the same ray (to rounding), so light leaving them tiles.
  const Vec3 a(0, 0, 0), b(1, 0.2, 0), c(0.3, 1, 0.1), d(0.6, -1, -0.1);
  const Vec3 ra = glm::normalize(Vec3(0.1, -1, 0.05)), rb = glm::normalize(Vec3(-0.2, -1, 0));
  const std::vector<Vec3> left{ra, rb, glm::normalize(Vec3(1, -1, 1))};
  const std::vector<Vec3> right{rb, ra, glm::normalize(Vec3(-1, -0.2, 0))};
  const ConvexPolygon l{{a, b, c}}, r{{b, a, d}};
  for (double s : {0.0, 0.1, 0.37, 0.5, 0.93, 1.0}) {
    const Vec3 x = a + (b - a) * s;
    const Vec3 dl = interpolate_ray(l, left, x), dr = interpolate_ray(r, right, x);
    EXPECT_LT(glm::length(dl - dr), 1e-15) << s;
    EXPECT_LT(glm::length(dl - glm::normalize(ra * (1 - s) + rb * s)), 1e-15) << s;
  }
  // Inside, every ray of the three counts.
  const Vec3 inside = (a + b + c) / 3.0;
  EXPECT_GT(glm::length(interpolate_ray(l, left, inside) - glm::normalize(ra + rb)), 0.1);
}

TEST(RayField, HitsOnAPlane) {
  const ConvexPolygon origins{{{0, 1, 0}, {1, 1, 0}, {0, 1, 1}}};
  const std::vector<Vec3> down{{0, -1, 0}, {0, -2, 0}, {1, -1, 0}};
  const auto hits = ray_hits(origins, down, {5, 0, 5}, {0, 1, 0});
  ASSERT_TRUE(hits);
  EXPECT_EQ(hits->v[0], Vec3(0, 0, 0));
  EXPECT_EQ(hits->v[1], Vec3(1, 0, 0));
  EXPECT_EQ(hits->v[2], Vec3(1, 0, 1));
  // Along the plane, or away from it: no hits.
  EXPECT_FALSE(ray_hits(origins, std::vector<Vec3>{{0, -1, 0}, {1, 0, 0}, {0, -1, 0}}, {0, 0, 0}, {0, 1, 0}));
  EXPECT_FALSE(ray_hits(origins, std::vector<Vec3>{{0, -1, 0}, {0, 1, 0}, {0, -1, 0}}, {0, 0, 0}, {0, 1, 0}));
  // The apex's rays.
  const auto cone = ray_hits(origins, Apex(Vec3(0, 2, 0)), false, {0, 0, 0}, {0, 1, 0});
  ASSERT_TRUE(cone);
  EXPECT_EQ(cone->v[1], Vec3(2, 0, 0));
}

// The exact irradiance under a thick glass slab (a point light over it, the
// floor under it, one pass through both faces: refracted twice). The rays a
// flat interface refracts from a point do not meet in one; with a fitted apex
// alone, neighbouring beams overlapped or left gaps on the floor (100% off
// at any subdivision). With the true rays the error is that of cutting: it
// falls as the pieces shrink.
TEST(Glass, ThroughAThickSlabTheIrradianceIsExact) {
  const double h = 3.0, top = 2.0, bottom = 1.5, ior = 1.5, a = 3.0;
  Scene s;
  const int white = add_material(s, Spectrum(0.8));
  add_quad(s, {-20, 0, -20}, {-20, 0, 20}, {20, 0, 20}, {20, 0, -20}, white);
  const int g = add_material(s, Spectrum(1.0), MaterialKind::Glass);
  s.materials[g].thin_walled = false;
  s.materials[g].ior = ior;
  add_quad(s, {-a, top, -a}, {-a, top, a}, {a, top, a}, {a, top, -a}, g);
  add_quad(s, {-a, bottom, -a}, {a, bottom, -a}, {a, bottom, a}, {-a, bottom, a}, g);
  add_point_light(s, {0, h, 0}, Spectrum(1.0));
  s.finalise();
  // The floor's distance from the axis of a ray leaving the light at angle t.
  auto offset = [&](double t) {
    return (h - top + bottom) * std::tan(t) + (top - bottom) * std::tan(std::asin(std::sin(t) / ior));
  };
  auto exact = [&](double rho) {
    double lo = 0.0, hi = 1.5;
    for (int i = 0; i < 100; ++i) (offset(0.5 * (lo + hi)) < rho ? lo : hi) = 0.5 * (lo + hi);
    const double t = 0.5 * (lo + hi), inside = std::asin(std::sin(t) / ior), dt = 1e-6;
    const double transmitted =
        (1 - fresnel_dielectric(std::cos(t), 1.0, ior)) * (1 - fresnel_dielectric(std::cos(inside), ior, 1.0));
    return transmitted * std::sin(t) / (rho * (offset(t + dt) - offset(t - dt)) / (2 * dt));
  };
  struct Error {
    double worst = 0.0, rms = 0.0;
  };
  auto error = [&](int subdivision) {
    TraceOptions opt;
    opt.max_depth = 2;  // light, top, bottom: the inner bounces are truncated
    opt.max_fragment_subdivision = subdivision;
    const LightTransport t = trace_lights(s, opt);
    EXPECT_LE(t.ledger.total().rel_imbalance(), 1e-12);
    const FootprintIndex index(t.footprints, s.triangles);
    Error e;
    int n = 0;
    for (double rho = 0.03; rho < 2.0; rho += 0.049)
      for (double phi = 0.1; phi < 6.28; phi += 0.41) {
        const Vec3 x(rho * std::cos(phi), 0.0, rho * std::sin(phi));
        const int tri = x.x <= x.z ? 0 : 1;  // the floor's two triangles meet along x = z
        const double rel = index.irradiance(s, tri, x, true).x / exact(rho) - 1.0;
        e.worst = std::max(e.worst, std::abs(rel));
        e.rms += rel * rel;
        ++n;
      }
    e.rms = std::sqrt(e.rms / n);
    return e;
  };
  const Error coarse = error(2), fine = error(3);
  std::printf("slab: subdivision 2: worst %.4f rms %.4f; 3: worst %.4f rms %.4f\n", coarse.worst, coarse.rms,
              fine.worst, fine.rms);
  // Measured 0.071 and 0.034 (the fitted apex alone, cut twice: 1.04 and
  // 0.26 over a sparser grid, from gaps and overlaps). What is left: the octant beams through the slab's top are wide
  // (up to 71 degrees), and where a piece meets two smaller ones the refracted
  // ray at their common corner is not its sides' interpolation (1.24 at one
  // point of 1,600 after two cuts).
  EXPECT_LT(fine.worst, 0.08);
  EXPECT_LT(fine.rms, 0.04);
  EXPECT_LT(fine.rms, 0.5 * coarse.rms);
}

// Cutting a glass fragment into pieces to meet the tolerance must not cull
// the light that leaves it. A wide slab close under a point light (incidence up
// to 35 degrees, so every piece is subdivided to the cap): with the pieces of a
// fragment each below the flux threshold, but the fragments above it, the floor
// must receive what it receives when nothing is cut. (Before the threshold
// judged pieces as parts of their uncut fragment one generation down, the
// pieces' exit beams were culled: the floor lost 84% of the slab's light.)
TEST(Glass, SubdividingForAccuracyDoesNotCullLight) {
  Scene s;
  const int white = add_material(s, Spectrum(0.8));
  add_quad(s, {-50, 0, -50}, {-50, 0, 50}, {50, 0, 50}, {50, 0, -50}, white);
  const int g = add_material(s, Spectrum(1.0), MaterialKind::Glass);
  s.materials[g].thin_walled = false;
  const double a = 0.5, top = 1.0, bottom = 0.9;
  add_quad(s, {-a, top, -a}, {-a, top, a}, {a, top, a}, {a, top, -a}, g);
  add_quad(s, {-a, bottom, -a}, {a, bottom, -a}, {a, bottom, a}, {-a, bottom, a}, g);
  const Vec3 light(0.05, 2.0, 0.02);  // off the octant planes: the primary beams cut the slab unevenly
  add_point_light(s, light, Spectrum(1.0));
  s.finalise();
  const ConvexPolygon face{{{-a, top, -a}, {-a, top, a}, {a, top, a}, {a, top, -a}}};
  const double slab = solid_angle(face, light);  // W: the light's intensity is 1 W/sr
  auto run = [&](int subdivision) {
    TraceOptions opt;
    opt.tolerance = 1e-9;  // always cut, to the cap
    opt.max_fragment_subdivision = subdivision;
    // Between a fragment's flux (a part of the slab's, cut by the light's
    // eight primary beams) and a piece's (1/64 of its fragment's).
    opt.min_flux = slab / (4.0 * kPi) / 64.0;
    const LightTransport t = trace_lights(s, opt);
    EXPECT_LE(t.ledger.total().rel_imbalance(), 1e-12);
    return t;
  };
  const LightTransport whole = run(0), cut = run(3);
  EXPECT_GT(cut.stats.refracted, 16 * whole.stats.refracted);  // the pieces were traced
  const LedgerEntry w = whole.ledger.total(), c = cut.ledger.total();
  // What may differ: where each piece samples its Fresnel factor (it varies by
  // 0.003 over the slab), and the inner bounces, judged on their own flux
  // (R^2 of the slab's light). Measured: 4e-4 of the slab's light, both.
  EXPECT_NEAR(c.deposited.x, w.deposited.x, 2e-3 * slab);
  EXPECT_LE(c.culled.x, w.culled.x + 2e-3 * slab);
}

// Issue 3, test 1: the faceted glass sphere against the independent reference,
// rel_rmse <= 3% and |rel_bias| <= 1% asked, with the defaults. Measured 1.71%
// (the reference's own noise is 1.27%), and 1.54% on the reference's own light
// paths (L S* D E: in the pixels at the ball's outline the reference leaves
// the view through the ball out). Its caustic's focus is 45 times the mean
// radiance: with every pixel sampled (16, 64 at edges) it was 2.10%, and 3.6%
// before refracted beams kept their true rays.
TEST(Glass, GlassSphereCausticAgainstReference) {
  const auto run = render_against_reference("s2_glass_sphere");
  const FilmDifference& d = run.difference;
  testing::print_difference("glass_sphere", d, 0.0127);
  testing::print_difference("glass_sphere, L S* D E", run.direct_paths, 0.0127);
  EXPECT_GT(run.transport.stats.refracted, 1000u);
  EXPECT_LE(run.transport.ledger.total().rel_imbalance(), 1e-12);
  EXPECT_LE(d.rel_rmse, 0.019);
  EXPECT_LE(std::abs(d.rel_bias), 0.01);
  EXPECT_LE(run.direct_paths.rel_rmse, 0.017);
  EXPECT_LE(std::abs(run.direct_paths.rel_bias), 0.01);
}

// The beam budget on the faceted glass ball (50k beams split without one):
// a budget that bites bounds the beams its spawned beams may split, books what
// it leaves untraced as truncated (the ledger still balancing), cuts the same
// beams on any number of threads, and loses less light the larger it is. A
// huge one cuts only the slivers that carry next to nothing (a beam may spend
// its share of the budget by flux, and rounding slivers carry 1e-19 of it).
TEST(Glass, BeamBudgetBoundsTheTreeAndBooksTheRest) {
  const Scene s = load_gltf(testing::data_dir() + "/refs/s2_glass_sphere.gltf");
  auto run = [&](std::uint64_t max_beams, int threads) {
    TraceOptions o;
    o.max_beams = max_beams;
    o.threads = threads;
    return trace_lights(s, o);
  };
  const LightTransport free = run(0, 0), roomy = run(std::uint64_t(1) << 62, 0);
  const LedgerEntry r = roomy.ledger.total();
  EXPECT_LE(sum(r.truncated), 1e-12 * sum(r.emitted));
  EXPECT_NEAR(sum(r.deposited), sum(free.ledger.total().deposited), 1e-12 * sum(r.emitted));
  EXPECT_LE(roomy.stats.beams, free.stats.beams);
  EXPECT_GT(free.stats.beams, 40000u);

  double lost_before = INFINITY;
  for (const std::uint64_t budget : {20000, 200000, 2000000}) {
    const LightTransport one = run(budget, 1), two = run(budget, 2);
    const LedgerEntry e = one.ledger.total();
    EXPECT_LE(e.rel_imbalance(), 1e-12);
    EXPECT_GT(one.stats.over_budget, 0u) << budget;
    // Every split takes one of the budget, except those of the primary beams'
    // quarters, which are always traced.
    EXPECT_LE(one.stats.beams, budget + one.stats.subdivided * 4) << budget;
    EXPECT_LT(one.stats.beams, free.stats.beams) << budget;
    EXPECT_EQ(two.stats.beams, one.stats.beams);
    EXPECT_EQ(two.ledger.total().truncated, e.truncated);
    EXPECT_EQ(two.ledger.total().deposited, e.deposited);
    // Nothing here reaches the depth cap: all that is truncated is the budget's.
    EXPECT_GT(sum(e.truncated), 0.0);
    EXPECT_EQ(free.stats.truncated, 0u);
    const double lost = sum(e.truncated);
    EXPECT_LT(lost, lost_before) << budget;
    lost_before = lost;
  }
}

}  // namespace
}  // namespace frustra
