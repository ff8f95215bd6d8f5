#include "surface_optics.h"

#include <glm/mat3x3.hpp>

#include <algorithm>
#include <cmath>

namespace frustra {

SurfaceResponse surface_response(const Material& material, bool front) {
  switch (material.kind) {
    case MaterialKind::Glass: return SurfaceResponse::Dielectric;
    case MaterialKind::Mirror: return front || material.double_sided ? SurfaceResponse::Mirror : SurfaceResponse::Absorbs;
    case MaterialKind::Diffuse: return front || material.double_sided ? SurfaceResponse::Diffuse : SurfaceResponse::Absorbs;
  }
  return SurfaceResponse::Absorbs;
}

double band_ior(const Material& material, const Bands& bands, int band) {
  return band >= 0 ? material.ior_at(bands.wavelength[std::size_t(band)]) : material.ior;
}

Interface::Interface(const Material& material, const Vec3& normal, bool front, double ior)
    : facing_(front ? glm::normalize(normal) : -glm::normalize(normal)),
      ior_(ior),
      n1_(material.thin_walled || front ? 1.0 : ior),
      n2_(material.thin_walled || !front ? 1.0 : ior),
      thin_(material.thin_walled) {}

double Interface::reflectance(const Vec3& d) const {
  const double c = -glm::dot(d, facing_);
  return thin_ ? fresnel_thin_sheet(c, ior_) : fresnel_dielectric(c, n1_, n2_);
}

std::optional<Vec3> Interface::transmitted(const Vec3& d) const {
  return thin_ ? std::optional<Vec3>(d) : refract(d, facing_, n1_, n2_);
}

namespace {

// Whether, at normal n (unit, front side), light along d arriving on `front`
// comes from the right side and reflects back to it across the geometric surface.
bool reflects_on_its_side(const Vec3& d, const Vec3& geometric, const Vec3& n, bool front) {
  const double side = front ? 1.0 : -1.0;
  return side * glm::dot(d, n) < 0.0 && side * glm::dot(reflect(d, n), geometric) > 0.0;
}

}  // namespace

Vec3 mirror_normal(const Vec3& d, const Vec3& geometric, const Vec3& shading, bool front) {
  return reflects_on_its_side(d, geometric, shading, front) ? shading : geometric;
}

Interface interface_at(const Material& material, const Vec3& geometric, const Vec3& shading, bool front,
                       double ior, const Vec3& d) {
  if (reflects_on_its_side(d, geometric, shading, front)) {
    const Interface smooth(material, shading, front, ior);
    const std::optional<Vec3> t = smooth.transmitted(d);
    if (!t || (front ? -1.0 : 1.0) * glm::dot(*t, geometric) > 0.0) return smooth;
  }
  return Interface(material, geometric, front, ior);
}

double shading_adjoint(const Vec3& d, const Vec3& out, const Vec3& shading, const Vec3& geometric) {
  const double across = std::abs(glm::dot(out, shading) * glm::dot(d, geometric));
  // Light along the surface carries no flux to correct (a light in its plane).
  if (shading == geometric || !(across > 0.0)) return 1.0;
  return std::abs(glm::dot(d, shading) * glm::dot(out, geometric)) / across;
}

int medium_beyond(int current, int material, const Material& mat, bool front) {
  if (mat.thin_walled) return current;
  return front ? material : -1;
}

Spectrum transmittance(const Spectrum& extinction, double length) {
  Spectrum t;
  for (int c = 0; c < 3; ++c) t[c] = extinction[c] == 0.0 || length <= 0.0 ? 1.0 : std::exp(-extinction[c] * length);
  return t;
}

double fresnel_dielectric(double cos_i, double n1, double n2) {
  cos_i = std::clamp(cos_i, 0.0, 1.0);
  const double eta = n1 / n2;
  const double sin_t2 = eta * eta * (1.0 - cos_i * cos_i);
  if (sin_t2 >= 1.0) return 1.0;
  const double cos_t = std::sqrt(1.0 - sin_t2);
  const double rs = (n1 * cos_i - n2 * cos_t) / (n1 * cos_i + n2 * cos_t);
  const double rp = (n2 * cos_i - n1 * cos_t) / (n2 * cos_i + n1 * cos_t);
  return 0.5 * (rs * rs + rp * rp);
}

double fresnel_thin_sheet(double cos_i, double ior) {
  const double r = fresnel_dielectric(cos_i, 1.0, ior);
  return 2.0 * r / (1.0 + r);
}

Vec3 reflect(const Vec3& d, const Vec3& n) { return d - n * (2.0 * glm::dot(d, n) / glm::dot(n, n)); }

std::optional<Vec3> refract(const Vec3& d, const Vec3& n, double n1, double n2) {
  const double eta = n1 / n2;
  const double cos_i = -glm::dot(d, n);
  const double sin_t2 = eta * eta * (1.0 - cos_i * cos_i);
  if (sin_t2 >= 1.0) return std::nullopt;
  const double cos_t = std::sqrt(1.0 - sin_t2);
  return glm::normalize(d * eta + n * (eta * cos_i - cos_t));
}

namespace {

// The angle between unit vectors u and d as the fits measure it: from the
// sine, so that small angles keep their digits, plus pi when they oppose.
double angle_between(const Vec3& u, const Vec3& d) {
  return std::asin(std::min(1.0, glm::length(glm::cross(u, d)))) + (glm::dot(u, d) < 0.0 ? kPi : 0.0);
}

// The largest angle by which the cone from `apex` (towards it when
// converging) misses the rays.
double misfit(const Apex& apex, bool converging, const std::vector<Vec3>& points, const std::vector<Vec3>& dirs) {
  double error = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3 cone = apex.at_infinity ? apex.p
                                       : glm::normalize(converging ? apex.p - points[i] : points[i] - apex.p);
    error = std::max(error, angle_between(cone, dirs[i]));
  }
  return error;
}

}  // namespace

FittedApex fit_parallel(const std::vector<Vec3>& points, const std::vector<Vec3>& dirs) {
  Vec3 mean(0.0);
  for (const Vec3& d : dirs) mean += d;
  FittedApex fit{Apex::infinite(glm::normalize(mean))};
  fit.error = misfit(fit.apex, false, points, dirs);
  return fit;
}

FittedApex fit_pencil(const std::vector<Vec3>& points, const std::vector<Vec3>& dirs) {
  // In a frame (e1, e2, m) about the mean direction m, with the points at
  // (r_i, a_i) from their centroid c, a ray through the apex c + (P, P_m) has
  // the tangents w_i = (r_i - P) / (a_i - P_m). With k = -1 / P_m and
  // u = -k P that is w_i = u + k (r_i - a_i w_i): linear in (u, k), and k = 0
  // is parallel light along m + u.
  const std::size_t n = points.size();
  Vec3 c(0.0), mean(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    c += points[i];
    mean += dirs[i];
  }
  c /= double(n);
  const Vec3 m = glm::normalize(mean);
  Vec3 e1, e2;
  orthonormal_frame(m, e1, e2);
  FittedApex fit{Apex::infinite(m), false, kPi};
  std::vector<glm::dvec2> w(n), x(n);
  glm::dvec2 w_mean(0.0), x_mean(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double along = glm::dot(dirs[i], m);
    if (!(along > 0.0)) return fit;  // a ray against the rest: no cone fits
    const Vec3 q = points[i] - c;
    w[i] = glm::dvec2(glm::dot(dirs[i], e1), glm::dot(dirs[i], e2)) / along;
    x[i] = glm::dvec2(glm::dot(q, e1), glm::dot(q, e2)) - glm::dot(q, m) * w[i];
    w_mean += w[i] / double(n);
    x_mean += x[i] / double(n);
  }
  double sxx = 0.0, sxw = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += glm::dot(x[i] - x_mean, x[i] - x_mean);
    sxw += glm::dot(x[i] - x_mean, w[i] - w_mean);
  }
  if (!(sxx > 0.0)) return fit;
  const double k = sxw / sxx;
  const glm::dvec2 u = w_mean - k * x_mean;
  const Vec3 along = m + e1 * u.x + e2 * u.y;
  // k > 0: the apex lies behind the points and the rays leave it.
  fit.apex = k == 0.0 ? Apex::infinite(glm::normalize(along)) : Apex(c - along / k);
  fit.converging = k < 0.0;
  if (!std::isfinite(fit.apex.p.x + fit.apex.p.y + fit.apex.p.z)) return fit;
  fit.error = misfit(fit.apex, fit.converging, points, dirs);
  return fit;
}

FittedApex fit_virtual_apex(const std::vector<Vec3>& points, const std::vector<Vec3>& dirs) {
  // Minimise sum |(I - t t^T)(p - q)|^2: (sum (I - t t^T)) p = sum (I - t t^T) q.
  glm::dmat3 a(0.0);
  Vec3 b(0.0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& t = dirs[i];
    const glm::dmat3 proj = glm::dmat3(1.0) - glm::outerProduct(t, t);
    a += proj;
    b += proj * points[i];
  }
  const Vec3 p = glm::inverse(a) * b;
  FittedApex fit{Apex(p)};
  if (!std::isfinite(p.x + p.y + p.z)) {
    fit.error = kPi;
    return fit;
  }
  // The rays run towards the apex when they do so on the whole.
  double towards = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) towards += glm::dot(glm::normalize(p - points[i]), dirs[i]);
  fit.converging = towards > 0.0;
  fit.error = misfit(fit.apex, fit.converging, points, dirs);
  return fit;
}

}  // namespace frustra
