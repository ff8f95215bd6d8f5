// Error-free transformations and double-word arithmetic: the cheap exact and
// near-exact steps shared by the predicates' exact stage (predicates.cpp) and
// the filtered constructions' fallback (exact_constructions.cpp).
#pragma once

#include <cmath>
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
// The exact difference a - b of two doubles, as a double word.
inline DoubleWord difference(double a, double b) {
  DoubleWord d;
  two_sum(a, -b, d.hi, d.lo);
  return d;
}

// det(rows) of a 3x3 matrix whose entries are double words (hi[i] + lo[i]
// exactly), with its permanent P (the sum of the six triple products' sizes,
// in doubles). Each triple product is off by at most 32.01u^2 of its size and
// the five sums add at most 15.01u^2 of the sum of the sizes, so |value - det|
// < 48u^2 P; error_bound() adds margin for P's own rounding. Valid for entries
// within 2^-300 .. 2^250 and P above 2^-800 (what underflows is then far below
// the bound); the caller checks the entries, `valid` the permanent.
struct Det3 {
  DoubleWord value;
  double permanent = 0.0;
  bool valid() const { return permanent > 0x1p-800; }
  double error_bound() const { return 0x1p-100 * permanent; }  // 64 u^2 P
};
template <bool kFma>
inline Det3 det3_with(const double (&hi)[9], const double (&lo)[9]) {
  static constexpr int kTerms[6][3] = {{0, 4, 8}, {0, 5, 7}, {1, 3, 8}, {1, 5, 6}, {2, 3, 7}, {2, 4, 6}};
  static constexpr bool kNegative[6] = {false, true, true, false, false, true};
  Det3 d;
  for (int t = 0; t < 6; ++t) {
    const int i = kTerms[t][0], j = kTerms[t][1], k = kTerms[t][2];
    const DoubleWord p = multiply<kFma>(multiply<kFma>({hi[i], lo[i]}, {hi[j], lo[j]}), {hi[k], lo[k]});
    d.value = d.value + (kNegative[t] ? -p : p);
    d.permanent += std::abs(hi[i]) * std::abs(hi[j]) * std::abs(hi[k]);
  }
  return d;
}
// det3_with on this machine's fastest exact product (double_word.cpp): the
// same bits either way.
Det3 det3(const double (&hi)[9], const double (&lo)[9]);

// Whether every nonzero part of the entries lies within 2^-300 .. 2^250, the
// range in which det3's bound, and Dekker's product, hold.
inline bool in_det3_range(const double (&hi)[9], const double (&lo)[9]) {
  for (int i = 0; i < 9; ++i)
    for (double x : {hi[i], lo[i]})
      if (x != 0.0 && !(std::abs(x) >= 0x1p-300 && std::abs(x) <= 0x1p250)) return false;
  return true;
}

}  // namespace frustra::double_word
