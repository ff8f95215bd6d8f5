// Cameras as glTF defines them: the orthographic camera's parallel view
// (data/loader/orthographic.gltf: a 2 x 1 white quad at y = 0 and a 0.6 x 0.5
// grey one 3 m below, seen from above over [-2, 2] x [-1, 1]), integrated
// exactly: each quad covers its own area of the image at any depth.
#include "frustra/camera.h"
#include "frustra/film.h"
#include "frustra/gltf_loader.h"
#include "frustra/renderer.h"
#include "frustra/staging.h"
#include "frustra/tracer.h"
#include "support/scene_builder.h"

#include <gtest/gtest.h>

namespace frustra {
namespace {

using testing::data_dir;

TEST(Cameras, OrthographicViewIsParallelAndExact) {
  Scene s = load_gltf(data_dir() + "/loader/orthographic.gltf");
  ASSERT_EQ(s.cameras.size(), 1u);
  const Camera& c = s.camera("plan view");
  EXPECT_TRUE(c.orthographic);
  EXPECT_DOUBLE_EQ(c.aspect, 2.0);
  StagingOptions sun;
  sun.suns.push_back({Vec3(0, 1, 0), std::nullopt});
  const Staging st = stage_scene(s, sun);
  EXPECT_FALSE(st.camera_added);  // the file's orthographic camera is used

  // Rays: parallel, from the camera's plane.
  const ImagePlane plane(c, 64, 32);
  const Ray r0 = plane.ray(0.0, 0.0), r1 = plane.ray(64.0, 32.0);
  EXPECT_EQ(r0.dir, r1.dir);
  EXPECT_NEAR(glm::length(r0.origin - Vec3(-2, 5, -1)), 0.0, 1e-12);
  EXPECT_NEAR(glm::length(r1.origin - Vec3(2, 5, 1)), 0.0, 1e-12);
  const glm::dvec2 p = plane.point(Vec3(1.8, -3.0, 0.25));
  EXPECT_NEAR(p.x, 60.8, 1e-12);
  EXPECT_NEAR(p.y, 20.0, 1e-12);

  TraceOptions t;
  t.bands = Bands::rgb();
  const LightTransport transport = trace_lights(s, t);
  const FootprintIndex index(transport.footprints, s.triangles);
  for (bool exact : {true, false}) {
    RenderOptions r;
    r.width = 64;
    r.bands = Bands::rgb();
    r.exact_direct_view = exact;
    r.spp = 64;
    const Film film = render_camera(s, index, r);
    ASSERT_EQ(film.height, 32);
    // The white quad fills pixels [16, 48) x [8, 24) at radiance 1; the grey
    // one covers 9.6 x 8 pixels at 0.5: 512 + 38.4 in all.
    EXPECT_NEAR(film.at(20, 10).x, 1.0, 1e-12);
    EXPECT_NEAR(film.at(55, 15).x, 0.5, 1e-12);
    EXPECT_EQ(film.at(2, 2).x, 0.0);
    double total = 0.0;
    for (const Spectrum& px : film.pixels) total += px.x;
    // The grey quad's width as the file's float32 stores it, 16 pixels a metre.
    const double grey = 16.0 * (float(1.8) - float(1.2)) * 8.0;
    // Sampled (8 x 8 a pixel), the grey quad's partial columns come to 1/8 of a pixel.
    EXPECT_NEAR(total, 512.0 + 0.5 * grey, exact ? 1e-9 : 0.5 * 8 * (2.0 / 8.0)) << exact;
  }
}

}  // namespace
}  // namespace frustra
