// Light from an environment map: an equirectangular (latitude-longitude)
// image of the radiance arriving from every direction, as HDRIs are, turned
// into directional lights by median cut (Debevec, "A Median Cut Algorithm for
// Light Probe Sampling", 2005). Each light is a sun the light pass traces
// exactly, with exact shadows; together they carry the map's irradiance. The
// cost is that of as many suns (64 by default: 64 light passes).
//
// Orientation (Mitsuba 3's, +Y up): pixel (u, v) in [0, 1]^2 (u to the right,
// v down) looks along d = (sin(2 pi u) sin(pi v), cos(pi v), -cos(2 pi u) sin(pi v)):
// the top row is straight up, the image's centre looks along +Z, its left and
// right edges along -Z.
#pragma once

#include "frustra/export.h"

#include "frustra/film.h"
#include "frustra/math.h"
#include "frustra/scene.h"

#include <string>
#include <vector>

namespace frustra {

class FRUSTRA_API EnvironmentMap {
 public:
  // `radiance` in W/(m^2 sr) per band; `name` (its file) is used in messages.
  // Throws SceneError when it is empty or a pixel is negative or not finite.
  EnvironmentMap(Film radiance, std::string name);

  const std::string& name() const { return name_; }
  int width() const { return map_.width; }
  int height() const { return map_.height; }
  // The direction pixel coordinates (u, v) look along (unit).
  static Vec3 direction(double u, double v);
  // The radiance arriving from direction d (any length but zero), bilinear
  // between pixel centres (wrapping around in u).
  Spectrum radiance(const Vec3& d) const;
  // The solid angle of pixel row j.
  double pixel_solid_angle(int row) const;

  // At most `count` directional lights (fewer when the map has fewer lit
  // pixels) by median cut: the map's regions, split along their angularly
  // longer side where their luminance times solid angle halves, the most
  // energetic first; each region becomes a light along its energy centroid
  // with the irradiance its pixels send (the sum of radiance times solid
  // angle, per band). Named "env 1", "env 2", ...
  std::vector<Light> median_cut(int count) const;

 private:
  Film map_;
  std::string name_;
};

}  // namespace frustra
