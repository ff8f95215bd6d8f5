// libFuzzer target: the whole light pass on a degenerate scene built from the
// bytes by the scene generator (scene_generator.h): the first byte picks the
// kind of scene and the kernel (filtered or exact), the rest are the
// generator's choices. The scene goes through the glTF loader as a file would.
// Checks: the ledger balances to 1e-9, no number in it or in any footprint is
// NaN or infinite, and each split's parts add up to its beam (1e-6: child beams
// can be slivers, whose rounding the tracer corrects and reports).
#include "frustra/gltf_loader.h"
#include "scene_generator.h"
#include "splitter.h"
#include "frustra/tracer.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

using namespace frustra;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const DegenerateKind kind = kAllDegenerateKinds[data[0] % std::size(kAllDegenerateKinds)];
  ByteChoices choices(data + 1, size - 1);
  const std::string gltf = generate_degenerate_gltf(kind, choices);
  const Scene scene = load_gltf_from_memory(gltf, "generated", ".", {LightUnits::Radiometric});
  TraceOptions options;
  // Small trees: a mirror box under the exact kernel and the sanitizers would
  // take minutes per input at the default depth and threshold.
  options.threads = 1;
  options.max_depth = 4;
  options.min_flux = 1e-4;
  options.kernel = (data[0] / std::size(kAllDegenerateKinds)) % 4 == 0 ? Kernel::Exact : Kernel::Filtered;
  // Splits partition their beams; finer beams landed on another's split
  // (SplitEvent::was_split) are booked on its parts in their cones, not split.
  options.on_split = [](const SplitEvent& event) {
    const bool landed = !event.was_split && !event.candidates.empty();
    if (!landed && !(partition_error(event.split, event.beam) <= 1e-6)) std::abort();
  };
  const LightTransport t = trace_lights(scene, options);
  const LedgerEntry e = t.ledger.total();
  for (const Spectrum& s :
       {e.emitted, e.deposited, e.escaped, e.absorbed, e.scattered, e.culled, e.truncated, e.shading_gain})
    if (!finite(s)) std::abort();
  if (!(e.rel_imbalance() <= 1e-9)) std::abort();
  for (const Footprint& f : t.footprints)
    if (!finite(f.intensity)) std::abort();
  return 0;
}
