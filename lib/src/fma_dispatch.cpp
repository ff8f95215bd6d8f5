// The exact stage's kernels built twice, with and without a fused
// multiply-add, and the choice made once, at load. x86-64 builds do not
// assume one; most machines have it, and it makes an exact product two
// operations instead of seventeen. Both ways are exact: the same bits.
#include "double_word.h"
#include "exact_sum.h"

namespace frustra {

#if defined(__x86_64__) && !defined(__FMA__)
namespace {
const bool kHasFma = [] {
  __builtin_cpu_init();  // before __builtin_cpu_supports in a static initialiser
  return __builtin_cpu_supports("fma") != 0;
}();
[[gnu::target("fma")]] double_word::Det3 det3_fma(const double (&hi)[9], const double (&lo)[9]) {
  return double_word::det3_with<true>(hi, lo);
}
[[gnu::target("fma")]] ExactSum exact_det3_fma(const double (&hi)[9], const double (&lo)[9]) {
  return exact_det3_with<true>(hi, lo);
}
}  // namespace

double_word::Det3 double_word::det3(const double (&hi)[9], const double (&lo)[9]) {
  return kHasFma ? det3_fma(hi, lo) : det3_with<false>(hi, lo);
}
ExactSum exact_det3(const double (&hi)[9], const double (&lo)[9]) {
  return kHasFma ? exact_det3_fma(hi, lo) : exact_det3_with<false>(hi, lo);
}
#else
#if defined(__FMA__) || defined(__aarch64__)
constexpr bool kFma = true;
#else
constexpr bool kFma = false;
#endif
double_word::Det3 double_word::det3(const double (&hi)[9], const double (&lo)[9]) { return det3_with<kFma>(hi, lo); }
ExactSum exact_det3(const double (&hi)[9], const double (&lo)[9]) { return exact_det3_with<kFma>(hi, lo); }
#endif

}  // namespace frustra
