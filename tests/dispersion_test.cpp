// Wavelength bands and dispersion: the bands' colours, the extension's ior
// formula, and the prism of shared/refs, whose note says by Snell's law where
// light of 450, 550 and 650 nm through the prism's centre meets the screen.
#include "frustra/gltf_loader.h"
#include "frustra/renderer.h"
#include "frustra/tracer.h"
#include "support/scene_builder.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>

namespace frustra {
namespace {

using testing::add_camera;
using testing::add_material;
using testing::add_outward;
using testing::add_point_light;
using testing::add_quad;
using testing::data_dir;

TEST(Bands, ColoursAddUpToWhite) {
  for (int n : {3, 7, 32, 200}) {
    const Bands b = Bands::spectral(n);
    ASSERT_EQ(b.size(), std::size_t(n));
    Spectrum total(0.0);
    for (const Spectrum& c : b.colour) total += c;
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(total[ch], 1.0, 1e-12) << n;
    EXPECT_NEAR(b.wavelength.front(), 380.0 + 200.0 / n, 1e-9);
  }
  const Bands b = Bands::spectral(40);  // 10 nm bands: 445-455 nm is blue, 645-655 nm red
  const Spectrum blue = b.colour[7], red = b.colour[27];
  EXPECT_NEAR(b.wavelength[7], 455.0, 1e-9);
  EXPECT_GT(blue.z, 5.0 * std::max(blue.x, blue.y));
  EXPECT_GT(red.x, 5.0 * std::max(red.y, red.z));
  EXPECT_THROW(Bands::spectral(2), std::invalid_argument);
}

// The fit follows the CIE table where it is tabulated to 4 digits (x, y, z
// bar at 450, 550, 600 nm) to within the fit's stated accuracy.
TEST(Bands, ColourMatchingFunctionsFollowTheCieObserver) {
  const struct {
    double l;
    Vec3 xyz;
  } table[] = {{450, {0.3362, 0.0380, 1.7721}}, {550, {0.4334, 0.9950, 0.0087}}, {600, {1.0622, 0.6310, 0.0008}}};
  for (const auto& row : table) {
    const Vec3 f = cie_xyz(row.l);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(f[c], row.xyz[c], 0.03 * std::max(row.xyz[c], 0.3)) << row.l;
  }
}

nlohmann::json prism_note() {
  std::ifstream in(data_dir() + "/refs/s4_prism_screen_dispersion_note.json");
  return nlohmann::json::parse(in);
}

Vec3 vec(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

TEST(Dispersion, IorFollowsTheExtensionsFormula) {
  const Scene scene = load_gltf(data_dir() + "/refs/s4_prism_screen_dispersion.gltf");
  const Material* glass = nullptr;
  for (const Material& m : scene.materials)
    if (m.kind == MaterialKind::Glass) glass = &m;
  ASSERT_NE(glass, nullptr);
  EXPECT_EQ(glass->dispersion, 1.0);
  const nlohmann::json note = prism_note();
  for (const char* band : {"450_nm", "550_nm", "650_nm"})
    EXPECT_NEAR(glass->ior_at(std::stod(band)), note["rays"][band]["ior"].get<double>(), 1e-14) << band;
}

// Area-weighted centroid and area of convex polygons.
void accumulate(PolygonView p, Vec3& moment, double& total) {
  for (std::size_t i = 1; i + 1 < p.v.size(); ++i) {
    const double a = 0.5 * glm::length(glm::cross(p.v[i] - p.v[0], p.v[i + 1] - p.v[0]));
    moment += (p.v[0] + p.v[i] + p.v[i + 1]) * (a / 3.0);
    total += a;
  }
}

// Issue 3, test 2. An opaque plate across the light with a small square hole
// centred on the ray that, at this band's ior, crosses the prism's centre. The
// light through it stays parallel through the prism's flat faces, so the map
// from the hole to the screen is affine and the centroid of the lit patch is
// exactly where that ray lands: it must be within 2 mm of the note's point.
TEST(Dispersion, PrismSendsEachBandWhereSnellsLawDoes) {
  const nlohmann::json note = prism_note();
  const Vec3 d = glm::normalize(vec(note["light_direction"]));
  const struct {
    const char* key;
    int channel;  // --rgb: 650 nm carries red, 550 green, 450 blue
  } bands[] = {{"650_nm", 0}, {"550_nm", 1}, {"450_nm", 2}};
  Vec3 previous(0.0);
  for (const auto& band : bands) {
    Scene scene = load_gltf(data_dir() + "/refs/s4_prism_screen_dispersion.gltf");
    const nlohmann::json& ray = note["rays"][band.key];
    const Vec3 entry = vec(ray["entry_point"]);
    Vec3 u = glm::normalize(glm::cross(d, Vec3(0, 1, 0))), v = glm::cross(u, d);
    const Vec3 c = entry - d * 0.05;  // the plate, 5 cm before the prism
    const double hole = 1e-3, outer = 0.5;
    const int black = add_material(scene, Spectrum(0.0));
    const Vec3 o[4] = {c + (-u - v) * outer, c + (u - v) * outer, c + (u + v) * outer, c + (-u + v) * outer};
    const Vec3 h[4] = {c + (-u - v) * hole, c + (u - v) * hole, c + (u + v) * hole, c + (-u + v) * hole};
    for (int i = 0; i < 4; ++i) {
      const int j = (i + 1) % 4;
      scene.triangles.push_back({{o[i], o[j], h[j]}, black});
      scene.triangles.push_back({{o[i], h[j], h[i]}, black});
    }
    scene.finalise();
    TraceOptions opt;
    opt.bands = Bands::rgb();
    const LightTransport t = trace_lights(scene, opt);
    EXPECT_LE(t.ledger.total().rel_imbalance(), 1e-12);
    // This band's light on the screen (triangles 0 and 1), along the strongest
    // path (twice refracted; inner reflections are 4% of it or less). The hole
    // may reach the prism as several beams, equal to rounding.
    const Footprint* main = nullptr;
    double best = 0.0;
    for (const Footprint& f : t.footprints) {
      if (f.triangle > 1 || f.intensity[band.channel] <= best) continue;
      bool pure = true;
      for (int ch = 0; ch < 3; ++ch) pure &= ch == band.channel || f.intensity[ch] == 0.0;
      if (pure && f.apex.at_infinity) main = &f, best = f.intensity[band.channel];
    }
    ASSERT_NE(main, nullptr) << band.key;
    // The note's light direction is rounded from the file's quaternion: 1e-7.
    EXPECT_NEAR(glm::distance(main->apex.p, vec(ray["exit_dir"])), 0.0, 1e-6) << band.key;
    Vec3 moment(0.0);
    double total = 0.0;
    for (const Footprint& f : t.footprints)
      if (f.triangle <= 1 && f.apex == main->apex &&
          std::abs(f.intensity[band.channel] - best) <= 1e-9 * best)
        for (const PolygonView p : f.pieces) accumulate(p, moment, total);
    ASSERT_GT(total, 0.0);
    const Vec3 landed = moment / total;
    EXPECT_LE(glm::distance(landed, vec(ray["screen_hit"])), 2e-3) << band.key;
    std::printf("prism: %s lands %.3g mm from Snell's point\n", band.key,
                1e3 * glm::distance(landed, vec(ray["screen_hit"])));
    // Red is bent least: the bands land in spectral order along the screen.
    if (band.channel > 0) {
      EXPECT_GT(glm::distance(landed, previous), 0.03) << band.key;
    }
    previous = landed;
  }
}

// The camera sees dispersion as the light pass makes it: a camera ray meeting
// dispersive glass is followed band by band, each refracted with its band's
// ior. With the three rgb bands (one channel each), every channel of the view
// through a dispersive prism is then that channel of the view through a plain
// prism of that band's ior, light pass included: the prism seen through
// itself shows its colours.
struct PrismView {
  Scene scene;
  Film film;
};

PrismView view_through_prism(double ior, double dispersion) {
  PrismView v;
  Scene& s = v.scene;
  // A far backdrop of glowing and dark vertical stripes, lit faintly through
  // the prism by a point light beside the camera.
  const int bright = add_material(s, Spectrum(0.5));
  s.materials[bright].emission = Spectrum(1.0);
  const int dark = add_material(s, Spectrum(0.5));
  for (int i = 0; i < 30; ++i) {
    const double x0 = -45.0 + 3.0 * i, x1 = x0 + 3.0;
    add_quad(s, {x0, -20, -20}, {x1, -20, -20}, {x1, 20, -20}, {x0, 20, -20}, i % 2 ? dark : bright);
  }
  const int glass = add_material(s, Spectrum(1.0), MaterialKind::Glass);
  s.materials[glass].thin_walled = false;
  s.materials[glass].ior = ior;
  s.materials[glass].dispersion = dispersion;
  // A prism along y, apex towards the camera.
  const Vec3 a{-0.6, 0, -0.4}, b{0.6, 0, -0.4}, c{0, 0, 0.5}, up{0, 1.2, 0}, inside{0, 0, -0.1};
  add_outward(s, a - up, b - up, c - up, inside, glass);
  add_outward(s, a + up, b + up, c + up, inside, glass);
  for (const auto& [p, q] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
    add_outward(s, p - up, q - up, q + up, inside, glass);
    add_outward(s, p - up, q + up, p + up, inside, glass);
  }
  add_point_light(s, {0.4, 0.5, 3.0}, Spectrum(20.0));
  add_camera(s, {0, 0, 3}, {0, 0, 0}, 0.6, 1.0);
  s.finalise();
  TraceOptions trace;
  trace.bands = Bands::rgb();
  trace.threads = 2;
  // Bands are culled as parts of the beam they came from (Beam::share), so
  // that culling differs from a plain prism's by up to min_flux of the light:
  // nothing is culled here, and the tree ends at the depth cap.
  trace.min_flux = 0.0;
  trace.max_depth = 4;
  const LightTransport t = trace_lights(s, trace);
  EXPECT_LE(t.ledger.total().rel_imbalance(), 1e-12);
  RenderOptions render;
  render.width = 40;
  render.spp = 4;
  render.edge_spp = 4;  // which pixels are edges depends on the paths a sample takes
  render.bands = Bands::rgb();
  render.threads = 2;
  v.film = render_camera(s, FootprintIndex(t.footprints, s.triangles), render);
  return v;
}

TEST(Dispersion, CameraSeesEachBandRefractedWithItsIor) {
  const double ior = 1.5, dispersion = 20.0 / 10.0;  // Abbe number 10: a wide spectrum
  const PrismView dispersive = view_through_prism(ior, dispersion);
  const Bands rgb = Bands::rgb();
  std::vector<PrismView> plain;
  for (int c = 0; c < 3; ++c)
    plain.push_back(view_through_prism(dispersive.scene.materials[2].ior_at(rgb.wavelength[c]), 0.0));
  const Film& f = dispersive.film;
  int coloured = 0, differ = 0;
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) {
      const Spectrum d = f.at(x, y);
      for (int c = 0; c < 3; ++c) {
        const double want = plain[c].film.at(x, y)[c];
        EXPECT_NEAR(d[c], want, 1e-9 * std::max(1.0, std::abs(want))) << x << "," << y << " channel " << c;
      }
      // The plain prisms disagree where the backdrop's edge is seen through
      // the prism (so the test can tell the bands apart), and the dispersive
      // prism shows colour there.
      if (std::abs(plain[0].film.at(x, y).x - plain[2].film.at(x, y).x) > 0.05) ++differ;
      if (std::max({d.x, d.y, d.z}) > 0.1 && std::min({d.x, d.y, d.z}) < 0.5 * std::max({d.x, d.y, d.z}))
        ++coloured;
    }
  EXPECT_GE(differ, 8);
  EXPECT_GE(coloured, 8);
}

}  // namespace
}  // namespace frustra
