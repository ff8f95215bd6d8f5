// What a surface does to light: the one place where the light pass (a beam's
// fragment) and the camera pass (a ray) decide how a side of a surface
// responds, which index each side has, how much a dielectric reflects and
// where it refracts, and which medium light is in beyond it. Both passes ask
// the same questions here so that what the camera sees through glass is what
// the light pass sent through it (the pattern is Mitsuba 3's fresnel.h).
#pragma once

#include "frustra/math.h"
#include "frustra/polygon.h"
#include "frustra/scene.h"
#include "frustra/spectrum.h"

#include <optional>
#include <vector>

namespace frustra {

// How one side of a surface responds to the light that reaches it.
enum class SurfaceResponse {
  Absorbs,   // the back of a one-sided opaque surface: nothing leaves it (the camera sees black)
  Diffuse,   // deposited (light pass); albedo / pi times the irradiance (camera)
  Mirror,    // reflected, tinted by the base colour
  Dielectric // glass: Fresnel-split into a reflection and a refraction
};

// Glass has two sides by nature; a one-sided opaque surface only its front.
SurfaceResponse surface_response(const Material& material, bool front);

// The ior light of `band` (an index into `bands`, or -1 for light not yet
// split into bands) sees in `material`: the band's where it has one.
double band_ior(const Material& material, const Bands& bands, int band);

// Whether light meeting this material must from here on be followed one
// wavelength band at a time (dispersive glass, met by light of no band yet).
inline bool splits_into_bands(const Material& material, int band) {
  return band < 0 && material.kind == MaterialKind::Glass && material.dispersive();
}

// A dielectric interface as light arriving on one side of it sees it: a thin
// sheet (two interfaces close together: reflectance 2R / (1 + R), light passes
// straight through) or one side of a solid (indices n1 on the light's side, n2
// beyond).
class Interface {
 public:
  // `normal` is the surface's geometric normal (any length), `front` whether
  // the light arrives on its side, `ior` the material's for this light.
  Interface(const Material& material, const Vec3& normal, bool front, double ior);

  // The Fresnel reflectance for light along unit direction d.
  double reflectance(const Vec3& d) const;
  // The direction light along unit d leaves in through the surface; none past
  // the critical angle (total internal reflection).
  std::optional<Vec3> transmitted(const Vec3& d) const;

  const Vec3& facing() const { return facing_; }  // unit normal toward the light
  bool thin() const { return thin_; }

 private:
  Vec3 facing_;
  double ior_, n1_, n2_;
  bool thin_;
};

// Smooth surfaces: the normal a specular interaction uses at a point whose
// unit geometric normal is `geometric` and unit shading normal (interpolated
// vertex normals) `shading`, both on the surface's front side, for light along
// unit d arriving on side `front`. The shading normal, unless with it the
// light would arrive from behind that normal or its reflection would leave
// through the surface: then the geometric normal (the wrong-side rule: a
// shading normal never sends light through a surface it bounces off).
Vec3 mirror_normal(const Vec3& d, const Vec3& geometric, const Vec3& shading, bool front);
// The same for glass: the interface at the shading normal, unless by the rule
// above, or because its refraction would not pass through the surface, it
// must be the geometric one.
Interface interface_at(const Material& material, const Vec3& geometric, const Vec3& shading, bool front,
                       double ior, const Vec3& d);

// Veach's adjoint correction for shading normals (his thesis, section 5.3):
// light traced forwards along unit d that leaves along unit `out` about the
// unit normal `shading` of a surface whose unit geometric normal is
// `geometric` carries |d.shading| |out.geometric| / (|out.shading| |d.geometric|)
// times the flux the surface's reflectance or transmittance gives it. With it,
// light traced from the lights shows what tracing from the eye with the same
// normals shows (what every renderer does, and frustra's camera pass through
// glass); without it, the caustics of a smooth mesh differ from theirs by a
// few percent. Not a conservation of flux: the light pass books what it adds
// or takes (LedgerEntry::shading_gain). 1 where `shading` is `geometric`, and
// where d runs along the surface or `out` square to `shading` (no flux).
double shading_adjoint(const Vec3& d, const Vec3& out, const Vec3& shading, const Vec3& geometric);

// The medium (an index into the scene's materials; -1 for air) that light in
// `current` is in once refracted through a surface of material `material`
// arriving on its front or back: a solid's surface is entered through its
// front and left through its back; a thin sheet keeps the medium. Reflections
// keep it too.
int medium_beyond(int current, int material, const Material& mat, bool front);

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

// An apex fitted to light leaving points[i] along unit dirs[i]. `error` is the
// largest angle (radians) between dirs[i] and the cone's ray at points[i] (pi
// and more where a ray runs the other way).
struct FittedApex {
  Apex apex;
  bool converging = false;  // the rays travel towards it (see Beam::converging)
  double error = 0.0;
};
// The point nearest, in least squares, to their lines. The rays leave it (a
// virtual apex behind the surface, as flat glass gives) or travel towards it
// (a real focus: a smooth lens or concave mirror), as they do on the whole.
// Not finite, with the error pi, when the lines are parallel.
FittedApex fit_virtual_apex(const std::vector<Vec3>& points, const std::vector<Vec3>& dirs);
// An apex at infinity along their mean direction: the better fit where the
// rays are so nearly parallel that their lines' nearest point is rounding
// noise.
FittedApex fit_parallel(const std::vector<Vec3>& points, const std::vector<Vec3>& dirs);
// The apex whose cone misses the rays by the least angles, in least squares
// of the tangents seen along their mean direction: linear in its inverse
// distance, so nearly parallel rays, which fit_virtual_apex puts anywhere
// along them (often at the surface, where they are closest), fit a far apex
// (or one at infinity) as they should. Exact for rays through one point.
FittedApex fit_pencil(const std::vector<Vec3>& points, const std::vector<Vec3>& dirs);

}  // namespace frustra
