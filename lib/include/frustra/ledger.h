// The ledger: where every watt of every light went. The light pass books each
// beam ending under one term, so that for each light and band
//   emitted + shading_gain = deposited + escaped + absorbed + scattered + culled + truncated
// holds to rounding. A mismatch beyond rounding is a bug, and is reported.
#pragma once

#include "frustra/export.h"

#include "frustra/spectrum.h"

#include <iosfwd>
#include <string>
#include <vector>

namespace frustra {

struct FRUSTRA_API LedgerEntry {
  std::string light;
  Spectrum emitted{0.0};    // the light's radiant flux, W
  Spectrum deposited{0.0};  // reached the scattering side of a diffuse surface
  Spectrum escaped{0.0};    // left the scene without meeting anything
  // taken by the backs of one-sided surfaces, mirrors (1 - their colour)
  // and attenuating media
  Spectrum absorbed{0.0};
  // scattered out of the beams by a medium (medium.h): single scattering
  // brings some of it to the camera (shafts.h), and follows it no further
  Spectrum scattered{0.0};
  Spectrum culled{0.0};     // beams below the flux threshold
  Spectrum truncated{0.0};  // beams stopped by the depth cap or the beam budget
  // What smooth mirrors and glass added (negative: took) by the adjoint
  // correction of their shading normals (surface_optics.h: shading_adjoint),
  // the one term that is not an ending: 0 in a scene without vertex normals.
  Spectrum shading_gain{0.0};

  Spectrum accounted() const { return deposited + escaped + absorbed + scattered + culled + truncated; }
  // |emitted + shading_gain - accounted| / emitted, summed over bands (0 when
  // nothing is emitted).
  double rel_imbalance() const;
  LedgerEntry& operator+=(const LedgerEntry& o);
};

struct FRUSTRA_API Ledger {
  std::vector<LedgerEntry> lights;  // one per light, in scene order
  LedgerEntry total() const;
  // Human-readable table.
  void print(std::ostream& os) const;
  // JSON: {"total": {...}, "lights": [{...}, ...]}; each entry holds every term
  // per band ("r", "g", "b") and summed ("sum"), and rel_imbalance.
  std::string to_json() const;
};

}  // namespace frustra
