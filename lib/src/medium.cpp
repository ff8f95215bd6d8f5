#include "frustra/medium.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace frustra {

Spectrum Medium::scattered_share() const {
  const Spectrum t = extinction();
  Spectrum s(0.0);
  for (int c = 0; c < 3; ++c)
    if (sigma_s[c] > 0.0) s[c] = std::isfinite(t[c]) ? sigma_s[c] / t[c] : 0.0;
  return s;
}

double henyey_greenstein(double cos_theta, double g) {
  const double denom = 1.0 + g * g - 2.0 * g * cos_theta;
  return (1.0 - g * g) / (4.0 * kPi * denom * std::sqrt(denom));
}

Interval clip_to_box(const Bounds3& box, const Vec3& a, const Vec3& d, double s0, double s1) {
  Interval r{s0, s1};
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) {
      if (a[k] < box.lo[k] || a[k] > box.hi[k]) return {};
      continue;
    }
    double t0 = (box.lo[k] - a[k]) / d[k], t1 = (box.hi[k] - a[k]) / d[k];
    if (t0 > t1) std::swap(t0, t1);
    r.lo = std::max(r.lo, t0);
    r.hi = std::min(r.hi, t1);
  }
  return r;
}

namespace {

// How far back from x along -u (u the light's direction at x, any length) the
// light's path starts, in multiples of u: at its start plane, at a finite
// diverging apex, or infinitely far.
double start_back(const LightPath& p, const Vec3& x, const Vec3& u) {
  if (p.start) {
    const Vec3 o = p.start->a.p;
    const Vec3 n = glm::cross(p.start->b - o, p.start->c - o);
    const double s = glm::dot(n, x - o) / glm::dot(n, u);
    return std::isfinite(s) ? std::max(0.0, s) : 0.0;
  }
  if (!p.apex.at_infinity && !p.converging) return 1.0;
  return std::numeric_limits<double>::infinity();
}

}  // namespace

double LightPath::length_to(const Vec3& x) const {
  const Vec3 u = apex.light_at(x, converging);
  const double back = start_back(*this, x, u);
  const double speed = glm::length(u);
  if (!box) return back * speed;
  return clip_to_box(*box, x, -u, 0.0, back).length() * speed;
}

double LightPath::length_through(const Vec3& x) const {
  const Vec3 u = apex.light_at(x, converging);
  if (!box) return std::numeric_limits<double>::infinity();
  const double back = start_back(*this, x, u);
  return clip_to_box(*box, x, u, -back, std::numeric_limits<double>::infinity()).length() * glm::length(u);
}

}  // namespace frustra
