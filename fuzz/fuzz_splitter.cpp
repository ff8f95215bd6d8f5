// libFuzzer target: the beam splitter on a beam and up to eight triangles whose
// coordinates the bytes pick from a coarse grid (half units in [-2, 2], and
// the apex above them), so that coplanar, collinear, coincident and touching
// configurations are the common case. The apex may be at infinity, and the
// beam may have a near plane, and with one converge (its light travelling
// towards a finite apex). Checks, on the default (filtered) kernel's
// result: every vertex finite, the fragments plus the escaped part add up to
// the beam's measure (the partition) to 1e-9, and no two of them share more
// than a rounding-sized sliver (1e-12 of the beam). With exact constructions
// (exact_partition_defect): the parts lie in the beam and are pairwise
// disjoint, exactly.
#include "splitter.h"
#include "grid_bytes.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

using namespace frustra;

// Smallest angle of the triangle abc (radians).
double min_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 p[3] = {a, b, c};
  double m = kPi;
  for (int i = 0; i < 3; ++i) {
    const Vec3 u = p[(i + 1) % 3] - p[i], v = p[(i + 2) % 3] - p[i];
    const double lu = glm::length(u), lv = glm::length(v);
    if (lu == 0.0 || lv == 0.0) return 0.0;
    m = std::min(m, std::acos(std::clamp(glm::dot(u, v) / (lu * lv), -1.0, 1.0)));
  }
  return m;
}

bool finite(const ConvexPolygon& poly) {
  for (const Vec3& v : poly.v)
    if (!std::isfinite(v.x + v.y + v.z)) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::GridBytes in{data, size};
  const int flags = in.next();
  Beam beam;
  const Vec3 origin = in.point(4.0);
  beam.apex = (flags & 1) ? Apex::infinite(glm::normalize(Vec3(in.coord(), -4.0, in.coord()))) : Apex(origin);
  for (int k = 0; k < 3; ++k) beam.corners.push_back(origin + Vec3(in.coord(), -2.0, in.coord()));
  // Beams as frustra makes them are not needles: rounding alone unbalances a
  // needle's partition (see the splitter tests).
  if (min_angle(beam.corners[0], beam.corners[1], beam.corners[2]) < 0.1) return 0;
  const Sign s = orient3d(beam.apex, beam.corners[0], beam.corners[1], beam.corners[2]);
  if (s == Sign::Zero) return 0;
  if (s == Sign::Negative) std::swap(beam.corners[1], beam.corners[2]);
  if (flags & 2) {
    PointPlane near{in.point(), in.point(), in.point()};
    if (collinear(near.a.p, near.b, near.c) || near.side(beam.apex) == Sign::Zero) return 0;
    // A converging beam (light travelling towards a finite apex, as a smooth
    // lens sends it) has its apex in front of its near plane, any other behind.
    beam.converging = (flags & 4) && !beam.apex.at_infinity;
    if ((near.side(beam.apex) == Sign::Positive) != beam.converging) near = near.flipped();
    beam.near = near;
  }
  std::vector<Triangle> tris;
  while (tris.size() < 8 && in.i + 9 <= in.n) {
    Triangle t{{in.point(), in.point(), in.point()}};
    if (!collinear(t.v[0], t.v[1], t.v[2])) tris.push_back(t);
  }
  std::vector<int> ids(tris.size());
  for (std::size_t k = 0; k < ids.size(); ++k) ids[k] = int(k);
  const SplitResult r = split_beam(tris, ids, beam);
  for (const Fragment& f : r.fragments)
    if (!finite(f.polygon)) std::abort();
  for (const ConvexPolygon& e : r.escaped)
    if (!finite(e)) std::abort();
  if (!(partition_error(r, beam) <= 1e-9)) std::abort();
  if (!(max_overlap(r, beam) <= 1e-12)) std::abort();
  if (const auto defect = exact_partition_defect(tris, ids, beam)) {
    std::fprintf(stderr, "exact split: %s\n", defect->c_str());
    std::abort();
  }
  return 0;
}
