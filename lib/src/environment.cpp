#include "frustra/environment.h"

#include "frustra/errors.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <tuple>

namespace frustra {
namespace {

// Rec. 709 luminance of linear sRGB: what the cut balances.
double luminance(const Spectrum& s) { return 0.2126 * s.x + 0.7152 * s.y + 0.0722 * s.z; }

// A rectangle of pixels [x0, x1) x [y0, y1) and its energy.
struct Region {
  int x0, y0, x1, y1;
  double energy;
};

}  // namespace

EnvironmentMap::EnvironmentMap(Film radiance, std::string name) : map_(std::move(radiance)), name_(std::move(name)) {
  if (map_.width < 1 || map_.height < 1) throw SceneError(name_ + ": the environment map is empty");
  for (int j = 0; j < map_.height; ++j)
    for (int i = 0; i < map_.width; ++i) {
      const Spectrum& l = map_.at(i, j);
      for (int c = 0; c < 3; ++c)
        if (!(l[c] >= 0.0) || !std::isfinite(l[c]))
          throw SceneError(name_ + ": pixel (" + std::to_string(i) + ", " + std::to_string(j) +
                           ") of the environment map is negative or not finite");
    }
}

Vec3 EnvironmentMap::direction(double u, double v) {
  const double phi = 2.0 * kPi * u, theta = kPi * v;
  return {std::sin(phi) * std::sin(theta), std::cos(theta), -std::cos(phi) * std::sin(theta)};
}

double EnvironmentMap::pixel_solid_angle(int row) const {
  return 2.0 * kPi / map_.width * (kPi / map_.height) * std::sin(kPi * (row + 0.5) / map_.height);
}

Spectrum EnvironmentMap::radiance(const Vec3& d) const {
  const Vec3 n = glm::normalize(d);
  const double v = std::acos(std::clamp(n.y, -1.0, 1.0)) / kPi;
  double u = std::atan2(n.x, -n.z) / (2.0 * kPi);
  u -= std::floor(u);
  const double x = u * map_.width - 0.5, y = std::clamp(v * map_.height - 0.5, 0.0, map_.height - 1.0);
  const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
  const double tx = x - x0, ty = y - y0;
  const int y1 = std::min(y0 + 1, map_.height - 1);
  auto at = [&](int i, int j) { return map_.at(((i % map_.width) + map_.width) % map_.width, j); };
  return (at(x0, y0) * (1.0 - tx) + at(x0 + 1, y0) * tx) * (1.0 - ty) +
         (at(x0, y1) * (1.0 - tx) + at(x0 + 1, y1) * tx) * ty;
}

std::vector<Light> EnvironmentMap::median_cut(int count) const {
  const int w = map_.width, h = map_.height;
  // Summed-area table of luminance times solid angle.
  std::vector<double> sat(std::size_t(w + 1) * (h + 1), 0.0);
  auto s = [&](int i, int j) -> double& { return sat[std::size_t(j) * (w + 1) + i]; };
  for (int j = 0; j < h; ++j) {
    const double omega = pixel_solid_angle(j);
    for (int i = 0; i < w; ++i)
      s(i + 1, j + 1) = luminance(map_.at(i, j)) * omega + s(i, j + 1) + s(i + 1, j) - s(i, j);
  }
  auto energy = [&](int x0, int y0, int x1, int y1) { return s(x1, y1) - s(x0, y1) - s(x1, y0) + s(x0, y0); };

  // Splits r into two where the energy halves, along its angularly longer side;
  // false for a single pixel.
  auto split = [&](const Region& r, Region& a, Region& b) {
    const double width = (r.x1 - r.x0) * (2.0 * kPi / w) * std::sin(kPi * 0.5 * (r.y0 + r.y1) / h);
    const double height = (r.y1 - r.y0) * (kPi / h);
    const bool across_u = r.x1 - r.x0 >= 2 && (width >= height || r.y1 - r.y0 < 2);
    if (!across_u && r.y1 - r.y0 < 2) return false;
    const int lo = (across_u ? r.x0 : r.y0) + 1, hi = (across_u ? r.x1 : r.y1) - 1;
    auto part = [&](int k) { return across_u ? energy(r.x0, r.y0, k, r.y1) : energy(r.x0, r.y0, r.x1, k); };
    // The first cut with at least half below it, or the one before if closer.
    int k = hi;
    for (int a0 = lo, b0 = hi; a0 <= b0;) {
      const int mid = a0 + (b0 - a0) / 2;
      if (part(mid) >= 0.5 * r.energy) {
        k = mid;
        b0 = mid - 1;
      } else {
        a0 = mid + 1;
      }
    }
    if (k > lo && std::abs(part(k - 1) - 0.5 * r.energy) < std::abs(part(k) - 0.5 * r.energy)) --k;
    a = r, b = r;
    (across_u ? a.x1 : a.y1) = k;
    (across_u ? b.x0 : b.y0) = k;
    a.energy = part(k);
    b.energy = r.energy - a.energy;
    return true;
  };

  auto less_energy = [](const Region& a, const Region& b) {
    if (a.energy != b.energy) return a.energy < b.energy;
    return std::tie(a.y0, a.x0) > std::tie(b.y0, b.x0);  // deterministic among equals
  };
  std::priority_queue<Region, std::vector<Region>, decltype(less_energy)> open(less_energy);
  std::vector<Region> done;
  const Region all{0, 0, w, h, energy(0, 0, w, h)};
  if (all.energy > 0.0) open.push(all);
  while (!open.empty() && int(open.size() + done.size()) < count) {
    const Region r = open.top();
    open.pop();
    Region a, b;
    if (!split(r, a, b)) {
      done.push_back(r);
      continue;
    }
    for (const Region& c : {a, b})
      if (c.energy > 0.0) open.push(c);
  }
  for (; !open.empty(); open.pop()) done.push_back(open.top());
  std::sort(done.begin(), done.end(), [](const Region& a, const Region& b) {
    return std::tie(a.y0, a.x0) < std::tie(b.y0, b.x0);
  });

  std::vector<Light> lights;
  for (const Region& r : done) {
    Spectrum irradiance(0.0);
    Vec3 centroid(0.0);
    for (int j = r.y0; j < r.y1; ++j) {
      const double omega = pixel_solid_angle(j);
      for (int i = r.x0; i < r.x1; ++i) {
        const Spectrum& l = map_.at(i, j);
        irradiance += l * omega;
        centroid += direction((i + 0.5) / w, (j + 0.5) / h) * (luminance(l) * omega);
      }
    }
    // A region whose directions cancel (a whole band of latitude) shines from its middle.
    if (!(glm::length(centroid) > 0.0))
      centroid = direction(0.5 * (r.x0 + r.x1) / w, 0.5 * (r.y0 + r.y1) / h);
    Light l;
    l.name = "env " + std::to_string(lights.size() + 1);
    l.kind = LightKind::Directional;
    l.direction = -glm::normalize(centroid);
    l.intensity = irradiance;
    lights.push_back(l);
  }
  return lights;
}

}  // namespace frustra
