// Splitting a beam against the scene: the heart of frustra.
//
// The result partitions the beam exactly: convex fragments of triangles, each
// the part of its triangle first seen from the apex inside the beam, mutually
// non-overlapping, and the escaped part of the beam that meets nothing. Every
// topological decision (sides of planes, depth order, emptiness) is a predicate
// on stored points, exact unless the Double kernel is in force (kernel.h); the
// new vertices are rounded, or under the Exact kernel built exactly and rounded
// only when handed back.
#pragma once

#include "frustra/beam.h"
#include "frustra/fragment.h"
#include "frustra/polygon.h"
#include "frustra/triangle.h"

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace frustra {

class Bvh;

// Candidate triangles of a beam: those whose boxes touch its cone.
void beam_candidates(std::span<const Triangle> triangles, const Bvh& bvh, const Beam& beam,
                     std::vector<int>& out);

// Splits `beam` against the candidate triangles `candidates` of `triangles`,
// with the kernel in force on this thread.
SplitResult split_beam(std::span<const Triangle> triangles, std::span<const int> candidates,
                       const Beam& beam);

// The same with exact constructions throughout (what split_beam does under the
// Exact kernel).
SplitResult split_beam_exact(std::span<const Triangle> triangles, std::span<const int> candidates,
                             const Beam& beam);

// Checks of a split's result for tests and benchmarks, with exact predicates
// whatever the kernel in force. Both are relative to the beam's measure, or for
// a needle-thin beam to the square of its width across (rounding moves a
// needle's measure by an amount that scales with its length, not its area).
// The largest measure two of its parts (fragments and escaped pieces) share: 0
// for a true partition, rounding-sized where constructed vertices stand for
// one point.
double max_overlap(const SplitResult& split, const Beam& beam);
// The measure those are relative to: max(the beam's measure, its width squared).
double measure_scale(const Beam& beam);
// |measure of the parts - measure of the beam|.
double partition_error(const SplitResult& split, const Beam& beam);

// A referee for tests and fuzzing: splits with exact constructions and checks,
// exactly and before any rounding, that the parts (fragments, then escaped
// pieces) tile the beam without overlap: each lies inside the beam, and no
// direction lies inside two of them. Returns what is wrong (naming the parts by
// index), or nothing. The measures adding up is the caller's to check.
std::optional<std::string> exact_partition_defect(std::span<const Triangle> triangles,
                                                  std::span<const int> candidates, const Beam& beam);

}  // namespace frustra
