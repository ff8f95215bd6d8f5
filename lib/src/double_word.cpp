#include "double_word.h"

namespace frustra::double_word {

// x86-64 builds do not assume a fused multiply-add; most machines have one,
// and it makes the exact product five operations instead of seventeen. The
// choice is made once, at load.
#if defined(__x86_64__) && !defined(__FMA__)
namespace {
[[gnu::target("fma")]] Det3 det3_fma(const double (&hi)[9], const double (&lo)[9]) { return det3_with<true>(hi, lo); }
Det3 det3_plain(const double (&hi)[9], const double (&lo)[9]) { return det3_with<false>(hi, lo); }
const bool kHasFma = [] {
  __builtin_cpu_init();  // before __builtin_cpu_supports in a static initialiser
  return __builtin_cpu_supports("fma") != 0;
}();
}  // namespace

Det3 det3(const double (&hi)[9], const double (&lo)[9]) { return kHasFma ? det3_fma(hi, lo) : det3_plain(hi, lo); }
#else
#if defined(__FMA__) || defined(__aarch64__)
constexpr bool kFma = true;
#else
constexpr bool kFma = false;
#endif
Det3 det3(const double (&hi)[9], const double (&lo)[9]) { return det3_with<kFma>(hi, lo); }
#endif

}  // namespace frustra::double_word
