// Bounding volume hierarchy over the scene's triangles, built once. It answers
// the two queries of the two passes: the triangles a beam's cone may touch (light
// pass) and the first triangle a camera ray hits (camera pass).
#pragma once

#include "frustra/export.h"

#include "frustra/math.h"
#include "frustra/polygon.h"
#include "frustra/triangle.h"

#include <cstdint>
#include <span>
#include <vector>

namespace frustra {

struct FRUSTRA_API Ray {
  Vec3 origin;
  Vec3 dir;
};

struct FRUSTRA_API RayHit {
  int triangle = -1;
  double t = 0.0;
  bool front = true;  // the ray met the triangle's front side
  explicit operator bool() const { return triangle >= 0; }
};

class FRUSTRA_API Bvh {
 public:
  void build(std::span<const Triangle> triangles);
  // Whether it was built over these triangles (as many as it indexes).
  bool built_for(std::span<const Triangle> triangles) const {
    return built_ && order_.size() == triangles.size();
  }
  Bounds3 bounds() const { return nodes_.empty() ? Bounds3{} : nodes_[0].box; }

  // Closest hit with t in (t_min, t_max). Watertight: a ray through an edge
  // shared by two triangles hits exactly one of them (Woop, Benthin and Wald,
  // "Watertight Ray/Triangle Intersection", JCGT 2013). `ignore` is a triangle
  // to skip (the one the ray leaves from).
  RayHit intersect(std::span<const Triangle> triangles, const Ray& ray, double t_min,
                   double t_max, int ignore = -1) const;

  // Indices of the triangles that may meet the cone from `apex` through
  // the convex polygon `section` (positively oriented, see polygon.h). A box or
  // a triangle is left out only when it is exactly known to miss the cone:
  // wholly outside one side plane (exact side tests: PlaneTest), or beyond an
  // axis-aligned plane the cone never crosses (compared on stored coordinates).
  // Conservative: no triangle that touches the cone is missed.
  // With `near`, boxes and triangles wholly on its non-positive side are left
  // out too (the beam cannot reach them). A `converging` cone (with a near
  // plane) ends at its apex: triangles whose plane has the apex and the
  // section on one side are left out too (a floor below a focus, say),
  // decided exactly (compare_heights, orient3d_at_crossing).
  void query_cone(std::span<const Triangle> triangles, const Apex& apex, const ConvexPolygon& section,
                  const PointPlane* near, bool converging, std::vector<int>& out) const;

 private:
  struct Node {
    Bounds3 box;
    std::uint32_t first = 0;  // leaf: first index into order_; inner: left child
    std::uint32_t count = 0;  // leaf: triangle count; inner: 0
    std::uint32_t right = 0;  // inner: right child
    std::uint32_t axis = 0;   // inner: the split axis (left holds the lower centroids)
  };
  std::vector<Node> nodes_;
  std::vector<int> order_;
  std::uint32_t depth_ = 0;  // of the deepest leaf (the root: 0)
  bool built_ = false;
};

}  // namespace frustra
