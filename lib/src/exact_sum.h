// An exact sum of doubles, and the exact 3x3 determinant built on it: the
// last exact step of the predicates (predicates.cpp) and of the filtered
// constructions (exact_constructions.cpp) before CGAL's multiprecision.
#pragma once

#include "frustra/predicates.h"

#include "double_word.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace frustra {

// An exact sum of doubles: a fixed-point accumulator over the whole double
// range, in 32-bit limbs held in 64-bit integers (room for 2^31 additions
// before the carries are settled). Each double lands on the limbs its 53-bit
// mantissa covers, so nothing is ever rounded. Add first, then read the sign
// or the rounded sum.
class ExactSum {
 public:
  void add(double x) {
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
    if ((bits << 1) == 0) return;  // either zero
    const unsigned biased = unsigned(bits >> 52) & 0x7ff;
    std::uint64_t mantissa = bits & ((std::uint64_t(1) << 52) - 1);
    if (biased != 0) mantissa |= std::uint64_t(1) << 52;
    // x = mantissa * 2^(biased - 1075) (subnormals: biased 0 stands for 1),
    // so its lowest bit is bit max(biased, 1) - 1 of the accumulator.
    const unsigned shift = std::max(biased, 1u) - 1;
    const unsigned limb = shift / 32, offset = shift % 32;
    // The mantissa shifted into place spans at most 85 bits: three limbs.
    const unsigned __int128 placed = static_cast<unsigned __int128>(mantissa) << offset;
    // Negated without a branch when x is negative: (v ^ -1) + 1 = -v.
    const std::int64_t negative = std::int64_t(bits >> 63);
    auto signed_part = [&](std::uint64_t v) { return (std::int64_t(v) ^ -negative) + negative; };
    limbs_[limb] += signed_part(std::uint64_t(placed) & 0xffffffffu);
    limbs_[limb + 1] += signed_part(std::uint64_t(placed >> 32) & 0xffffffffu);
    limbs_[limb + 2] += signed_part(std::uint64_t(placed >> 64));
    low_ = std::min(low_, int(limb));
    high_ = std::max(high_, int(limb) + 3);  // and a spare: the carries of 2^31 additions fit in it
  }
  Sign sign() {
    settle();
    if (negative_) return Sign::Negative;
    for (int i = high_; i >= low_; --i)
      if (limbs_[i] != 0) return Sign::Positive;
    return Sign::Zero;
  }

  // The sum rounded to the nearest double (ties to even).
  double rounded() {
    const Sign s = sign();
    if (s == Sign::Zero) return 0.0;
    int top = high_;
    while (limbs_[top] == 0) --top;
    // The top three limbs hold at least 65 significant bits; what lies below
    // them only matters as a sticky bit, for rounding a tie the right way.
    unsigned __int128 m = 0;
    for (int i = top; i > top - 3; --i) m = m << 32 | std::uint64_t(i >= low_ ? limbs_[i] : 0);
    for (int i = top - 3; i >= low_; --i)
      if (limbs_[i] != 0) {
        m |= 1;
        break;
      }
    const double magnitude = std::ldexp(double(m), 32 * (top - 2) - kBias);
    return s == Sign::Negative ? -magnitude : magnitude;
  }

 private:
  // Settles the carries upwards over the limbs touched, so that each lies in
  // [0, 2^32) and together they hold |sum| (a negative sum comes out as
  // 2^(32 (high + 1)) - |sum| and is negated and settled again; |sum| is below
  // the spare top limb, so it comes out whole). Once: later additions are not
  // supported.
  void settle() {
    if (settled_) return;
    settled_ = true;
    if (carry_limbs() >= 0) return;
    negative_ = true;
    for (int i = low_; i <= high_; ++i) limbs_[i] = -limbs_[i];
    carry_limbs();
  }
  std::int64_t carry_limbs() {
    std::int64_t carry = 0;
    for (int i = low_; i <= high_; ++i) {
      limbs_[i] += carry;
      carry = limbs_[i] >> 32;  // arithmetic: floor
      limbs_[i] -= carry * (std::int64_t(1) << 32);
    }
    return carry;
  }

  // Bit 0 of the accumulator stands for 2^-1074 (the smallest subnormal);
  // 2^1024 and a sign's worth of carries fit below the top.
  static constexpr int kBias = 1074;
  static constexpr int kLimbs = (1074 + 1024 + 64) / 32 + 3;
  std::int64_t limbs_[kLimbs] = {};
  int low_ = kLimbs, high_ = -1;
  bool settled_ = false, negative_ = false;
};

// det(rows), each entry the exact sum hi + lo of two doubles, as an exact
// sum: its six triple products expanded over the parts into sums of doubles
// by exact products (double_word.h), which are exact when no partial product
// underflows or overflows. That holds for entries whose nonzero parts lie
// within 2^-300 .. 2^250 (double_word::in_det3_range), which the caller checks.
template <bool kFma>
inline ExactSum exact_det3_with(const double (&hi)[9], const double (&lo)[9]) {
  // det = m0 m4 m8 - m0 m5 m7 - m1 m3 m8 + m1 m5 m6 + m2 m3 m7 - m2 m4 m6
  static constexpr int kTerms[6][3] = {{0, 4, 8}, {0, 5, 7}, {1, 3, 8}, {1, 5, 6}, {2, 3, 7}, {2, 4, 6}};
  static constexpr bool kNegative[6] = {false, true, true, false, false, true};
  ExactSum sum;
  for (int t = 0; t < 6; ++t) {
    const int i = kTerms[t][0], j = kTerms[t][1], k = kTerms[t][2];
    for (double x : {hi[i], lo[i]})
      for (double y : {hi[j], lo[j]}) {
        if (x == 0.0 || y == 0.0) continue;
        double p1, p0;
        double_word::two_product<kFma>(x, y, p1, p0);
        for (double z : {hi[k], lo[k]}) {
          if (z == 0.0) continue;
          double q[4];
          double_word::two_product<kFma>(p1, z, q[0], q[1]);
          double_word::two_product<kFma>(p0, z, q[2], q[3]);
          for (double v : q) sum.add(kNegative[t] ? -v : v);
        }
      }
  }
  return sum;
}
// exact_det3_with on this machine's fastest exact product (fma_dispatch.cpp).
ExactSum exact_det3(const double (&hi)[9], const double (&lo)[9]);

}  // namespace frustra
