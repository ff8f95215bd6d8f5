// The apex of a beam: a finite point (a light, a mirror image of one, a fitted
// virtual source) or a point at infinity, where every ray of the beam is
// parallel (a directional light, and its reflections and refractions in flat
// surfaces, which stay parallel exactly). Treating both as one homogeneous
// point lets the splitter, the optics and the camera pass share every
// predicate: a side plane through an apex at infinity is the plane through two
// corners that contains the travel direction.
#pragma once

#include "frustra/export.h"

#include "frustra/math.h"

namespace frustra {

struct FRUSTRA_API Apex {
  // The point; for an apex at infinity, the unit direction in which light travels.
  Vec3 p{0.0};
  bool at_infinity = false;

  Apex() = default;
  // A point is a finite apex (implicit: most apexes are points).
  Apex(const Vec3& point) : p(point) {}
  static Apex infinite(const Vec3& travel) {
    Apex a;
    a.p = travel;
    a.at_infinity = true;
    return a;
  }

  // Direction of the ray from the apex through x (not normalised).
  Vec3 ray_to(const Vec3& x) const { return at_infinity ? p : x - p; }
  // The direction light travels at x in a beam from this apex, or, when
  // `converging`, towards it (see Beam::converging); not normalised.
  Vec3 light_at(const Vec3& x, bool converging) const { return converging ? p - x : ray_to(x); }
  bool operator==(const Apex&) const = default;
};

}  // namespace frustra
