// Real assets as users bring them: small Khronos sample models (data/assets/,
// attribution in its README: no light, no camera, textures stripped), staged
// as frustra-render stages them (staging.h: the default sun, a camera framing
// the model, and a floor at its lowest point), and the variants a user's
// scene makes of them: without the floor, in millimetres and in kilometres
// (scaled by 1e-3 and 1e3), and 1 km off the origin. Each is traced and
// rendered (in CI also under ASan and UBSan): the ledger balances, nothing is
// NaN, the image is lit; and since neither the sun's irradiance nor radiance
// depends on the scene's size or place, every variant but the floorless one
// lands the same fraction of the light and shows the same image as the
// staged asset.
#include "frustra/film.h"
#include "frustra/gltf_loader.h"
#include "frustra/renderer.h"
#include "frustra/staging.h"
#include "frustra/tracer.h"
#include "support/scene_builder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

namespace frustra {
namespace {

using testing::data_dir;

// The candle holder's thick glass runs to 430k beams (internal reflections
// fragment on every facet); a beam budget keeps its sanitizer run short and
// puts the budget's booking under test on real geometry. The budget is a
// share of the sun's flux, and the sun's beam covers the scene's box with a
// margin that grows with its distance from the origin and is at least 1 m:
// so the share that reaches the model, and what the budget cuts, differ from
// one variant to another, and its variants are not compared.
constexpr std::uint64_t kBeamBudget = 60000;
bool budgeted(const std::string& asset) { return asset == "GlassHurricaneCandleHolder"; }

enum class Variant { Staged, NoFloor, Millimetres, Kilometres, Moved };
const char* to_string(Variant v) {
  switch (v) {
    case Variant::Staged: return "staged";
    case Variant::NoFloor: return "no_floor";
    case Variant::Millimetres: return "in_millimetres";
    case Variant::Kilometres: return "in_kilometres";
    case Variant::Moved: return "moved_1km";
  }
  return "";
}

// Every vertex of the scene through `f`.
void transform(Scene& s, const std::function<Vec3(const Vec3&)>& f) {
  for (Triangle& t : s.triangles)
    for (Vec3& v : t.v) v = f(v);
}

Scene load_variant(const std::string& asset, Variant v) {
  Scene s = load_gltf(data_dir() + "/assets/" + asset + "/" + asset + ".gltf");
  switch (v) {
    case Variant::Staged:
    case Variant::NoFloor: break;
    case Variant::Millimetres: transform(s, [](const Vec3& p) { return p * 1e-3; }); break;
    case Variant::Kilometres: transform(s, [](const Vec3& p) { return p * 1e3; }); break;
    case Variant::Moved: transform(s, [](const Vec3& p) { return p + Vec3(734.2, -281.9, 596.3); }); break;
  }
  EXPECT_TRUE(s.lights.empty() && s.cameras.empty()) << asset << " comes with a light or a camera";
  StagingOptions staging;
  staging.floor = v != Variant::NoFloor;
  const Staging st = stage_scene(s, staging);
  EXPECT_TRUE(st.default_light_added && st.camera_added);
  return s;
}

struct Outcome {
  LightTransport transport;
  Film film;
};

Outcome render(const Scene& s, std::uint64_t max_beams) {
  TraceOptions trace;
  trace.max_beams = max_beams;
  Outcome o{trace_lights(s, trace), {}};
  const FootprintIndex index(o.transport.footprints, s.triangles);
  RenderOptions r;
  r.width = 48;
  r.spp = 4;
  r.edge_spp = 4;
  o.film = render_camera(s, index, r);
  return o;
}

double mean(const Film& f) {
  double m = 0.0;
  for (const Spectrum& p : f.pixels) m += sum(p);
  return m / double(f.pixels.size());
}

class RealAsset : public ::testing::TestWithParam<std::tuple<std::string, Variant>> {};

TEST_P(RealAsset, RendersLitBalancedAndTheSameAtAnyScaleOrPlace) {
  const auto& [asset, variant] = GetParam();
  const std::uint64_t max_beams = budgeted(asset) ? kBeamBudget : 0;
  const Outcome o = render(load_variant(asset, variant), max_beams);
  const LedgerEntry e = o.transport.ledger.total();
  EXPECT_LE(e.rel_imbalance(), 1e-12);
  for (const Spectrum& x : {e.emitted, e.deposited, e.escaped, e.absorbed, e.scattered, e.culled, e.truncated,
                            e.shading_gain})
    EXPECT_TRUE(finite(x));
  EXPECT_GT(sum(e.deposited), 0.1 * sum(e.emitted));
  if (budgeted(asset)) {
    EXPECT_GT(o.transport.stats.over_budget, 0u);
  }
  for (const Footprint& f : o.transport.footprints) ASSERT_TRUE(finite(f.intensity)) << f.beam;
  std::size_t lit = 0;
  for (const Spectrum& p : o.film.pixels) {
    ASSERT_TRUE(finite(p) && p.x >= 0.0 && p.y >= 0.0 && p.z >= 0.0);
    lit += sum(p) > 0.0;
  }
  // The floor fills most of the view; without it, the model some of it.
  EXPECT_GT(lit, o.film.pixels.size() / (variant == Variant::NoFloor ? 20 : 4)) << "pixels lit";
  if (variant == Variant::Staged || budgeted(asset)) return;

  const Outcome staged = render(load_variant(asset, Variant::Staged), 0);
  const double staged_deposit = sum(staged.transport.ledger.total().deposited);
  if (variant == Variant::NoFloor) {
    EXPECT_LT(sum(e.deposited), staged_deposit);  // what the floor caught now escapes
    return;
  }
  // The sun lands E cos(theta) per unit area whatever the size, so the
  // deposit scales with the area; radiance does not scale at all. Rounding
  // moves with the scale and the offset (1e-13 m at 1 km: 1e-11 of a 1 cm
  // detail), so a near-degenerate contact (the floor at the model's lowest
  // point) may tip the other way: equal to 1e-6.
  const double area = variant == Variant::Millimetres ? 1e-6 : variant == Variant::Kilometres ? 1e6 : 1.0;
  EXPECT_NEAR(sum(e.deposited) / area, staged_deposit, 1e-6 * staged_deposit);
  EXPECT_NEAR(mean(o.film), mean(staged.film), 1e-6 * mean(staged.film));
}

INSTANTIATE_TEST_SUITE_P(
    Khronos, RealAsset,
    ::testing::Combine(::testing::Values(std::string("Avocado"), std::string("GlassBrokenWindow"),
                                         std::string("GlassHurricaneCandleHolder"), std::string("WaterBottle"),
                                         std::string("WaterBottleTextured")),
                       ::testing::Values(Variant::Staged, Variant::NoFloor, Variant::Millimetres,
                                         Variant::Kilometres, Variant::Moved)),
    [](const auto& info) { return std::string(std::get<0>(info.param)) + "_" + to_string(std::get<1>(info.param)); });

// Blender exports (data/blender/, written by Blender's own glTF exporter
// through bpy: make_blender_files.py), as a user's files come: staged where
// they lack a light or a camera, traced (the thin glass Suzanne under the
// budget) and rendered: balanced, finite, lit.
class BlenderExport : public ::testing::TestWithParam<std::string> {};

TEST_P(BlenderExport, RendersAsExported) {
  Scene s = load_gltf(data_dir() + "/blender/" + GetParam());
  const bool own_light = !s.lights.empty();
  const Staging st = stage_scene(s, {});
  EXPECT_NE(st.default_light_added, own_light);
  const Outcome o = render(s, kBeamBudget);
  const LedgerEntry e = o.transport.ledger.total();
  EXPECT_LE(e.rel_imbalance(), 1e-12);
  EXPECT_GT(sum(e.deposited), 0.0);
  std::size_t lit = 0;
  for (const Spectrum& p : o.film.pixels) {
    ASSERT_TRUE(finite(p) && p.x >= 0.0 && p.y >= 0.0 && p.z >= 0.0);
    lit += sum(p) > 0.0;
  }
  EXPECT_GT(lit, o.film.pixels.size() / 20) << "pixels lit";
  if (GetParam() == "glass_monkey.glb") {
    // Blender's sun of 3 W/m^2 comes as 2049 lux; its glass without a
    // thickness is a thin sheet, tinted by Principled's default base colour.
    ASSERT_EQ(s.lights.size(), 1u);
    EXPECT_NEAR(s.lights[0].intensity.x, 3.0, 1e-12);
    EXPECT_EQ(s.materials[0].kind, MaterialKind::Glass);
    EXPECT_TRUE(s.materials[0].thin_walled);
    EXPECT_NEAR(s.camera().aspect, 16.0 / 9.0, 1e-12);
  }
  if (GetParam() == "painted_plane.gltf") {
    // Emission (1, 0.8, 0.2) x 2 over the albedo's share: every pixel on the
    // plane at least that, and at most that plus E cos / pi of a white one.
    const Spectrum emitted = Spectrum(1.0, 0.8, 0.2) * 2.0;
    std::size_t on_plane = 0;
    for (const Spectrum& p : o.film.pixels) {
      if (!(p.x > emitted.x)) continue;
      ++on_plane;
      for (int c = 0; c < 3; ++c) EXPECT_LE(p[c], emitted[c] + kDefaultSunTowards.y + 1e-9);
    }
    EXPECT_GT(on_plane, o.film.pixels.size() / 20);
  }
}

INSTANTIATE_TEST_SUITE_P(Blender, BlenderExport,
                         ::testing::Values(std::string("default_cube.glb"), std::string("glass_monkey.glb"),
                                           std::string("painted_plane.gltf")),
                         [](const auto& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '.', '_');
                           return name;
                         });

}  // namespace
}  // namespace frustra
