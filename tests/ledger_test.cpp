#include "frustra/gltf_loader.h"
#include "frustra/tracer.h"
#include "scene_generator.h"
#include "support/scene_builder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

namespace frustra {
namespace {

// Issue 3, test 5: every scene the project ships (all of data/ but the
// deliberately broken files), traced as frustra-render traces it by default
// but for a beam budget (which books what it cuts as truncated), balances:
// emitted = deposited + escaped + absorbed + culled + truncated.
constexpr std::uint64_t kLargeTreeBudget = 300000;

TEST(Ledger, BalancesOnEveryShippedScene) {
  int scenes = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(testing::data_dir())) {
    const auto ext = entry.path().extension();
    if ((ext != ".gltf" && ext != ".glb") || entry.path().parent_path().filename() == "bad") continue;
    const Scene s = load_gltf(entry.path().string());
    TraceOptions options;
    options.bands = default_bands(s);
    // The candle holder's smooth thick glass grows a tree of millions of
    // beams: a budget bounds it, booking the rest as truncated.
    options.max_beams = kLargeTreeBudget;
    const LightTransport t = trace_lights(s, options);
    for (const LedgerEntry& e : t.ledger.lights) {
      EXPECT_LE(e.rel_imbalance(), 1e-12) << entry.path() << " " << e.light;
      EXPECT_GT(sum(e.emitted), 0.0) << entry.path() << " " << e.light;
    }
    EXPECT_LE(t.ledger.total().rel_imbalance(), 1e-12) << entry.path();
    ++scenes;
  }
  EXPECT_GE(scenes, 12);  // data/refs, data/loader and data/scenes
}

// A polygon cut for accuracy (a glass piece for its refraction, a smooth
// mirror's reflection, a piece in a medium) hands each part its share of the
// polygon's flux. On a sliver (a generated scene of smooth glass, whose true
// rays fold a fragment to 1e-33 sr and give it a density of 1e15) each part's
// measure is rounding: measured one by one, its four quarters carried 6.9e-9 W
// where the sliver carried 6.6e-24, and the ledger was off by 9.1e-11.
TEST(Ledger, SliversCutForAccuracyHandOnTheirFlux) {
  SeededChoices choices(49);
  const Scene s = load_gltf_from_memory(generate_degenerate_gltf(DegenerateKind::Smooth, choices), "smooth 49", ".",
                                        {LightUnits::Radiometric});
  TraceOptions options;
  options.threads = 1;
  const LightTransport t = trace_lights(s, options);
  EXPECT_LE(t.ledger.total().rel_imbalance(), 1e-12);
}

TEST(Ledger, JsonHasTotalAndPerLightEntries) {
  Ledger l;
  LedgerEntry a;
  a.light = "a";
  a.emitted = Spectrum(1.0, 2.0, 3.0);
  a.deposited = Spectrum(0.5, 1.0, 1.5);
  a.escaped = Spectrum(0.5, 1.0, 1.0);
  l.lights = {a, a};
  const auto j = nlohmann::json::parse(l.to_json());
  EXPECT_DOUBLE_EQ(j["total"]["emitted"]["sum"].get<double>(), 12.0);
  EXPECT_DOUBLE_EQ(j["total"]["deposited"]["g"].get<double>(), 2.0);
  EXPECT_EQ(j["lights"].size(), 2u);
  EXPECT_NEAR(j["lights"][1]["rel_imbalance"].get<double>(), 0.5 / 6.0, 1e-15);
  for (const char* key : {"absorbed", "culled", "truncated"}) EXPECT_TRUE(j["total"].contains(key));
}

}  // namespace
}  // namespace frustra
