#include "frustra/bvh.h"
#include "frustra/gltf_loader.h"
#include "predicate_state.h"
#include "splitter.h"
#include "frustra/tracer.h"
#include "support/reference.h"
#include "support/scene_builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <random>

namespace frustra {
namespace {

using testing::add_material;
using testing::add_point_light;
using testing::add_quad;
using testing::rect_solid_angle;

// Smallest angle of the triangle abc.
double min_angle(const std::vector<Vec3>& c) {
  double m = kPi;
  for (int i = 0; i < 3; ++i) {
    const Vec3 u = glm::normalize(c[(i + 1) % 3] - c[i]), v = glm::normalize(c[(i + 2) % 3] - c[i]);
    m = std::min(m, std::acos(std::clamp(glm::dot(u, v), -1.0, 1.0)));
  }
  return m;
}

// A random beam of reasonable shape, as frustra's beams are (quartered octants).
// Needles are left out on purpose: with rounded vertices, the solid angle of a
// region of width w is known only to about 1e-16 |x| / w relative, so a needle
// of aspect ratio 1e5 cannot balance to 1e-12 whatever the topology does.
// With `prism`, the apex is at infinity (a directional light's beam).
Beam random_beam(std::mt19937_64& rng, bool on_grid, bool prism = false) {
  std::uniform_real_distribution<double> d(-1, 1);
  auto coord = [&] { return on_grid ? std::round(d(rng) * 4) / 4 : d(rng); };
  Beam b;
  const Vec3 origin{coord(), 2.0 + coord(), coord()};
  b.apex = prism ? Apex::infinite(glm::normalize(Vec3(coord() * 0.5, -1.0, coord() * 0.5))) : Apex(origin);
  // A cone pointing roughly down (-y), narrow enough that its base is a section.
  for (;;) {
    b.corners.clear();
    for (int i = 0; i < 3; ++i) b.corners.push_back(origin + Vec3(coord(), -1.0, coord()));
    const Sign s = orient3d(b.apex, b.corners[0], b.corners[1], b.corners[2]);
    if (s == Sign::Zero || min_angle(b.corners) < 15.0 * kPi / 180.0) continue;
    if (s == Sign::Negative) std::swap(b.corners[1], b.corners[2]);
    return b;
  }
}

// A ray of the beam through `target`: from the apex, or for an apex at
// infinity from far enough upstream to be in front of every test triangle.
Ray beam_ray(const Beam& beam, const Vec3& target) {
  if (beam.apex.at_infinity) return {target - beam.apex.p * 100.0, beam.apex.p};
  return {beam.apex.p, target - beam.apex.p};
}

// Random triangles below the apex: loose ones, fans around a shared vertex and
// strips with shared edges; on a coarse grid, so coplanar, collinear and
// coincident configurations are common.
std::vector<Triangle> random_triangles(std::mt19937_64& rng, bool on_grid) {
  std::uniform_real_distribution<double> d(-1.5, 1.5);
  auto coord = [&] { return on_grid ? std::round(d(rng) * 2) / 2 : d(rng); };
  auto point = [&] { return Vec3(coord(), std::abs(coord()) * 0.6 - 0.5, coord()); };
  std::vector<Triangle> tris;
  auto add = [&](Vec3 a, Vec3 b, Vec3 c) {
    if (!collinear(a, b, c)) tris.push_back({{a, b, c}});
  };
  const int loose = std::uniform_int_distribution<int>(1, 6)(rng);
  for (int i = 0; i < loose; ++i) add(point(), point(), point());
  const Vec3 hub = point();
  Vec3 prev = point();
  for (int i = 0; i < 4; ++i) {
    const Vec3 next = point();
    add(hub, prev, next);
    prev = next;
  }
  Vec3 s0 = point(), s1 = point();
  for (int i = 0; i < 4; ++i) {
    const Vec3 s2 = point();
    add(s0, s1, s2);
    s0 = s1;
    s1 = s2;
  }
  return tris;
}

std::vector<int> all_indices(std::size_t n) {
  std::vector<int> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = int(i);
  return v;
}

double total_measure(const SplitResult& r, const Apex& apex) {
  double s = 0.0;
  for (const Fragment& f : r.fragments) s += beam_measure(f.polygon, apex);
  for (const ConvexPolygon& e : r.escaped) s += beam_measure(e, apex);
  return s;
}

// Invariant 1: fragments and escaped part partition the beam's solid angle (a
// prism's cross-section).
TEST(Splitter, PartitionOfSolidAngle) {
  std::mt19937_64 rng(2024);
  for (int trial = 0; trial < 800; ++trial) {
    const bool grid = trial % 2 == 1, prism = trial % 4 >= 2;
    const Beam beam = random_beam(rng, grid, prism);
    const std::vector<Triangle> tris = random_triangles(rng, grid);
    const SplitResult r = split_beam(tris, all_indices(tris.size()), beam);
    const double want = beam_measure(beam.base(), beam.apex);
    ASSERT_NEAR(total_measure(r, beam.apex), want, 1e-12 * want) << "trial " << trial;
  }
}

// Invariant 2: along a direction inside the beam, exactly one part of the
// partition contains it, and a fragment's triangle is the first one the ray
// from the apex hits (checked against the watertight ray cast).
TEST(Splitter, FragmentsAreWhatTheApexSees) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0, 1);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const bool grid = trial % 2 == 1, prism = trial % 3 == 2;
    const Beam beam = random_beam(rng, grid, prism);
    const std::vector<Triangle> tris = random_triangles(rng, grid);
    Bvh bvh;
    bvh.build(tris);
    const SplitResult r = split_beam(tris, all_indices(tris.size()), beam);
    for (int k = 0; k < 200; ++k) {
      double a = u(rng), b = u(rng);
      if (a + b > 1) a = 1 - a, b = 1 - b;
      const Vec3 target = beam.corners[0] + (beam.corners[1] - beam.corners[0]) * a +
                          (beam.corners[2] - beam.corners[0]) * b;
      int containing = 0, triangle = -1;
      for (const Fragment& f : r.fragments) {
        ConvexPolygon p = f.polygon;
        orient_positive(p, beam.apex);
        if (cone_contains(p, beam.apex, target)) ++containing, triangle = f.triangle;
      }
      for (ConvexPolygon e : r.escaped) {
        orient_positive(e, beam.apex);
        if (cone_contains(e, beam.apex, target)) ++containing, triangle = -1;
      }
      const Ray ray = beam_ray(beam, target);
      const RayHit hit = bvh.intersect(tris, ray, 0.0, 1e300);
      // Samples on a boundary (measure zero, but the grid makes some likely) are skipped.
      if (containing != 1) continue;
      ++checked;
      if (triangle < 0) {
        ASSERT_FALSE(hit) << "escaped, yet the ray hits " << hit.triangle << "; trial " << trial;
        continue;
      }
      // The fragment's triangle is the nearest one, or coplanar with it (then
      // the two distances agree to rounding and either may be reported).
      ASSERT_TRUE(hit) << "trial " << trial << " sample " << k;
      const Triangle& t = tris[triangle];
      const double t_frag = glm::dot(t.normal(), t.v[0] - ray.origin) / glm::dot(t.normal(), ray.dir);
      ASSERT_LE(t_frag, hit.t * (1 + 1e-9)) << "trial " << trial << " sample " << k << ": fragment of "
                                           << triangle << ", nearest " << hit.triangle;
    }
  }
  EXPECT_GT(checked, 45000);
}

// The beam's candidates among `tris` (into `candidates`): every triangle its
// exact split sees is one, and splitting them gives what splitting all does.
// Counts the triangles left out and the fragments.
void check_candidates(const std::vector<Triangle>& tris, const Beam& beam, int trial, std::vector<int>& candidates,
                      std::size_t& culled, std::size_t& fragments) {
  Bvh bvh;
  bvh.build(tris);
  beam_candidates(tris, bvh, beam, candidates);
  culled += tris.size() - candidates.size();
  const SplitResult all = split_beam_exact(tris, all_indices(tris.size()), beam);
  for (const Fragment& f : all.fragments)
    ASSERT_TRUE(std::binary_search(candidates.begin(), candidates.end(), f.triangle))
        << "trial " << trial << ": triangle " << f.triangle << " is seen but was culled";
  fragments += all.fragments.size();
  const SplitResult some = split_beam_exact(tris, candidates, beam);
  ASSERT_EQ(some.fragments.size(), all.fragments.size()) << "trial " << trial;
  for (std::size_t i = 0; i < some.fragments.size(); ++i) {
    ASSERT_EQ(some.fragments[i].triangle, all.fragments[i].triangle) << "trial " << trial;
    ASSERT_EQ(some.fragments[i].polygon.v, all.fragments[i].polygon.v) << "trial " << trial;
  }
}

// The candidates a beam's cone query returns hold every triangle the beam
// sees: splitting against all triangles (exactly) gives no fragment of one it
// culled, and the split against the candidates alone is the same partition.
// On the grid, triangles and boxes touch the beam's side and near planes and
// lie on them; a near plane half the time. The culling is not vacuous.
TEST(Splitter, CandidatesHoldEveryVisibleTriangle) {
  std::mt19937_64 rng(77);
  std::size_t culled = 0, fragments = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const bool grid = trial % 2 == 1, prism = trial % 3 == 2;
    Beam beam = random_beam(rng, grid, prism);
    if (trial % 4 >= 2) {
      // A horizontal near plane between the apex and the triangles (y = 0.5 or
      // on the grid's y = 0.5 row); the beam travels into its positive side.
      PointPlane near{Apex(Vec3(0, 0.5, 0)), Vec3(1, 0.5, 0), Vec3(0, 0.5, 1)};
      if (near.side(beam.corners[0] + Vec3(0, -10, 0)) != Sign::Positive) near = near.flipped();
      beam.near = near;
    }
    std::vector<Triangle> tris = random_triangles(rng, grid);
    // Triangles through the beam's corners and along its sides, to make
    // contact with its side planes exact.
    tris.push_back({{beam.corners[0], beam.corners[1], beam.corners[0] + Vec3(0, -1, 0)}});
    tris.push_back({{beam.corners[1] + Vec3(0.5, 0, 0), beam.corners[2], beam.corners[2] + Vec3(0, -1, 0.5)}});
    std::vector<int> candidates;
    check_candidates(tris, beam, trial, candidates, culled, fragments);
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(fragments, 1000u);
  EXPECT_GT(culled, 1000u);
}

// The same for converging beams (light focused towards the apex), whose
// candidates leave out what lies beyond the focus: a section at y = 1 focused
// to an apex among the triangles, so that some lie before the focus and some
// beyond, with tall triangles reaching behind the near plane, and corners
// rounded a step in front of it or behind (as a split's corners are).
TEST(Splitter, ConvergingCandidatesHoldEveryVisibleTriangle) {
  std::mt19937_64 rng(78);
  std::uniform_real_distribution<double> d(-1, 1);
  std::size_t culled = 0, fragments = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const bool grid = trial % 2 == 1;
    auto coord = [&] { return grid ? std::round(d(rng) * 4) / 4 : d(rng); };
    Beam beam;
    beam.converging = true;
    beam.apex = Apex(Vec3(coord() * 0.5, 0.35 * coord() - 0.05, coord() * 0.5));
    for (;;) {
      beam.corners.clear();
      for (int i = 0; i < 3; ++i) beam.corners.push_back(Vec3(coord(), 1.0, coord()));
      const Sign s = orient3d(beam.apex, beam.corners[0], beam.corners[1], beam.corners[2]);
      if (s == Sign::Zero || min_angle(beam.corners) < 15.0 * kPi / 180.0) continue;
      if (s == Sign::Negative) std::swap(beam.corners[1], beam.corners[2]);
      break;
    }
    PointPlane near{Apex(Vec3(0, 1, 0)), Vec3(1, 1, 0), Vec3(0, 1, 1)};
    if (near.side(beam.apex) != Sign::Positive) near = near.flipped();
    beam.near = near;
    if (trial % 3 != 0)
      for (Vec3& c : beam.corners) c.y = std::nextafter(1.0, (trial + int(&c - beam.corners.data())) % 2 ? 2.0 : 0.0);
    std::vector<Triangle> tris = random_triangles(rng, grid);
    for (int i = 0; i < 3; ++i) {
      // Tall ones, from below the apex to behind the near plane.
      const Vec3 foot(coord() * 1.5, -0.5, coord() * 1.5);
      tris.push_back({{foot, foot + Vec3(coord(), 2.0, coord()), foot + Vec3(coord(), 0.25 * coord(), coord())}});
    }
    // One through the apex, and a floor far below the focus.
    tris.push_back({{beam.apex.p, beam.apex.p + Vec3(1, -0.5, 0), beam.apex.p + Vec3(0, -0.5, 1)}});
    tris.push_back({{Vec3(-9, -3, -9), Vec3(-9, -3, 9), Vec3(9, -3, 0)}});
    std::vector<int> candidates;
    check_candidates(tris, beam, trial, candidates, culled, fragments);
    if (HasFatalFailure()) return;
    // The floor lies wholly beyond the focus.
    EXPECT_FALSE(std::binary_search(candidates.begin(), candidates.end(), int(tris.size()) - 1)) << "trial " << trial;
  }
  EXPECT_GT(fragments, 1000u);
  EXPECT_GT(culled, 3000u);
}

// A converging beam's corners lie a rounding step off its near plane; where
// one lies in front of it, its edge ray meets the plane beyond it. A triangle
// whose plane passes between the two (half a step off the corner, and behind
// the other corners and the apex) meets the beam in a sliver there: it is a
// candidate, though every corner lies on the apex's side of it.
TEST(Splitter, ConvergingCandidatesKeepWhatLiesWithinRoundingOfACorner) {
  const double below = std::nextafter(1.0, 0.0);  // 1 - 2^-53: in front of y = 1
  Beam beam;
  beam.converging = true;
  beam.apex = Apex(Vec3(0.25, 0.0, 0.25));
  beam.corners = {{-0.5, below, 0.0}, {0.75, below, -0.5}, {0.75, below, 0.5}};
  if (orient3d(beam.apex, beam.corners[0], beam.corners[1], beam.corners[2]) != Sign::Positive)
    std::swap(beam.corners[1], beam.corners[2]);
  PointPlane near{Apex(Vec3(0, 1, 0)), Vec3(1, 1, 0), Vec3(0, 1, 1)};
  if (near.side(beam.apex) != Sign::Positive) near = near.flipped();
  beam.near = near;
  // Its plane y = ya + (x + 1.5) (1.25 - ya) / 2 is at 1 - 2^-54 over the
  // first corner: above it, below where its edge ray meets y = 1.
  const double ya = 0.75 - 0x1p-53;
  const std::vector<Triangle> tris{{{Vec3(-1.5, ya, -1), Vec3(-1.5, ya, 3), Vec3(0.5, 1.25, -1)}}};
  for (const Vec3& c : beam.corners) ASSERT_EQ(orient3d(tris[0].v[0], tris[0].v[1], tris[0].v[2], c),
                                               orient3d(tris[0].v[0], tris[0].v[1], tris[0].v[2], beam.apex.p));
  const SplitResult all = split_beam_exact(tris, all_indices(1), beam);
  ASSERT_EQ(all.fragments.size(), 1u) << "the sliver is seen";
  Bvh bvh;
  bvh.build(tris);
  std::vector<int> candidates;
  beam_candidates(tris, bvh, beam, candidates);
  EXPECT_EQ(candidates, std::vector<int>{0});
}

// A converging beam going up, from a section at y = -1 to a focus at the
// origin, and a steep plane (x + y = -2) below the section: it crosses the
// cone's sides where they run on behind the near plane (so no side test sets
// it apart), it reaches in front of the near plane, and its triangle's box
// holds the cone's; but its plane has the apex and the section on one side.
// A triangle between section and focus is seen.
TEST(Splitter, ConvergingCandidatesLeaveOutAPlaneBeyondTheirEnd) {
  Beam beam;
  beam.converging = true;
  beam.apex = Apex(Vec3(0.0));
  ConvexPolygon section{{{-0.5, -1, -0.5}, {0.5, -1, -0.5}, {0.0, -1, 0.5}}};
  orient_positive(section, beam.apex);
  beam.corners = section.v;
  beam.near = PointPlane{Vec3(0, -1, 0), {1, -1, 0}, {0, -1, 1}};
  if (beam.near->side(beam.apex) != Sign::Positive) beam.near = beam.near->flipped();
  const std::vector<Triangle> tris{
      {{Vec3(-51, 49, -50), Vec3(-51, 49, 50), Vec3(49, -51, 0)}},  // x + y = -2
      {{Vec3(-5, -0.5, -5), Vec3(-5, -0.5, 5), Vec3(5, -0.5, 0)}}};  // before the focus
  Bvh bvh;
  bvh.build(tris);
  std::vector<int> candidates;
  beam_candidates(tris, bvh, beam, candidates);
  EXPECT_EQ(candidates, std::vector<int>{1});
  const SplitResult all = split_beam_exact(tris, all_indices(tris.size()), beam);
  ASSERT_EQ(all.fragments.size(), 1u);
  EXPECT_EQ(all.fragments[0].triangle, 1);
}

// A square occluder above a floor lit by a point light: the shadow is the
// occluder's projection and the flux on the floor is the analytic one.
TEST(Splitter, ExactShadowOfASquare) {
  Scene s;
  const int white = add_material(s, Spectrum(0.8));
  const double h = 1.25, ho = 0.5, half = 0.3;  // light height, occluder height, half-size
  add_quad(s, {-2, 0, -2}, {-2, 0, 2}, {2, 0, 2}, {2, 0, -2}, white);
  add_quad(s, {-half, ho, -half}, {-half, ho, half}, {half, ho, half}, {half, ho, -half}, white);
  add_point_light(s, {0, h, 0}, Spectrum(5.0));
  s.finalise();
  const LightTransport t = trace_lights(s);

  // The shadow: every fragment of the occluder, projected from the light onto
  // the floor, lies in the analytic shadow square, and its corners are reached.
  const double shadow = half * h / (h - ho);
  double floor_flux = 0.0, occluder_flux = 0.0;
  int corners_found = 0;
  for (const Footprint& f : t.footprints) {
    for (const PolygonView p : f.pieces) {
      const double flux = 5.0 * solid_angle(p, f.apex.p);
      if (f.triangle < 2) {
        floor_flux += flux;
        for (const Vec3& v : p.v)
          if (std::abs(std::abs(v.x) - shadow) <= 1e-9 * shadow &&
              std::abs(std::abs(v.z) - shadow) <= 1e-9 * shadow)
            ++corners_found;
      } else {
        occluder_flux += flux;
        for (const Vec3& v : p.v) {
          const Vec3 proj = f.apex.p + (v - f.apex.p) * (h / (h - ho));
          EXPECT_NEAR(proj.y, 0.0, 1e-12);
          EXPECT_LE(std::abs(proj.x), shadow * (1 + 1e-9));
          EXPECT_LE(std::abs(proj.z), shadow * (1 + 1e-9));
        }
      }
    }
  }
  // Each shadow corner is a vertex of the lit floor fragments.
  EXPECT_GE(corners_found, 4);
  const double omega_floor = rect_solid_angle(-2, 2, -2, 2, h);
  const double omega_shadow = rect_solid_angle(-shadow, shadow, -shadow, shadow, h);
  EXPECT_NEAR(floor_flux, 5.0 * (omega_floor - omega_shadow), 1e-9 * floor_flux);
  EXPECT_NEAR(occluder_flux, 5.0 * omega_shadow, 1e-9 * occluder_flux);
  // And the ledger agrees, per band (three bands of 5 W/sr).
  const LedgerEntry e = t.ledger.total();
  EXPECT_NEAR(sum(e.deposited), 3.0 * (floor_flux + occluder_flux), 1e-12 * sum(e.deposited));
  EXPECT_NEAR(sum(e.escaped), 3.0 * 5.0 * (4 * kPi - omega_floor), 1e-9 * sum(e.escaped));
}

// A converging beam (light travelling towards its apex, as a smooth lens
// focuses it) from the square of half-width 1 at height 2 down to the origin:
// what is seen is what lies nearest the light, not the apex; triangles are lit
// on the side facing the light; nothing behind the near plane or past the
// apex takes part. Square A at height 1.5 (half-width 0.5) shadows square B at
// height 1, which covers the beam; the floor at -1 is past the focus.
TEST(Splitter, ConvergingBeamsSeeWhatIsNearestTheLight) {
  Scene s;
  const int white = add_material(s, Spectrum(0.8));
  add_quad(s, {-0.5, 1.5, -0.5}, {-0.5, 1.5, 0.5}, {0.5, 1.5, 0.5}, {0.5, 1.5, -0.5}, white);  // A: 0, 1
  add_quad(s, {-1, 1, -1}, {-1, 1, 1}, {1, 1, 1}, {1, 1, -1}, white);                          // B: 2, 3
  add_quad(s, {-3, -1, -3}, {-3, -1, 3}, {3, -1, 3}, {3, -1, -3}, white);                      // past the focus
  add_quad(s, {-3, 3, -3}, {-3, 3, 3}, {3, 3, 3}, {3, 3, -3}, white);                          // behind the near plane
  s.finalise();
  Beam beam;
  beam.apex = Vec3(0.0);
  beam.converging = true;
  ConvexPolygon section{{{-1, 2, -1}, {-1, 2, 1}, {1, 2, 1}, {1, 2, -1}}};
  orient_positive(section, beam.apex);
  beam.corners = section.v;
  beam.near = PointPlane{Vec3(0, 2, 0), {1, 2, 0}, {0, 2, 1}};
  if (beam.near->side(beam.apex) != Sign::Positive) beam.near = beam.near->flipped();
  std::vector<int> candidates;
  beam_candidates(s.triangles, s.bvh, beam, candidates);
  const SplitResult split = split_beam(s.triangles, candidates, beam);
  EXPECT_FALSE(exact_partition_defect(s.triangles, candidates, beam));
  EXPECT_TRUE(split.escaped.empty());
  double seen_a = 0.0, seen_b = 0.0;
  for (const Fragment& f : split.fragments) {
    ASSERT_LT(f.triangle, 4) << "past the focus or behind the near plane";
    EXPECT_TRUE(f.front) << "lit from above";
    (f.triangle < 2 ? seen_a : seen_b) += solid_angle(f.polygon, beam.apex.p);
  }
  const double whole = rect_solid_angle(-1, 1, -1, 1, 2), a = rect_solid_angle(-0.5, 0.5, -0.5, 0.5, 1.5);
  EXPECT_NEAR(seen_a, a, 1e-12);
  EXPECT_NEAR(seen_b, whole - a, 1e-12);
}

// A light exactly in the plane of a wall: the wall is seen edge-on, takes no
// light and casts no shadow; everything still balances.
TEST(Splitter, LightInThePlaneOfAWall) {
  Scene s;
  const int white = add_material(s, Spectrum(0.8));
  add_quad(s, {-2, 0, -2}, {-2, 0, 2}, {2, 0, 2}, {2, 0, -2}, white);
  add_quad(s, {0, 0, -1}, {0, 1, -1}, {0, 1, 1}, {0, 0, 1}, white);  // the wall x = 0
  add_point_light(s, {0, 0.5, 0}, Spectrum(1.0));
  s.finalise();
  const LightTransport t = trace_lights(s);
  for (const Footprint& f : t.footprints) EXPECT_LT(f.triangle, 2);
  EXPECT_NEAR(sum(t.ledger.total().deposited), 3.0 * rect_solid_angle(-2, 2, -2, 2, 0.5), 1e-12);
  EXPECT_LT(t.ledger.total().rel_imbalance(), 1e-13);
}

// Coincident triangles (the same quad twice): the light lands once.
TEST(Splitter, CoincidentTrianglesAreLitOnce) {
  Scene s;
  const int white = add_material(s, Spectrum(0.8));
  add_quad(s, {-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}, white);
  add_quad(s, {-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}, white);
  add_point_light(s, {0.1, 0.7, 0.2}, Spectrum(1.0));
  s.finalise();
  const LightTransport t = trace_lights(s);
  const double want = rect_solid_angle(-1.1, 0.9, -1.2, 0.8, 0.7);
  EXPECT_NEAR(sum(t.ledger.total().deposited), 3.0 * want, 1e-12);
  for (const Footprint& f : t.footprints) EXPECT_LT(f.triangle, 2);  // the first copy wins
}

// A double-sided plate made of two coincident, oppositely wound copies, cut by
// a beam's near plane: the clipped copies meet the plane at rounded points, yet
// they must still be judged coplanar (their depth order comes from the input
// triangles), so the beam's light lands on one copy and the partition holds.
// Found by the prism showcase scene, where such a beam lost half its flux.
// Fragment::whole: a triangle nothing in front of touches is whole (its part
// in the beam is all of its fragment); one partly behind another is not, nor
// is one the near plane cut.
TEST(Splitter, WholeFragmentsAreTheUnhiddenOnes) {
  std::vector<Triangle> tris;
  tris.push_back({{{-3, -2, -3}, {3, -2, -3}, {0, -2, 4}}});      // 0: floor, partly in 1's shadow
  tris.push_back({{{-0.1, -1, -0.1}, {0.1, -1, -0.1}, {0, -1, 0.1}}});  // 1: small plate above it
  tris.push_back({{{2, -1.5, 2}, {3, -1.5, 2}, {2, -1.5, 3}}});    // 2: off to the side, outside the beam
  Beam beam;
  beam.apex = Apex(Vec3(0, 1, 0));
  beam.corners = {{-0.5, 0, -0.5}, {0.5, 0, -0.5}, {0.0, 0, 0.6}};
  if (orient3d(beam.apex, beam.corners[0], beam.corners[1], beam.corners[2]) == Sign::Negative)
    std::swap(beam.corners[1], beam.corners[2]);
  const SplitResult r = split_beam(tris, all_indices(tris.size()), beam);
  bool seen[3] = {false, false, false};
  for (const Fragment& f : r.fragments) {
    seen[f.triangle] = true;
    EXPECT_EQ(f.whole, f.triangle == 1) << f.triangle;
  }
  EXPECT_TRUE(seen[0] && seen[1] && !seen[2]);
  // Without the plate the floor is whole; cut by a near plane it is not.
  const std::vector<Triangle> floor_only{tris[0]};
  const SplitResult alone = split_beam(floor_only, all_indices(1), beam);
  ASSERT_EQ(alone.fragments.size(), 1u);
  EXPECT_TRUE(alone.fragments[0].whole);
  PointPlane near{Vec3(0, -2.5, 0), Vec3(1, -1.5, 0), Vec3(0, -2.5, 1)};
  if (near.side(beam.apex) == Sign::Positive) near = near.flipped();
  beam.near = near;
  const SplitResult cut = split_beam(floor_only, all_indices(1), beam);
  ASSERT_FALSE(cut.fragments.empty());
  for (const Fragment& f : cut.fragments) EXPECT_FALSE(f.whole);
}

TEST(Splitter, CoincidentCopiesCutByTheNearPlane) {
  std::vector<Triangle> tris;
  const Vec3 a(-3, -1, -2), b(3, -1.2, -1.9), c(0.2, -0.8, 3);  // a tilted plate below
  tris.push_back({{a, c, b}});
  tris.push_back({{a, b, c}});
  for (bool prism : {false, true}) {
    Beam beam;
    beam.apex = prism ? Apex::infinite(glm::normalize(Vec3(0.1, -1, 0.05))) : Apex(Vec3(0.05, 1, 0.1));
    beam.corners = {{-0.3, 0, -0.2}, {0.4, 0, -0.25}, {0.1, 0, 0.35}};
    if (orient3d(beam.apex, beam.corners[0], beam.corners[1], beam.corners[2]) == Sign::Negative)
      std::swap(beam.corners[1], beam.corners[2]);
    // A near plane slanting through the plate, so that both copies are clipped.
    PointPlane near{Vec3(0, -1.0, 0), Vec3(1, -0.7, 0), Vec3(0, -1.1, 1)};
    if (near.side(beam.apex) == Sign::Positive) near = near.flipped();
    beam.near = near;
    const SplitResult r = split_beam(tris, all_indices(tris.size()), beam);
    const double want = beam_measure(beam.base(), beam.apex);
    ASSERT_NEAR(total_measure(r, beam.apex), want, 1e-12 * want) << prism;
    // The first copy takes the light; the second keeps at most rounding
    // slivers (1e-17 of the beam), where constructed vertices fall off a plane.
    double lit[2] = {0.0, 0.0};
    for (const Fragment& f : r.fragments) lit[f.triangle] += beam_measure(f.polygon, beam.apex);
    EXPECT_GT(lit[0], 0.1 * want) << prism;
    EXPECT_LE(lit[1], 1e-15 * want) << prism;
  }
}

// A room of boxes on a floor, its meshes' triangles sharing edges: every
// piece cut along a triangle's cone is cut again by its neighbour's copy of
// the plane. The exact kernel's constructed points lie on their planes, so the
// second cut is clean; the filtered kernel's are rounded, and it knows them
// (OnPlaneScope) rather than cut slivers along every shared edge. Before it
// did, it split this room into 43% more fragments than the exact kernel.
TEST(Splitter, SharedEdgesCutNoSlivers) {
  const Scene scene = load_gltf(testing::data_dir() + "/scenes/shadows_room.gltf");
  std::uint64_t fragments[2];
  for (const Kernel k : {Kernel::Filtered, Kernel::Exact}) {
    TraceOptions options;
    options.kernel = k;
    options.bands = default_bands(scene);
    fragments[k == Kernel::Exact] = trace_lights(scene, options).stats.fragments;
  }
  EXPECT_LE(double(fragments[0]), 1.15 * double(fragments[1])) << fragments[0] << " vs " << fragments[1];
}

}  // namespace
}  // namespace frustra
