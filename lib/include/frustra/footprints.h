// Footprints: the light that landed on diffuse surfaces, kept exactly.
//
// A footprint is one beam's visible part of one receiver triangle: convex
// pieces with the beam's apex and intensity, so that the irradiance at any of
// their points is E = I f(w) cos(theta) / r^2 exactly (E = E0 cos(theta) from
// an apex at infinity; times the Beer-Lambert transmittance of the path
// through a medium), with no light map and no
// resolution. The index answers "what irradiance reaches this point of this
// triangle" for the camera pass.
#pragma once

#include "frustra/export.h"

#include "frustra/beam.h"
#include "frustra/polygon.h"
#include "frustra/spectrum.h"
#include "frustra/triangle.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

namespace frustra {

struct Scene;

// Read through views: a footprint lies in the storage of the FootprintList that
// holds it (below), and is valid while that list lives.
struct FRUSTRA_API Footprint {
  int triangle = -1;
  int light = 0;
  bool front = true;                  // which side of the triangle the light reached
  Apex apex;
  bool converging = false;            // the light travels towards the apex (Beam::converging)
  Spectrum intensity{0.0};            // W/sr (W/m^2 at infinity) before the falloff
  std::optional<Vec3> axis;           // the spot falloff's axis in the beam's frame
  // For a beam with true rays (ray_field.h), the pieces and the section are
  // where those rays land, and the irradiance is the apex's times this: the
  // area the apex's rays cut out of the triangle's plane (of the section, or
  // of the fan triangle that carried the pieces) over the area the true rays
  // cut out of it, times the share of the beam's light the partition handed
  // the fragments the true rays left (so that the pieces show the flux booked
  // for them). 1 otherwise.
  double density = 1.0;
  // Through an attenuating medium: its extinction (0: none), where the
  // beam's light entered it (null: from the light itself), and whether it is
  // the fog (its path counts inside the fog's box only), so that Beer-Lambert
  // is applied exactly at each point (LightPath, medium.h).
  Spectrum extinction{0.0};
  const PointPlane* medium_entry = nullptr;
  bool in_fog = false;
  std::string_view beam;              // the id of the beam that deposited it (see Beam::id)
  PolygonView beam_section;           // the beam's corners, for the half-open rule
  // For a curved beam landed by its true rays: one triangle of the fan of
  // its section from corner 0 (corners 0, j, j + 1), and beam_section is then
  // where that triangle's true rays land (both turned over where that winds
  // the other way seen from the apex: the rays crossed a focus on the way, or
  // fold the landing over there). The light at x is the beam's through the
  // point of the source that the affine map of beam_section onto it takes x
  // to, times the density (the partition's scale; see footprint_irradiance).
  // One footprint per fan triangle: where the true rays fold the landing
  // over, the landings of two overlap, and each shows its own light there.
  // Empty: the apex's irradiance times the density.
  PolygonView source;
  // How the beam's light lies over that source (Beam::arrived): the light at x
  // is then the arrival's measure per unit area there, times its scale.
  std::optional<ArrivedLight> arrived;
  PolygonList pieces;                 // convex, on the triangle, inside positive
};

// The footprints of a light pass, in its order, with the storage they lie in
// (the light pass's arenas). Copies share the storage (footprints are never
// changed once stored).
class FRUSTRA_API FootprintList {
 public:
  FootprintList() = default;
  // The footprints `items` (in this order), which lie in `storage`, of
  // `storage_bytes` in use: the list keeps it alive.
  FootprintList(std::vector<const Footprint*> items, std::shared_ptr<const void> storage, std::size_t storage_bytes)
      : items_(std::move(items)), storage_(std::move(storage)), storage_bytes_(storage_bytes) {}

  std::size_t size() const { return items_.size(); }
  bool empty() const { return items_.empty(); }
  const Footprint& operator[](std::size_t i) const { return *items_[i]; }

  class iterator {
   public:
    using value_type = Footprint;
    using difference_type = std::ptrdiff_t;
    iterator() = default;
    explicit iterator(const Footprint* const* p) : p_(p) {}
    const Footprint& operator*() const { return **p_; }
    const Footprint* operator->() const { return *p_; }
    iterator& operator++() { return ++p_, *this; }
    iterator operator++(int) { iterator old = *this; ++p_; return old; }
    bool operator==(const iterator& o) const { return p_ == o.p_; }
   private:
    const Footprint* const* p_ = nullptr;
  };
  iterator begin() const { return iterator(items_.data()); }
  iterator end() const { return iterator(items_.data() + items_.size()); }

  // Bytes the footprints take: what they use of their arenas' blocks, and
  // this list's order.
  std::size_t bytes() const;

 private:
  std::vector<const Footprint*> items_;
  std::shared_ptr<const void> storage_;
  std::size_t storage_bytes_ = 0;
};

// The irradiance footprint `f` brings to its point x (on its pieces), with
// `unit_normal` its triangle's unit normal. With `shading` (a smooth
// triangle's unit shading normal at x, front side), the cosine is taken
// to it instead, and is 0 where the light arrives from behind it: what the
// camera shows of a smooth diffuse surface. The light pass books the flux the
// geometry receives either way.
FRUSTRA_API Spectrum footprint_irradiance(const Scene& scene, const Footprint& f, const Vec3& x, const Vec3& unit_normal,
                                          const Vec3* shading = nullptr);

class FRUSTRA_API FootprintIndex {
 public:
  FootprintIndex() = default;
  // Keeps a reference to `footprints`, which must outlive the index.
  FootprintIndex(const FootprintList& footprints, std::span<const Triangle> triangles);

  // Irradiance (W/m^2 per band) at point x of triangle `tri`, on its front or
  // back side. A point on the common side of two beams counts in exactly one
  // (the beam that owns that side, decided by an exact predicate); within one
  // beam, the pieces on a triangle are tested as closed sets and counted once.
  // `signature`, if given, gathers which light that is (apex, intensity and
  // medium, so that the quarters of one beam are one light; for a footprint
  // shown through its section, the fan triangle too): points with equal
  // signatures lie in one smooth piece of the irradiance.
  Spectrum irradiance(const Scene& scene, int tri, const Vec3& x, bool front,
                      std::uint64_t* signature = nullptr) const;

  // The footprints (indices into the vector given) whose light reaches x on
  // that side of `tri`: the ones irradiance() sums.
  std::vector<std::uint32_t> lighting(int tri, const Vec3& x, bool front) const;

  // The pieces on that side of `tri` whose boxes meet `box`, as (footprint,
  // piece) indices, ascending: what may light a region of the triangle.
  struct PieceRef {
    std::uint32_t footprint = 0, piece = 0;
  };
  void pieces_near(int tri, bool front, const Bounds3& box, std::vector<PieceRef>& out) const;

  const FootprintList& footprints() const { return *footprints_; }

  // Bytes the index holds (its buffers' capacities; the allocator's headers
  // not counted).
  std::size_t bytes() const;

 private:
  template <class Visit>
  void for_each_lighting(int tri, const Vec3& x, bool front, Visit&& visit) const;
  // One convex piece of one footprint, the unit the index finds: a footprint
  // in a shadow's penumbra of a fine mesh has hundreds of pieces, and a point
  // lies in at most a few of them.
  struct Piece {
    Bounds3 box;                 // padded (see footprints.cpp)
    std::uint32_t footprint = 0;
    std::uint32_t index = 0;     // into the footprint's pieces
    std::size_t first_plane = 0; // its edges' prepared planes in planes_
  };
  // The pieces on one triangle, ascending (so by footprint, then in order).
  // With many of them, a uniform grid over the triangle's projection onto its
  // dominant coordinate plane lists, per cell, the pieces whose boxes reach it;
  // a piece wider than a few cells is listed in `wide` instead, looked at from
  // every cell, so that the grid's size stays linear in the pieces.
  struct TriangleIndex {
    std::vector<std::uint32_t> all, wide;
    int u = 0, w = 1;            // projection axes
    double lo_u = 0, lo_w = 0, inv_du = 0, inv_dw = 0;
    int nu = 0, nw = 0;          // 0: no grid, scan `all`
    std::vector<std::uint32_t> cell_start, cell_items;
    int cell(double x, double lo, double inv, int n) const;
    // The cells a box reaches, [u0, u1] x [w0, w1]; the pieces listed in one.
    struct Cells {
      int u0, u1, w0, w1;
    };
    Cells cells(const Bounds3& box) const;
    std::span<const std::uint32_t> items(int cu, int cw) const;
  };

  const FootprintList* footprints_ = nullptr;
  std::vector<Piece> pieces_;
  std::vector<std::uint64_t> signatures_;  // per footprint, for irradiance()'s signature
  // Each footprint's edge planes prepared for the camera's many side tests:
  // its section's edges from section_plane_[i], its pieces' from theirs.
  std::vector<PreparedOrientation> planes_;
  std::vector<std::size_t> section_plane_;
  std::vector<TriangleIndex> by_triangle_;
};

}  // namespace frustra
