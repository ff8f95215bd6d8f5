// Shards: the parts of a sharded light pass add up to the whole pass, per
// pixel to 1e-12 (in memory, in double), and the apps' path (GNU parallel,
// frustra-render --shard, frustra-merge) to the float precision of OpenEXR.
#include "frustra/gltf_loader.h"
#include "frustra/image_io.h"
#include "frustra/renderer.h"
#include "frustra/tracer.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

namespace frustra {
namespace {

const std::string kScene = std::string(FRUSTRA_DATA_DIR) + "/scenes/shadows_room.gltf";

Film render(const Scene& scene, const LightTransport& t) {
  const FootprintIndex index(t.footprints, scene.triangles);
  RenderOptions options;
  options.width = 160;
  options.spp = 4;
  options.edge_spp = 1;  // which pixels are edges depends on all the light
  return render_camera(scene, index, options);
}

TEST(Shards, FourShardsAddUpToTheWhole) {
  const Scene scene = load_gltf(kScene);
  const LightTransport whole = trace_lights(scene);
  const Film full = render(scene, whole);
  Film total(full.width, full.height);
  LedgerEntry ledger;
  for (int k = 0; k < 4; ++k) {
    TraceOptions options;
    options.shard = k;
    options.shards = 4;
    const LightTransport part = trace_lights(scene, options);
    EXPECT_LT(part.ledger.total().rel_imbalance(), 1e-12);
    EXPECT_GT(part.stats.beams, 0u);
    ledger += part.ledger.total();
    const Film f = render(scene, part);
    for (std::size_t i = 0; i < total.pixels.size(); ++i) total.pixels[i] += f.pixels[i];
  }
  for (std::size_t i = 0; i < total.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) ASSERT_LE(std::abs(total.pixels[i][c] - full.pixels[i][c]), 1e-12 * std::abs(full.pixels[i][c])) << i;
  const LedgerEntry w = whole.ledger.total();
  EXPECT_NEAR(sum(ledger.emitted), sum(w.emitted), 1e-12 * sum(w.emitted));
  EXPECT_NEAR(sum(ledger.deposited), sum(w.deposited), 1e-12 * sum(w.deposited));
}

TEST(Shards, BadShardsAreErrors) {
  const Scene scene = load_gltf(kScene);
  TraceOptions options;
  options.shard = 4;
  options.shards = 4;
  EXPECT_THROW(trace_lights(scene, options), std::invalid_argument);
  options.shard = 0;
  options.shards = 0;
  EXPECT_THROW(trace_lights(scene, options), std::invalid_argument);
}

// The README's GNU parallel one-liner, then frustra-merge; the merged image
// equals a single render to the precision of EXR's 32-bit floats.
TEST(Shards, GnuParallelShardsMergeToTheWhole) {
  const std::string dir = ::testing::TempDir() + "frustra_shards_";
  const std::string render = FRUSTRA_RENDER_BIN, merge = FRUSTRA_MERGE_BIN;
  const std::string common = " -w 160 -s 4 -t 1 -q";
  ASSERT_EQ(std::system(("parallel " + render + " " + kScene + " -o " + dir + "{}.exr --ledger-json " + dir +
                         "{}.json --shard {}/4" + common + " ::: 0 1 2 3")
                            .c_str()),
            0);
  ASSERT_EQ(std::system((merge + " " + dir + "0.exr " + dir + "1.exr " + dir + "2.exr " + dir + "3.exr -o " + dir +
                         "merged.exr --ledgers " + dir + "0.json " + dir + "1.json " + dir + "2.json " + dir +
                         "3.json --ledger-json " + dir + "merged.json")
                            .c_str()),
            0);
  ASSERT_EQ(std::system((render + " " + kScene + " -o " + dir + "whole.exr --edge-spp 1" + common).c_str()), 0);
  const Film merged = read_exr(dir + "merged.exr"), whole = read_exr(dir + "whole.exr");
  ASSERT_EQ(merged.pixels.size(), whole.pixels.size());
  for (std::size_t i = 0; i < whole.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c)
      ASSERT_LE(std::abs(merged.pixels[i][c] - whole.pixels[i][c]), 1e-6 * std::abs(whole.pixels[i][c]) + 1e-30) << i;
}

// frustra-merge sums the shading gain of the ledgers that book one (smooth
// mirrors and glass) and reads a ledger written before it was booked as 0;
// the merged balance counts it.
TEST(Shards, MergeSumsTheShadingGain) {
  const std::string dir = ::testing::TempDir() + "frustra_merge_gain_";
  write_exr(dir + "a.exr", Film(2, 2));
  write_exr(dir + "b.exr", Film(2, 2));
  auto spectrum = [](double v) { return nlohmann::json{{"r", v}, {"g", v}, {"b", v}, {"sum", 3 * v}}; };
  auto entry = [&](double emitted, double deposited, double gain, bool has_gain) {
    nlohmann::json e{{"light", "light0"}, {"emitted", spectrum(emitted)}, {"deposited", spectrum(deposited)}};
    for (const char* term : {"escaped", "absorbed", "scattered", "culled", "truncated"}) e[term] = spectrum(0.0);
    if (has_gain) e["shading_gain"] = spectrum(gain);
    return e;
  };
  auto ledger = [&](const std::string& path, double emitted, double deposited, double gain, bool has_gain) {
    const nlohmann::json e = entry(emitted, deposited, gain, has_gain);
    std::ofstream(path) << nlohmann::json{{"total", e}, {"lights", nlohmann::json::array({e})}}.dump();
  };
  ledger(dir + "a.json", 1.0, 1.0 - 0.02, -0.02, true);  // a smooth shard: its mirrors took 2%
  ledger(dir + "b.json", 1.0, 1.0, 0.0, false);          // a ledger from before the shading gain
  ASSERT_EQ(std::system((std::string(FRUSTRA_MERGE_BIN) + " " + dir + "a.exr " + dir + "b.exr -o " + dir +
                         "merged.exr --ledgers " + dir + "a.json " + dir + "b.json --ledger-json " + dir + "merged.json")
                            .c_str()),
            0);
  nlohmann::json merged;
  std::ifstream(dir + "merged.json") >> merged;
  for (const nlohmann::json& e : {merged["total"], merged["lights"][0]}) {
    EXPECT_DOUBLE_EQ(e["shading_gain"]["sum"].get<double>(), -0.06);
    EXPECT_DOUBLE_EQ(e["emitted"]["sum"].get<double>(), 6.0);
    EXPECT_LT(e["rel_imbalance"].get<double>(), 1e-15);
  }
}

}  // namespace
}  // namespace frustra
