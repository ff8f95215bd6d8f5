#include "frustra/lights.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace frustra {
namespace {

// Spot lights narrower than this get a fan of beams circumscribing their outer
// cone; wider ones (up to glTF's limit of pi/2) the whole sphere.
constexpr double kMaxFanCone = kPi / 3.0;
constexpr int kFanBeams = 8;

Beam make_beam(const Light& light, int light_index, std::vector<Vec3> corners) {
  Beam b;
  b.apex = light.kind == LightKind::Directional ? Apex::infinite(light.direction) : Apex(light.position);
  if (orient3d(b.apex, corners[0], corners[1], corners[2]) == Sign::Negative)
    std::reverse(corners.begin(), corners.end());
  b.corners = std::move(corners);
  b.light = light_index;
  b.intensity = light.intensity;
  if (light.kind == LightKind::Spot) b.axis = light.direction;
  b.kind = BeamKind::Primary;
  return b;
}

// Gauss-Legendre nodes and weights on [-1, 1], by Newton's iteration on P_n.
template <int N>
struct GaussLegendre {
  std::array<double, N> x{}, w{};
  GaussLegendre() {
    for (int i = 0; i < N; ++i) {
      double z = std::cos(kPi * (i + 0.75) / (N + 0.5)), dp = 0.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = 0.0;
        for (int k = 1; k <= N; ++k) {
          const double p2 = p1;
          p1 = p0;
          p0 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p2) / k;
        }
        dp = N * (z * p0 - p1) / (z * z - 1.0);
        const double dz = p0 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x[i] = z;
      w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
  }
};

// Antiderivative in c of the spot falloff f(c) (see Light::falloff).
struct SpotProfile {
  double co, s, cs;
  explicit SpotProfile(const Light& l) {
    co = std::cos(l.outer_cone);
    s = std::max(1e-3, std::cos(l.inner_cone) - co);  // glTF's guard, as in Light::falloff
    cs = std::min(1.0, co + s);
  }
  double H(double c) const {
    if (c <= co) return 0.0;
    const double k = std::min(c, cs) - co;
    return k * k * k / (3.0 * s * s) + std::max(0.0, c - cs);
  }
  // G / sin^2 theta with G = H(1) - H(c); where f = 1 this is 1 / (1 + c).
  double g(double c) const {
    if (c >= cs) return 1.0 / (1.0 + c);
    return (H(1.0) - H(c)) / (1.0 - c * c);
  }
};

// The integral of f over a spherical polygon by Green's theorem on the sphere:
// the integral equals the contour integral of G(theta) dphi about the spot axis,
// and along a great arc from u to w, a . (omega x d omega) / sin^2 theta = dphi
// reduces it to k * integral of g(a . omega(s)) ds with a constant k. Each arc is
// cut where f has kinks and integrated by Gauss-Legendre, which is then exact
// to rounding for these smooth pieces.
//
// The potential G vanishes on the axis and is singular only opposite it, so the
// polygon is first clipped to the hemisphere about the axis. f is zero outside
// it (the outer cone is at most pi/2), so the clip changes no light, and it
// keeps the antipode, where the formula would break down, out of the polygon.
double spot_integral(const Light& light, const Vec3& a, const ConvexPolygon& whole, const Vec3& apex) {
  static const GaussLegendre<20> gl;
  const SpotProfile prof(light);
  Vec3 fu, fv;
  orthonormal_frame(a, fu, fv);
  PointPlane hemisphere{apex, apex + fu, apex + fv};
  if (glm::dot(glm::cross(fu, fv), a) < 0.0) hemisphere = hemisphere.flipped();
  const ConvexPolygon poly = clip(whole, hemisphere);
  double total = 0.0;
  for (std::size_t i = 0; i < poly.v.size(); ++i) {
    const Vec3 u = glm::normalize(poly.v[i] - apex);
    const Vec3 w = glm::normalize(poly.v[(i + 1) % poly.v.size()] - apex);
    const Vec3 perp = w - glm::dot(u, w) * u;
    const double plen = glm::length(perp);
    if (plen == 0.0) continue;
    const Vec3 e = perp / plen;
    const double alpha = std::atan2(plen, glm::dot(u, w));
    const double k = glm::dot(a, glm::cross(u, e));
    const double A = glm::dot(a, u), B = glm::dot(a, e);
    const double R = std::hypot(A, B), phi0 = std::atan2(B, A);
    std::vector<double> cuts{0.0, alpha};
    for (double ck : {prof.co, prof.cs}) {
      if (R == 0.0 || std::abs(ck) > R) continue;
      const double d = std::acos(std::clamp(ck / R, -1.0, 1.0));
      for (double s0 : {phi0 + d, phi0 - d})
        for (double sh : {-2.0 * kPi, 0.0, 2.0 * kPi})
          if (s0 + sh > 0.0 && s0 + sh < alpha) cuts.push_back(s0 + sh);
    }
    std::sort(cuts.begin(), cuts.end());
    double edge = 0.0;
    for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
      const double lo = cuts[c], hi = cuts[c + 1];
      const int panels = std::max(1, int(std::ceil((hi - lo) / 0.2)));
      for (int p = 0; p < panels; ++p) {
        const double pl = lo + (hi - lo) * p / panels, ph = lo + (hi - lo) * (p + 1) / panels;
        const double mid = 0.5 * (pl + ph), half = 0.5 * (ph - pl);
        for (int q = 0; q < 20; ++q) {
          const double s = mid + half * gl.x[q];
          edge += gl.w[q] * half * prof.g(A * std::cos(s) + B * std::sin(s));
        }
      }
    }
    total += k * edge;
  }
  return std::abs(total);
}

// Convex hull of 2D points, counter-clockwise (Andrew's monotone chain).
std::vector<std::array<double, 2>> convex_hull(std::vector<std::array<double, 2>> p) {
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  auto turn = [](const auto& o, const auto& a, const auto& b) {
    return orient2d(o[0], o[1], a[0], a[1], b[0], b[1]);
  };
  std::vector<std::array<double, 2>> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && turn(h[k - 2], h[k - 1], p[i]) != Sign::Positive) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && turn(h[k - 2], h[k - 1], p[i - 1]) != Sign::Positive) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// The prism of a directional light: its section is the outline of the scene's
// box seen along the light (the hull of the projected corners), widened by
// this fraction of the box's size so that rounding in the projection cannot
// leave a corner of the scene outside. The light is booked as the flux
// through that section: what misses every triangle escapes.
constexpr double kDirectionalMargin = 1e-9;

Beam directional_beam(const Light& light, int light_index, const Bounds3& scene_bounds) {
  Vec3 u, v;
  orthonormal_frame(light.direction, u, v);
  const double size = glm::length(scene_bounds.hi - scene_bounds.lo) +
                      glm::length(glm::max(glm::abs(scene_bounds.lo), glm::abs(scene_bounds.hi)));
  const double margin = kDirectionalMargin * std::max(size, 1.0);
  std::vector<std::array<double, 2>> projected;
  double depth = 1e300;
  for (int c = 0; c < 8; ++c) {
    const Vec3 p = scene_bounds.corner(c);
    projected.push_back({glm::dot(p, u), glm::dot(p, v)});
    depth = std::min(depth, glm::dot(p, light.direction));
  }
  // A box seen along an axis projects to a rectangle or a point; a flat scene
  // to a segment: pad those into a polygon too.
  std::vector<std::array<double, 2>> hull = convex_hull(projected);
  double cx = 0.0, cy = 0.0;
  for (const auto& h : hull) cx += h[0] / hull.size(), cy += h[1] / hull.size();
  if (hull.size() < 3)
    hull = {{cx - margin, cy - margin}, {cx + margin, cy - margin}, {cx + margin, cy + margin},
            {cx - margin, cy + margin}};
  std::vector<Vec3> corners;
  for (const auto& h : hull) {
    const double dx = h[0] - cx, dy = h[1] - cy, len = std::hypot(dx, dy);
    const double grow = len > 0.0 ? 1.0 + margin / len : 1.0;
    corners.push_back(u * (cx + dx * grow) + v * (cy + dy * grow) + light.direction * (depth - margin));
  }
  return make_beam(light, light_index, std::move(corners));
}

}  // namespace

std::vector<Beam> primary_beams(const Light& light, int light_index, const Bounds3& scene_bounds) {
  std::vector<Beam> beams;
  if (light.kind == LightKind::Directional) {
    if (!scene_bounds.empty()) beams.push_back(directional_beam(light, light_index, scene_bounds));
    return beams;
  }
  const Vec3& o = light.position;
  if (light.kind == LightKind::Spot && light.outer_cone < kMaxFanCone) {
    Vec3 u, v;
    orthonormal_frame(light.direction, u, v);
    // Rim of a polygon circumscribing the outer cone's circle.
    const double beta = std::atan(std::tan(light.outer_cone) / std::cos(kPi / kFanBeams));
    std::vector<Vec3> rim(kFanBeams);
    for (int k = 0; k < kFanBeams; ++k) {
      const double phi = 2.0 * kPi * k / kFanBeams;
      rim[k] = o + light.direction * std::cos(beta) +
               (u * std::cos(phi) + v * std::sin(phi)) * std::sin(beta);
    }
    const Vec3 centre = o + light.direction;
    for (int k = 0; k < kFanBeams; ++k)
      beams.push_back(make_beam(light, light_index, {centre, rim[k], rim[(k + 1) % kFanBeams]}));
    return beams;
  }
  // The octahedron: eight beams, one per octant.
  for (int oct = 0; oct < 8; ++oct) {
    const double sx = (oct & 1) ? -1.0 : 1.0, sy = (oct & 2) ? -1.0 : 1.0,
                 sz = (oct & 4) ? -1.0 : 1.0;
    beams.push_back(make_beam(light, light_index,
                              {o + Vec3(sx, 0, 0), o + Vec3(0, sy, 0), o + Vec3(0, 0, sz)}));
  }
  return beams;
}

double falloff_measure(const Light& light, const std::optional<Vec3>& axis, const ConvexPolygon& poly,
                       const Apex& apex) {
  if (light.kind == LightKind::Spot && axis && !apex.at_infinity) return spot_integral(light, *axis, poly, apex.p);
  return beam_measure(poly, apex);
}

}  // namespace frustra
