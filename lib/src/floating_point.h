// The rounding of IEEE 754 doubles, named once for every error bound and
// clean-up threshold that is stated in ulps.
#pragma once

namespace frustra {

// The gap between 1 and the next double (2^-52): one ulp of numbers in [1, 2).
inline constexpr double kDoubleEpsilon = 0x1p-52;
// Half of it (2^-53): the largest relative error of one correctly rounded
// operation (Higham's unit roundoff u), from which the filters' bounds derive.
inline constexpr double kUnitRoundoff = 0x1p-53;

}  // namespace frustra
