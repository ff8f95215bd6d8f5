// Error-free transformations and double-word arithmetic: the cheap exact and
// near-exact steps shared by the predicates' exact stage (predicates.cpp) and
// the filtered constructions' fallback (exact_constructions.cpp).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <initializer_list>

namespace frustra::double_word {

// Shewchuk's error-free transformations: x + y = a + b and x + y = a * b
// exactly, x the rounded result. The product's error comes from a fused
// multiply-add where the code is built for one (kFma), else from Dekker's
// product by Veltkamp's split; both are exact, so the bits do not depend on
// the machine. (They need every operation rounded on its own: the library is
// built with -ffp-contract=off.)
inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a, av = x - bv;
  y = (a - av) + (b - bv);
}
inline void split(double a, double& hi, double& lo) {
  const double c = 134217729.0 * a;  // 2^27 + 1
  hi = c - (c - a);
  lo = a - hi;
}
template <bool kFma = false>
inline void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  if constexpr (kFma) {
    y = __builtin_fma(a, b, -x);
  } else {
    double ahi, alo, bhi, blo;
    split(a, ahi, alo);
    split(b, bhi, blo);
    y = alo * blo - (((x - ahi * bhi) - alo * bhi) - ahi * blo);
  }
}

// Double-word arithmetic (Joldes, Muller and Popescu, "Tight and rigorous
// error bounds for basic building blocks of double-word arithmetic", ACM TOMS
// 2017): a value is hi + lo, |lo| <= ulp(hi) / 2. Their Algorithm 6 adds two
// with relative error below 3u^2 + 13u^3, Algorithm 10 multiplies two
// (CRlibm's Mul22, on an exact product however it is had) with relative error
// below 7u^2 by their proof, 16u^2 by CRlibm's, the one used here; u = 2^-53.
struct DoubleWord {
  double hi = 0.0, lo = 0.0;
};
inline DoubleWord fast_two_sum(double a, double b) {  // |a| >= |b|
  const double s = a + b;
  return {s, b - (s - a)};
}
inline DoubleWord operator+(DoubleWord x, DoubleWord y) {
  double sh, sl, th, tl;
  two_sum(x.hi, y.hi, sh, sl);
  two_sum(x.lo, y.lo, th, tl);
  const DoubleWord v = fast_two_sum(sh, sl + th);
  return fast_two_sum(v.hi, tl + v.lo);
}
inline DoubleWord operator-(DoubleWord x) { return {-x.hi, -x.lo}; }
template <bool kFma = false>
inline DoubleWord multiply(DoubleWord x, DoubleWord y) {
  double ch, cl1;
  two_product<kFma>(x.hi, y.hi, ch, cl1);
  return fast_two_sum(ch, cl1 + (x.hi * y.lo + x.lo * y.hi));
}

// det(rows) of a 3x3 matrix whose entries are double words (hi[i] + lo[i]
// exactly), with its permanent P (the sum of the six triple products' sizes,
// in doubles), expanded along the first row: det = sum_k a_k m_k, m_k the
// 2x2 minors of the other rows. A minor's two products are off by 16u^2 of
// their sizes and their difference adds 3.01u^2, so it is off by 19.02u^2 of
// the sum S of its products' sizes; times a_k, 35.03u^2 of |a_k| S; the two
// sums add 6.04u^2 of P. So |value - det| < 41.1u^2 P; error_bound() allows
// 64u^2 P, margin for P's own rounding. Valid for entries within
// 2^-300 .. 2^250 and P above 2^-800 (what underflows is then far below the
// bound); the caller checks the entries, `valid` the permanent.
struct Det3 {
  DoubleWord value;
  double permanent = 0.0;
  bool valid() const { return permanent > 0x1p-800; }
  double error_bound() const { return 0x1p-100 * permanent; }  // 64 u^2 P
};
template <bool kFma>
inline Det3 det3_with(const double (&hi)[9], const double (&lo)[9]) {
  auto entry = [&](int i) { return DoubleWord{hi[i], lo[i]}; };
  Det3 d;
  DoubleWord terms[3];
  for (int k = 0; k < 3; ++k) {
    const int i = 3 + (k + 1) % 3, j = 3 + (k + 2) % 3;  // m_k = b_i c_j - b_j c_i, of rows 1 and 2
    const DoubleWord minor = multiply<kFma>(entry(i), entry(j + 3)) + -multiply<kFma>(entry(j), entry(i + 3));
    terms[k] = multiply<kFma>(entry(k), minor);
    d.permanent += std::abs(hi[k]) * (std::abs(hi[i] * hi[j + 3]) + std::abs(hi[j] * hi[i + 3]));
  }
  d.value = (terms[0] + terms[1]) + terms[2];
  return d;
}
// det3_with on this machine's fastest exact product (fma_dispatch.cpp): the
// same bits either way.
Det3 det3(const double (&hi)[9], const double (&lo)[9]);

// Whether every nonzero part of the entries lies within 2^-300 .. 2^250, the
// range in which det3's bound, and Dekker's product, hold.
inline bool in_det3_range(const double (&hi)[9], const double (&lo)[9]) {
  // On the exponent bits, without branches: 2^-300 <= |x| < 2^250 is a biased
  // exponent in [723, 1272]; zero is let through.
  bool out = false;
  for (int i = 0; i < 9; ++i)
    for (double x : {hi[i], lo[i]}) {
      const std::uint64_t bits = std::bit_cast<std::uint64_t>(x) << 1;  // without the sign
      out |= bits != 0 && (bits >> 53) - 723 > 1272 - 723;
    }
  return !out;
}

}  // namespace frustra::double_word
