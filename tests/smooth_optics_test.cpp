// The light pass on smooth surfaces: each ray reflects and refracts at the
// shading normal where it meets the surface, so a tessellated lens or dish
// focuses light as the true surface would, to a real point in front of it
// (converging beams) and on past it. Checked against closed-form optics.
#include "frustra/footprints.h"
#include "frustra/gltf_loader.h"
#include "frustra/renderer.h"
#include "frustra/tracer.h"
#include "support/reference.h"
#include "support/scene_builder.h"
#include "surface_optics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <vector>
#include <cmath>
#include <cstdio>
#include <functional>
#include <mutex>
#include <optional>
#include <string_view>

namespace frustra {
namespace {

using testing::add_directional_light;
using testing::add_material;
using testing::add_sphere;

// A pencil of focused light: a beam's apex and its corners' true rays (see
// Beam::rays), and the height h above the optical axis of the light that
// formed it.
struct Pencil {
  double h;
  Apex apex;
  std::vector<Vec3> corners, rays;
};

// A focus as a function of height: (h, where the pencil at h focuses).
using Foci = std::vector<std::pair<double, double>>;

// The paraxial limit of the foci: the intercept of a least-squares line
// against h^2 (spherical aberration moves a pencil's focus by a multiple of h^2).
double paraxial(const Foci& foci) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [h, y] : foci) {
    const double x = h * h;
    n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  EXPECT_GE(n, 8) << "too few pencils near the axis";
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  const double focus = (sy - slope * sx) / n;
  std::printf("paraxial focus %.6f from %g pencils\n", focus, n);
  return focus;
}

// `coordinate` of the finite apexes of the pencils below height h_max.
template <class Coordinate>
Foci apexes(const std::vector<Pencil>& pencils, double h_max, Coordinate&& coordinate) {
  Foci out;
  for (const Pencil& p : pencils)
    if (p.h <= h_max && !p.apex.at_infinity) out.emplace_back(p.h, coordinate(p.apex.p));
  return out;
}

double along_y(const Vec3& a) { return a.y; }

// The scene's light traced to `depth` generations: the beams of that
// generation in the air that came from a surface (not light gone on past a
// focus), each with the height `height` gives of its section's centroid, or
// with `of_parent`, of its parent's (for a lens: where the light entered it).
template <class Height>
std::vector<Pencil> focused_pencils(Scene& s, int depth, bool of_parent, Height&& height,
                                    TraceStats* stats = nullptr) {
  s.finalise();
  std::vector<Pencil> pencils;
  std::mutex lock;
  TraceOptions o;
  o.max_depth = depth;
  o.on_split = [&](const SplitEvent& e) {
    if (e.beam.kind == BeamKind::PastFocus) return;
    for (const Beam& c : e.children) {
      if (c.kind == BeamKind::PastFocus || c.generation != depth || c.medium != -1) continue;
      const double h = height((of_parent ? e.beam : c).base().centroid());
      const std::lock_guard<std::mutex> hold(lock);
      pencils.push_back({h, c.apex, c.corners, c.rays});
    }
  };
  const LightTransport t = trace_lights(s, o);
  EXPECT_LT(t.ledger.total().rel_imbalance(), 1e-12);
  if (stats) *stats = t.stats;
  return pencils;
}

int solid_glass(Scene& s, double ior) {
  const int glass = add_material(s, Spectrum(1.0), MaterialKind::Glass);
  s.materials[glass].thin_walled = false;
  s.materials[glass].ior = ior;
  return glass;
}

// A ball lens: parallel light through a smooth glass ball of radius R and
// index n focuses at n R / (2 (n - 1)) from its centre (paraxially), here
// 1.5 R, on its axis. The mesh's own error decides the size: 5,120 faces
// focus at 1.49885 R, 20,480 at 1.50008 R.
TEST(SmoothOptics, BallLensFocusesAtItsParaxialFocus) {
  Scene s;
  add_sphere(s, {0, 0, 0}, 1.0, 5, solid_glass(s, 1.5), true);
  add_directional_light(s, {0, -1, 0}, Spectrum(1.0));
  TraceStats stats;
  const std::vector<Pencil> pencils =
      focused_pencils(s, 2, true, [](const Vec3& q) { return std::hypot(q.x, q.z); }, &stats);
  EXPECT_GT(stats.converging, 0u);
  EXPECT_GT(stats.past_focus, 0u);
  EXPECT_EQ(stats.inside_out, 0u);
  EXPECT_NEAR(paraxial(apexes(pencils, 0.15, along_y)), -1.5, 1e-3);
  EXPECT_NEAR(paraxial(apexes(pencils, 0.15, [](const Vec3& a) { return std::hypot(a.x, a.z); })), 0.0, 1e-3);
}

// Light from a point outside a smooth glass ball, its fragments cut twice for
// their refraction: each triangle of a fragment's fan (the fragment itself,
// if a triangle) reflects as one beam, whatever its refraction was cut into;
// the ledger still balances.
TEST(SmoothOptics, AGlassPieceCutForItsRefractionReflectsWhole) {
  Scene s;
  add_sphere(s, {0, 0, 0}, 1.0, 3, solid_glass(s, 1.5), true);
  testing::add_point_light(s, {0.3, 4.0, 0.2}, Spectrum(1.0));
  s.finalise();
  std::mutex lock;
  std::uint64_t reflected = 0, refracted = 0, fans = 0;
  TraceOptions o;
  o.max_fragment_subdivision = 2;
  o.max_depth = 1;
  o.on_split = [&](const SplitEvent& e) {
    if (e.beam.medium != -1) return;  // from the air: no total internal reflection
    const std::lock_guard<std::mutex> hold(lock);
    for (const Fragment& f : e.split.fragments) fans += std::max<std::size_t>(1, f.polygon.v.size() - 2);
    for (const Beam& c : e.children) (c.kind == BeamKind::Reflected ? reflected : refracted) += 1;
  };
  const LightTransport t = trace_lights(s, o);
  EXPECT_LT(t.ledger.total().rel_imbalance(), 1e-12);
  std::printf("fan triangles %llu, reflected %llu, refracted %llu\n", (unsigned long long)fans,
              (unsigned long long)reflected, (unsigned long long)refracted);
  EXPECT_GT(refracted, 2 * fans) << "the refraction is cut";
  EXPECT_LE(reflected, fans);
  EXPECT_GT(reflected, fans / 2);
}

// A glass rod (a smooth cylinder of radius R along z) under parallel light
// across its axis focuses it to a line, paraxially at n R / (2 (n - 1)) from
// the axis, as the ball does in its plane.
// The rod: 256 sides of radius 1 about the z axis, |z| <= 1, ior 1.5, the
// cylinder's normals at its vertices, flat ends.
void add_glass_rod(Scene& s) {
  const int glass = solid_glass(s, 1.5);
  const int around = 256;
  const double half = 1.0;
  auto at = [&](int k, double z) {
    const double phi = 2.0 * kPi * k / around;
    return Vec3(std::cos(phi), std::sin(phi), z);
  };
  for (int k = 0; k < around; ++k) {
    const Vec3 a = at(k, -half), b = at(k + 1, -half), c = at(k + 1, half), d = at(k, half);
    for (const auto& [p, q, r] : {std::array<Vec3, 3>{a, b, c}, std::array<Vec3, 3>{a, c, d}}) {
      Triangle t{{p, q, r}, glass};
      t.shading = int(s.vertex_normals.size());
      s.vertex_normals.push_back({Vec3(p.x, p.y, 0), Vec3(q.x, q.y, 0), Vec3(r.x, r.y, 0)});
      s.triangles.push_back(t);
    }
    // The flat ends.
    testing::add_outward(s, at(k, -half), at(k + 1, -half), Vec3(0, 0, -half), Vec3(0, 0, 0), glass);
    testing::add_outward(s, at(k, half), at(k + 1, half), Vec3(0, 0, half), Vec3(0, 0, 0), glass);
  }
  for (const Triangle& t : s.triangles) ASSERT_GT(glm::dot(t.normal(), t.v[0] + t.v[1] + t.v[2]), 0.0);
}

TEST(SmoothOptics, GlassRodFocusesToALine) {
  Scene s;
  add_glass_rod(s);
  const double half = 1.0;
  add_directional_light(s, {0, -1, 0}, Spectrum(1.0));
  TraceStats stats;
  // Away from the ends, where the rod is a cylinder.
  const std::vector<Pencil> pencils = focused_pencils(
      s, 2, true, [&](const Vec3& q) { return std::abs(q.z) < 0.5 * half ? std::abs(q.x) : 1e9; }, &stats);
  // A point apex cannot stand for a focal line: the true rays find it, where
  // they cross the plane of the axis and the light.
  Foci crossings;
  for (const Pencil& p : pencils) {
    if (p.h > 0.15) continue;
    EXPECT_FALSE(p.rays.empty());
    for (std::size_t k = 0; k < p.rays.size(); ++k)
      if (p.rays[k].x != 0.0) crossings.emplace_back(p.h, p.corners[k].y - p.corners[k].x * p.rays[k].y / p.rays[k].x);
  }
  EXPECT_NEAR(paraxial(crossings), -1.5, 1e-3);
}

// Past the rod's focal line the light spreads across the axis only, as from
// a line: on a screen at distance z from the axis, near the middle of the
// rod's shadow, E = E0 T^2 f / (z - f) with f = n R / (2 (n - 1)) = 1.5 R
// (a ball or rod lens's principal planes pass through its centre) and T the
// transmittance at normal incidence, 0.96. The beams that carry it have gone
// past foci fitted to pencils that meet in no point (a line, not a point, is
// their focus). Measured 2.4e-3 (the mesh and the aberration near the axis).
TEST(SmoothOptics, LightPastTheRodsFocalLineSpreadsAsFromALine) {
  Scene s;
  add_glass_rod(s);
  const double z = 4.5, f = 1.5;
  const int screen = add_material(s, Spectrum(0.8));
  testing::add_quad(s, {-3, -z, -3}, {-3, -z, 3}, {3, -z, 3}, {3, -z, -3}, screen);
  add_directional_light(s, {0, -1, 0}, Spectrum(1.0));
  s.finalise();
  const LightTransport t = trace_lights(s, {});
  EXPECT_LT(t.ledger.total().rel_imbalance(), 1e-12);
  EXPECT_GT(t.stats.past_focus, 0u);
  const FootprintIndex index(t.footprints, s.triangles);
  const int first = int(s.triangles.size()) - 2;
  const double want = 0.96 * 0.96 * f / (z - f);
  double worst = 0.0;
  // (Off x = 0, the line of the rod's lowest vertices, where the two
  // halves' light meets: a sample exactly on it reads the rounding of the
  // pieces' constructed edges.)
  for (int i = -4; i < 4; ++i)
    for (int k = -4; k <= 4; ++k) {
      const Vec3 x(0.0025 + 0.005 * i, -z, 0.1 * k);
      const double got = index.irradiance(s, first, x, true).x + index.irradiance(s, first + 1, x, true).x;
      worst = std::max(worst, std::abs(got / want - 1.0));
    }
  std::printf("past the focal line: worst relative error %.2e\n", worst);
  EXPECT_LT(worst, 1e-2);
}

// The rod's light leaves it converging to its focal line and meets nothing
// before it (the screen lies beyond; inside, some internal reflections focus
// before the far wall): such a beam is not split; all of it goes on past the
// focus, and the pass counts as split only the beams that were (nor the
// finer beams landed on the split of one that stood for them). The screen is
// no candidate of light converging to a focus before it: in the air, the
// converging beams that are split are the ones that meet it.
TEST(SmoothOptics, BeamsThatMeetNothingBeforeTheirFocusAreNotSplit) {
  Scene s;
  add_glass_rod(s);
  const int screen = add_material(s, Spectrum(0.8));
  testing::add_quad(s, {-3, -4.5, -3}, {-3, -4.5, 3}, {3, -4.5, 3}, {3, -4.5, -3}, screen);
  add_directional_light(s, {0, -1, 0}, Spectrum(1.0));
  s.finalise();
  std::mutex lock;
  std::uint64_t seen = 0, unsplit = 0, passed = 0, passed_outside = 0, converging_exits = 0, childless = 0,
                split_unmet = 0;
  TraceOptions o;
  o.on_split = [&](const SplitEvent& e) {
    const std::lock_guard<std::mutex> hold(lock);
    ++seen;
    unsplit += !e.was_split;
    if (!e.beam.converging) return;
    const bool outside = e.beam.medium == -1;
    converging_exits += outside;
    if (!e.candidates.empty()) {
      split_unmet += outside && e.split.fragments.empty();
      return;
    }
    ++passed;
    passed_outside += outside;
    EXPECT_FALSE(e.was_split);
    EXPECT_TRUE(e.split.fragments.empty());
    ASSERT_EQ(e.split.escaped.size(), 1u);
    // (None where the image of a sliver in the focus is degenerate: culled.)
    ASSERT_LE(e.children.size(), 1u);
    for (const Beam& c : e.children) EXPECT_EQ(c.kind, BeamKind::PastFocus);
    childless += e.children.empty();
  };
  const LightTransport t = trace_lights(s, o);
  EXPECT_LT(t.ledger.total().rel_imbalance(), 1e-12);
  EXPECT_GT(passed, 0u);
  // In the air, a converging beam is split only when it meets the screen
  // before its focus (the nearly parallel ones, whose foci lie far off).
  std::printf("converging beams in the air %llu, passing their focus unsplit %llu (and %llu inside; %llu culled)\n",
              (unsigned long long)converging_exits, (unsigned long long)passed_outside,
              (unsigned long long)(passed - passed_outside), (unsigned long long)childless);
  EXPECT_GT(passed_outside, 0u);
  EXPECT_EQ(split_unmet, 0u);
  EXPECT_EQ(t.stats.beams, seen - unsplit);
  EXPECT_EQ(unsplit - passed, t.stats.landed_unsplit);
  EXPECT_GE(t.stats.past_focus, passed);
}

// A smooth paraboloid mirror y = r^2 / (4 f) over the square |x|, |z| <= 1
// (reflectance 0.9, its front up), as an n x n grid of triangle pairs whose
// vertex normals are the paraboloid's.
void add_paraboloid(Scene& s, double f, int n) {
  const int mirror = add_material(s, Spectrum(0.9), MaterialKind::Mirror);
  const double a = 1.0 / (4.0 * f);
  auto vertex = [&](int i, int k) {
    const double x = -1.0 + 2.0 * i / n, z = -1.0 + 2.0 * k / n;
    return Vec3(x, a * (x * x + z * z), z);
  };
  auto normal = [&](const Vec3& p) { return glm::normalize(Vec3(-2.0 * a * p.x, 1.0, -2.0 * a * p.z)); };
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) {
      const Vec3 p = vertex(i, k), q = vertex(i + 1, k), r = vertex(i + 1, k + 1), w = vertex(i, k + 1);
      for (const auto& [u, v, x] : {std::array<Vec3, 3>{p, w, r}, std::array<Vec3, 3>{p, r, q}}) {
        Triangle t{{u, v, x}, mirror};
        t.shading = int(s.vertex_normals.size());
        s.vertex_normals.push_back({normal(u), normal(v), normal(x)});
        s.triangles.push_back(t);
      }
    }
  for (const Triangle& t : s.triangles) ASSERT_GT(t.normal().y, 0.0);
}

// Parallel light along the paraboloid's axis reflects to its focus, from
// every point of it.
TEST(SmoothOptics, ParaboloidMirrorFocusesParallelLight) {
  Scene s;
  const double f = 1.0;
  add_paraboloid(s, f, 48);
  add_directional_light(s, {0, -1, 0}, Spectrum(1.0));
  TraceStats stats;
  const std::vector<Pencil> pencils =
      focused_pencils(s, 1, false, [](const Vec3& q) { return std::hypot(q.x, q.z); }, &stats);
  EXPECT_GT(stats.converging, 0u);
  EXPECT_EQ(stats.inside_out, 0u);
  EXPECT_NEAR(paraxial(apexes(pencils, 0.3, along_y)), f, 1e-3);
  double worst = 0.0;
  for (const Pencil& p : pencils) worst = std::max(worst, p.apex.at_infinity ? kPi : glm::length(p.apex.p - Vec3(0, f, 0)));
  EXPECT_LT(worst, 1e-2) << "a pencil's focus off the paraboloid's";
}

// Past the focus the light goes on as from a point source of intensity
// I = E0 R f^2 / cos^4(b / 2) at angle b from the axis (the paraboloid's
// aperture per solid angle about its focus), so a ceiling at height h above
// the focus, lit from below, receives E = I cos^3(b) / h^2. The ceiling
// (one-sided, off the axis) shadows part of the dish; the light it receives
// comes through the focus from the other side.
TEST(SmoothOptics, LightPastTheFocusSpreadsAsFromAPointSource) {
  Scene s;
  const double f = 1.0, e0 = 1.0, reflectance = 0.9, h = 2.0;
  add_paraboloid(s, f, 48);
  const int ceiling = add_material(s, Spectrum(0.5));
  const int first = int(s.triangles.size());
  testing::add_quad(s, {0.3, f + h, -0.3}, {0.9, f + h, -0.3}, {0.9, f + h, 0.3}, {0.3, f + h, 0.3}, ceiling);
  ASSERT_LT(s.triangles.back().normal().y, 0.0);  // facing down
  add_directional_light(s, {0, -1, 0}, Spectrum(e0));
  s.finalise();
  const LightTransport t = trace_lights(s);
  EXPECT_LT(t.ledger.total().rel_imbalance(), 1e-12);
  EXPECT_GT(t.stats.past_focus, 0u);
  const FootprintIndex index(t.footprints, s.triangles);
  double worst = 0.0;
  // Points off the quad's diagonal, so each lies in one of its triangles.
  for (const double x : {0.4, 0.6, 0.8})
    for (const double z : {-0.15, 0.05, 0.25}) {
      const Vec3 at(x, f + h, z);
      const double cos_b = h / glm::length(at - Vec3(0, f, 0));
      const double cos_half = std::sqrt((1.0 + cos_b) / 2.0);
      const double want = e0 * reflectance * f * f / std::pow(cos_half, 4) * std::pow(cos_b, 3) / (h * h);
      const double got = index.irradiance(s, first, at, true).x + index.irradiance(s, first + 1, at, true).x;
      worst = std::max(worst, std::abs(got / want - 1.0));
    }
  // The mesh's own error: between its vertices the dish is flat, below the
  // paraboloid (5e-3 at 48 x 48, 2e-3 at 96 x 96; the tolerance does not
  // change it).
  std::printf("past the focus: worst relative error %.2e\n", worst);
  EXPECT_LT(worst, 1e-2);
}

// Sunlight through a rippled water surface (ior 1.33), n x n cells over a
// metre square, onto a floor 0.6 below; smooth, with the ripples' normals at
// the vertices.
Scene rippled_water(bool smooth, int n) {
  Scene s;
  const int floor = add_material(s, Spectrum(0.8));
  testing::add_quad(s, {-2, 0, -2}, {-2, 0, 2}, {2, 0, 2}, {2, 0, -2}, floor);
  const int water = solid_glass(s, 1.33);
  const double half = 0.5;
  auto height = [](double x, double z) {
    return 0.6 + 0.01 * std::sin(9.1 * x + 3.3 * z) + 0.008 * std::sin(-5.2 * x + 11.7 * z);
  };
  auto normal = [](const Vec3& p) {
    const double u = 9.1 * p.x + 3.3 * p.z, w = -5.2 * p.x + 11.7 * p.z;
    const double hx = 0.01 * 9.1 * std::cos(u) - 0.008 * 5.2 * std::cos(w);
    const double hz = 0.01 * 3.3 * std::cos(u) + 0.008 * 11.7 * std::cos(w);
    return glm::normalize(Vec3(-hx, 1.0, -hz));
  };
  auto vertex = [&](int i, int k) {
    const double x = -half + 2.0 * half * i / n, z = -half + 2.0 * half * k / n;
    return Vec3(x, height(x, z), z);
  };
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) {
      const Vec3 p = vertex(i, k), q = vertex(i + 1, k), r = vertex(i + 1, k + 1), w = vertex(i, k + 1);
      for (const auto& [a, b, c] : {std::array<Vec3, 3>{p, w, r}, std::array<Vec3, 3>{p, r, q}}) {
        Triangle t{{a, b, c}, water};
        if (smooth) {
          t.shading = int(s.vertex_normals.size());
          s.vertex_normals.push_back({normal(a), normal(b), normal(c)});
        }
        s.triangles.push_back(t);
      }
    }
  add_directional_light(s, {0.3, -1.0, 0.2}, Spectrum(1.0));
  s.finalise();
  return s;
}

LightTransport trace_water(const Scene& s, double tolerance, int subdivision) {
  TraceOptions o;
  o.tolerance = tolerance;
  o.max_fragment_subdivision = subdivision;
  LightTransport t = trace_lights(s, o);
  EXPECT_LT(t.ledger.total().rel_imbalance(), 1e-12);
  return t;
}

// The largest jump in the floor's irradiance between points 0.2 mm apart
// along a line under the water (clear of the floor's diagonal), relative to
// the mean there. Flat, neighbouring facets refract the sun into parallel
// beams that part or overlap along their shared edges: gaps and double light,
// seams of the order of the irradiance itself at any mesh size. Smooth,
// neighbours share their edges' rays, and what jumps is the irradiance of the
// mesh itself: its interpolated normals bend at the edges (they are
// continuous, their derivatives are not), so its jumps shrink with the cells.
double largest_seam(bool smooth, int n, double tolerance, int subdivision) {
  const Scene s = rippled_water(smooth, n);
  const LightTransport t = trace_water(s, tolerance, subdivision);
  const FootprintIndex index(t.footprints, s.triangles);
  std::vector<double> e;
  for (int j = 0; j <= 1500; ++j) {
    const Vec3 x(-0.14 + 0.3 * j / 1500.0, 0.0, 0.17);
    e.push_back(index.irradiance(s, 0, x, true).x + index.irradiance(s, 1, x, true).x);
  }
  double mean = 0.0, jump = 0.0;
  for (const double v : e) mean += v / double(e.size());
  for (std::size_t j = 1; j < e.size(); ++j) jump = std::max(jump, std::abs(e[j] - e[j - 1]));
  return jump / mean;
}

// Measured (jump / mean): flat 0.95, 1.89, 0.88 at 12, 24, 48 cells a side;
// smooth 0.157, 0.085, 0.043 (0.022 at 96), the same to 1% uncut or cut three
// times and from tolerance 1e-2 to 3e-4: the mesh's own jumps, first order in
// the cell size.
TEST(SmoothOptics, SmoothWaterCastsNoSeams) {
  double previous = 0.0;
  for (const int n : {12, 24, 48}) {
    const double flat = largest_seam(false, n, 1e-3, 1), smooth = largest_seam(true, n, 1e-3, 1);
    std::printf("%d cells a side: largest jump flat %.3f, smooth %.4f\n", n, flat, smooth);
    EXPECT_GT(flat, 0.5);
    EXPECT_LT(smooth, 0.2);
    if (previous > 0.0) {
      EXPECT_LT(smooth, 0.6 * previous);
    }
    previous = smooth;
  }
  // Neither the tolerance nor cutting changes them: nothing is left of the
  // beams' own seams (cut more than once, pieces of a fragment once did not
  // share their rays with their neighbours').
  const double reference = largest_seam(true, 12, 1e-3, 1);
  for (const auto& [tolerance, subdivision] : {std::pair{1e-2, 0}, std::pair{1e-3, 0}, std::pair{1e-3, 3},
                                               std::pair{3e-4, 2}})
    EXPECT_NEAR(largest_seam(true, 12, tolerance, subdivision), reference, 0.02 * reference)
        << "tolerance " << tolerance << ", cut " << subdivision << " times";
}

// A smooth piece cut for its rays' fit is sent on as one beam standing for
// its pieces (Beam::finer): where that beam lands wholly on surfaces nothing
// hides, its pieces land on its split without splits of their own, each where
// its true rays take it: the same light as when they are split themselves, at
// fewer beams. Measured on the floor under the water (rms of the irradiance
// along a line, relative to its mean): 1.107e-3 from the water cut three times
// at tolerance 1e-5 either way (1.27e-3 uncut), 5,953 beams split against
// 8,973, the two 4.6e-17 apart (rounding).
double floor_rms(const Scene& s, const LightTransport& t, const LightTransport& reference) {
  const FootprintIndex index(t.footprints, s.triangles), ref(reference.footprints, s.triangles);
  double mean = 0.0, square = 0.0;
  const int n = 3000;
  for (int j = 0; j <= n; ++j) {
    const Vec3 x(-0.3 + 0.5 * j / double(n), 0.0, 0.25 + 0.05 * j / double(n));  // clear of the diagonal
    const double want = ref.irradiance(s, 0, x, true).x + ref.irradiance(s, 1, x, true).x;
    const double got = index.irradiance(s, 0, x, true).x + index.irradiance(s, 1, x, true).x;
    mean += want / (n + 1);
    square += (got - want) * (got - want) / (n + 1);
  }
  return std::sqrt(square) / mean;
}

TEST(SmoothOptics, PiecesCutForTheirFitLandWithoutSplitsWhereNothingHides) {
  const Scene s = rippled_water(true, 24);
  TraceOptions o;
  const LightTransport landed = trace_lights(s, o);
  o.land_finer = false;
  const LightTransport split = trace_lights(s, o);
  o.max_fragment_subdivision = 3;
  o.tolerance = 1e-5;
  const LightTransport reference = trace_lights(s, o);
  for (const LightTransport* t : {&landed, &split, &reference})
    EXPECT_LT(t->ledger.total().rel_imbalance(), 1e-12);
  const double apart = floor_rms(s, landed, split);
  const double landed_rms = floor_rms(s, landed, reference), split_rms = floor_rms(s, split, reference);
  std::printf("floor rms from the reference: landed %.6g (%llu beams split, %llu landed), split %.6g (%llu); "
              "apart %.2g\n",
              landed_rms, (unsigned long long)landed.stats.beams, (unsigned long long)landed.stats.landed_unsplit,
              split_rms, (unsigned long long)split.stats.beams, apart);
  EXPECT_EQ(split.stats.landed_unsplit, 0u);
  EXPECT_GT(landed.stats.landed_unsplit, landed.stats.beams / 2);
  EXPECT_LT(landed.stats.beams, 0.75 * double(split.stats.beams));
  EXPECT_LT(apart, 1e-12);
  EXPECT_LT(landed_rms, split_rms * (1.0 + 1e-4));
}

// The irradiance every footprint gives its points, integrated over its
// pieces, is the flux the ledger deposited: the camera sees the light the
// light pass booked, wherever true rays moved it (their density) and
// whichever map carried it (fan triangles of a curved beam's section).
// Only the footprints `counted` (all, without), clipped to the positive side
// of `within` when given.
double shown_flux(const Scene& s, const LightTransport& t, const std::function<bool(const Footprint&)>& counted = {},
                  const std::optional<PointPlane>& within = std::nullopt) {
  // Dunavant's degree-5 rule on a triangle: weights and barycentrics.
  const double a1 = 0.059715871789770, b1 = 0.470142064105115, a2 = 0.797426985353087, b2 = 0.101286507323456;
  const double w0 = 0.225, w1 = 0.132394152788506, w2 = 0.125939180544827;
  const std::array<std::pair<double, std::array<double, 3>>, 7> rule{{{w0, {1 / 3.0, 1 / 3.0, 1 / 3.0}},
                                                                      {w1, {a1, b1, b1}}, {w1, {b1, a1, b1}},
                                                                      {w1, {b1, b1, a1}}, {w2, {a2, b2, b2}},
                                                                      {w2, {b2, a2, b2}}, {w2, {b2, b2, a2}}}};
  double shown = 0.0;
  for (const Footprint& f : t.footprints) {
    if (counted && !counted(f)) continue;
    const Vec3 n = glm::normalize(s.triangles[f.triangle].normal());
    // Cut into four until a triangle is small beside its distance from the
    // apex (where 1 / r^2 and a spot's falloff vary).
    std::function<void(const Vec3&, const Vec3&, const Vec3&, int)> integrate = [&](const Vec3& a, const Vec3& b,
                                                                                  const Vec3& c, int depth) {
      const double size = std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
      const double r = f.apex.at_infinity ? INFINITY : glm::length((a + b + c) / 3.0 - f.apex.p);
      if (size > 0.02 * r && depth < 12) {
        const Vec3 ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
        for (const auto& [p, q, w] : {std::array<Vec3, 3>{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}})
          integrate(p, q, w, depth + 1);
        return;
      }
      const double area = 0.5 * glm::length(glm::cross(b - a, c - a));
      for (const auto& [w, l] : rule) shown += w * area * footprint_irradiance(s, f, a * l[0] + b * l[1] + c * l[2], n).x;
    };
    for (const PolygonView view : f.pieces) {
      ConvexPolygon piece{{view.v.begin(), view.v.end()}};
      if (within) piece = clip(piece, *within);
      for (std::size_t j = 1; j + 1 < piece.v.size(); ++j) integrate(piece.v[0], piece.v[j], piece.v[j + 1], 0);
    }
  }
  return shown;
}

TEST(SmoothOptics, FootprintsShowTheFluxTheyDeposit) {
  for (const bool smooth : {false, true}) {
    const Scene s = rippled_water(smooth, 24);
    const LightTransport t = trace_water(s, 1e-3, 1);
    const double shown = shown_flux(s, t), deposited = t.ledger.total().deposited.x;
    std::printf("%s: footprints show %.9g W, the ledger deposited %.9g W\n", smooth ? "smooth" : "flat", shown,
                deposited);
    EXPECT_NEAR(shown, deposited, 1e-9 * deposited);
  }
  // Shipped scenes without attenuating media (whose deposits take the
  // transmittance at each piece's centroid, to the tolerance). Spots to 1e-6:
  // the quadrature's error where their falloff bends at its cone's edges.
  for (const char* name : {"scenes/default.gltf", "scenes/mirror_corridor.gltf", "scenes/shadows_room.gltf",
                           "refs/s1_plane_point.gltf", "refs/s2_glass_sphere.gltf", "refs/s3_mirror_shadow.gltf"}) {
    const Scene s = load_gltf(testing::data_dir() + "/" + name);
    const LightTransport t = trace_lights(s, {});
    const double shown = shown_flux(s, t), deposited = t.ledger.total().deposited.x;
    std::printf("%s: footprints show %.9g W, the ledger deposited %.9g W\n", name, shown, deposited);
    const bool spot = std::any_of(s.lights.begin(), s.lights.end(), [](const Light& l) { return l.kind == LightKind::Spot; });
    EXPECT_NEAR(shown, deposited, (spot ? 1e-6 : 1e-9) * deposited) << name;
  }
  // Uncut, the smooth ball sends on curved beams of four and more corners
  // whose true rays fold their landings over (two fan triangles' landings
  // overlap): each shows its own light there. Shown by the fan triangle a
  // point lies in, they showed 1.5e-4 more than the ledger booked.
  const Scene s = load_gltf(testing::data_dir() + "/scenes/default.gltf");
  TraceOptions uncut;
  uncut.max_fragment_subdivision = 0;
  const LightTransport t = trace_lights(s, uncut);
  const double shown = shown_flux(s, t), deposited = t.ledger.total().deposited.x;
  std::printf("scenes/default.gltf uncut: footprints show %.9g W, the ledger deposited %.9g W\n", shown, deposited);
  EXPECT_NEAR(shown, deposited, 1e-6 * deposited);
  // The camera's half-open rule reads each footprint's section as a positive
  // cone from its apex: a fan triangle the true rays folded over is turned
  // (86 of the 11,380 shown through their sections here were not, and their
  // light was missing wherever the camera samples).
  std::size_t turned = 0;
  for (const Footprint& f : t.footprints)
    turned += orient3d(f.apex, f.beam_section.v[0], f.beam_section.v[1], f.beam_section.v[2]) != Sign::Positive;
  EXPECT_EQ(turned, 0u);
}

// Whether a footprint's light came off a surface (its beam has a parent:
// an id with a generation past the primary's, see Beam::id).
bool off_a_surface(const Footprint& f) {
  std::size_t at = f.beam.find('.');
  while (at != std::string_view::npos) {
    if (at + 1 < f.beam.size() && f.beam[at + 1] != 'q') return true;
    at = f.beam.find('.', at + 1);
  }
  return false;
}

// A smooth mirror ball (320 faces) under a point light off its axis, on a
// floor that takes what the ball reflects down. Each reflected beam's fitted
// apex sees its section otherwise than the light did; its light is spread
// over the section as it arrived there (Beam::arrived), so that uncut the
// floor shows nearly what a trace cut four times (68k beams) shows: 3.2% off
// in all and 9.5% on the half of the floor away from the light, where spread
// uniformly in the fitted apex's measure 6.4% and 17%.
TEST(SmoothOptics, ASmoothMirrorReflectsTheLightWhereItArrived) {
  Scene s;
  const int mirror = add_material(s, Spectrum(1.0), MaterialKind::Mirror);
  add_sphere(s, {0, 0.5, 0}, 0.5, 2, mirror, true);
  const int white = add_material(s, Spectrum(1.0));
  testing::add_quad(s, {-3, 0, -3}, {-3, 0, 3}, {3, 0, 3}, {3, 0, -3}, white);
  testing::add_point_light(s, {0.7, 1.6, 0.2}, Spectrum(1.0));
  s.finalise();
  PointPlane away{Apex(Vec3(0.3, 0, 0)), Vec3(0.3, 1, 0), Vec3(0.3, 0, 1)};
  if (away.side({0, 0, 0}) != Sign::Positive) away = away.flipped();
  auto floor = [&](int cuts) {
    TraceOptions o;
    o.max_fragment_subdivision = cuts;
    const LightTransport t = trace_lights(s, o);
    EXPECT_LT(t.ledger.total().rel_imbalance(), 1e-12);
    const std::pair<double, double> shown{shown_flux(s, t, off_a_surface), shown_flux(s, t, off_a_surface, away)};
    std::printf("cut %d times: %zu beams, %.7f W reflected onto the floor, %.7f W of it at x < 0.3\n", cuts,
                std::size_t(t.stats.beams), shown.first, shown.second);
    return shown;
  };
  const auto [all, far_half] = floor(0);
  const auto [all_converged, far_converged] = floor(4);
  EXPECT_NEAR(all, all_converged, 0.04 * all_converged);
  EXPECT_NEAR(far_half, far_converged, 0.11 * far_converged);
}

// Veach's adjoint for shading normals: a flat square (side 2, facing +y) whose
// vertex normals all lean by alpha from its face's, under a sun straight
// above. Its mirror reflects about the leaning normal, carrying
// |r.n_g| / |d.n_g| = cos 2 alpha of the light (|d.n_s| = |r.n_s|); glass
// reflects so its Fresnel share and refracts the rest by angle t (sin alpha =
// n sin t), carrying cos alpha cos(alpha - t) / cos t of it. The ledger books
// what the adjoint adds or takes, and balances.
double first_shading_gain(MaterialKind kind, const Vec3& leaning, const Vec3& sun = {0, -1, 0}) {
  Scene s;
  const int material = kind == MaterialKind::Glass ? solid_glass(s, 1.5) : add_material(s, Spectrum(1.0), kind);
  testing::add_quad(s, {-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}, material);
  for (Triangle& t : s.triangles) {
    EXPECT_GT(t.normal().y, 0.0);
    t.shading = int(s.vertex_normals.size());
    s.vertex_normals.push_back({leaning, leaning, leaning});
  }
  add_directional_light(s, sun, Spectrum(1.0));
  s.finalise();
  std::mutex lock;
  double gain = 0.0;
  TraceOptions o;
  o.on_split = [&](const SplitEvent& e) {
    const std::lock_guard<std::mutex> hold(lock);
    if (e.beam.generation == 0) gain += sum(e.booked.shading_gain);
  };
  const LightTransport t = trace_lights(s, o);
  EXPECT_LT(t.ledger.total().rel_imbalance(), 1e-12);
  EXPECT_NEAR(sum(t.ledger.total().shading_gain), gain, 1e-12) << "nothing else has a shading normal";
  return gain;
}

TEST(SmoothOptics, ShadingNormalsCarryTheirAdjoint) {
  const double alpha = 0.2, on_square = 3 * 4.0;  // W: three bands of irradiance 1 on 4 m^2
  const Vec3 leaning(std::sin(alpha), std::cos(alpha), 0.0);
  EXPECT_NEAR(first_shading_gain(MaterialKind::Mirror, leaning), on_square * (std::cos(2 * alpha) - 1), 1e-12);
  const double r = fresnel_dielectric(std::cos(alpha), 1.0, 1.5), t = std::asin(std::sin(alpha) / 1.5);
  const double refracted = std::cos(alpha) * std::cos(alpha - t) / std::cos(t);
  EXPECT_NEAR(first_shading_gain(MaterialKind::Glass, leaning),
              on_square * (r * (std::cos(2 * alpha) - 1) + (1 - r) * (refracted - 1)), 1e-12);
  EXPECT_NEAR(first_shading_gain(MaterialKind::Mirror, {0, 1, 0}), 0.0, 1e-12) << "normals of the face: no adjoint";
  // Light along the surface, which carries no flux: no correction, and no infinity.
  EXPECT_EQ(shading_adjoint({1, 0, 0}, {1, 0, 0}, {std::sin(alpha), std::cos(alpha), 0}, {0, 1, 0}), 1.0);
}

// Normals leaning all but into their triangle's plane: the square's mirror
// under a sun that grazes it (its rays 1e-5 rad below the plane) reflects
// about a normal 1e-3 rad above the plane, back up at 2e-3 rad: its adjoint
// would be about 200, and the path's stops at kShadingAdjointLimit, so the first
// split gains (limit - 1) times the light on the mirror. With the culling
// judged without the adjoint, the tree is what it is without one.
TEST(SmoothOptics, ShadingAdjointsAreBounded) {
  const double grazing = 1e-5, lean = 1e-3;
  const Vec3 sun = glm::normalize(Vec3(-1.0, -std::tan(grazing), 0.0));
  const double on_mirror = 3 * 4.0 * std::sin(grazing);
  EXPECT_NEAR(first_shading_gain(MaterialKind::Mirror, glm::normalize(Vec3(1.0, std::tan(lean), 0.0)), sun),
              (kShadingAdjointLimit - 1) * on_mirror, 1e-9 * on_mirror);
}

// The smooth glass ball (the shared s2 scene's sphere as a 1,280-face mesh
// with the sphere's normals at its vertices, data/refs/s2_smooth_mesh.*)
// against Mitsuba 3's particle tracer rendering that mesh with those normals
// (bench/smooth_mesh_ref.py, 20,096 spp, own noise 2.56%): cut twice, within
// 1.5 times that noise, with the view through the ball and without it
// (measured 3.26% and 3.17%, bias -0.05%). Without the shading normals'
// adjoint both were 4.2% and 4.1%, however finely cut.
TEST(SmoothOptics, SmoothBallAgainstMitsubasImageOfTheMesh) {
  TraceOptions o;
  o.max_fragment_subdivision = 2;
  const auto run = testing::render_against_reference("s2_smooth_mesh", {}, o);
  const double noise = 0.02557;
  testing::print_difference("smooth mesh", run.difference, noise);
  testing::print_difference("smooth mesh, L S* D E", run.direct_paths, noise);
  EXPECT_LE(run.transport.ledger.total().rel_imbalance(), 1e-12);
  EXPECT_LE(run.difference.rel_rmse, 1.5 * noise);
  EXPECT_LE(run.direct_paths.rel_rmse, 1.5 * noise);
  EXPECT_LE(std::abs(run.difference.rel_bias), 0.005);
  EXPECT_LE(std::abs(run.direct_paths.rel_bias), 0.005);
}

}  // namespace
}  // namespace frustra
