#include "frustra/footprints.h"

#include "frustra/optics.h"

#include "frustra/scene.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace frustra {
namespace {

// Footprints per triangle above which a grid is built.
constexpr std::size_t kGridThreshold = 16;
constexpr int kMaxGridSide = 256;

// The footprint's box, widened so that rounding in its constructed vertices (and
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
  return h;
}

}  // namespace

// Monotone in x, so a point inside a box lands in a cell inside the box's range.
int FootprintIndex::TriangleIndex::cell(double x, double lo, double inv, int n) const {
  const double c = std::floor((x - lo) * inv);
  return c < 0.0 ? 0 : c >= n ? n - 1 : int(c);
}

FootprintIndex::FootprintIndex(const std::vector<Footprint>& footprints,
                               std::span<const Triangle> triangles)
    : footprints_(&footprints), by_triangle_(triangles.size()) {
  padded_.reserve(footprints.size());
  first_plane_.reserve(footprints.size());
  signatures_.reserve(footprints.size());
  for (std::size_t i = 0; i < footprints.size(); ++i) {
    const Footprint& f = footprints[i];
    by_triangle_[f.triangle].all.push_back(std::uint32_t(i));
    padded_.push_back(padded(f.bounds));
    signatures_.push_back(light_signature(f));
    first_plane_.push_back(planes_.size());
    auto prepare = [&](const ConvexPolygon& poly) {
      for (std::size_t k = 0; k < poly.v.size(); ++k)
        planes_.push_back(prepare_orientation(f.apex, poly.v[k], poly.v[(k + 1) % poly.v.size()]));
    };
    prepare(f.beam_section);
    for (const ConvexPolygon& piece : f.pieces) prepare(piece);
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
    // Counting sort of (cell, footprint) pairs: cells in order, footprints ascending.
    std::vector<std::uint32_t> count(std::size_t(side) * side + 1, 0);
    auto each_cell = [&](std::uint32_t f, auto&& fn) {
      const Bounds3& b = padded_[f];
      const int u0 = ti.cell(b.lo[ti.u], ti.lo_u, ti.inv_du, side), u1 = ti.cell(b.hi[ti.u], ti.lo_u, ti.inv_du, side);
      const int w0 = ti.cell(b.lo[ti.w], ti.lo_w, ti.inv_dw, side), w1 = ti.cell(b.hi[ti.w], ti.lo_w, ti.inv_dw, side);
      for (int cu = u0; cu <= u1; ++cu)
        for (int cw = w0; cw <= w1; ++cw) fn(std::size_t(cu) * side + cw);
    };
    for (std::uint32_t f : ti.all) each_cell(f, [&](std::size_t c) { ++count[c + 1]; });
    for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
    ti.cell_start = count;
    ti.cell_items.resize(count.back());
    for (std::uint32_t f : ti.all) each_cell(f, [&](std::size_t c) { ti.cell_items[count[c]++] = f; });
  }
}

std::span<const std::uint32_t> FootprintIndex::candidates(const TriangleIndex& t, const Vec3& x) const {
  if (t.nu == 0) return t.all;
  const std::size_t c = std::size_t(t.cell(x[t.u], t.lo_u, t.inv_du, t.nu)) * t.nw +
                        t.cell(x[t.w], t.lo_w, t.inv_dw, t.nw);
  return std::span(t.cell_items).subspan(t.cell_start[c], t.cell_start[c + 1] - t.cell_start[c]);
}

template <class Visit>
void FootprintIndex::for_each_lighting(int tri, const Vec3& x, bool front, Visit&& visit) const {
  if (!footprints_ || tri < 0 || std::size_t(tri) >= by_triangle_.size()) return;
  for (std::uint32_t i : candidates(by_triangle_[tri], x)) {
    const Footprint& f = (*footprints_)[i];
    if (f.front != front || !inside(padded_[i], x)) continue;
    // A piece first: most points in the box are outside the footprint.
    const PreparedOrientation* section = &planes_[first_plane_[i]];
    const PreparedOrientation* plane = section + f.beam_section.v.size();
    bool lit = false;
    for (const ConvexPolygon& piece : f.pieces) {
      if ((lit = cone_contains(piece, f.apex, x, plane))) break;
      plane += piece.v.size();
    }
    const bool owned = lit && cone_contains_half_open(f.beam_section, f.apex, x, section);
    if (owned) visit(i, f);
  }
}

std::vector<std::uint32_t> FootprintIndex::lighting(int tri, const Vec3& x, bool front) const {
  std::vector<std::uint32_t> out;
  for_each_lighting(tri, x, front, [&](std::uint32_t i, const Footprint&) { out.push_back(i); });
  return out;
}

Spectrum FootprintIndex::irradiance(const Scene& scene, int tri, const Vec3& x, bool front,
                                    std::uint64_t* signature) const {
  Spectrum e(0.0);
  if (tri < 0 || std::size_t(tri) >= scene.triangles.size()) return e;
  const Vec3 n = scene.triangles[tri].normal();
  const double n_len = glm::length(n);
  for_each_lighting(tri, x, front, [&](std::uint32_t i, const Footprint& f) {
    if (signature) *signature += signatures_[i];
    const Spectrum medium =
        f.medium_entry ? transmittance(f.extinction, path_in_medium(f.apex, *f.medium_entry, x)) : Spectrum(1.0);
    if (f.apex.at_infinity) {
      e += f.intensity * medium * (std::abs(glm::dot(n, f.apex.p)) / n_len);
      return;
    }
    const Vec3 d = x - f.apex.p;
    const double r2 = glm::dot(d, d);
    const double r = std::sqrt(r2);
    const double cos_theta = std::abs(glm::dot(n, d)) / (n_len * r);
    const double fall = f.axis ? scene.lights[f.light].falloff(d / r, *f.axis) : 1.0;
    e += f.intensity * medium * (f.density * fall * cos_theta / r2);
  });
  return e;
}

}  // namespace frustra
