// The acceleration structure's queries on trees of any shape.
#include "frustra/bvh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace frustra {
namespace {

// Triangles spaced geometrically along x, each 17 times as far out as the
// last (1e-147 to 1e147), leave the binned SAH (16 bins over the centroids'
// range) only one triangle to split off a level: a tree as deep as it has
// triangles, deeper than a ray's fixed traversal stack, which once dropped
// the children of nodes beyond it and so missed the triangles there.
TEST(Bvh, RaysFindEveryTriangleOfAVeryDeepTree) {
  std::vector<Triangle> tris;
  for (int i = -120; i < 120; ++i) {
    const double x = std::pow(17.0, i), w = 0.01 * x;
    tris.push_back({{Vec3{x, -w, -1.0}, Vec3{x + w, -w, -1.0}, Vec3{x, w, -1.0}}, 0});
  }
  Bvh bvh;
  bvh.build(tris);
  for (int i = 0; i < int(tris.size()); ++i) {
    const Vec3 target = (tris[i].v[0] + tris[i].v[1] + tris[i].v[2]) / 3.0;
    const Ray down{{target.x, target.y, 1.0}, {0.0, 0.0, -1.0}};
    const RayHit hit = bvh.intersect(tris, down, 0.0, 1e300);
    ASSERT_TRUE(hit) << i;
    EXPECT_EQ(hit.triangle, i);
    EXPECT_NEAR(hit.t, 2.0, 1e-12);
  }
}

}  // namespace
}  // namespace frustra
