// The optics of smooth specular surfaces: Fresnel factors, Snell's law, and the
// virtual apex of a refracted beam.
#pragma once

#include "frustra/math.h"
#include "frustra/polygon.h"
#include "frustra/spectrum.h"

#include <optional>

namespace frustra {

// Length of the path inside a medium, from the plane `entry` (where a beam
// from `apex` entered it) to the point x, along the beam's ray through x.
double path_in_medium(const Apex& apex, const PointPlane& entry, const Vec3& x);

// Beer-Lambert: the fraction of light left after `length` in a medium with
// extinction coefficients `extinction` (1/m per channel).
Spectrum transmittance(const Spectrum& extinction, double length);

// Unpolarised Fresnel reflectance of a smooth dielectric interface for light
// arriving with cosine cos_i (> 0) to the normal, from index n1 into index n2.
// 1 beyond the critical angle (total internal reflection).
double fresnel_dielectric(double cos_i, double n1, double n2);

// Reflectance of a thin-walled sheet (two interfaces, inner bounces summed):
// 2R / (1 + R), with R the single interface's (shared/SCENES.md).
double fresnel_thin_sheet(double cos_i, double ior);

// Mirror reflection of direction d about the plane with normal n (any length).
Vec3 reflect(const Vec3& d, const Vec3& n);

// Refraction of unit direction d through the plane with unit normal n facing
// the incoming side (d . n < 0), from index n1 into n2; none past the critical
// angle.
std::optional<Vec3> refract(const Vec3& d, const Vec3& n, double n1, double n2);

// The point nearest, in least squares, to the lines through points[i] along
// unit dirs[i]; the virtual apex of a refracted beam. `error` is the largest
// angle (radians) between dirs[i] and the ray from the apex to points[i].
Vec3 fit_virtual_apex(const std::vector<Vec3>& points, const std::vector<Vec3>& dirs, double& error);

}  // namespace frustra
