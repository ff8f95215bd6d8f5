#include "frustra/lights.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace frustra {
namespace {

Light spot(double inner, double outer, Vec3 axis) {
  Light l;
  l.kind = LightKind::Spot;
  l.position = {0.3, 1.0, -0.2};
  l.direction = glm::normalize(axis);
  l.inner_cone = inner;
  l.outer_cone = outer;
  l.intensity = Spectrum(2.0);
  return l;
}

TEST(Lights, PointLightBeamsTileTheSphere) {
  Light l;
  l.position = {0.1, 0.2, 0.3};
  l.intensity = Spectrum(1.0);
  double omega = 0.0;
  for (const Beam& b : primary_beams(l, 0)) {
    ASSERT_EQ(orient3d(b.apex, b.corners[0], b.corners[1], b.corners[2]), Sign::Positive);
    omega += solid_angle(b.base(), b.apex.p);
  }
  EXPECT_NEAR(omega, 4.0 * kPi, 1e-13);
  EXPECT_NEAR(l.flux().x, 4.0 * kPi, 1e-13);
}

// The spot's primary beams carry exactly its analytic flux, for narrow (fan)
// and wide (octahedron) cones and for a hard edge (inner = outer - tiny).
TEST(Lights, SpotBeamsCarryTheAnalyticFlux) {
  for (auto [inner, outer] : {std::pair{0.0, 0.4}, {0.3, 0.5}, {0.2, 1.2}, {0.0, kPi / 2}, {0.7, 0.7001}}) {
    const Light l = spot(inner, outer, {0.2, -1.0, 0.4});
    double integral = 0.0;
    for (const Beam& b : primary_beams(l, 0)) integral += falloff_measure(l, b.axis, b.base(), b.apex);
    EXPECT_NEAR(integral * 2.0, l.flux().x, 1e-12 * l.flux().x) << inner << " " << outer;
  }
}

// The boundary integral against brute-force quadrature of the falloff over a
// polygon straddling the falloff band.
TEST(Lights, SpotFalloffIntegralMatchesQuadrature) {
  const Light l = spot(0.2, 0.6, {0, -1, 0});
  const ConvexPolygon quad{{{-0.1, 0, -0.5}, {0.9, 0, -0.5}, {0.9, 0, 0.4}, {-0.1, 0, 0.4}}};
  // Midpoint rule over the quad in the plane y = 0: dw = cos / r^2 dA.
  const int n = 1500;
  double brute = 0.0;
  const double dx = 1.0 / n, dz = 0.9 / n;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) {
      const Vec3 p(-0.1 + (i + 0.5) * dx, 0, -0.5 + (k + 0.5) * dz);
      const Vec3 d = p - l.position;
      const double r = glm::length(d);
      brute += l.falloff(d / r) * (l.position.y / r) / (r * r) * dx * dz;
    }
  EXPECT_NEAR(falloff_measure(l, l.direction, quad, l.position), brute, 2e-6 * brute);
}

TEST(Lights, SpotFalloffFollowsGltf) {
  const Light l = spot(0.2, 0.6, {0, 0, -1});
  EXPECT_DOUBLE_EQ(l.falloff({0, 0, -1}), 1.0);
  EXPECT_DOUBLE_EQ(l.falloff({std::sin(0.2), 0, -std::cos(0.2)}), 1.0);
  EXPECT_DOUBLE_EQ(l.falloff({std::sin(0.61), 0, -std::cos(0.61)}), 0.0);
  const double c = std::cos(0.4), t = (c - std::cos(0.6)) / (std::cos(0.2) - std::cos(0.6));
  EXPECT_NEAR(l.falloff({std::sin(0.4), 0, -c}), t * t, 1e-15);
}

}  // namespace
}  // namespace frustra
