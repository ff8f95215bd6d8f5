// Shafts: the volumes beams light inside a scattering medium, kept so that
// the camera pass can add the light they scatter towards the eye (single
// scattering, medium.h).
//
// A beam's light fills, exactly, the cone from its apex through each of its
// fragments, from the surface it left (its near plane; a light's beams from
// the light) to the fragment's triangle, and through each escaped piece to
// the edge of the fog. Each of those convex volumes is a shaft, with the
// beam's light: at a point x of it the irradiance across the rays is
// E = I f(w) / r^2 (E0 from an apex at infinity), times the transmittance of
// the path from where the beam's light entered the medium. A camera ray
// through a medium of scattering coefficient sigma_s and phase function p
// gains, over each segment where it is inside a shaft,
//   L = integral of T_eye(t) sigma_s p(theta(t)) E(x(t)) dt,
// theta being the angle between the light's travel and the way to the eye.
// The segment's ends are where the ray crosses the shaft's planes (the
// shadows in the fog are the beams' sides); the integral is smooth on it and
// taken by adaptive Gauss-Kronrod quadrature, in the angle seen from a finite
// apex (t = t_c + h tan xi turns dt / r^2 into dxi / h: no peak where the ray
// passes the light).
#pragma once

#include "frustra/export.h"

#include "frustra/apex.h"
#include "frustra/bvh.h"
#include "frustra/math.h"
#include "frustra/polygon.h"
#include "frustra/spectrum.h"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace frustra {

struct Scene;

struct FRUSTRA_API Shaft {
  Apex apex;
  bool converging = false;          // the light travels towards the apex (Beam::converging)
  // The fragment (or escaped piece) the shaft ends on, positively oriented
  // from the apex as the beam's corners are: its sides are the shaft's.
  std::vector<Vec3> section;
  int triangle = -1;                // the fragment's triangle; -1: an escaped piece, open to the fog's edge
  std::optional<PointPlane> near;   // the surface the beam left (Beam::near); the lit side is positive
  std::optional<PointPlane> start;  // where its light entered its medium (Beam::start)
  Spectrum intensity{0.0};          // W/sr (W/m^2 at infinity) before the falloff, as the beam's
  std::optional<Vec3> axis;         // the spot falloff's axis (Beam::axis)
  int light = 0;
  int medium = -1;                  // the medium it lies in (Beam::medium)
};

// The default tolerance of the in-scattering quadrature: each integral is
// refined until its Gauss and Kronrod estimates agree to this, relative.
inline constexpr double kDefaultInscatterTolerance = 1e-6;

// The shafts of a light pass, indexed for camera rays.
class FRUSTRA_API ShaftIndex {
 public:
  ShaftIndex() = default;
  // Keeps references to `shafts` and `scene`, which must outlive the index.
  // `tolerance`: see kDefaultInscatterTolerance.
  ShaftIndex(const Scene& scene, std::span<const Shaft> shafts, double tolerance = kDefaultInscatterTolerance);

  bool empty() const { return shafts_.empty(); }
  std::size_t size() const { return shafts_.size(); }

  // The radiance (W/(m^2 sr) per band) scattered towards the ray's origin by
  // medium `medium` (a glass material's index, -1 the air) along the ray
  // origin + t dir for t in [t0, t1] (dir need not be unit; t1 may be
  // infinite), attenuated on its way back along the ray from t = 0. The
  // shafts of one beam (its fragments, its quarters) carry one light: where
  // the ray crosses several of them in a row, their segments are integrated
  // as one.
  Spectrum inscattered(const Ray& ray, double t0, double t1, int medium) const;

  // The parameter intervals of the ray inside each shaft it crosses (for
  // tests and tools): (shaft index, [lo, hi]), ascending by shaft.
  struct Crossing {
    std::uint32_t shaft = 0;
    double lo = 0.0, hi = 0.0;
  };
  std::vector<Crossing> crossings(const Ray& ray, double t0, double t1, int medium) const;

  // Bytes the index holds (its shafts' planes and its tree).
  std::size_t bytes() const;

 private:
  struct Plane {
    Vec3 n;
    double offset = 0.0;  // the half-space n . x >= offset
  };
  struct Prepared {
    std::uint32_t first_plane = 0, planes = 0;
    std::uint32_t group = 0;  // shafts with the same light (see inscattered) share it
  };
  // A box in floats, rounded outwards: it holds the box it was made from.
  struct FloatBox {
    float lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    FloatBox() = default;
    explicit FloatBox(const Bounds3& b);
    Bounds3 bounds() const { return {{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}}; }
  };
  // A slice of a shaft, boxed: what the tree holds (see shafts.cpp).
  struct Item {
    FloatBox box;
    std::uint32_t shaft = 0;
  };
  struct Node {
    FloatBox box;
    std::uint32_t first = 0, count = 0, right = 0;  // leaf: count > 0 items from first; inner: children first, right
  };
  template <class Visit>
  void for_each_crossing(const Ray& ray, double t0, double t1, int medium, Visit&& visit) const;
  // Visits shaft i's interval of [t0, t1] if the ray crosses it.
  template <class Visit>
  void clip(std::uint32_t i, const Ray& ray, double t0, double t1, int medium, Visit&& visit) const;
  Spectrum integrate(const Shaft& s, const Ray& ray, double lo, double hi, double unit) const;

  const Scene* scene_ = nullptr;
  std::span<const Shaft> shafts_;
  double tolerance_ = kDefaultInscatterTolerance;
  std::vector<Prepared> prepared_;
  std::vector<Plane> planes_;
  std::vector<Item> items_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> order_;  // of the items, as the leaves list them
};

}  // namespace frustra
