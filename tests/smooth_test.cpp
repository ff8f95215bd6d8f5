// Smooth surfaces (vertex normals): what the loader reads, and what the camera
// makes of them (diffuse shading by the shading normal's cosine, mirrors and
// glass about the shading normal, the wrong-side rule). Flat stays flat.
#include "frustra/gltf_loader.h"
#include "frustra/renderer.h"
#include "frustra/tracer.h"
#include "support/scene_builder.h"
#include "surface_optics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace frustra {
namespace {

using testing::add_camera;
using testing::add_directional_light;
using testing::add_material;
using testing::add_point_light;
using testing::add_quad;
using testing::data_dir;

bool any_warning(const Scene& s, const std::string& text) {
  return std::any_of(s.warnings.begin(), s.warnings.end(),
                     [&](const std::string& w) { return w.find(text) != std::string::npos; });
}

// data/loader/smooth.gltf: a quad whose vertex normals lean outwards,
// (x, 4, z) normalised at corner (x, 0, z), instanced stretched by 2 along x
// and mirrored in x; and a triangle whose normals are zero.
TEST(Smooth, LoaderReadsVertexNormalsInWorldSpace) {
  const Scene s = load_gltf(data_dir() + "/loader/smooth.gltf");
  ASSERT_EQ(s.triangles.size(), 5u);
  int smooth = 0;
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    const Triangle& tri = s.triangles[t];
    if (tri.mesh == 1) {
      EXPECT_EQ(tri.shading, -1);  // zero normals: flat
      continue;
    }
    ASSERT_GE(tri.shading, 0);
    ++smooth;
    const Vec3 face = glm::normalize(tri.normal());
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = tri.v[k];
      const Vec3 n = s.vertex_normals[std::size_t(tri.shading)][k];
      // The local normal (x, 4, z) at local (x, 0, z), by the inverse transpose:
      // stretched by 2 along x, x / 2; mirrored, -x.
      const bool mirrored = p.z > 2.5;
      const Vec3 local = mirrored ? Vec3(-p.x, 4.0, p.z - 5.0) : Vec3(p.x / 2.0, 4.0, p.z);
      const Vec3 want = mirrored ? glm::normalize(Vec3(-local.x, 4.0, local.z))
                                 : glm::normalize(Vec3(local.x / 2.0, 4.0, local.z));
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(n[c], want[c], 1e-6) << t << " vertex " << k;
      EXPECT_GT(glm::dot(n, face), 0.9);  // on the side of the triangle's front
      // At a vertex the shading normal is the vertex's.
      const Vec3 at_vertex = s.shading_normal(int(t), p);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(at_vertex[c], n[c], 1e-12);
    }
    // Inside, the renormalised barycentric mean.
    const Vec3 centre = (tri.v[0] + tri.v[1] + tri.v[2]) / 3.0;
    const std::array<Vec3, 3>& n = s.vertex_normals[std::size_t(tri.shading)];
    const Vec3 mean = glm::normalize(n[0] + n[1] + n[2]);
    const Vec3 got = s.shading_normal(int(t), centre);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], mean[c], 1e-12);
  }
  EXPECT_EQ(smooth, 4);
  EXPECT_TRUE(any_warning(s, "meshes[1].primitives[0].NORMAL: vertex normals that are zero"));
  EXPECT_FALSE(any_warning(s, "meshes[0]"));  // smooth normals are honoured: nothing to warn of
}

// Normals equal to the faces' (a flat-shaded export) leave the triangles flat:
// today's path, today's bits.
TEST(Smooth, FlatNormalsTakeTheFlatPath) {
  const Scene s = load_gltf(data_dir() + "/loader/blender_like.gltf");
  ASSERT_FALSE(s.triangles.empty());
  for (const Triangle& t : s.triangles) EXPECT_EQ(t.shading, -1);
  EXPECT_TRUE(s.vertex_normals.empty());
  EXPECT_FALSE(any_warning(s, "vertex normals"));
}

// Every triangle of `s` smooth with one shading normal n.
void lean_all(Scene& s, const Vec3& n, int from = 0) {
  for (std::size_t t = std::size_t(from); t < s.triangles.size(); ++t) {
    s.triangles[t].shading = int(s.vertex_normals.size());
    s.vertex_normals.push_back({n, n, n});
  }
}

// A floor whose shading normals all lean by alpha, under sunlight straight
// down: the camera sees albedo / pi * E0 cos(alpha), exactly and by samples;
// the ledger books the flux the geometry receives, E0 times its area.
TEST(Smooth, DiffuseShadingTakesTheShadingNormalsCosine) {
  Scene s;
  const int white = add_material(s, Spectrum(0.5));
  add_quad(s, {-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}, white);
  const double alpha = 0.3, e0 = 2.0;
  lean_all(s, {std::sin(alpha), std::cos(alpha), 0.0});
  add_directional_light(s, {0, -1, 0}, Spectrum(e0));
  add_camera(s, {0.0, 3.0, 0.0001}, {0, 0, 0}, 0.01, 1.0);
  s.finalise();
  const LightTransport t = trace_lights(s);
  EXPECT_NEAR(sum(t.ledger.total().deposited), 3.0 * e0 * 4.0, 1e-12 * 3.0 * e0 * 4.0);
  const FootprintIndex index(t.footprints, s.triangles);
  const double want = 0.5 / kPi * e0 * std::cos(alpha);
  for (const bool exact : {true, false}) {
    RenderOptions o;
    o.width = 4;
    o.spp = 1;
    o.exact_direct_view = exact;
    const Film film = render_camera(s, index, o);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(film.at(1, 1)[c], want, 1e-9 * want) << (exact ? "exact" : "sampled");
  }
}

// What the camera of `s` sees at the centre of a 4x4 image, one sample a
// pixel, once its light is traced.
Spectrum seen_at_centre(Scene& s) {
  s.finalise();
  const LightTransport t = trace_lights(s);
  const FootprintIndex index(t.footprints, s.triangles);
  RenderOptions o;
  o.width = 4;
  o.spp = 1;
  o.edge_spp = 1;
  return render_camera(s, index, o).at(1, 1);
}

// A mirror floor (reflectance 0.9) seen straight down, its shading normals
// leaning by beta about z: the camera's ray reflects about the shading normal,
// to (sin 2 beta, cos 2 beta), and sees the glowing panel there (emission 1),
// not the one straight above (emission 0.5). Leaning past 45 degrees, the
// reflection would leave through the mirror: the wrong-side rule reflects it
// about the geometric normal, straight up, onto the other panel.
TEST(Smooth, MirrorReflectsAboutTheShadingNormalOrByTheWrongSideRule) {
  for (const double beta : {0.2, 0.87}) {
    Scene s;
    const int mirror = add_material(s, Spectrum(0.9), MaterialKind::Mirror);
    add_quad(s, {-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}, mirror);
    lean_all(s, {std::sin(beta), std::cos(beta), 0.0});
    const int panel = add_material(s, Spectrum(0.0), MaterialKind::Diffuse, true);
    s.materials[panel].emission = Spectrum(1.0);
    const int above = add_material(s, Spectrum(0.0), MaterialKind::Diffuse, true);
    s.materials[above].emission = Spectrum(0.5);
    add_quad(s, {0.3, 2, -1}, {5, 2, -1}, {5, 2, 1}, {0.3, 2, 1}, panel);       // where the lean sends it
    add_quad(s, {-0.1, 2, -1}, {0.1, 2, -1}, {0.1, 2, 1}, {-0.1, 2, 1}, above);  // straight above
    add_point_light(s, {0, -5, 0}, Spectrum(1.0));  // lights nothing the camera sees
    add_camera(s, {0.0, 1.5, 0.0001}, {0, 0, 0}, 0.01, 1.0);
    const Spectrum seen = seen_at_centre(s);
    const double want = beta < kPi / 4.0 ? 0.9 * 1.0 : 0.9 * 0.5;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(seen[c], want, 1e-12) << "beta " << beta;
  }
}

// A glass slab (ior 1.5, 1 m thick) whose top's shading normals lean by
// gamma, seen straight down over a far floor of glowing strips: the camera's
// ray refracts into it about the shading normal and out of its flat bottom,
// and lands where Snell's law at those normals sends it, weighted by both
// Fresnel transmissions. Leaning by 60 degrees, the reflection about the
// shading normal would leave through the glass: by the wrong-side rule the
// interface is the geometric one, and the ray goes straight through (with
// its inner reflections, (1 - R)^2 (1 + R^2) to the camera's weight cut-off).
TEST(Smooth, GlassRefractsAboutTheShadingNormalOrByTheWrongSideRule) {
  for (const double gamma : {0.2, 1.05}) {
    Scene s;
    const int glass = add_material(s, Spectrum(1.0), MaterialKind::Glass);
    s.materials[glass].thin_walled = false;
    s.materials[glass].ior = 1.5;
    add_quad(s, {-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}, glass);      // top, up
    add_quad(s, {-1, -1, -1}, {1, -1, -1}, {1, -1, 1}, {-1, -1, 1}, glass);  // bottom, down
    add_quad(s, {-1, -1, -1}, {-1, 0, -1}, {1, 0, -1}, {1, -1, -1}, glass);  // sides, out
    add_quad(s, {-1, -1, 1}, {1, -1, 1}, {1, 0, 1}, {-1, 0, 1}, glass);
    add_quad(s, {-1, -1, -1}, {-1, -1, 1}, {-1, 0, 1}, {-1, 0, -1}, glass);
    add_quad(s, {1, -1, -1}, {1, 0, -1}, {1, 0, 1}, {1, -1, 1}, glass);
    const Vec3 lean{std::sin(gamma), std::cos(gamma), 0.0};
    for (int t = 0; t < 2; ++t) {
      s.triangles[std::size_t(t)].shading = int(s.vertex_normals.size());
      s.vertex_normals.push_back({lean, lean, lean});
    }
    // Where the smooth path lands on the floor at y = -3, by Snell's law.
    const Vec3 down{0, -1, 0};
    const Vec3 t1 = *refract(down, lean, 1.0, 1.5);
    const Vec3 p1 = t1 * (1.0 / -t1.y);
    const Vec3 t2 = *refract(t1, {0, 1, 0}, 1.5, 1.0);
    const double x2 = p1.x + t2.x * (2.0 / -t2.y);
    const int strip = add_material(s, Spectrum(0.0), MaterialKind::Diffuse, true);
    s.materials[strip].emission = Spectrum(1.0);
    const int below = add_material(s, Spectrum(0.0), MaterialKind::Diffuse, true);
    s.materials[below].emission = Spectrum(0.5);
    add_quad(s, {x2 - 0.03, -3, -1}, {x2 + 0.03, -3, -1}, {x2 + 0.03, -3, 1}, {x2 - 0.03, -3, 1}, strip);
    add_quad(s, {-0.03, -3, -1}, {0.03, -3, -1}, {0.03, -3, 1}, {-0.03, -3, 1}, below);
    add_point_light(s, {0, -10, 0}, Spectrum(1.0));  // lights nothing the camera sees
    add_camera(s, {0.0, 2.0, 0.0001}, {0, 0, 0}, 0.001, 1.0);
    const Spectrum seen = seen_at_centre(s);
    double want;
    if (gamma < 0.5) {
      ASSERT_LT(x2, -0.1);  // far from the straight path's strip
      want = (1.0 - fresnel_dielectric(std::cos(gamma), 1.0, 1.5)) * (1.0 - fresnel_dielectric(-t1.y, 1.5, 1.0));
    } else {
      const double r = fresnel_dielectric(1.0, 1.0, 1.5);
      want = 0.5 * (1.0 - r) * (1.0 - r) * (1.0 + r * r);
    }
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(seen[c], want, 1e-5 * want) << "gamma " << gamma;
  }
}

}  // namespace
}  // namespace frustra
