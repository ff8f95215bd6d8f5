// Participating media: homogeneous volumes that absorb and scatter light.
//
// Two kinds fill space in frustra: the fog, one medium filling an
// axis-aligned box of the air (the CLI's --fog), and the interior of a glass
// solid (KHR_materials_volume's attenuation, with the draft
// KHR_materials_volume_scatter's albedo and anisotropy). Light crossing a
// length d of either keeps exp(-sigma_t d) (Beer-Lambert); of what it loses,
// sigma_a / sigma_t is absorbed and sigma_s / sigma_t scattered. frustra
// follows single scattering only: the scattered light reaches the camera
// straight from where it scattered (shafts.h), and is not scattered again.
#pragma once

#include "frustra/export.h"

#include "frustra/apex.h"
#include "frustra/math.h"
#include "frustra/polygon.h"
#include "frustra/spectrum.h"

namespace frustra {

struct FRUSTRA_API Medium {
  Spectrum sigma_s{0.0};  // scattering coefficient, 1/m per channel
  Spectrum sigma_a{0.0};  // absorption coefficient, 1/m per channel (may be infinite)
  double g = 0.0;         // Henyey-Greenstein anisotropy, in (-1, 1); 0 is isotropic

  Spectrum extinction() const { return sigma_s + sigma_a; }
  bool attenuates() const { return extinction() != Spectrum(0.0); }
  bool scatters() const { return sigma_s != Spectrum(0.0); }
  // Of light lost in the medium, the share that was scattered, per channel
  // (0 where it only absorbs).
  Spectrum scattered_share() const;
};

// The Henyey-Greenstein phase function (1/sr) for the angle theta between the
// direction light travelled and the direction it is scattered into:
// (1 - g^2) / (4 pi (1 + g^2 - 2 g cos theta)^(3/2)). g > 0 scatters forwards.
FRUSTRA_API double henyey_greenstein(double cos_theta, double g);

// The fog: a medium filling a box of the air (everything outside it is clear).
struct FRUSTRA_API Fog {
  Medium medium;
  Bounds3 box;
};

// Where a beam's light has come from, for the length of its path through a
// medium to a point: the surface it last left (`start`, a plane its rays
// cross), else its apex when finite (a light), else infinity (a sun). With
// `box`, only the part of the path inside the box counts (the fog); without,
// all of it (a glass interior, entered at `start`).
struct FRUSTRA_API LightPath {
  Apex apex;
  bool converging = false;       // the light travels towards the apex (Beam::converging)
  const PointPlane* start = nullptr;
  const Bounds3* box = nullptr;

  // The length of the path of the light that reaches x along its ray (the
  // apex's ray through x).
  double length_to(const Vec3& x) const;
  // The length of the whole path of the light along the ray through x, to
  // infinity: what light that escapes crosses before it leaves the box.
  double length_through(const Vec3& x) const;
};

// The part of the segment from a + s0 d to a + s1 d (s0 <= s1, s1 may be
// infinite) inside `box`, as a parameter interval [lo, hi]; empty (lo > hi)
// when it misses the box. d need not be unit.
struct FRUSTRA_API Interval {
  double lo = 0.0, hi = -1.0;
  bool empty() const { return !(lo <= hi); }
  double length() const { return empty() ? 0.0 : hi - lo; }
};
FRUSTRA_API Interval clip_to_box(const Bounds3& box, const Vec3& a, const Vec3& d, double s0, double s1);

}  // namespace frustra
