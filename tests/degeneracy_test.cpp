// The degenerate configurations naive geometry gets wrong, one named scene
// each, traced under the filtered and the exact kernel. Every split is audited:
// its parts add up to the beam (partition), no two share more than a rounding
// sliver (overlap), and the exact referee (exact_partition_defect) finds them
// disjoint and inside the beam; nothing is NaN or infinite; the ledger
// balances. Where the answer is known in closed form (a point light over a
// floor: its flux times the floor's solid angle), the deposited flux must match
// it: light through a shared edge counted twice or not at all would show.
// Last, the same scenes under the double kernel, to show what it breaks.
#include "splitter.h"
#include "frustra/tracer.h"
#include "support/reference.h"
#include "support/scene_builder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <set>
#include <string>

namespace frustra {
namespace {

using testing::add_material;
using testing::add_outward;
using testing::add_point_light;
using testing::add_quad;
using testing::rect_solid_angle;

struct Case {
  std::string name;
  std::function<Scene()> build;
  // The flux deposited, in closed form, per band (1 W/sr lights), if known.
  std::optional<double> deposited;
  int max_depth = 64;
  // The largest overlap of two parts of a split that rounding explains,
  // relative to the beam: a constructed vertex at distance |x| is off by about
  // 1e-16 |x|, which seen from a light at distance r is an angle of 1e-16 |x| / r.
  double rounding = 1e-12;
  // Set where the measures (partition, overlap, deposit) cannot be checked
  // under the filtered and exact kernels, saying why; the topological and
  // energy invariants are checked all the same.
  std::string no_measure_checks = "";
};

// The floor y = 0 over [-2, 2]^2 as unit tiles (shared edges on the grid lines).
void tiled_floor(Scene& s, int material) {
  for (int i = -2; i < 2; ++i)
    for (int k = -2; k < 2; ++k) add_quad(s, {i, 0, k}, {i, 0, k + 1}, {i + 1, 0, k + 1}, {i + 1, 0, k}, material);
}

const double kFloorFromOne = rect_solid_angle(-2, 2, -2, 2, 1.0);  // the tiled floor seen from y = 1

// The scene turned by 0.7 rad about (1, 2, 3) and shifted by about 1 km.
Scene moved(Scene s) {
  const Vec3 k = glm::normalize(Vec3(1, 2, 3)), shift(1234.5678, -987.6543, 3141.5926);
  const double angle = 0.7;
  auto turn = [&](const Vec3& v) {  // Rodrigues' formula
    return v * std::cos(angle) + glm::cross(k, v) * std::sin(angle) + k * glm::dot(k, v) * (1 - std::cos(angle));
  };
  for (Triangle& t : s.triangles)
    for (Vec3& v : t.v) v = turn(v) + shift;
  for (Light& l : s.lights) {
    l.position = turn(l.position) + shift;
    l.direction = turn(l.direction);
  }
  return s;
}

// A closed mesh standing on a floor and dipping through it, as a user's asset
// does when a ground plane is put at its lowest point: the StainedGlassLamp's
// base reached 3e-9 below its floor (shared/repro/sgl_floor_crash). A twisted
// vase of `segments` x 4 quads with caps, `size` tall, whose bottom ring and cap
// lie 1e-9 of its size below the floor y = 0 (8 sizes wide, two triangles);
// all of it one-sided diffuse, lit from above by a point light that sees the
// whole vase inside the floor's outline. So every watt that reaches the floor's
// plane lands on the floor or the vase, facing the light, and nothing on a
// back face: deposited = the floor's solid angle, absorbed = 0.
struct DippingVase {
  double size;
  Vec3 light;  // relative to the size
  static constexpr int kSegments = 48;
  static constexpr double kHalfFloor = 4.0;  // in sizes
  static constexpr double kDip = 1e-9;       // in sizes

  Scene build() const {
    Scene s;
    const int white = add_material(s, Spectrum(0.8));
    const double h = kHalfFloor * size;
    add_quad(s, {-h, 0, -h}, {-h, 0, h}, {h, 0, h}, {h, 0, -h}, white);
    const double heights[] = {-kDip, 0.12, 0.4, 0.7, 1.0};
    const double radii[] = {0.35, 0.42, 0.22, 0.3, 0.18};
    auto ring_point = [&](int i, int j) {
      const double a = 2 * kPi * (j + 0.37 * i) / kSegments;  // each ring twisted by a third of a segment
      return Vec3(radii[i] * std::cos(a), heights[i], radii[i] * std::sin(a)) * size;
    };
    for (int i = 0; i + 1 < 5; ++i)
      for (int j = 0; j < kSegments; ++j) {
        const Vec3 a = ring_point(i, j), b = ring_point(i, j + 1), c = ring_point(i + 1, j + 1), d = ring_point(i + 1, j);
        const Vec3 axis(0, 0.5 * (heights[i] + heights[i + 1]) * size, 0);
        add_outward(s, a, b, c, axis, white);
        add_outward(s, a, c, d, axis, white);
      }
    const Vec3 bottom(0, -kDip * size, 0), top(0, size, 0), middle(0, 0.5 * size, 0);
    for (int j = 0; j < kSegments; ++j) {
      add_outward(s, bottom, ring_point(0, j), ring_point(0, j + 1), middle, white);
      add_outward(s, top, ring_point(4, j), ring_point(4, j + 1), middle, white);
    }
    add_point_light(s, light * size, Spectrum(1.0));
    return s;
  }
  double floor_solid_angle() const {
    return rect_solid_angle(-kHalfFloor - light.x, kHalfFloor - light.x, -kHalfFloor - light.z,
                            kHalfFloor - light.z, light.y);
  }
};

std::vector<Case> cases() {
  std::vector<Case> c;
  // The octant beams' side planes x = 0 and z = 0 run exactly along tile edges.
  c.push_back({"beam_edges_along_tile_edges", [] {
                 Scene s;
                 tiled_floor(s, add_material(s, Spectrum(0.8)));
                 add_point_light(s, {0, 1, 0}, Spectrum(1.0));
                 return s;
               }, kFloorFromOne});
  // A one-sided wall in the light's plane is seen edge-on: no light, no shadow.
  c.push_back({"light_in_the_plane_of_a_wall", [] {
                 Scene s;
                 const int white = add_material(s, Spectrum(0.8));
                 tiled_floor(s, white);
                 add_quad(s, {0, 0, 0.5}, {0, 2, 0.5}, {0, 2, 1.5}, {0, 0, 1.5}, white);
                 add_point_light(s, {0, 1, 0}, Spectrum(1.0));
                 return s;
               }, kFloorFromOne});
  // A light on a floor inside a closed room: the half below escapes through
  // the floor's plane, the half above lands on walls and ceiling.
  c.push_back({"light_exactly_on_a_surface", [] {
                 Scene s;
                 const int white = add_material(s, Spectrum(0.8));
                 add_quad(s, {-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}, white);   // floor, up
                 add_quad(s, {-1, 2, -1}, {1, 2, -1}, {1, 2, 1}, {-1, 2, 1}, white);   // ceiling, down
                 add_quad(s, {-1, 0, -1}, {1, 0, -1}, {1, 2, -1}, {-1, 2, -1}, white); // walls, in
                 add_quad(s, {-1, 0, 1}, {-1, 2, 1}, {1, 2, 1}, {1, 0, 1}, white);
                 add_quad(s, {-1, 0, -1}, {-1, 2, -1}, {-1, 2, 1}, {-1, 0, 1}, white);
                 add_quad(s, {1, 0, -1}, {1, 0, 1}, {1, 2, 1}, {1, 2, -1}, white);
                 add_point_light(s, {0.5, 0, 0.25}, Spectrum(1.0));
                 return s;
               }, 2 * kPi});
  // Coincident copies, and a coplanar decal overlapping them: lit once.
  c.push_back({"coplanar_and_coincident_triangles", [] {
                 Scene s;
                 const int white = add_material(s, Spectrum(0.8)), red = add_material(s, Spectrum(0.8, 0.1, 0.1));
                 tiled_floor(s, white);
                 tiled_floor(s, white);
                 s.triangles.push_back({{{-1.5, 0, -0.5}, {0.5, 0, 1.5}, {1.5, 0, -1}}, red});
                 add_point_light(s, {0, 1, 0}, Spectrum(1.0));
                 return s;
               }, kFloorFromOne});
  // T-junctions: a big tile beside small ones whose corners lie on its edges,
  // the light straight above a T vertex.
  c.push_back({"shared_edges_and_t_junctions", [] {
                 Scene s;
                 const int white = add_material(s, Spectrum(0.8));
                 add_quad(s, {-2, 0, -2}, {-2, 0, 2}, {0, 0, 2}, {0, 0, -2}, white);
                 for (int k = -2; k < 2; ++k) add_quad(s, {0, 0, k}, {0, 0, k + 1}, {1, 0, k + 1}, {1, 0, k}, white);
                 for (double k = -2; k < 2; k += 0.5)
                   add_quad(s, {1, 0, k}, {1, 0, k + 0.5}, {2, 0, k + 0.5}, {2, 0, k}, white);
                 add_point_light(s, {0, 1, 0.5}, Spectrum(1.0));
                 return s;
               }, rect_solid_angle(-2, 2, -2.5, 1.5, 1.0)});
  // Zero-area triangles (a point, a segment) and needles over the floor; all
  // double-sided, so whatever the needles catch still counts as deposited.
  c.push_back({"zero_area_and_needle_triangles", [] {
                 Scene s;
                 const int white = add_material(s, Spectrum(0.8), MaterialKind::Diffuse, true);
                 tiled_floor(s, white);
                 s.triangles.push_back({{{0.3, 0.5, 0.3}, {0.3, 0.5, 0.3}, {0.3, 0.5, 0.3}}, white});
                 s.triangles.push_back({{{-1, 0.5, 0}, {0, 0.5, 0}, {1, 0.5, 0}}, white});
                 s.triangles.push_back({{{-1, 0.5, 0.25}, {1, 0.5, 0.25}, {1, 0.5 + 1e-12, 0.25}}, white});
                 s.triangles.push_back({{{-1, 0.25, -1}, {1, 0.25, 1}, {1, 0.25, 1 + 1e-9}}, white});
                 add_point_light(s, {0, 1, 0}, Spectrum(1.0));
                 return s;
               }, kFloorFromOne});
  // Two triangles passing through each other, double-sided, over the floor.
  c.push_back({"interpenetrating_triangles", [] {
                 Scene s;
                 const int white = add_material(s, Spectrum(0.8), MaterialKind::Diffuse, true);
                 tiled_floor(s, white);
                 s.triangles.push_back({{{-0.5, 0.2, -0.5}, {0.5, 0.6, -0.5}, {0, 0.4, 0.5}}, white});
                 s.triangles.push_back({{{-0.5, 0.6, -0.25}, {0.5, 0.2, -0.25}, {0.25, 0.4, 0.5}}, white});
                 add_point_light(s, {0, 1, 0}, Spectrum(1.0));
                 return s;
               }, kFloorFromOne});
  // A mirror standing on the floor, its lower edge on it; the reflected beams'
  // near plane contains the floor's edge line.
  c.push_back({"mirror_edge_touches_receiver", [] {
                 Scene s;
                 const int white = add_material(s, Spectrum(0.8));
                 const int mirror = add_material(s, Spectrum(0.9), MaterialKind::Mirror);
                 tiled_floor(s, white);
                 add_quad(s, {1, 0, -1}, {1, 0, 1}, {1, 1, 1}, {1, 1, -1}, mirror);
                 add_point_light(s, {0, 1, 0}, Spectrum(1.0));
                 return s;
               }, std::nullopt});
  // A mirror floor with a diffuse triangle lying on it (on the reflected
  // beams' near plane) and one standing on it along an edge.
  c.push_back({"triangles_on_and_touching_the_near_plane", [] {
                 Scene s;
                 const int white = add_material(s, Spectrum(0.8), MaterialKind::Diffuse, true);
                 const int mirror = add_material(s, Spectrum(0.9), MaterialKind::Mirror);
                 tiled_floor(s, mirror);
                 s.triangles.push_back({{{-1, 0, -1}, {0, 0, 1}, {1, 0, -1}}, white});
                 s.triangles.push_back({{{0.5, 0, -1}, {0.5, 0, 1}, {0.5, 1.5, 0}}, white});
                 add_point_light(s, {0, 1, 0}, Spectrum(1.0));
                 return s;
               }, std::nullopt});
  // Facing mirrors (a loop to the depth cap) and a corner reflector.
  c.push_back({"parallel_and_corner_mirrors", [] {
                 Scene s;
                 const int white = add_material(s, Spectrum(0.8));
                 const int mirror = add_material(s, Spectrum(0.9), MaterialKind::Mirror);
                 tiled_floor(s, white);
                 add_quad(s, {-1, 0, -1}, {-1, 1, -1}, {-1, 1, 1}, {-1, 0, 1}, mirror);  // x = -1, facing +x
                 add_quad(s, {1, 0, -1}, {1, 0, 1}, {1, 1, 1}, {1, 1, -1}, mirror);      // x = 1, facing -x
                 add_quad(s, {-1, 0, -1}, {1, 0, -1}, {1, 1, -1}, {-1, 1, -1}, mirror);  // z = -1: corners
                 add_point_light(s, {0, 0.5, 0}, Spectrum(1.0));
                 return s;
               }, std::nullopt, 16});
  // A solid glass cube resting on the floor: its bottom face in the floor's plane.
  c.push_back({"glass_solid_touching_a_floor", [] {
                 Scene s;
                 const int white = add_material(s, Spectrum(0.8));
                 const int glass = add_material(s, Spectrum(1.0), MaterialKind::Glass);
                 tiled_floor(s, white);
                 const Vec3 lo(-0.5, 0, -0.5), hi(0.5, 1, 0.5), mid = (lo + hi) * 0.5;
                 auto P = [&](int i) { return Vec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z); };
                 const int faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
                 for (const auto& f : faces) {
                   add_outward(s, P(f[0]), P(f[1]), P(f[2]), mid, glass);
                   add_outward(s, P(f[0]), P(f[2]), P(f[3]), mid, glass);
                 }
                 add_point_light(s, {0.25, 2, 0.6}, Spectrum(1.0));
                 return s;
               }, std::nullopt, 16});
  // Micrometre tiles a micrometre under the light cast metre-wide shadows on a
  // floor a million metres across: coordinates from 1e-6 to 1e6 in one scene.
  c.push_back({"micrometres_to_megametres", [] {
                 Scene s;
                 const int white = add_material(s, Spectrum(0.8), MaterialKind::Diffuse, true);
                 const double big = 1e6, u = 1e-6;
                 add_quad(s, {-big, 0, -big}, {-big, 0, big}, {big, 0, big}, {big, 0, -big}, white);
                 for (int i = -2; i < 2; ++i)
                   for (int k = -2; k < 2; ++k)
                     if ((i + k) % 2 == 0)
                       add_quad(s, {i * u, 1 - u, k * u}, {i * u, 1 - u, (k + 1) * u}, {(i + 1) * u, 1 - u, (k + 1) * u},
                                {(i + 1) * u, 1 - u, k * u}, white);
                 add_point_light(s, {0.3 * u, 1, 0.1 * u}, Spectrum(1.0));
                 return s;
               }, rect_solid_angle(-1e6, 1e6, -1e6, 1e6, 1.0), 64, /* 1e-16 * 1e6 m / 1 m */ 1e-9});
  // A closed mesh dipping through its floor by 1e-9 of its size, at the
  // sizes of a model in millimetres, in metres and in kilometres.
  for (const double size : {1e-3, 1.0, 1e3}) {
    const DippingVase vase{size, {0.61, 3.0, 0.23}};
    c.push_back({"closed_mesh_dipping_through_a_floor_" + std::string(size < 1 ? "mm" : size > 1 ? "km" : "m"),
                 [vase] { return vase.build(); }, vase.floor_solid_angle()});
  }
  // Each case again, moved by a rigid motion with no simple numbers in it and
  // far from the origin: the degeneracies become near-degeneracies of rounded
  // coordinates (what scenes from modelling tools have), which only exact
  // predicates decide consistently. Rounding grows with the offset (1e3 m).
  const std::size_t n = c.size();
  for (std::size_t i = 0; i < n; ++i) {
    Case m = c[i];
    m.name += "_moved";
    m.rounding = std::max(m.rounding, 1e-10);
    m.build = [build = c[i].build] { return moved(build()); };
    // A vertex rounded at 3 km is off by 2e-13 m, 2e-7 of a micrometre tile;
    // a split cuts a tile at many such vertices.
    if (c[i].name == "micrometres_to_megametres") m.rounding = 1e-5;
    if (c[i].name == "light_exactly_on_a_surface")
      m.no_measure_checks = "moved, the light is no longer on the floor but within the rounding of 1 km "
                            "coordinates (1e-13 m) of it: the floor's solid angle is not defined to rounding";
    c.push_back(std::move(m));
  }
  return c;
}

struct Audit {
  LightTransport transport;
  double worst_partition = 0.0, worst_overlap = 0.0;
  std::string exact_defect;
  bool finite = true;
};


// The exact referee re-splits every beam exactly: bounded, as a mirror loop has
// many beams.
constexpr int kRefereeSplits = 3000;

Audit audit(const Scene& scene, Kernel kernel, int max_depth) {
  Audit a;
  TraceOptions options;
  options.kernel = kernel;
  options.threads = 1;
  options.max_depth = max_depth;
  int refereed = 0;
  options.on_split = [&](const SplitEvent& event) {
    // Finer beams landed on another's split are not split (SplitEvent::was_split).
    if (!event.was_split && !event.candidates.empty()) return;
    const Beam& beam = event.beam;
    const SplitResult& split = event.split;
    const std::span<const int> candidates = event.candidates;
    a.worst_partition = std::max(a.worst_partition, std::isfinite(partition_error(split, beam)) ? partition_error(split, beam) : 1e300);
    a.worst_overlap = std::max(a.worst_overlap, max_overlap(split, beam));
    for (const Fragment& f : split.fragments)
      for (const Vec3& v : f.polygon.v) a.finite = a.finite && std::isfinite(v.x + v.y + v.z);
    if (a.exact_defect.empty() && refereed++ < kRefereeSplits)
      if (const auto d = exact_partition_defect(scene.triangles, candidates, beam)) a.exact_defect = *d;
  };
  a.transport = trace_lights(scene, options);
  const LedgerEntry e = a.transport.ledger.total();
  for (const Spectrum& s :
       {e.emitted, e.deposited, e.escaped, e.absorbed, e.scattered, e.culled, e.truncated, e.shading_gain})
    a.finite = a.finite && finite(s);
  for (const Footprint& f : a.transport.footprints) a.finite = a.finite && finite(f.intensity);
  return a;
}

// Whether the audit shows a broken invariant (the double kernel's failures).
bool broken(const Audit& a, const Case& c) {
  const LedgerEntry e = a.transport.ledger.total();
  const double tolerance = std::max(1e-9, c.rounding);
  if (!a.finite || !(a.worst_partition <= tolerance) || !(a.worst_overlap <= c.rounding) ||
      !(e.rel_imbalance() <= 1e-12))
    return true;
  return c.deposited && !(std::abs(sum(e.deposited) - 3.0 * *c.deposited) <= tolerance * 3.0 * *c.deposited);
}

class Degeneracy : public ::testing::TestWithParam<std::tuple<std::string, Kernel>> {};

TEST_P(Degeneracy, InvariantsHold) {
  const auto& [name, kernel] = GetParam();
  for (const Case& c : cases()) {
    if (c.name != name) continue;
    Scene scene = c.build();
    scene.finalise();
    const Audit a = audit(scene, kernel, c.max_depth);
    const LedgerEntry e = a.transport.ledger.total();
    EXPECT_TRUE(a.finite) << "a NaN or infinity";
    EXPECT_EQ(a.exact_defect, "");
    EXPECT_LE(e.rel_imbalance(), 1e-12);
    if (!c.no_measure_checks.empty()) {
      std::printf("measures not checked: %s\n", c.no_measure_checks.c_str());
      return;
    }
    const double tolerance = std::max(1e-9, c.rounding);
    EXPECT_LE(a.worst_partition, tolerance);
    EXPECT_LE(a.worst_overlap, c.rounding);
    // Three bands of 1 W/sr each.
    if (c.deposited) {
      EXPECT_NEAR(sum(e.deposited), 3.0 * *c.deposited, tolerance * 3.0 * *c.deposited);
    }
    if (name == "light_exactly_on_a_surface") {
      EXPECT_NEAR(sum(e.escaped), 3.0 * 2 * kPi, 1e-9);
    }
    if (name == "parallel_and_corner_mirrors") {
      EXPECT_GT(a.transport.stats.truncated, 0u);
    }
    return;
  }
  FAIL() << "no case " << name;
}

std::vector<std::string> case_names() {
  std::vector<std::string> names;
  for (const Case& c : cases()) names.push_back(c.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(Kernels, Degeneracy,
                         ::testing::Combine(::testing::ValuesIn(case_names()),
                                            ::testing::Values(Kernel::Filtered, Kernel::Exact)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + to_string(std::get<1>(info.param));
                         });

// The double kernel on the same scenes: which it gets wrong. Printed, and two
// asserted: the scale case, whose metre-sized shadows come from micrometre
// geometry where rounded determinants of nearly parallel rays decide at
// random, and coplanar triangles moved off the grid, where a rounded
// determinant is noise about zero and coplanar triangles seem to cross.
TEST(Degeneracy, WhatTheDoubleKernelGetsWrong) {
  std::set<std::string> wrong;
  for (const Case& c : cases()) {
    Scene scene = c.build();
    scene.finalise();
    const Audit a = audit(scene, Kernel::Double, c.max_depth);
    if (broken(a, c)) wrong.insert(c.name);
    std::printf("double kernel, %-42s %s (partition %.1e, overlap %.1e)\n", c.name.c_str(),
                broken(a, c) ? "BROKEN" : "holds", a.worst_partition, a.worst_overlap);
  }
  EXPECT_TRUE(wrong.count("micrometres_to_megametres"));
  EXPECT_TRUE(wrong.count("coplanar_and_coincident_triangles_moved"));
}

}  // namespace
}  // namespace frustra
