#include "frustra/footprints.h"

#include "ray_field.h"

#include "footprint_arena.h"
#include "surface_optics.h"

#include "frustra/scene.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <memory>
#include <new>
#include <type_traits>

namespace frustra {
namespace {

// Pieces per triangle above which a grid is built; the grid's side; the cells
// a piece may span before it is listed as wide.
constexpr std::size_t kGridThreshold = 16;
constexpr int kMaxGridSide = 256;
constexpr int kMaxCellsPerPiece = 64;

// A piece's box, widened so that rounding in its constructed vertices (and
// in the camera's hit point, which lies off the plane by rounding) can never
// make the box reject a point the exact tests would accept. It only prunes; the
// decision is the exact one.
Bounds3 padded(const Bounds3& b) {
  const Vec3 ext = b.hi - b.lo;
  const double scale = std::max({ext.x, ext.y, ext.z, glm::length(b.hi), glm::length(b.lo)});
  const Vec3 pad(scale * 1e-9);
  return {b.lo - pad, b.hi + pad};
}

bool inside(const Bounds3& b, const Vec3& x) {
  return x.x >= b.lo.x && x.x <= b.hi.x && x.y >= b.lo.y && x.y <= b.hi.y && x.z >= b.lo.z &&
         x.z <= b.hi.z;
}

// A hash of what makes a footprint's irradiance the function it is; a sum of
// them does not depend on the order footprints are visited in.
std::uint64_t light_signature(const Footprint& f) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  auto mix = [&](double v) {
    h ^= std::bit_cast<std::uint64_t>(v);
    h *= 0x100000001b3ull;
    h ^= h >> 29;
  };
  for (int k = 0; k < 3; ++k) {
    mix(f.apex.p[k]);
    mix(f.intensity[k]);
    mix(f.extinction[k]);
  }
  mix(f.density);
  mix(double(f.light));
  mix(f.apex.at_infinity ? 1.0 : 0.0);
  if (f.converging) mix(2.0);
  // Shown through its section, each fan triangle's map has its own area
  // ratio: the light jumps from one triangle's footprint to the next.
  for (const Vec3& v : f.source.v)
    for (int k = 0; k < 3; ++k) mix(v[k]);
  if (f.arrived) {
    for (int k = 0; k < 3; ++k) mix(f.arrived->apex.p[k]);
    mix(f.arrived->scale);
  }
  return h;
}

}  // namespace

// Monotone in x, so a point inside a box lands in a cell inside the box's range.
int FootprintIndex::TriangleIndex::cell(double x, double lo, double inv, int n) const {
  const double c = std::floor((x - lo) * inv);
  return c < 0.0 ? 0 : c >= n ? n - 1 : int(c);
}

FootprintIndex::TriangleIndex::Cells FootprintIndex::TriangleIndex::cells(const Bounds3& b) const {
  return {cell(b.lo[u], lo_u, inv_du, nu), cell(b.hi[u], lo_u, inv_du, nu), cell(b.lo[w], lo_w, inv_dw, nw),
          cell(b.hi[w], lo_w, inv_dw, nw)};
}

std::span<const std::uint32_t> FootprintIndex::TriangleIndex::items(int cu, int cw) const {
  const std::size_t c = std::size_t(cu) * nw + cw;
  return std::span(cell_items).subspan(cell_start[c], cell_start[c + 1] - cell_start[c]);
}

const Footprint& FootprintArena::add(const Footprint& record, std::string_view beam, PolygonView section,
                                     PolygonView source, const PointPlane* medium_entry, std::span<const ConvexPolygon> pieces) {
  static_assert(std::is_trivially_destructible_v<Footprint> && std::is_trivially_destructible_v<PointPlane>,
                "an arena frees its blocks without running destructors");
  static_assert(alignof(Footprint) % alignof(PointPlane) == 0 && alignof(Footprint) % alignof(Vec3) == 0);
  // One stretch: the record, the medium entry, the vertices (the section's,
  // then the pieces'), the pieces' ends, the id. Each part's size keeps the
  // next one aligned; the whole is rounded up to keep the next record so.
  std::size_t vertices = section.v.size() + source.v.size();
  for (const ConvexPolygon& p : pieces) vertices += p.v.size();
  const std::size_t medium_bytes = medium_entry ? sizeof(PointPlane) : 0;
  const std::size_t head = sizeof(Footprint) + medium_bytes + vertices * sizeof(Vec3);
  const std::size_t unrounded = head + pieces.size() * sizeof(std::uint32_t) + beam.size();
  const std::size_t bytes = (unrounded + alignof(Footprint) - 1) / alignof(Footprint) * alignof(Footprint);
  std::byte* at = take(bytes);

  Footprint* f = new (at) Footprint(record);
  std::byte* cursor = at + sizeof(Footprint);
  f->medium_entry = nullptr;
  if (medium_entry) {
    f->medium_entry = new (cursor) PointPlane(*medium_entry);
    cursor += sizeof(PointPlane);
  }
  Vec3* v = reinterpret_cast<Vec3*>(cursor);
  std::uninitialized_copy(section.v.begin(), section.v.end(), v);
  f->beam_section = {std::span<const Vec3>(v, section.v.size())};
  v += section.v.size();
  std::uninitialized_copy(source.v.begin(), source.v.end(), v);
  f->source = {std::span<const Vec3>(v, source.v.size())};
  Vec3* piece_vertices = v + source.v.size();
  std::uint32_t* ends = reinterpret_cast<std::uint32_t*>(at + head);
  std::uint32_t end = 0;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    std::uninitialized_copy(pieces[k].v.begin(), pieces[k].v.end(), piece_vertices + end);
    end += std::uint32_t(pieces[k].v.size());
    ends[k] = end;
  }
  f->pieces = PolygonList(piece_vertices, ends, std::uint32_t(pieces.size()));
  char* id = reinterpret_cast<char*>(ends + pieces.size());
  std::copy(beam.begin(), beam.end(), id);
  f->beam = std::string_view(id, beam.size());
  used_total_ += bytes;
  return *f;
}

std::byte* FootprintArena::take(std::size_t bytes) {
  // A footprint too big to share blocks well has one of its own, and the
  // current block stays open.
  if (bytes > kLargestBlock / 4) {
    blocks_.push_back(std::make_unique_for_overwrite<std::byte[]>(bytes));
    reserved_ += bytes;
    return blocks_.back().get();
  }
  if (bytes > std::size_t(end_ - next_)) {
    // While blocks are still small, one footprint may be bigger than the next
    // block in line: the new block is never smaller than what it must hold.
    const std::size_t size = std::max(next_block_, bytes);
    blocks_.push_back(std::make_unique_for_overwrite<std::byte[]>(size));
    next_ = blocks_.back().get();
    end_ = next_ + size;
    reserved_ += size;
    next_block_ = std::min(2 * next_block_, kLargestBlock);
  }
  std::byte* at = next_;
  next_ += bytes;
  return at;
}

FootprintList footprint_list(std::vector<const Footprint*> items, std::vector<FootprintArena> arenas) {
  std::size_t used = 0;
  for (const FootprintArena& a : arenas) used += a.used_bytes();
  return FootprintList(std::move(items), std::make_shared<const std::vector<FootprintArena>>(std::move(arenas)), used);
}

std::size_t FootprintList::bytes() const { return items_.capacity() * sizeof(const Footprint*) + storage_bytes_; }

FootprintIndex::FootprintIndex(const FootprintList& footprints,
                               std::span<const Triangle> triangles)
    : footprints_(&footprints), by_triangle_(triangles.size()) {
  // Sized first: grown by doubling, the largest buffers would pass through
  // twice their size and keep up to that.
  std::size_t pieces = 0, edges = 0;
  std::vector<std::uint32_t> per_triangle(triangles.size(), 0);
  for (const Footprint& f : footprints) {
    pieces += f.pieces.size();
    edges += f.beam_section.v.size();
    for (const PolygonView p : f.pieces) edges += p.v.size();
    per_triangle[f.triangle] += std::uint32_t(f.pieces.size());
  }
  pieces_.reserve(pieces);
  planes_.reserve(edges);
  for (std::size_t t = 0; t < triangles.size(); ++t) by_triangle_[t].all.reserve(per_triangle[t]);
  section_plane_.reserve(footprints.size());
  signatures_.reserve(footprints.size());
  auto prepare = [&](const Footprint& f, PolygonView poly) {
    for (std::size_t k = 0; k < poly.v.size(); ++k)
      planes_.push_back(prepare_orientation(f.apex, poly.v[k], poly.v[(k + 1) % poly.v.size()]));
  };
  for (std::size_t i = 0; i < footprints.size(); ++i) {
    const Footprint& f = footprints[i];
    signatures_.push_back(light_signature(f));
    section_plane_.push_back(planes_.size());
    prepare(f, f.beam_section);
    for (std::size_t k = 0; k < f.pieces.size(); ++k) {
      by_triangle_[f.triangle].all.push_back(std::uint32_t(pieces_.size()));
      pieces_.push_back({padded(f.pieces[k].bounds()), std::uint32_t(i), std::uint32_t(k), planes_.size()});
      prepare(f, f.pieces[k]);
    }
  }
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    TriangleIndex& ti = by_triangle_[t];
    if (ti.all.size() <= kGridThreshold) continue;
    const Vec3 n = glm::abs(triangles[t].normal());
    const int drop = n.x >= n.y && n.x >= n.z ? 0 : (n.y >= n.z ? 1 : 2);
    ti.u = (drop + 1) % 3;
    ti.w = (drop + 2) % 3;
    const Bounds3 box = padded(triangles[t].bounds());
    const int side = std::clamp(int(std::ceil(std::sqrt(double(ti.all.size())))), 1, kMaxGridSide);
    ti.nu = ti.nw = side;
    ti.lo_u = box.lo[ti.u];
    ti.lo_w = box.lo[ti.w];
    ti.inv_du = side / std::max(box.hi[ti.u] - box.lo[ti.u], 1e-300);
    ti.inv_dw = side / std::max(box.hi[ti.w] - box.lo[ti.w], 1e-300);
    std::vector<std::uint32_t> gridded;
    for (std::uint32_t p : ti.all) {
      const TriangleIndex::Cells s = ti.cells(pieces_[p].box);
      const bool wide = std::int64_t(s.u1 - s.u0 + 1) * (s.w1 - s.w0 + 1) > kMaxCellsPerPiece;
      (wide ? ti.wide : gridded).push_back(p);
    }
    // Counting sort of (cell, piece) pairs: cells in order, pieces ascending.
    std::vector<std::uint32_t> count(std::size_t(side) * side + 1, 0);
    auto each_cell = [&](std::uint32_t p, auto&& fn) {
      const TriangleIndex::Cells s = ti.cells(pieces_[p].box);
      for (int cu = s.u0; cu <= s.u1; ++cu)
        for (int cw = s.w0; cw <= s.w1; ++cw) fn(std::size_t(cu) * side + cw);
    };
    for (std::uint32_t p : gridded) each_cell(p, [&](std::size_t c) { ++count[c + 1]; });
    for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
    ti.cell_start = count;
    ti.cell_items.resize(count.back());
    for (std::uint32_t p : gridded) each_cell(p, [&](std::size_t c) { ti.cell_items[count[c]++] = p; });
  }
}

std::size_t FootprintIndex::bytes() const {
  auto held = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  std::size_t b = held(pieces_) + held(signatures_) + held(planes_) + held(section_plane_) + held(by_triangle_);
  for (const TriangleIndex& t : by_triangle_) b += held(t.all) + held(t.wide) + held(t.cell_start) + held(t.cell_items);
  return b;
}

template <class Visit>
void FootprintIndex::for_each_lighting(int tri, const Vec3& x, bool front, Visit&& visit) const {
  if (!footprints_ || tri < 0 || std::size_t(tri) >= by_triangle_.size()) return;
  const TriangleIndex& t = by_triangle_[tri];
  std::span<const std::uint32_t> cell = t.all, wide;
  if (t.nu > 0) {
    cell = t.items(t.cell(x[t.u], t.lo_u, t.inv_du, t.nu), t.cell(x[t.w], t.lo_w, t.inv_dw, t.nw));
    wide = t.wide;
  }
  // The cell's pieces and the wide ones, merged in ascending order, so that
  // footprints are visited in one order wherever x is and each at most once
  // (its pieces are closed sets: x on a common edge lies in two).
  std::size_t i = 0, j = 0;
  std::uint32_t done = ~std::uint32_t(0);
  while (i < cell.size() || j < wide.size()) {
    const std::uint32_t p = j == wide.size() || (i < cell.size() && cell[i] < wide[j]) ? cell[i++] : wide[j++];
    const Piece& piece = pieces_[p];
    if (piece.footprint == done || !inside(piece.box, x)) continue;
    const Footprint& f = (*footprints_)[piece.footprint];
    if (f.front != front || !cone_contains(f.pieces[piece.index], f.apex, x, &planes_[piece.first_plane]))
      continue;
    done = piece.footprint;
    if (cone_contains_half_open(f.beam_section, f.apex, x, &planes_[section_plane_[piece.footprint]]))
      visit(piece.footprint, f);
  }
}

std::vector<std::uint32_t> FootprintIndex::lighting(int tri, const Vec3& x, bool front) const {
  std::vector<std::uint32_t> out;
  for_each_lighting(tri, x, front, [&](std::uint32_t i, const Footprint&) { out.push_back(i); });
  return out;
}

void FootprintIndex::pieces_near(int tri, bool front, const Bounds3& box, std::vector<PieceRef>& out) const {
  out.clear();
  if (!footprints_ || tri < 0 || std::size_t(tri) >= by_triangle_.size()) return;
  const TriangleIndex& t = by_triangle_[tri];
  auto take = [&](std::span<const std::uint32_t> ps) {
    for (std::uint32_t p : ps) {
      const Bounds3& b = pieces_[p].box;
      if ((*footprints_)[pieces_[p].footprint].front == front && b.lo.x <= box.hi.x && b.hi.x >= box.lo.x &&
          b.lo.y <= box.hi.y && b.hi.y >= box.lo.y && b.lo.z <= box.hi.z && b.hi.z >= box.lo.z)
        out.push_back({pieces_[p].footprint, pieces_[p].index});
    }
  };
  if (t.nu == 0) return take(t.all);
  take(t.wide);
  const TriangleIndex::Cells c = t.cells(box);
  for (int cu = c.u0; cu <= c.u1; ++cu)
    for (int cw = c.w0; cw <= c.w1; ++cw) take(t.items(cu, cw));
  // A piece listed in several of the cells once, in the order of the pieces.
  auto key = [](const PieceRef& r) { return std::pair(r.footprint, r.piece); };
  std::sort(out.begin(), out.end(), [&](const PieceRef& a, const PieceRef& b) { return key(a) < key(b); });
  out.erase(std::unique(out.begin(), out.end(), [&](const PieceRef& a, const PieceRef& b) { return key(a) == key(b); }),
            out.end());
}

namespace {

// The irradiance of a footprint with a source triangle (Footprint::source) at
// x: the point u of the beam's section that the affine map of its landing
// triangle onto the source takes x to, the beam's flux per unit area of its
// section there (its intensity times the solid angle its apex, or the apex its
// light arrived from (Beam::arrived), sees per unit
// area, weighted by the falloff), times the area ratio of the source over the
// landing. Integrated over a piece it is the beam's flux through the piece's
// preimage, exactly: what the ledger booked for it.
Spectrum through_source(const Scene& scene, const Footprint& f, const Vec3& x, const Vec3& unit_normal,
                        const Vec3* shading) {
  const std::optional<FanTriangle> t = fan_triangle(f.beam_section.v, x);
  if (!t) return Spectrum(0.0);
  const std::span<const Vec3> land = f.beam_section.v, src = f.source.v;
  const Vec3 u = src[t->a] * t->wa + src[t->b] * t->wb + src[t->c] * t->wc;
  const Vec3 m = glm::cross(src[t->b] - src[t->a], src[t->c] - src[t->a]);
  const double area = glm::length(m);
  const Vec3 ns = area > 0.0 ? m / area : Vec3(0.0);
  const double ratio = area / glm::length(glm::cross(land[t->b] - land[t->a], land[t->c] - land[t->a]));
  // The light's direction at x, for the cosine to a shading normal: the apex's.
  const Vec3 travel = glm::normalize(f.apex.light_at(x, f.converging));
  const double geometric = std::abs(glm::dot(unit_normal, travel));
  const double shade = !shading ? 1.0
                       : geometric > 0.0
                           ? std::max(0.0, (f.front ? -1.0 : 1.0) * glm::dot(*shading, travel)) / geometric
                           : 0.0;
  // Over the source the light lies as its apex's measure has it, or as it
  // arrived there (Beam::arrived).
  const Apex& from = f.arrived ? f.arrived->apex : f.apex;
  const std::optional<Vec3>& axis = f.arrived ? f.arrived->axis : f.axis;
  const double density = f.arrived ? f.density * f.arrived->scale : f.density;
  if (from.at_infinity) return f.intensity * (density * std::abs(glm::dot(ns, from.p)) * ratio * shade);
  const Vec3 d = u - from.p;
  const double r2 = glm::dot(d, d);
  const double r = std::sqrt(r2);
  const double fall = axis ? scene.lights[f.light].falloff(d / r, *axis) : 1.0;
  return f.intensity * (density * fall * std::abs(glm::dot(ns, d)) / (r2 * r) * ratio * shade);
}

}  // namespace

Spectrum footprint_irradiance(const Scene& scene, const Footprint& f, const Vec3& x, const Vec3& unit_normal,
                              const Vec3* shading) {
  const Spectrum medium =
      f.extinction != Spectrum(0.0)
          ? transmittance(f.extinction, LightPath{f.apex, f.converging, f.medium_entry,
                                                  f.in_fog && scene.fog ? &scene.fog->box : nullptr}
                                            .length_to(x))
          : Spectrum(1.0);
  // The cosine of the light's arrival to the shading normal, on the lit side.
  auto shaded = [&](const Vec3& travel) { return std::max(0.0, (f.front ? -1.0 : 1.0) * glm::dot(*shading, travel)); };
  if (!f.source.v.empty()) return medium * through_source(scene, f, x, unit_normal, shading);
  if (f.apex.at_infinity)
    return f.intensity * medium * (f.density * (shading ? shaded(f.apex.p) : std::abs(glm::dot(unit_normal, f.apex.p))));
  const Vec3 d = x - f.apex.p;
  const double r2 = glm::dot(d, d);
  const double r = std::sqrt(r2);
  const double cos_theta = (shading ? shaded(f.converging ? -d : d) : std::abs(glm::dot(unit_normal, d))) / r;
  const double fall = f.axis ? scene.lights[f.light].falloff(d / r, *f.axis) : 1.0;
  return f.intensity * medium * (f.density * fall * cos_theta / r2);
}

Spectrum FootprintIndex::irradiance(const Scene& scene, int tri, const Vec3& x, bool front,
                                    std::uint64_t* signature) const {
  Spectrum e(0.0);
  if (tri < 0 || std::size_t(tri) >= scene.triangles.size()) return e;
  const Vec3 n = glm::normalize(scene.triangles[tri].normal());
  std::optional<Vec3> shading;
  if (scene.triangles[tri].shading >= 0) shading = scene.shading_normal(tri, x);
  for_each_lighting(tri, x, front, [&](std::uint32_t i, const Footprint& f) {
    if (signature) *signature += signatures_[i];
    e += footprint_irradiance(scene, f, x, n, shading ? &*shading : nullptr);
  });
  return e;
}

}  // namespace frustra
