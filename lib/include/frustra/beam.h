// The beam: a convex polygonal cone of light leaving an apex (the light itself,
// or later a virtual source; at infinity the cone is a prism), with its light
// and its place in the beam tree.
#pragma once

#include "frustra/export.h"

#include "frustra/apex.h"
#include "frustra/math.h"
#include "frustra/polygon.h"
#include "frustra/spectrum.h"

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace frustra {

// How a beam came to be: from a light, off a surface, or as the light of a
// converging beam going on past its focus (see Beam::converging).
enum class BeamKind { Primary, Reflected, Refracted, PastFocus };

// How a curved beam's light lies over its section (Beam::arrived): as it
// arrived there from a true apex `apex` (with its spot falloff `axis`). The
// flux through a region X of the section is the beam's intensity times
// `scale` times that apex's measure of X (falloff_measure); `scale` makes the
// whole section carry the beam's flux.
struct ArrivedLight {
  Apex apex;
  std::optional<Vec3> axis;
  double scale = 1.0;
};

struct FRUSTRA_API Beam {
  Apex apex;
  // Points on the beam's edge rays, in the order that makes
  // orient3d(apex, c[i], c[i+1], c[i+2]) Positive: the beam is the intersection
  // of the positive sides of the planes (apex, c[i], c[i+1]). Stored once and
  // reused, so the side planes are exact functions of stored doubles and two
  // beams sharing a side share it bit for bit.
  std::vector<Vec3> corners;
  // The true unit direction of the light at each corner when the apex is only
  // a fitted one (refracted beams and what they become; see ray_field.h);
  // empty when every ray of the beam comes from the apex.
  std::vector<Vec3> rays;
  // Where those rays pass, per corner, when not through the corner itself:
  // past a focus (BeamKind::PastFocus) the corners are the mirror image, in
  // the focus, of where the rays were known, and the true rays do not pass
  // through the focus unless it is a perfect one. Empty: the corners.
  std::vector<Vec3> ray_origins;
  // Whether a smooth surface bent those rays on the way (the beam or one it
  // came from left a smooth triangle): its fitted apex may then be far from
  // them, and where its light lands is taken from them wherever it can be
  // (see LightPass::land); a flat surface's fits are within the tolerance.
  bool curved = false;
  // A curved beam's light spread over its section as it arrived there, where
  // that arrival was a point's (a light, a flat mirror's image of one): a
  // fitted apex near a strongly curved section (a pencil converging inside a
  // ball) spreads it far from how it came. None: uniform in the apex's
  // measure, as every beam from a true apex is.
  std::optional<ArrivedLight> arrived;
  // The beams this one stands for, where a smooth surface's piece was cut for
  // its rays' fit (see LightPass::refract): the pieces, each with the true rays
  // at its own corners, carrying this beam's light between them. It is split,
  // never booked: they land on its split, or are split themselves where it
  // cannot land them (LightPass::lands_unhindered).
  // Shared, since a beam is copied as a parent (into bands, say) unchanged.
  std::shared_ptr<const std::vector<Beam>> finer;
  // The surface the beam left (a mirror's plane), oriented so that the beam
  // travels into its positive side: only geometry strictly beyond it can be hit.
  // None for primary beams, whose apex is the light itself.
  std::optional<PointPlane> near;
  // The surface the beam's light last left: its near plane, or for a beam
  // past a focus (which has none) its parent's. Attenuation in a medium is
  // measured along the rays from there.
  std::optional<PointPlane> start;
  // Whether the light travels towards the apex rather than away from it: a
  // smooth lens or concave mirror focuses light to a real point in front of
  // the surface. The beam is then the part of the cone between its near plane
  // and its apex (the same side planes; the near plane's positive side holds
  // the apex), and what reaches the apex unhindered goes on as a diverging
  // beam from it (BeamKind::PastFocus). Never with an apex at infinity.
  bool converging = false;
  int light = 0;
  // The wavelength band (see Bands) once the beam has been dispersed; -1 while
  // it carries all bands together (its ior is then the material's own).
  int band = -1;
  // The glass material whose volume the beam travels through (it entered
  // across its near plane), or -1 in air.
  int medium = -1;
  // Light per unit of the beam's measure (see beam_measure), per band, before
  // the light's own angular falloff: radiant intensity about a finite apex
  // (W/sr), irradiance across the rays for an apex at infinity (W/m^2). The
  // light's, times the reflectances met on the way (for a refracted beam, its
  // flux over its measure; spread over its section as `arrived` has it, if so).
  Spectrum intensity{0.0};
  // The spot light's axis as seen in this beam's frame (each mirror reflects
  // it), so that the falloff of a direction w from the apex is f(axis . w)
  // (in a converging beam w is against the light, so the axis is reversed).
  // None when the intensity is uniform over the beam (point lights, refracted
  // beams, reflections in smooth mirrors).
  std::optional<Vec3> axis;
  // Where the beam is in the tree, as a path: the primary beam's index, then
  // per generation the child's index among its parent's children, and "q<i>"
  // per quartering ("3.q1.0": the first child of the second quarter of primary
  // beam 3). Unique, and the same whatever the number of threads.
  std::string id;
  std::string parent;  // the beam whose fragment spawned this one; empty for primary beams
  int generation = 0;   // depth in the beam tree (primary = 0)
  int subdivision = 0;  // times the beam was quartered to limit its candidates
  // The fraction this beam is of the beam it would be had its parent's
  // fragment not been cut for accuracy (a glass fragment subdivided, split into
  // bands) and had it not been quartered to bound work: the flux threshold
  // judges its fragments as parts of that uncut beam, since such cuts must not
  // cull light.
  double share = 1.0;
  // The product of the adjoints of the shading normals its light met on its
  // way from the light (shading_adjoint): its flux over the flux it would
  // carry without them. The flux threshold judges the flux without them, so
  // that the correction neither keeps light alive that would have been culled
  // nor lets a chain of gains (normals leaning all but into their triangle's
  // plane) run to the depth cap, fragmenting at every bounce.
  double adjoint = 1.0;
  // How many beams this one and all it spawns may split (TraceOptions::
  // max_beams): its light's budget, handed down the tree by flux. Infinite
  // without a budget.
  double budget = std::numeric_limits<double>::infinity();
  BeamKind kind = BeamKind::Primary;

  std::size_t sides() const { return corners.size(); }
  PointPlane side(std::size_t i) const {
    return {apex, corners[i], corners[(i + 1) % corners.size()]};
  }
  // The polygon spanned by the corners: every direction of the beam crosses it.
  ConvexPolygon base() const { return {corners}; }
  // The points the true rays pass through, corner by corner (see ray_origins).
  ConvexPolygon ray_base() const { return {ray_origins.empty() ? corners : ray_origins}; }
  // The direction (not normalised) in which the light travels at x, as its
  // apex has it (a fitted apex's rays differ from the true ones: see rays).
  Vec3 travel(const Vec3& x) const { return apex.light_at(x, converging); }
};

}  // namespace frustra
