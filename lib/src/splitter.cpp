// The splitter's entry point: the algorithm (splitter_algorithm.h) with the
// geometry policy of the kernel in force. Rounded geometry is instantiated
// here; exact geometry in splitter_exact.cpp, the translation unit that pays for
// CGAL's lazy exact kernel.
#include "frustra/splitter.h"

#include "frustra/bvh.h"
#include "frustra/kernel.h"

#include "rounded_geometry.h"
#include "splitter_algorithm.h"

namespace frustra {

void beam_candidates(std::span<const Triangle> triangles, const Bvh& bvh, const Beam& beam,
                     std::vector<int>& out) {
  bvh.query_cone(triangles, beam.apex, beam.base(), beam.near ? &*beam.near : nullptr, out);
}

SplitResult split_beam(std::span<const Triangle> triangles, std::span<const int> candidates,
                       const Beam& beam) {
  if (active_kernel() == Kernel::Exact) return split_beam_exact(triangles, candidates, beam);
  splitting::Parts<RoundedGeometry> parts = splitting::split<RoundedGeometry>(triangles, candidates, beam);
  SplitResult result;
  result.candidates = candidates.size();
  result.escaped = std::move(parts.escaped);
  for (auto& f : parts.fragments) result.fragments.push_back({f.triangle, std::move(f.polygon), f.front});
  return result;
}

}  // namespace frustra
