// Beer-Lambert attenuation inside glass solids (KHR_materials_volume), checked
// with parallel light, where every path length is known in closed form.
#include "frustra/renderer.h"
#include "frustra/tracer.h"
#include "support/scene_builder.h"

#include <gtest/gtest.h>

#include <cmath>

namespace frustra {
namespace {

using testing::add_camera;
using testing::add_directional_light;
using testing::add_material;
using testing::add_quad;

int add_water(Scene& s, double ior, Spectrum colour, double distance) {
  const int m = add_material(s, Spectrum(1.0), MaterialKind::Glass);
  s.materials[m].ior = ior;
  s.materials[m].thin_walled = false;
  s.materials[m].attenuation_color = colour;
  s.materials[m].attenuation_distance = distance;
  return m;
}

// A glass slab of thickness h over a floor, sunlight straight down: each pass
// through the slab keeps T = c^(h / d), so the floor gets (1 - R)^2 T / (1 - R^2 T^2)
// of the light on the slab, and the ledger books the rest as reflected away
// (escaped) or absorbed.
TEST(Medium, AttenuatingSlabSumsItsInnerBounces) {
  Scene s;
  const int white = add_material(s, Spectrum(0.8));
  add_quad(s, {-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}, white);
  const Spectrum colour(0.5, 0.8, 0.95);
  const double h = 0.1, d = 0.2, a = 0.25;
  const int g = add_water(s, 1.5, colour, d);
  const double top = 0.5, bottom = top - h;
  add_quad(s, {-a, top, -a}, {-a, top, a}, {a, top, a}, {a, top, -a}, g);
  add_quad(s, {-a, bottom, -a}, {a, bottom, -a}, {a, bottom, a}, {-a, bottom, a}, g);
  add_directional_light(s, {0, -1, 0}, Spectrum(1.0));
  s.finalise();
  TraceOptions opt;
  opt.min_flux = 0.0;
  opt.max_depth = 30;
  const LightTransport t = trace_lights(s, opt);
  const LedgerEntry e = t.ledger.total();
  EXPECT_LE(e.rel_imbalance(), 1e-12);
  const double r = 0.04, slab = 4 * a * a;
  Spectrum want(0.0);
  for (int c = 0; c < 3; ++c) {
    const double tr = std::pow(colour[c], h / d);
    want[c] = (4.0 - slab) + slab * (1 - r) * (1 - r) * tr / (1 - r * r * tr * tr);
  }
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(e.deposited[c], want[c], 1e-12 * want[c]) << c;
  EXPECT_GT(e.absorbed.x, e.absorbed.z);  // red is taken most
  // And the footprints give the same irradiance under the slab.
  const FootprintIndex index(t.footprints, s.triangles);
  const Spectrum under = index.irradiance(s, 0, {-0.1, 0.0, 0.05}, true);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(under[c], (want[c] - (4.0 - slab)) / slab, 1e-12) << c;
}

// A pool: a water surface (front up) over a floor that lies inside the water.
// The floor's footprint applies the transmittance of the path from the surface
// at each point, and a camera looking straight down through the surface sees
// the floor through the same water again.
TEST(Medium, PoolFloorSeenThroughTheWater) {
  Scene s;
  const int white = add_material(s, Spectrum(0.6));
  add_quad(s, {-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}, white);
  const Spectrum colour(0.3, 0.7, 0.9);
  const double depth = 0.4, d = 1.0, ior = 1.33;
  const int water = add_water(s, ior, colour, d);
  add_quad(s, {-1, depth, -1}, {-1, depth, 1}, {1, depth, 1}, {1, depth, -1}, water);
  add_directional_light(s, {0, -1, 0}, Spectrum(2.0));
  add_camera(s, {0.0, 3.0, 0.0001}, {0, 0, 0}, 0.01, 1.0);  // a narrow view straight down
  s.finalise();
  const LightTransport t = trace_lights(s);
  EXPECT_LE(t.ledger.total().rel_imbalance(), 1e-12);
  const double r = (ior - 1) * (ior - 1) / ((ior + 1) * (ior + 1));
  Spectrum tr;
  for (int c = 0; c < 3; ++c) tr[c] = std::pow(colour[c], depth / d);
  const Spectrum e_floor = 2.0 * (1 - r) * tr;
  const FootprintIndex index(t.footprints, s.triangles);
  const Spectrum e = index.irradiance(s, 0, {0.2, 0.0, 0.3}, true);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(e[c], e_floor[c], 1e-12 * e_floor[c]) << c;
  EXPECT_NEAR(sum(t.ledger.total().deposited), sum(e_floor) * 4.0, 1e-12 * sum(e_floor) * 4.0);
  RenderOptions o;
  o.width = 4;
  o.spp = 1;
  const Film film = render_camera(s, index, o);
  const Spectrum want = (1 - r) * tr * 0.6 / kPi * e_floor;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(film.at(1, 1)[c], want[c], 1e-6 * want[c]) << c;
}

}  // namespace
}  // namespace frustra
