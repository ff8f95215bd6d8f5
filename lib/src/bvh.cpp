#include "frustra/bvh.h"

#include "dcheck.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

namespace frustra {
namespace {

// Leaves hold at most this many triangles; the surface area heuristic may stop
// earlier. Inner nodes are split at the best of kSahBins candidate planes per axis.
constexpr std::uint32_t kLeafSize = 4;
constexpr int kSahBins = 16;
// The cost of visiting a node, in triangle tests (Wald 2007: about one).
constexpr double kTraversalCost = 1.0;

double half_area(const Bounds3& b) {
  if (b.empty()) return 0.0;
  const Vec3 e = b.hi - b.lo;
  return e.x * e.y + e.y * e.z + e.z * e.x;
}

// Woop, Benthin and Wald 2013: shear the triangle into the ray's frame so that
// the edge functions are evaluated the same way for both triangles sharing an
// edge; a zero edge function is resolved in double as a tie, never a gap.
bool hit_triangle(const Triangle& tri, const Ray& ray, int kx, int ky, int kz, double sx,
                  double sy, double sz, double t_min, double t_max, double& t_out, bool& front) {
  const Vec3 a = tri.v[0] - ray.origin, b = tri.v[1] - ray.origin, c = tri.v[2] - ray.origin;
  const double ax = a[kx] - sx * a[kz], ay = a[ky] - sy * a[kz];
  const double bx = b[kx] - sx * b[kz], by = b[ky] - sy * b[kz];
  const double cx = c[kx] - sx * c[kz], cy = c[ky] - sy * c[kz];
  const double u = cx * by - cy * bx;
  const double v = ax * cy - ay * cx;
  const double w = bx * ay - by * ax;
  if ((u < 0 || v < 0 || w < 0) && (u > 0 || v > 0 || w > 0)) return false;
  const double det = u + v + w;
  if (det == 0.0) return false;
  const double az = sz * a[kz], bz = sz * b[kz], cz = sz * c[kz];
  const double t_scaled = u * az + v * bz + w * cz;
  const double t = t_scaled / det;
  if (!(t > t_min && t <= t_max)) return false;
  t_out = t;
  front = glm::dot(tri.normal(), ray.dir) < 0.0;
  return true;
}

}  // namespace

void Bvh::build(std::span<const Triangle> triangles) {
  nodes_.clear();
  built_ = true;
  order_.resize(triangles.size());
  std::iota(order_.begin(), order_.end(), 0);
  if (triangles.empty()) return;
  std::vector<Bounds3> boxes(triangles.size());
  std::vector<Vec3> centres(triangles.size());
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    boxes[i] = triangles[i].bounds();
    centres[i] = boxes[i].centre();
  }
  nodes_.reserve(2 * triangles.size() + 1);
  // Binned surface area heuristic (Wald 2007) on the centroids; iterative, so
  // deep trees cannot overflow the stack. Every choice is on stored values, so
  // the tree is the same on every run.
  struct Task { std::uint32_t node, begin, end, depth; };
  std::vector<Task> stack;
  nodes_.push_back({});
  stack.push_back({0, 0, std::uint32_t(triangles.size()), 0});
  depth_ = 0;
  while (!stack.empty()) {
    const Task task = stack.back();
    stack.pop_back();
    depth_ = std::max(depth_, task.depth);
    Bounds3 box, cbox;
    for (std::uint32_t i = task.begin; i < task.end; ++i) {
      box.extend(boxes[order_[i]]);
      cbox.extend(centres[order_[i]]);
    }
    nodes_[task.node].box = box;
    const std::uint32_t n = task.end - task.begin;
    auto make_leaf = [&] {
      nodes_[task.node].first = task.begin;
      nodes_[task.node].count = n;
    };
    const Vec3 ext = cbox.hi - cbox.lo;
    if (n <= 1 || std::max({ext.x, ext.y, ext.z}) <= 0.0) {
      make_leaf();  // one triangle, or all centroids in one point
      continue;
    }
    auto bin_of = [&](int axis, int tri) {
      return std::min(kSahBins - 1, int((centres[tri][axis] - cbox.lo[axis]) * (kSahBins / ext[axis])));
    };
    double best_cost = 1e300;
    int best_axis = -1, best_split = 0;
    for (int axis = 0; axis < 3; ++axis) {
      if (!(ext[axis] > 0.0)) continue;
      Bounds3 bin_box[kSahBins];
      std::uint32_t bin_count[kSahBins] = {};
      for (std::uint32_t i = task.begin; i < task.end; ++i) {
        const int b = bin_of(axis, order_[i]);
        bin_box[b].extend(boxes[order_[i]]);
        ++bin_count[b];
      }
      // Sweep from the right, then from the left: the cost of splitting
      // after bin `s` for every s.
      double right_cost[kSahBins];
      Bounds3 acc;
      std::uint32_t cnt = 0;
      for (int b = kSahBins - 1; b > 0; --b) {
        acc.extend(bin_box[b]);
        cnt += bin_count[b];
        right_cost[b] = half_area(acc) * cnt;
      }
      acc = {};
      cnt = 0;
      for (int b = 0; b + 1 < kSahBins; ++b) {
        acc.extend(bin_box[b]);
        cnt += bin_count[b];
        if (cnt == 0 || cnt == n) continue;
        const double cost = half_area(acc) * cnt + right_cost[b + 1];
        if (cost < best_cost) {
          best_cost = cost;
          best_axis = axis;
          best_split = b;
        }
      }
    }
    const double leaf_cost = double(n);
    best_cost = kTraversalCost + best_cost / half_area(box);
    std::uint32_t mid;
    int axis = best_axis;
    if (best_axis >= 0 && (best_cost < leaf_cost || n > kLeafSize)) {
      mid = std::uint32_t(std::partition(order_.begin() + task.begin, order_.begin() + task.end,
                                         [&](int tri) { return bin_of(best_axis, tri) <= best_split; }) -
                          order_.begin());
    } else if (n <= kLeafSize) {
      make_leaf();
      continue;
    } else {
      // The centroids share one bin on every axis (they differ by a rounding):
      // the median on the longest axis, by index where they are equal.
      axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
      mid = task.begin + n / 2;
      std::nth_element(order_.begin() + task.begin, order_.begin() + mid, order_.begin() + task.end,
                       [&](int l, int r) {
                         if (centres[l][axis] != centres[r][axis])
                           return centres[l][axis] < centres[r][axis];
                         return l < r;
                       });
    }
    const std::uint32_t left = std::uint32_t(nodes_.size());
    nodes_.push_back({});
    const std::uint32_t right = std::uint32_t(nodes_.size());
    nodes_.push_back({});
    nodes_[task.node].first = left;
    nodes_[task.node].right = right;
    nodes_[task.node].count = 0;
    nodes_[task.node].axis = std::uint32_t(axis);
    stack.push_back({right, mid, task.end, task.depth + 1});
    stack.push_back({left, task.begin, mid, task.depth + 1});
  }
}

RayHit Bvh::intersect(std::span<const Triangle> triangles, const Ray& ray, double t_min,
                      double t_max, int ignore) const {
  RayHit best;
  if (nodes_.empty()) return best;
  // Ray frame of Woop et al.: kz the dominant axis, winding kept by swapping.
  int kz = 0;
  const Vec3 ad = glm::abs(ray.dir);
  if (ad.y > ad[kz]) kz = 1;
  if (ad.z > ad[kz]) kz = 2;
  int kx = (kz + 1) % 3, ky = (kx + 1) % 3;
  if (ray.dir[kz] < 0.0) std::swap(kx, ky);
  const double sx = ray.dir[kx] / ray.dir[kz], sy = ray.dir[ky] / ray.dir[kz],
               sz = 1.0 / ray.dir[kz];
  // Per axis, which face of a box the ray meets first; an axis the ray runs
  // parallel to is a containment test instead.
  const Vec3 inv = 1.0 / ray.dir;
  int near_face[3], far_face[3];
  bool parallel[3];
  for (int k = 0; k < 3; ++k) {
    parallel[k] = ray.dir[k] == 0.0;
    near_face[k] = inv[k] < 0.0 ? 1 : 0;
    far_face[k] = 1 - near_face[k];
  }
  double t_best = t_max;
  // Depth first, near child first: the stack never holds more than one node
  // a level plus the one popped. A tree deeper than the fixed stack holds
  // (degenerate centroid distributions under the SAH) gets one on the heap.
  constexpr std::size_t kFixedStack = 128;
  std::uint32_t fixed[kFixedStack];
  std::vector<std::uint32_t> deep;
  const std::size_t capacity = std::max<std::size_t>(kFixedStack, depth_ + 2);
  if (capacity > kFixedStack) deep.resize(capacity);
  std::uint32_t* stack = capacity > kFixedStack ? deep.data() : fixed;
  std::size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    // Slab test, conservative against rounding (it only prunes), with one
    // branch at the end rather than one per axis.
    double t0 = t_min, t1 = t_best;
    bool outside = false;
    const Vec3* faces[2] = {&node.box.lo, &node.box.hi};
    for (int k = 0; k < 3; ++k) {
      if (parallel[k]) {
        // Strictly outside the slab misses; on its plane, as inside, does not.
        outside |= ray.origin[k] < node.box.lo[k] || ray.origin[k] > node.box.hi[k];
        continue;
      }
      const double ta = ((*faces[near_face[k]])[k] - ray.origin[k]) * inv[k];
      const double tb = ((*faces[far_face[k]])[k] - ray.origin[k]) * inv[k] * (1.0 + 4e-16);  // Ize 2013
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (outside || t0 > t1) continue;
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const int tri = order_[i];
        if (tri == ignore) continue;
        double t;
        bool front;
        // Ties (equal t) go to the lower index, so the answer does not depend on
        // traversal order.
        if (hit_triangle(triangles[tri], ray, kx, ky, kz, sx, sy, sz, t_min, t_best, t, front) &&
            (t < t_best || best.triangle < 0 || tri < best.triangle)) {
          t_best = t;
          best = {tri, t, front};
        }
      }
    } else {
      FRUSTRA_DCHECK(top + 2 <= capacity, "BVH ray traversal: stack full");
      // Near child first (popped first), so that its hits prune the far one.
      const bool left_first = ray.dir[node.axis] >= 0.0;
      stack[top++] = left_first ? node.right : node.first;
      stack[top++] = left_first ? node.first : node.right;
    }
  }
  return best;
}

void Bvh::query_cone(std::span<const Triangle> triangles, const Apex& apex, const ConvexPolygon& section,
                     const PointPlane* near, bool converging, std::vector<int>& out) const {
  out.clear();
  if (nodes_.empty() || section.v.size() < 3) return;
  // Along each axis, the cone stays on one side of the apex when every edge ray
  // does: then boxes wholly beyond the apex on the other side cannot meet it.
  // (A prism, from an apex at infinity, has no such side.)
  bool never_below[3], never_above[3];
  const Vec3& o = apex.p;
  for (int k = 0; k < 3; ++k) {
    never_below[k] = never_above[k] = !apex.at_infinity;
    for (const Vec3& c : section.v) {
      never_below[k] = never_below[k] && c[k] >= o[k];
      never_above[k] = never_above[k] && c[k] <= o[k];
    }
  }
  const std::size_t n = section.v.size();
  // The section's side planes and the near plane, prepared once: a box is
  // tested at its one corner farthest inside each.
  std::vector<PlaneTest> sides;
  sides.reserve(n);
  for (std::size_t i = 0; i < n; ++i) sides.emplace_back(apex, section.v[i], section.v[(i + 1) % n]);
  const std::optional<PlaneTest> near_test =
      near ? std::optional<PlaneTest>(std::in_place, near->a, near->b, near->c) : std::nullopt;
  // A converging cone (its apex finite, in front of the near plane) ends at
  // its apex: it lies in the box of its apex and of the points where its edge
  // rays meet the near plane, each within a certified step of its corner.
  converging = converging && near && !near->a.at_infinity && !apex.at_infinity;
  Bounds3 reach;
  if (converging) {
    reach.extend(o);
    for (const Vec3& c : section.v) {
      const double offset = crossing_offset_bound(near->a.p, near->b, near->c, o, c);
      for (int k = 0; k < 3; ++k) {
        // The step, and the rounding of the box's sides, with room to spare.
        const double step = offset * std::abs(c[k] - o[k]) * (1.0 + 0x1p-48) + std::abs(c[k]) * 0x1p-50 + 0x1p-1000;
        reach.lo[k] = std::min(reach.lo[k], c[k] - step);
        reach.hi[k] = std::max(reach.hi[k], c[k] + step);
      }
    }
  }
  auto beyond_reach = [&](const Vec3& lo, const Vec3& hi) {
    if (!converging) return false;
    for (int k = 0; k < 3; ++k)
      if (hi[k] < reach.lo[k] || lo[k] > reach.hi[k]) return true;
    return false;
  };
  // The same tests on a triangle's own vertices: a box of a few triangles is a
  // loose fit for a narrow cone.
  auto triangle_outside = [&](const Triangle& t) {
    if (beyond_reach(glm::min(t.v[0], glm::min(t.v[1], t.v[2])), glm::max(t.v[0], glm::max(t.v[1], t.v[2]))))
      return true;
    if (near_test && near_test->side(t.v[0]) != Sign::Positive && near_test->side(t.v[1]) != Sign::Positive &&
        near_test->side(t.v[2]) != Sign::Positive)
      return true;
    for (int k = 0; k < 3; ++k) {
      if (never_below[k] && t.v[0][k] < o[k] && t.v[1][k] < o[k] && t.v[2][k] < o[k]) return true;
      if (never_above[k] && t.v[0][k] > o[k] && t.v[1][k] > o[k] && t.v[2][k] > o[k]) return true;
    }
    for (const PlaneTest& side : sides)
      if (side.side(t.v[0]) == Sign::Negative && side.side(t.v[1]) == Sign::Negative &&
          side.side(t.v[2]) == Sign::Negative)
        return true;
    // And the triangle's own side planes through the apex, the other half of a
    // separating-axis test: a sliver of a beam lies wholly beside triangles
    // that straddle the lines of its long sides, which the test above keeps.
    // The section's cone is in the open half-space away from the third vertex.
    for (int e = 0; e < 3; ++e) {
      const Vec3 &p = t.v[e], &q = t.v[(e + 1) % 3];
      const PreparedOrientation edge = prepare_orientation(apex, p, q);  // points only: no box tests
      const Sign inside = orient3d(edge, apex, p, q, t.v[(e + 2) % 3]);
      if (inside == Sign::Zero) continue;  // the triangle is edge-on from the apex
      bool beside = true;
      for (std::size_t i = 0; i < n && beside; ++i) beside = orient3d(edge, apex, p, q, section.v[i]) == -inside;
      if (beside) return true;
    }
    // Last, for a converging cone, its end: it is the hull of its apex and of
    // the points where its edge rays meet the near plane (its corners, but
    // for rounding), which the triangle's plane may have all on one side (a
    // floor below a focus, lit only past it). A ray's meeting point is on the
    // apex's side when its corner is and the ray leaves the apex away from
    // the plane (or along it); else where it lies decides. A corner on the
    // other side keeps the triangle at once: the point may be within rounding
    // of it, and keeping is safe.
    if (converging) {
      const Sign apex_side = orient3d(t.v[0], t.v[1], t.v[2], o);
      bool apart = apex_side != Sign::Zero;
      for (std::size_t i = 0; i < n && apart; ++i) {
        const Vec3& c = section.v[i];
        if (orient3d(t.v[0], t.v[1], t.v[2], c) != apex_side) apart = false;
        else if (const Sign away = compare_heights(t.v[0], t.v[1], t.v[2], o, c); away != apex_side && away != Sign::Zero)
          apart = orient3d_at_crossing(t.v[0], t.v[1], t.v[2], near->a.p, near->b, near->c, o, c) == apex_side;
      }
      return apart;
    }
    return false;
  };
  std::vector<std::uint32_t> stack{0};
  while (!stack.empty()) {
    const std::uint32_t index = stack.back();
    stack.pop_back();
    const Node& node = nodes_[index];
    bool outside = beyond_reach(node.box.lo, node.box.hi);
    for (int k = 0; k < 3 && !outside; ++k)
      outside = (never_below[k] && node.box.hi[k] < o[k]) || (never_above[k] && node.box.lo[k] > o[k]);
    if (near_test && !outside) outside = near_test->highest_side(node.box) != Sign::Positive;
    for (std::size_t i = 0; i < n && !outside; ++i) outside = sides[i].highest_side(node.box) == Sign::Negative;
    if (outside) continue;
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i)
        if (!triangle_outside(triangles[order_[i]])) out.push_back(order_[i]);
    } else {
      stack.push_back(node.right);
      stack.push_back(node.first);
    }
  }
  std::sort(out.begin(), out.end());
}

}  // namespace frustra
