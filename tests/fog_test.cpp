// Fog and single scattering (medium.h, shafts.h): attenuation of the light
// that reaches surfaces, the light scattered towards a camera ray against
// closed forms, the shadow shafts' exact segments, and the ledger.
#include "frustra/camera.h"
#include "frustra/errors.h"
#include "frustra/gltf_loader.h"
#include "frustra/medium.h"
#include "frustra/renderer.h"
#include "frustra/shafts.h"
#include "frustra/tracer.h"
#include "support/scene_builder.h"

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

namespace frustra {
namespace {

using testing::add_camera;
using testing::add_directional_light;
using testing::add_material;
using testing::add_point_light;
using testing::add_quad;

Medium fog_medium(double sigma_s, double sigma_a, double g = 0.0) {
  Medium m;
  m.sigma_s = Spectrum(sigma_s);
  m.sigma_a = Spectrum(sigma_a);
  m.g = g;
  return m;
}

LightTransport trace(const Scene& s) {
  TraceOptions opt;
  opt.min_flux = 0.0;
  opt.bands = Bands::rgb();
  return trace_lights(s, opt);
}

// The radiance a point light of intensity I in a non-absorbing fog of
// coefficient beta scatters (isotropically) towards the origin of a ray that
// passes it at distance h, its nearest point at t_c, over t in [0, D]: with
// t - t_c = h tan(xi) and eta = pi/4 + xi/2 (Sun, Ramamoorthi, Narasimhan and
// Nayar, "A practical analytic single scattering model for real time
// rendering", 2005),
//   L = beta I e^(-beta t_c) / (2 pi h) [F(beta h, eta1) - F(beta h, eta0)],
//   F(u, v) = integral from 0 to v of exp(-u tan eta) d eta,
// F taken here by 61-point Gauss-Kronrod to 1e-14.
double air_light(double beta, double intensity, double h, double tc, double d) {
  auto F = [&](double v) {
    return boost::math::quadrature::gauss_kronrod<double, 61>::integrate(
        [&](double eta) { return std::exp(-beta * h * std::tan(eta)); }, 0.0, v, 15, 1e-14);
  };
  const double eta0 = kPi / 4 + 0.5 * std::atan(-tc / h), eta1 = kPi / 4 + 0.5 * std::atan((d - tc) / h);
  return beta * intensity * std::exp(-beta * tc) / (2 * kPi * h) * (F(eta1) - F(eta0));
}

// A point light in fog, a dark wall behind: the light a ray gathers on its
// way to the wall is the closed-form air-light, for thin and for thick fog.
TEST(Fog, AirLightOfAPointLightMatchesTheClosedForm) {
  for (const double beta : {1e-6, 0.05, 0.5, 2.0}) {
    Scene s;
    const int black = add_material(s, Spectrum(0.0));
    add_quad(s, {-10, -10, -5}, {10, -10, -5}, {10, 10, -5}, {-10, 10, -5}, black);
    const double intensity = 3.0;
    add_point_light(s, {0.3, 0.4, 0.0}, Spectrum(intensity));
    s.fog = Fog{fog_medium(beta, 0.0), {{-20, -20, -20}, {20, 20, 20}}};
    s.finalise();
    const LightTransport t = trace(s);
    const ShaftIndex shafts(s, t.shafts, 1e-12);
    // From (-2, 0, 1) towards (1, 0.2, -5): the wall at t = 1.
    const Ray ray{{-2, 0, 1}, {3, 0.2, -6}};
    const Vec3 a = s.lights[0].position;
    const double unit = glm::length(ray.dir);
    const double tc = glm::dot(a - ray.origin, ray.dir) / unit;  // as a length
    const double h = glm::length(a - (ray.origin + ray.dir * (tc / unit)));
    const double want = air_light(beta, intensity, h, tc, unit);
    const Spectrum got = shafts.inscattered(ray, 0.0, 1.0, -1);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want, 1e-6 * want) << "beta " << beta << " channel " << c;
    // In the thin limit the closed form is elementary: beta I / (4 pi h) times
    // the angle the segment spans seen from the light.
    if (beta == 1e-6) {
      const double angle = std::atan((unit - tc) / h) - std::atan(-tc / h);
      EXPECT_NEAR(got.x, beta * intensity / (4 * kPi * h) * angle, 1e-5 * got.x);
    }
  }
}

// Sunlight straight down through fog onto a floor, an opaque square above it
// casting a shadow: a horizontal ray at half its height crosses the lit fog,
// the shadow shaft and the lit fog again, exactly at the shadow's sides, and
// gathers sigma_s p(90 deg) E0 exp(-sigma_t (top - y)) times the integral of
// exp(-sigma_t s) over the lit lengths s of its path.
TEST(Fog, AShadowShaftLeavesExactlyTheLitSegments) {
  Scene s;
  const int white = add_material(s, Spectrum(0.5));
  add_quad(s, {-4, 0, -4}, {-4, 0, 4}, {4, 0, 4}, {4, 0, -4}, white);
  add_quad(s, {-0.5, 1, -0.5}, {-0.5, 1, 0.5}, {0.5, 1, 0.5}, {0.5, 1, -0.5}, white);  // the occluder
  const double e0 = 2.0, sigma_s = 0.3, sigma_a = 0.1, g = 0.4, top = 3.0;
  add_directional_light(s, {0, -1, 0}, Spectrum(e0));
  s.fog = Fog{fog_medium(sigma_s, sigma_a, g), {{-3, -1, -3}, {3, top, 3}}};
  s.finalise();
  const LightTransport t = trace(s);
  ASSERT_FALSE(t.shafts.empty());
  const ShaftIndex shafts(s, t.shafts, 1e-12);
  const double y = 0.5, z = 0.1;
  const Ray ray{{-5, y, z}, {1, 0, 0}};
  // The lit parts of the path inside the box: x in [-3, -0.5] and [0.5, 3].
  std::vector<std::pair<double, double>> lit;
  for (const ShaftIndex::Crossing& c : shafts.crossings(ray, 0.0, 20.0, -1)) lit.push_back({c.lo, c.hi});
  std::sort(lit.begin(), lit.end());
  std::vector<std::pair<double, double>> merged;
  for (const auto& [lo, hi] : lit) {
    if (!merged.empty() && lo <= merged.back().second) merged.back().second = std::max(merged.back().second, hi);
    else merged.push_back({lo, hi});
  }
  ASSERT_EQ(merged.size(), 2u);
  EXPECT_NEAR(merged[0].first, 2.0, 1e-12);
  EXPECT_NEAR(merged[0].second, 4.5, 1e-12);
  EXPECT_NEAR(merged[1].first, 5.5, 1e-12);
  EXPECT_NEAR(merged[1].second, 8.0, 1e-12);
  // The radiance: the eye's path starts in the box at t = 2.
  const double k = sigma_s + sigma_a;
  auto lit_integral = [&](double a, double b) { return (std::exp(-k * (a - 2.0)) - std::exp(-k * (b - 2.0))) / k; };
  const double want = sigma_s * henyey_greenstein(0.0, g) * e0 * std::exp(-k * (top - y)) *
                      (lit_integral(2.0, 4.5) + lit_integral(5.5, 8.0));
  const Spectrum got = shafts.inscattered(ray, 0.0, 20.0, -1);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want, 1e-9 * want) << c;
  // The floor under the fog gets the sun attenuated from the box's top.
  const FootprintIndex index(t.footprints, s.triangles);
  const Spectrum floor = index.irradiance(s, 0, {2.0, 0.0, 2.5}, true);
  EXPECT_NEAR(floor.x, e0 * std::exp(-k * top), 1e-12);
  EXPECT_NEAR(index.irradiance(s, 0, {0.1, 0.0, 0.2}, true).x, 0.0, 1e-15);  // in the shadow
}

// A sun straight down onto a mirror in fog: a horizontal ray crosses the
// light going down and its reflection going up, each scattered at 90
// degrees, the reflection having come the longer way.
TEST(Fog, ReflectedBeamsScatterLikePrimaryOnes) {
  Scene s;
  const int mirror = add_material(s, Spectrum(0.9), MaterialKind::Mirror);
  add_quad(s, {-4, 0, -4}, {-4, 0, 4}, {4, 0, 4}, {4, 0, -4}, mirror);
  const double e0 = 1.5, sigma_s = 0.2, sigma_a = 0.05, g = -0.3, top = 2.0, y = 0.75;
  add_directional_light(s, {0, -1, 0}, Spectrum(e0));
  s.fog = Fog{fog_medium(sigma_s, sigma_a, g), {{-2, -1, -2}, {2, top, 2}}};
  s.finalise();
  const LightTransport t = trace(s);
  const ShaftIndex shafts(s, t.shafts, 1e-12);
  const Ray ray{{-3, y, 0.2}, {1, 0, 0}};
  const double k = sigma_s + sigma_a;
  const double path = (1 - std::exp(-k * 4.0)) / k;  // the eye's path through the box, x in [-2, 2]
  const double down = e0 * std::exp(-k * (top - y)), up = 0.9 * e0 * std::exp(-k * (top + y));
  const double want = sigma_s * henyey_greenstein(0.0, g) * (down + up) * path;
  const Spectrum got = shafts.inscattered(ray, 0.0, 10.0, -1);
  EXPECT_NEAR(got.x, want, 1e-9 * want);
}

// The same through a thin glass sheet: what it transmits, 1 - 2R/(1 + R) at
// normal incidence, scatters below it, its path counted from the box's top.
TEST(Fog, RefractedBeamsScatterLikePrimaryOnes) {
  Scene s;
  const int white = add_material(s, Spectrum(0.5));
  add_quad(s, {-4, 0, -4}, {-4, 0, 4}, {4, 0, 4}, {4, 0, -4}, white);
  const int sheet = add_material(s, Spectrum(1.0), MaterialKind::Glass);
  s.materials[sheet].ior = 1.5;
  add_quad(s, {-4, 1, -4}, {-4, 1, 4}, {4, 1, 4}, {4, 1, -4}, sheet);
  const double e0 = 2.0, sigma_s = 0.3, sigma_a = 0.1, top = 2.5, y = 0.4;
  add_directional_light(s, {0, -1, 0}, Spectrum(e0));
  s.fog = Fog{fog_medium(sigma_s, sigma_a), {{-2, -1, -2}, {2, top, 2}}};
  s.finalise();
  const LightTransport t = trace(s);
  EXPECT_LE(t.ledger.total().rel_imbalance(), 1e-12);
  const ShaftIndex shafts(s, t.shafts, 1e-12);
  const Ray ray{{-3, y, 0.3}, {1, 0, 0}};
  const double k = sigma_s + sigma_a, r = 0.04, transmitted = 1 - 2 * r / (1 + r);
  const double want = sigma_s * henyey_greenstein(0.0, 0.0) * e0 * transmitted * std::exp(-k * (top - y)) *
                      (1 - std::exp(-k * 4.0)) / k;
  EXPECT_NEAR(shafts.inscattered(ray, 0.0, 10.0, -1).x, want, 1e-9 * want);
}

// Every watt of a point light in fog is booked: what reaches the floor
// (I cos / r^2 attenuated), what the fog takes (scattered and absorbed in the
// ratio of its coefficients) and what leaves the fog's box.
TEST(Fog, TheLedgerBooksWhatTheFogScattersAndAbsorbs) {
  Scene s;
  const int white = add_material(s, Spectrum(0.7));
  add_quad(s, {-3, 0, -3}, {-3, 0, 3}, {3, 0, 3}, {3, 0, -3}, white);
  const int grey = add_material(s, Spectrum(0.4), MaterialKind::Diffuse, true);
  add_quad(s, {-0.3, 1.2, -0.3}, {-0.3, 1.2, 0.3}, {0.3, 1.2, 0.3}, {0.3, 1.2, -0.3}, grey);
  const double intensity = 5.0, sigma_s = 0.25, sigma_a = 0.15, height = 2.0;
  add_point_light(s, {0.1, height, 0.2}, Spectrum(intensity));
  s.fog = Fog{fog_medium(sigma_s, sigma_a, 0.5), {{-4, -0.5, -4}, {4, 3, 4}}};
  s.finalise();
  const LightTransport t = trace(s);
  const LedgerEntry e = t.ledger.total();
  EXPECT_LE(e.rel_imbalance(), 1e-12);
  EXPECT_GT(sum(e.scattered), 0.0);
  EXPECT_GT(sum(e.escaped), 0.0);
  EXPECT_NEAR(e.scattered.x / (e.scattered.x + e.absorbed.x), sigma_s / (sigma_s + sigma_a), 1e-12);
  const double total_flux = 4 * kPi * intensity;
  EXPECT_NEAR(sum(e.emitted) / 3, total_flux, 1e-9 * total_flux);
  // The floor beside the occluder's shadow: I cos / r^2 times exp(-sigma_t r).
  const FootprintIndex index(t.footprints, s.triangles);
  const Vec3 x{-1.0, 0.0, 1.5};  // on triangle 0, beside the shadow
  const Vec3 d = x - s.lights[0].position;
  const double r = glm::length(d);
  const double want = intensity * (height / r) / (r * r) * std::exp(-(sigma_s + sigma_a) * r);
  EXPECT_NEAR(index.irradiance(s, 0, x, true).x, want, 1e-12 * want);
}

// The camera pass adds what the fog scatters and attenuates what it sees:
// with one sample per pixel, a pixel is the ray through its centre.
TEST(Fog, TheCameraSeesTheShaftsAndThroughTheFog) {
  Scene s;
  const int white = add_material(s, Spectrum(0.8));
  add_quad(s, {-3, 0, -3}, {-3, 0, 3}, {3, 0, 3}, {3, 0, -3}, white);
  add_point_light(s, {0.0, 2.0, 0.0}, Spectrum(4.0));
  add_camera(s, {0.0, 1.0, 5.0}, {0.0, 0.5, 0.0}, 0.8, 1.0);
  s.fog = Fog{fog_medium(0.2, 0.05), {{-4, -1, -4}, {4, 3, 6}}};
  s.finalise();
  const LightTransport t = trace(s);
  const FootprintIndex index(t.footprints, s.triangles);
  const ShaftIndex shafts(s, t.shafts);
  RenderOptions ro;
  ro.width = 16;
  ro.spp = 1;
  ro.edge_spp = 1;
  const Film film = render_camera(s, index, shafts, ro);
  const Film clear = render_camera(s, index, ro);
  const ImagePlane image(s.cameras[0], film.width, film.height);
  for (const auto& [i, j] : {std::pair{8, 12}, std::pair{3, 14}, std::pair{8, 2}}) {
    const Ray ray = image.ray(i + 0.5, j + 0.5);
    const RayHit hit = s.bvh.intersect(s.triangles, ray, 0.0, 1e300);
    const double t_end = hit ? hit.t : std::numeric_limits<double>::infinity();
    Spectrum want = shafts.inscattered(ray, 0.0, t_end, -1);
    Spectrum without = Spectrum(0.0);
    if (hit) {
      const Vec3 x = ray.origin + ray.dir * hit.t;
      const double length = clip_to_box(s.fog->box, ray.origin, ray.dir, 0.0, hit.t).length() * glm::length(ray.dir);
      without = s.albedo(hit.triangle, x) / kPi * index.irradiance(s, hit.triangle, x, hit.front) *
                std::exp(-0.25 * length);
      want += without;
    }
    EXPECT_NEAR(film.at(i, j).x, want.x, 1e-9 * want.x + 1e-15) << i << "," << j;
    EXPECT_NEAR(clear.at(i, j).x, without.x, 1e-9 * without.x + 1e-15) << i << "," << j;
    EXPECT_GT(want.x, without.x);
  }
}

// A glass slab whose interior scatters (KHR_materials_volume_scatter's albedo
// and anisotropy), sunlight straight down: a ray inside the slab gathers the
// light going down and the light the bottom reflects back up, each summed
// over the inner bounces (R^2 T^2 per round trip, T = exp(-sigma_t h)); the
// medium books its albedo's share of what it takes as scattered.
TEST(Fog, AScatteringSolidScattersInside) {
  Scene s;
  const int white = add_material(s, Spectrum(0.8));
  add_quad(s, {-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}, white);
  const int glass = add_material(s, Spectrum(1.0), MaterialKind::Glass);
  Material& m = s.materials[glass];
  m.ior = 1.5;
  m.thin_walled = false;
  m.attenuation_color = Spectrum(0.5);
  m.attenuation_distance = 0.4;
  m.scatter_albedo = Spectrum(0.8, 0.6, 0.3);
  m.scatter_anisotropy = 0.2;
  const double a = 0.25, top = 0.5, h = 0.1, bottom = top - h, e0 = 1.0;
  add_quad(s, {-a, top, -a}, {-a, top, a}, {a, top, a}, {a, top, -a}, glass);
  add_quad(s, {-a, bottom, -a}, {a, bottom, -a}, {a, bottom, a}, {-a, bottom, a}, glass);
  add_directional_light(s, {0, -1, 0}, Spectrum(e0));
  s.finalise();
  TraceOptions opt;
  opt.min_flux = 0.0;
  opt.max_depth = 40;
  const LightTransport t = trace_lights(s, opt);
  const LedgerEntry e = t.ledger.total();
  EXPECT_LE(e.rel_imbalance(), 1e-12);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(e.scattered[c] / (e.scattered[c] + e.absorbed[c]), m.scatter_albedo[c], 1e-12) << c;
  const ShaftIndex shafts(s, t.shafts, 1e-12);
  const double k = -std::log(0.5) / 0.4, r = 0.04, tr = std::exp(-k * h), y = 0.47;
  const double down = e0 * (1 - r) * std::exp(-k * (top - y)) / (1 - r * r * tr * tr);
  const double up = e0 * (1 - r) * r * tr * std::exp(-k * (y - bottom)) / (1 - r * r * tr * tr);
  const Ray ray{{-0.2, y, 0.05}, {1, 0, 0}};
  const double length = 0.4;
  const double want = m.interior().sigma_s.x * henyey_greenstein(0.0, 0.2) * (down + up) * (1 - std::exp(-k * length)) / k;
  EXPECT_NEAR(shafts.inscattered(ray, 0.0, length, glass).x, want, 1e-9 * want);
  EXPECT_EQ(shafts.inscattered(ray, 0.0, length, -1), Spectrum(0.0));  // the air does not scatter
}

std::string materials_with_scatter(const nlohmann::json& scatter, const nlohmann::json& volume) {
  std::ifstream in(testing::data_dir() + "/loader/materials.gltf");
  nlohmann::json g = nlohmann::json::parse(in);
  g["materials"][2]["extensions"]["KHR_materials_volume"] = volume;
  g["materials"][2]["extensions"]["KHR_materials_volume_scatter"] = scatter;
  g["extensionsUsed"].push_back("KHR_materials_volume_scatter");
  return g.dump();
}

// The draft KHR_materials_volume_scatter: read, said to be a draft, checked.
TEST(Fog, VolumeScatterIsReadFromGltf) {
  const nlohmann::json volume = {{"thicknessFactor", 0.1}, {"attenuationDistance", 2.0},
                                 {"attenuationColor", {0.5, 0.6, 0.7}}};
  const Scene s = load_gltf_from_memory(
      materials_with_scatter({{"multiscatterColor", {0.9, 0.5, 0.1}}, {"scatterAnisotropy", -0.4}}, volume),
      "scatter.gltf", testing::data_dir() + "/loader");
  const Material& m = s.materials[2];
  EXPECT_EQ(m.scatter_albedo, Spectrum(0.9, 0.5, 0.1));
  EXPECT_EQ(m.scatter_anisotropy, -0.4);
  const Medium inside = m.interior();
  EXPECT_NEAR(inside.sigma_s.y, 0.5 * -std::log(0.6) / 2.0, 1e-15);
  EXPECT_NEAR(inside.sigma_a.y, 0.5 * -std::log(0.6) / 2.0, 1e-15);
  EXPECT_TRUE(std::any_of(s.warnings.begin(), s.warnings.end(), [](const std::string& w) {
    return w.find("KHR_materials_volume_scatter is a draft") != std::string::npos;
  }));
  // Without an attenuation there is nothing to scatter: ignored, and said so.
  const Scene clear = load_gltf_from_memory(materials_with_scatter({{"multiscatterColor", {0.9, 0.5, 0.1}}},
                                                                   {{"thicknessFactor", 0.1}}),
                                            "clear.gltf", testing::data_dir() + "/loader");
  EXPECT_EQ(clear.materials[2].scatter_albedo, Spectrum(0.0));
  EXPECT_TRUE(std::any_of(clear.warnings.begin(), clear.warnings.end(), [](const std::string& w) {
    return w.find("KHR_materials_volume_scatter is ignored") != std::string::npos;
  }));
  for (const auto& [bad, says] :
       {std::pair{nlohmann::json{{"multiscatterColor", {1.5, 0.5, 0.1}}}, "multiscatterColor must be numbers in [0, 1]"},
        std::pair{nlohmann::json{{"multiscatterColor", {0.5, 0.1}}}, "multiscatterColor must be an array of 3"},
        std::pair{nlohmann::json{{"scatterAnisotropy", 1.0}}, "scatterAnisotropy must be a number in (-1, 1)"}}) {
    try {
      load_gltf_from_memory(materials_with_scatter(bad, volume), "bad.gltf", testing::data_dir() + "/loader");
      ADD_FAILURE() << says;
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.gltf: materials[2]"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  }
}

// The phase function is a probability density over the sphere, with mean
// cosine g.
TEST(Fog, HenyeyGreensteinIsNormalisedWithMeanCosineG) {
  for (const double g : {-0.7, 0.0, 0.3, 0.9}) {
    auto integral = [&](auto weight) {
      return 2 * kPi * boost::math::quadrature::gauss_kronrod<double, 61>::integrate(
                           [&](double c) { return henyey_greenstein(c, g) * weight(c); }, -1.0, 1.0, 15, 1e-13);
    };
    EXPECT_NEAR(integral([](double) { return 1.0; }), 1.0, 1e-10) << g;
    EXPECT_NEAR(integral([](double c) { return c; }), g, 1e-10) << g;
  }
}

TEST(Fog, ClipToBox) {
  const Bounds3 box{{0, 0, 0}, {1, 2, 3}};
  const Interval in = clip_to_box(box, {-1, 1, 1}, {2, 0, 0}, 0.0, 10.0);
  EXPECT_DOUBLE_EQ(in.lo, 0.5);
  EXPECT_DOUBLE_EQ(in.hi, 1.0);
  EXPECT_TRUE(clip_to_box(box, {-1, 5, 1}, {1, 0, 0}, 0.0, 10.0).empty());
  EXPECT_DOUBLE_EQ(clip_to_box(box, {0.5, 1, 1}, {0, 0, 1}, 0.0, std::numeric_limits<double>::infinity()).hi, 2.0);
  // A light path from a sun: the part inside the box behind x.
  const LightPath sun{Apex::infinite({0, -1, 0}), false, nullptr, &box};
  EXPECT_DOUBLE_EQ(sun.length_to({0.5, 0.5, 1}), 1.5);
  EXPECT_DOUBLE_EQ(sun.length_through({0.5, 0.5, 1}), 2.0);
}

}  // namespace
}  // namespace frustra
