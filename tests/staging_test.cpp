// Staging (staging.h): the light, camera and floor a scene lacks, added by the
// documented rules, each against what it must give: the default light's
// radiance on a white surface, the light units of requested lights, a camera
// that frames the model, a floor that catches the model's exact shadow.
#include "frustra/camera.h"
#include "frustra/errors.h"
#include "frustra/film.h"
#include "frustra/renderer.h"
#include "frustra/staging.h"
#include "frustra/tracer.h"
#include "support/scene_builder.h"

#include <gtest/gtest.h>

#include <cmath>

namespace frustra {
namespace {

using testing::add_material;
using testing::add_quad;

// A square of side 2 h centred on c, its front facing unit n.
void add_square(Scene& s, const Vec3& c, const Vec3& n, double h, int material) {
  Vec3 u, v;
  orthonormal_frame(n, u, v);
  if (glm::dot(glm::cross(u, v), n) < 0.0) std::swap(u, v);
  add_quad(s, c - u * h - v * h, c + u * h - v * h, c + u * h + v * h, c - u * h + v * h, material);
}

// The axis-aligned box [lo, hi], its faces wound outwards.
void add_box(Scene& s, const Vec3& lo, const Vec3& hi, int material) {
  const Vec3 inside = (lo + hi) * 0.5;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      Vec3 q[4];
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      for (int k = 0; k < 4; ++k) {
        q[k][axis] = side ? hi[axis] : lo[axis];
        q[k][a] = (k == 1 || k == 2) ? hi[a] : lo[a];
        q[k][b] = (k >= 2) ? hi[b] : lo[b];
      }
      testing::add_outward(s, q[0], q[1], q[2], inside, material);
      testing::add_outward(s, q[0], q[2], q[3], inside, material);
    }
}

bool any_note(const Staging& st, const std::string& text) {
  for (const std::string& n : st.notes)
    if (n.find(text) != std::string::npos) return true;
  return false;
}

LightTransport trace(const Scene& s) {
  TraceOptions t;
  t.bands = Bands::rgb();
  return trace_lights(s, t);
}

double relative_imbalance(const LightTransport& t) {
  const LedgerEntry e = t.ledger.total();
  return std::abs(sum(e.emitted) - sum(e.deposited) - sum(e.escaped) - sum(e.absorbed) - sum(e.culled) -
                  sum(e.truncated)) /
         sum(e.emitted);
}

TEST(Staging, ASceneWithoutLightGetsASunGivingAWhiteSurfaceRadianceOne) {
  Scene s;
  const int white = add_material(s, Spectrum(1.0));
  add_square(s, Vec3(0.0), kDefaultSunTowards, 1.0, white);
  const Staging st = stage_scene(s, {});
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_TRUE(st.default_light_added);
  EXPECT_TRUE(any_note(st, "no light: added 'default sun'"));
  EXPECT_EQ(s.lights[0].kind, LightKind::Directional);
  EXPECT_NEAR(glm::length(s.lights[0].direction + kDefaultSunTowards), 0.0, 1e-15);
  ASSERT_TRUE(st.camera_added);
  ASSERT_TRUE(s.finalised());

  const LightTransport t = trace(s);
  EXPECT_LT(relative_imbalance(t), 1e-12);
  const FootprintIndex index(t.footprints, s.triangles);
  const Spectrum e = index.irradiance(s, 0, Vec3(0.1, -0.05, 0.02) - kDefaultSunTowards * glm::dot(
                                                Vec3(0.1, -0.05, 0.02), kDefaultSunTowards), true);
  EXPECT_NEAR(e.x, kPi, 1e-12);
  // The camera sees it: radiance E / pi at the image's centre, aimed at the model's centre.
  RenderOptions r;
  r.width = 33;
  r.bands = Bands::rgb();
  const Film film = render_camera(s, index, r);
  const Spectrum centre = film.at(film.width / 2, film.height / 2);
  EXPECT_NEAR(centre.y, 1.0, 1e-9);
}

TEST(Staging, RequestedLightsReadTheLightUnitsAndJoinTheFilesOwn) {
  Scene s;
  const int white = add_material(s, Spectrum(1.0));
  add_square(s, Vec3(0.0), Vec3(0, 1, 0), 1.0, white);
  testing::add_point_light(s, Vec3(0, 5, 0), Spectrum(2.0));
  StagingOptions o;
  o.suns.push_back({Vec3(0, 2, 0), 683.0});
  o.points.push_back({Vec3(0, 3, 0), 683.0});
  o.points.push_back({Vec3(0, 3, 0), std::nullopt});
  Staging st = stage_scene(s, o);
  ASSERT_EQ(s.lights.size(), 4u);
  EXPECT_FALSE(st.default_light_added);
  EXPECT_EQ(s.lights[0].name, "light0");  // the file's light stays, first
  EXPECT_EQ(s.lights[1].name, "sun 1");
  EXPECT_EQ(s.lights[1].direction, Vec3(0, -1, 0));
  EXPECT_DOUBLE_EQ(s.lights[1].intensity.x, 1.0);  // 683 lux = 1 W/m^2
  EXPECT_DOUBLE_EQ(s.lights[2].intensity.x, 1.0);  // 683 cd = 1 W/sr
  // Without an intensity: irradiance pi at the model's centre, 3 m below.
  EXPECT_DOUBLE_EQ(s.lights[3].intensity.x, kPi * 9.0);
  s.lights.erase(s.lights.begin(), s.lights.begin() + 3);
  s.finalise();
  const LightTransport t = trace(s);
  const FootprintIndex index(t.footprints, s.triangles);
  EXPECT_NEAR(index.irradiance(s, 0, Vec3(0.0), true).x, kPi, 1e-12);

  Scene r;
  add_square(r, Vec3(0.0), Vec3(0, 1, 0), 1.0, add_material(r, Spectrum(1.0)));
  o.light_units = LightUnits::Radiometric;
  o.points.clear();
  stage_scene(r, o);
  EXPECT_DOUBLE_EQ(r.lights[0].intensity.x, 683.0);
}

// Every vertex of the model is in view, its centre at the image's centre,
// and its bounding sphere fills most of the view's height.
void expect_framed(Scene s, const std::string& what) {
  const Bounds3 b = model_bounds(s);
  const Staging st = stage_scene(s, {});
  ASSERT_TRUE(st.camera_added) << what;
  const Camera& c = s.camera();
  const int w = 400, h = image_height(c, w);
  const ImagePlane plane(c, w, h);
  const glm::dvec2 centre = plane.point(b.centre());
  EXPECT_NEAR(centre.x, 0.5 * w, 1e-6 * w) << what;
  EXPECT_NEAR(centre.y, 0.5 * h, 1e-6 * h) << what;
  for (const Triangle& t : s.triangles)
    for (const Vec3& v : t.v) {
      const glm::dvec2 p = plane.point(v);
      EXPECT_TRUE(p.x > 0.0 && p.x < w && p.y > 0.0 && p.y < h) << what << ": " << p.x << ", " << p.y;
    }
  // The bounding sphere's angular radius is asin(sin(yfov / 2) / 1.1).
  const double radius = 0.5 * glm::length(b.hi - b.lo);
  EXPECT_NEAR(std::asin(radius / glm::length(c.position - b.centre())), std::asin(std::sin(0.5 * c.yfov) / 1.1),
              1e-12)
      << what;
  EXPECT_NEAR(glm::dot(glm::normalize(c.position - b.centre()), kDefaultViewTowards), 1.0, 1e-12) << what;
}

TEST(Staging, TheStagedCameraFramesTheModel) {
  struct Shape {
    const char* what;
    Vec3 lo, hi;
  } shapes[] = {{"unit box", {-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}},
                {"tall pole off the origin", {99.95, -5.0, 19.95}, {100.05, -2.0, 20.05}},
                {"flat slab", {-5.0, 0.0, -5.0}, {5.0, 0.01, 5.0}},
                {"long rod along the view", {-0.05, -0.05, -4.0}, {0.05, 0.05, 4.0}},
                {"kilometres", {-2000.0, 0.0, -1500.0}, {1000.0, 3000.0, 2500.0}},
                {"millimetres", {0.001, 0.002, -0.003}, {0.004, 0.006, 0.001}}};
  for (const Shape& sh : shapes) {
    Scene s;
    add_box(s, sh.lo, sh.hi, add_material(s, Spectrum(0.5)));
    expect_framed(s, sh.what);
  }
}

TEST(Staging, LookFromAndLookAtPlaceTheCameraFirst) {
  Scene s;
  add_box(s, Vec3(-1.0), Vec3(1.0), add_material(s, Spectrum(0.5)));
  testing::add_camera(s, Vec3(0, 0, 10), Vec3(0.0), 0.5, 1.5);
  StagingOptions o;
  o.look_from = Vec3(3, 4, 5);
  o.look_at = Vec3(0.5, 0, 0);
  o.yfov = 0.7;
  Staging st = stage_scene(s, o);
  ASSERT_EQ(s.cameras.size(), 2u);
  const Camera& c = s.camera();
  EXPECT_EQ(c.name, "staged camera");
  EXPECT_EQ(c.position, Vec3(3, 4, 5));
  EXPECT_NEAR(glm::length(c.forward - glm::normalize(Vec3(0.5, 0, 0) - Vec3(3, 4, 5))), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(c.yfov, 0.7);
  EXPECT_NEAR(glm::dot(c.right, c.up), 0.0, 1e-15);
  EXPECT_GT(c.up.y, 0.0);
  EXPECT_EQ(s.camera("camera0").position, Vec3(0, 0, 10));  // the file's camera is kept

  // Looking straight down: +Z is the up of the image plane's frame.
  Scene d;
  add_box(d, Vec3(-1.0), Vec3(1.0), add_material(d, Spectrum(0.5)));
  StagingOptions down;
  down.look_from = Vec3(0, 10, 0);
  stage_scene(d, down);
  const Camera& top = d.camera();
  EXPECT_EQ(top.forward, Vec3(0, -1, 0));
  EXPECT_NEAR(std::abs(glm::dot(top.right, top.up)), 0.0, 1e-15);
  EXPECT_NEAR(glm::length(glm::cross(top.right, top.up) + top.forward), 0.0, 1e-15);

  // Only a look-at point: the default direction, framing the model from there.
  Scene a;
  add_box(a, Vec3(-1.0), Vec3(1.0), add_material(a, Spectrum(0.5)));
  StagingOptions at;
  at.look_at = Vec3(1, 0, 0);
  stage_scene(a, at);
  EXPECT_NEAR(glm::dot(glm::normalize(a.camera().position - Vec3(1, 0, 0)), kDefaultViewTowards), 1.0, 1e-12);
}

// A box resting on the staged floor (its bottom face on the floor's plane,
// facing the other way) under the default sun: every watt lands, on the
// floor or the box; the floor is lit at E cos(theta) outside the shadow and
// not at all inside it.
TEST(Staging, TheFloorCatchesTheModelsShadow) {
  Scene s;
  add_box(s, Vec3(-0.5, 1.3, -0.5), Vec3(0.5, 2.3, 0.5), add_material(s, Spectrum(0.5)));
  const std::size_t box_triangles = s.triangles.size();
  StagingOptions o;
  o.floor = true;
  const Staging st = stage_scene(s, o);
  EXPECT_TRUE(any_note(st, "added a floor"));
  ASSERT_EQ(s.triangles.size(), box_triangles + 2);
  const double radius = 0.5 * std::sqrt(3.0);
  double area = 0.0;
  for (std::size_t i = box_triangles; i < s.triangles.size(); ++i) {
    const Triangle& f = s.triangles[i];
    EXPECT_GT(f.normal().y, 0.0);
    for (const Vec3& v : f.v) EXPECT_EQ(v.y, 1.3);
    area += 0.5 * glm::length(f.normal());
  }
  EXPECT_NEAR(area, std::pow(2.0 * kFloorHalfSize * radius, 2), 1e-9);
  EXPECT_DOUBLE_EQ(s.materials[s.triangles.back().material].base_color.x, kFloorAlbedo);

  const LightTransport t = trace(s);
  EXPECT_LT(relative_imbalance(t), 1e-12);
  // The floor's cross-section to the sun: all the light lands.
  const LedgerEntry e = t.ledger.total();
  EXPECT_NEAR(e.deposited.x, kPi * area * kDefaultSunTowards.y, 1e-9 * e.deposited.x);
  const FootprintIndex index(t.footprints, s.triangles);
  auto floor_irradiance = [&](const Vec3& x) {
    for (std::size_t i = box_triangles; i < s.triangles.size(); ++i) {
      const Triangle& f = s.triangles[i];
      const Vec3 b = f.barycentric(x);
      if (b.x >= 0.0 && b.y >= 0.0 && b.z >= 0.0) return index.irradiance(s, int(i), x, true).x;
    }
    ADD_FAILURE() << "not on the floor";
    return -1.0;
  };
  // Under the box, and where the sun's line through a point inside it meets
  // the floor beyond its base: in the shadow.
  EXPECT_EQ(floor_irradiance(Vec3(-0.1, 1.3, 0.2)), 0.0);
  const Vec3 inside(-0.3, 2.0, -0.3);
  const Vec3 shadow = inside - kDefaultSunTowards * (0.7 / kDefaultSunTowards.y);
  ASSERT_LT(shadow.x, -0.5);
  EXPECT_EQ(floor_irradiance(shadow), 0.0);
  // Beside the box, on the sun's side, and far behind it: lit.
  EXPECT_NEAR(floor_irradiance(Vec3(1.0, 1.3, 1.0)), kPi * kDefaultSunTowards.y, 1e-12);
  EXPECT_NEAR(floor_irradiance(Vec3(-3.0, 1.3, -3.0)), kPi * kDefaultSunTowards.y, 1e-12);
}

TEST(Staging, ASceneWithoutTrianglesIsStagedAroundTheOrigin) {
  Scene s;
  StagingOptions o;
  o.floor = true;
  const Staging st = stage_scene(s, o);
  EXPECT_TRUE(any_note(st, "no triangles"));
  ASSERT_EQ(s.triangles.size(), 2u);
  ASSERT_EQ(s.cameras.size(), 1u);
  const LightTransport t = trace(s);
  EXPECT_LT(relative_imbalance(t), 1e-12);
  EXPECT_GT(sum(t.ledger.total().deposited), 0.0);
}

TEST(Staging, RequestsThatCannotBeMetAreErrors) {
  auto fails = [](StagingOptions o, const std::string& text) {
    Scene s;
    add_box(s, Vec3(-1.0), Vec3(1.0), add_material(s, Spectrum(0.5)));
    try {
      stage_scene(s, o);
      ADD_FAILURE() << "staged: " << text;
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  StagingOptions o;
  o.suns.push_back({Vec3(0.0), std::nullopt});
  fails(o, "sun 1: the direction towards the sun must be finite and not zero");
  o.suns = {{Vec3(0, 1, 0), -1.0}};
  fails(o, "sun 1: the illuminance must be a finite number >= 0");
  o.suns.clear();
  o.points.push_back({Vec3(std::nan(""), 0, 0), std::nullopt});
  fails(o, "point 1: its position must be finite");
  o.points.clear();
  o.look_from = o.look_at = Vec3(1, 2, 3);
  fails(o, "is the look-at point");
  o.look_at.reset();
  o.yfov = kPi;
  fails(o, "field of view");
}

}  // namespace
}  // namespace frustra
