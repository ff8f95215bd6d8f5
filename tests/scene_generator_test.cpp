#include "frustra/gltf_loader.h"
#include "scene_generator.h"
#include "frustra/tracer.h"

#include <gtest/gtest.h>

#include <set>

namespace frustra {
namespace {

// Every kind, many seeds: valid glTF the loader accepts, with a light, and a
// light pass that balances.
TEST(SceneGenerator, EveryKindWritesValidScenes) {
  for (DegenerateKind kind : kAllDegenerateKinds) {
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      SeededChoices choices(seed);
      const std::string gltf = generate_degenerate_gltf(kind, choices);
      Scene scene;
      ASSERT_NO_THROW(scene = load_gltf_from_memory(gltf, "generated", ".", {LightUnits::Radiometric}))
          << to_string(kind) << " seed " << seed;
      EXPECT_EQ(scene.lights.size() >= 1, true);
      // Small trees: this is about the files, and it also runs under the sanitizers.
      TraceOptions options;
      options.max_depth = 3;
      options.min_flux = 1e-4;
      options.threads = 1;
      const LightTransport t = trace_lights(scene, options);
      EXPECT_LE(t.ledger.total().rel_imbalance(), 1e-12) << to_string(kind) << " seed " << seed;
    }
  }
}

TEST(SceneGenerator, SameSeedSameSceneOtherSeedOther) {
  std::set<std::string> seen;
  for (DegenerateKind kind : kAllDegenerateKinds) {
    SeededChoices a(7), b(7), c(8);
    const std::string sa = generate_degenerate_gltf(kind, a), sb = generate_degenerate_gltf(kind, b);
    EXPECT_EQ(sa, sb);
    EXPECT_NE(sa, generate_degenerate_gltf(kind, c));
    seen.insert(sa);
  }
  EXPECT_EQ(seen.size(), std::size(kAllDegenerateKinds));  // the kinds differ
}

// Degenerate on purpose: the grid makes the filter fail often (exact zeros).
TEST(SceneGenerator, ScenesAreDegenerate) {
  std::uint64_t zeros = 0, calls = 0;
  for (DegenerateKind kind : kAllDegenerateKinds) {
    SeededChoices choices(3);
    const Scene scene =
        load_gltf_from_memory(generate_degenerate_gltf(kind, choices), "generated", ".", {LightUnits::Radiometric});
    TraceOptions options;
    options.max_depth = 3;
    options.min_flux = 1e-4;
    const LightTransport t = trace_lights(scene, options);
    zeros += t.stats.predicate_zeros;
    calls += t.stats.predicate_calls;
  }
  EXPECT_GT(double(zeros), 0.01 * double(calls));
}

TEST(SceneGenerator, ByteChoicesReadZeroPastTheEnd) {
  const std::uint8_t bytes[2] = {5, 200};
  ByteChoices c(bytes, 2);
  EXPECT_EQ(c.next(), 5u);
  EXPECT_EQ(c.next(), 200u);
  EXPECT_EQ(c.next(), 0u);
  EXPECT_EQ(c.below(7), 0);
  EXPECT_TRUE(parse_degenerate_kind("mirrors"));
  EXPECT_FALSE(parse_degenerate_kind("cubes"));
}

}  // namespace
}  // namespace frustra
