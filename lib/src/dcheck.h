// Checks of frustra's own invariants (never of its input: bad input throws).
// FRUSTRA_DCHECK(condition, what) is on where FRUSTRA_DCHECKS is defined (the
// sanitizer and fuzz builds: see the top-level CMakeLists) and compiles to
// nothing otherwise, so that release builds keep their speed and their bits. A
// check that fires is a bug in frustra: it says where and what, and aborts.
#pragma once

#include <cstdio>
#include <cstdlib>

namespace frustra {

[[noreturn]] inline void dcheck_failed(const char* condition, const char* what, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: frustra invariant broken: %s (%s)\n", file, line, what, condition);
  std::abort();
}

#ifdef FRUSTRA_DCHECKS
inline constexpr bool kDchecks = true;
#define FRUSTRA_DCHECK(condition, what) \
  ((condition) ? void(0) : ::frustra::dcheck_failed(#condition, what, __FILE__, __LINE__))
#else
inline constexpr bool kDchecks = false;
#define FRUSTRA_DCHECK(condition, what) ((void)sizeof(!(condition)))
#endif

}  // namespace frustra
