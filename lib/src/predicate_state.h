// The predicates' per-thread state, for the splitter and the passes (not part
// of the public API): the points a split has constructed on planes, and the
// counts of predicate calls.
#pragma once

#include "frustra/apex.h"
#include "frustra/kernel.h"
#include "frustra/math.h"

namespace frustra {

// Points constructed on planes, known to lie on them. A crossing built on the
// plane through (a, b, c) lies on it, which its rounded coordinates can only
// approximate: tested against that plane again (either way round: the cut of
// a neighbour sharing the edge) its exact sign is that of its rounding error,
// and a polygon cut by one plane and then by its copy falls into slivers.
// Within an OnPlaneScope the filtered kernel remembers each crossing it
// constructs (remember_on_plane) and decides such a test as zero, as the exact
// kernel's exact constructions give it. One scope is one beam's split on one
// thread: a split's decisions depend on its own constructions only, so the
// output stays the same on any number of threads. Other kernels, and threads
// with no scope, ignore both.
class OnPlaneScope {
 public:
  OnPlaneScope();
  ~OnPlaneScope();
  OnPlaneScope(const OnPlaneScope&) = delete;
  OnPlaneScope& operator=(const OnPlaneScope&) = delete;
};
void remember_on_plane(const Apex& a, const Vec3& b, const Vec3& c, const Vec3& x);

// This thread's counts of predicate calls (PredicateStats, kernel.h): the
// passes read them before and after each split.
PredicateStats& predicate_stats();

// Predicate calls made in this scope's lifetime are not counted (invariant
// checks, which must not change what a pass reports).
class UncountedPredicates {
 public:
  UncountedPredicates() : saved_(predicate_stats()) {}
  ~UncountedPredicates() { predicate_stats() = saved_; }
  UncountedPredicates(const UncountedPredicates&) = delete;
  UncountedPredicates& operator=(const UncountedPredicates&) = delete;

 private:
  PredicateStats saved_;
};

}  // namespace frustra
