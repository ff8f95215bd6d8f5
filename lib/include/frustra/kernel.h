// The geometric kernel: how exactly frustra decides and constructs.
//
//   Double    plain double-precision predicates (the sign of a rounded
//             determinant). Naive and inconsistent near degeneracies; kept only
//             to show what the other two are for.
//   Filtered  exact predicates behind a floating-point filter (the default;
//             frustra's own cascade, predicates.h): every decision is exact
//             for the stored doubles; the splitter's new vertices are rounded.
//   Exact     the same predicates, and the splitter also builds its geometry
//             exactly (CGAL's Epeck: lazy exact numbers), rounding only the
//             fragments it hands back.
//
// The kernel is a per-thread setting read by the predicates (predicates.h) and
// the splitter (splitter.h); nothing else looks at it. Predicates are free
// functions called deep inside geometry code, so it is not passed down: the
// entry points of a pass (each of its parallel tasks) install it with a
// KernelScope from their options.
#pragma once

#include "frustra/export.h"

#include <cstdint>
#include <optional>
#include <string_view>

namespace frustra {

enum class Kernel { Double, Filtered, Exact };

// Counts of predicate calls: how many there were, how many the static float
// filter could not certify (they went on to exact arithmetic: where a scene's
// degeneracies are), and how many of those were exactly zero.
struct FRUSTRA_API PredicateStats {
  std::uint64_t calls = 0;
  std::uint64_t filter_failures = 0;
  std::uint64_t zero_results = 0;
};
// The calls between two readings of the counts.
inline PredicateStats operator-(const PredicateStats& a, const PredicateStats& b) {
  return {a.calls - b.calls, a.filter_failures - b.filter_failures, a.zero_results - b.zero_results};
}

FRUSTRA_API const char* to_string(Kernel kernel);
// "double", "filtered" or "exact".
FRUSTRA_API std::optional<Kernel> parse_kernel(std::string_view name);

// The kernel in force on this thread (Filtered unless a scope says otherwise).
FRUSTRA_API Kernel active_kernel();

// Installs a kernel on this thread for its lifetime, restoring the previous one.
class FRUSTRA_API KernelScope {
 public:
  explicit KernelScope(Kernel kernel);
  ~KernelScope();
  KernelScope(const KernelScope&) = delete;
  KernelScope& operator=(const KernelScope&) = delete;

 private:
  Kernel previous_;
};

}  // namespace frustra
