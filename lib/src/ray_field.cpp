#include "ray_field.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace frustra {
namespace {

template <class Direction>
std::optional<ConvexPolygon> hits(const ConvexPolygon& origins, Direction&& dir, const Vec3& point,
                                  const Vec3& normal) {
  ConvexPolygon out;
  out.v.reserve(origins.v.size());
  for (std::size_t i = 0; i < origins.v.size(); ++i) {
    const Vec3& o = origins.v[i];
    const Vec3 d = dir(i);
    const double t = glm::dot(point - o, normal) / glm::dot(d, normal);
    if (!(t > 0.0) || !std::isfinite(t)) return std::nullopt;
    out.v.push_back(o + d * t);
  }
  return out;
}

}  // namespace

std::optional<ConvexPolygon> ray_hits(const ConvexPolygon& origins, std::span<const Vec3> dirs, const Vec3& point,
                                      const Vec3& normal) {
  if (dirs.size() != origins.v.size()) return std::nullopt;
  return hits(origins, [&](std::size_t i) { return dirs[i]; }, point, normal);
}

std::optional<ConvexPolygon> ray_hits(const ConvexPolygon& origins, const Apex& apex, bool converging,
                                      const Vec3& point, const Vec3& normal) {
  return hits(origins, [&](std::size_t i) { return apex.light_at(origins.v[i], converging); }, point, normal);
}

Vec3 interpolate_ray(const ConvexPolygon& frame, std::span<const Vec3> dirs, const Vec3& x) {
  return glm::normalize(interpolate(frame, dirs, x));
}

Vec3 interpolate(const ConvexPolygon& frame, std::span<const Vec3> values, const Vec3& x) {
  const std::optional<FanTriangle> t = fan_triangle(frame.v, x);
  if (!t) return values[0];
  return values[t->a] * t->wa + values[t->b] * t->wb + values[t->c] * t->wc;
}

std::optional<FanTriangle> fan_triangle(std::span<const Vec3> frame, const Vec3& x) {
  // The fan triangle whose smallest barycentric coordinate of x is largest:
  // the one that holds x, or for a point just outside (rounding) the nearest.
  // A field interpolated over the fan is continuous across its diagonals, so
  // near one either choice gives the same value to rounding: a construction,
  // not a decision.
  const std::size_t n = frame.size();
  double best = -INFINITY;
  std::optional<FanTriangle> out;
  for (std::size_t j = 1; j + 1 < n; ++j) {
    const FanTriangle t{0, j, j + 1};
    const Vec3 &a = frame[t.a], &b = frame[t.b], &c = frame[t.c];
    const Vec3 nl = glm::cross(b - a, c - a);
    const double nn = glm::dot(nl, nl);
    if (!(nn > 0.0)) continue;
    const double wb = glm::dot(glm::cross(x - a, c - a), nl) / nn;
    const double wc = glm::dot(glm::cross(b - a, x - a), nl) / nn;
    const double wa = 1.0 - wb - wc;
    const double worst = std::min({wa, wb, wc});
    if (worst <= best) continue;
    best = worst;
    out = FanTriangle{t.a, t.b, t.c, wa, wb, wc};
  }
  return out;
}

}  // namespace frustra
