// The light pass: primary beams of every light are split against the scene,
// depth first, and each fragment's light is booked (deposited as a footprint,
// absorbed or escaped) in the ledger.
#pragma once

#include "frustra/footprints.h"
#include "frustra/ledger.h"
#include "frustra/scene.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace frustra {

struct TraceOptions {
  // A beam with more candidate triangles than this is quartered (up to
  // max_subdivision times) before it is split: it keeps the per-beam work
  // bounded so that cost follows the visible fragments, not the scene size.
  int max_candidates = 24;
  int max_subdivision = 10;
  int threads = 0;  // 0: all cores
  // Called with the fraction of emitted flux traced so far, from any thread.
  std::function<void(double)> progress;
};

struct TraceStats {
  std::uint64_t beams = 0;        // beams split (leaves of the subdivision)
  std::uint64_t subdivided = 0;   // beams quartered
  std::uint64_t candidates = 0;   // candidate triangles over all splits
  std::uint64_t fragments = 0;
  std::uint64_t escaped_pieces = 0;
  std::uint64_t specular_fragments = 0;  // mirror/glass fragments (not traced on yet)
  std::uint64_t predicate_calls = 0;
  std::uint64_t filter_failures = 0;
  double seconds = 0.0;
  std::vector<std::string> warnings;
};

struct LightTransport {
  std::vector<Footprint> footprints;
  Ledger ledger;
  TraceStats stats;
};

LightTransport trace_lights(const Scene& scene, const TraceOptions& options = {});

}  // namespace frustra
