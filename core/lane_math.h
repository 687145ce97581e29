// Sine, cosine and the natural logarithm in plain IEEE arithmetic (+, −, ×,
// ÷ and bit operations on the representation), written once, templated on
// the lane type (core/lanes.h): for `double` they are the scalar functions,
// for lanes the vectorised ones, and lane k of a vector result is bitwise the
// scalar result for lane k's argument on every instruction-set level. The
// library's std::sin and std::log cannot promise that (their code and their
// last bit depend on the libm and the level), which is why the integrators
// and the indicators use these instead.
//
//   double s, c;
//   atlas::lanes::SinCos(1.2, &s, &c);       // sin 1.2, cos 1.2
//   double l = atlas::lanes::Log(10.0);      // ln 10
//
// Accuracy (tested against long double over 10⁶ arguments each, see
// tests/core/lane_math_test.cc): SinCos within 1 ulp for |x| ≤ 10⁵, Log
// within 1 ulp for every positive finite x, subnormals included.
//
// SinCos: x = k·π/2 + r with k = round(2x/π) and r from a three-part
// Cody–Waite reduction (the first two parts have 33 significant bits, so
// k·C1 and k·C2 are exact for |k| < 2²⁰), carried as r + r_lo (the rounding
// of r kept); on |r| ≤ π/4 sin r and cos r by
// their Taylor series to r¹⁷ and r¹⁸ (the first omitted terms are below
// 1.3e-19 and 4e-21 relative), cos written as w + ((1 − w) − r²/2 + r⁴Q)
// with w = 1 − r²/2 so that the cancellation loses nothing; the quadrant
// k mod 4 picks ±sin r or ±cos r. Beyond |x| ≈ 2²⁰·π/2 the reduction loses
// accuracy, and beyond |x| = 2⁵¹ (where 2x/π no longer rounds to an integer
// by the shifter) the results are no approximation at all, though still
// deterministic; NaN and ±∞ give NaN.
//
// Log: x = 2^e·m with m ∈ [√½, √2), f = m − 1, s = f/(2 + f), and
//   ln(1 + f) = f − (f²/2 − s(f²/2 + R(s²))),  R(z) = Σ_{n≥1} 2zⁿ/(2n + 1)
// (the series of 2 atanh s − 2s + … rearranged as in fdlibm's e_log.c; here
// R is the Taylor series itself, to z¹¹, whose first omitted term is below
// 1e-19 relative), plus e·ln 2 in two parts (ln2_hi has 32 significant bits,
// so e·ln2_hi is exact). Subnormal x are scaled by 2⁵⁴ first; ln 0 = −∞,
// ln(x < 0) and ln NaN = NaN, ln ∞ = ∞.
#ifndef ATLAS_CORE_LANE_MATH_H_
#define ATLAS_CORE_LANE_MATH_H_

#include <cstdint>

#include "core/lanes.h"

namespace atlas::lanes {
inline namespace ATLAS_LANES_ISA {

namespace math_internal {

// Horner's rule, c[0] + x(c[1] + x(c[2] + …)), multiplications and additions only.
template <typename T, std::size_t N>
T Horner(const double (&c)[N], const T& x) {
  T sum = c[N - 1];
  for (std::size_t k = N - 1; k-- > 0;) sum = sum * x + c[k];
  return sum;
}

// round-to-nearest-even of |x| < 2⁵¹: adding and removing 1.5·2⁵² leaves
// the integer part in the significand.
template <typename T>
T RoundToInteger(const T& x) {
  constexpr double kShifter = 0x1.8p52;
  return (x + kShifter) - kShifter;
}

}  // namespace math_internal

// sin x and cos x of one argument (see the header comment).
template <typename T>
void SinCos(const T& x, T* sin_x, T* cos_x) {
  using math_internal::Horner;
  // 2/π, and π/2 = kC1 + kC2 + kC3 with kC1, kC2 of 33 significant bits.
  constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
  constexpr double kC1 = 0x1.921fb544p+0;
  constexpr double kC2 = 0x1.0b4611a6p-34;
  constexpr double kC3 = 0x1.3198a2e037073p-69;
  // Taylor coefficients of (sin r − r)/r³ and (cos r − 1 + r²/2)/r⁴ in r².
  constexpr double kSin[] = {-1.0 / 6,
                             1.0 / 120,
                             -1.0 / 5040,
                             1.0 / 362880,
                             -1.0 / 39916800,
                             1.0 / 6227020800.0,
                             -1.0 / 1307674368000.0,
                             1.0 / 355687428096000.0};
  constexpr double kCos[] = {1.0 / 24,
                             -1.0 / 720,
                             1.0 / 40320,
                             -1.0 / 3628800,
                             1.0 / 479001600.0,
                             -1.0 / 87178291200.0,
                             1.0 / 20922789888000.0,
                             -1.0 / 6402373705728000.0};
  // ±∞ and NaN make k, and so r and both results, NaN.
  const T k = math_internal::RoundToInteger(x * kTwoOverPi);
  // r = x − k·π/2 as r + r_lo: x − k·kC1 is exact (Sterbenz, since
  // |x| ≥ (|k| − ½)π/2), k·kC2 is exact, their difference's rounding error
  // is recovered by Knuth's TwoSum, and k·kC3 is small enough to round.
  const T t = x - k * kC1;
  const T w = k * kC2;
  const T r = t - w;
  const T back = r - t;
  const T r_lo = ((t - (r - back)) - (w + back)) - k * kC3;
  const T r2 = r * r;
  const T half_r2 = 0.5 * r2;
  // sin(r + r_lo) = sin r + r_lo(1 − r²/2) and cos(r + r_lo) = cos r − r·r_lo
  // to the order that matters (r_lo ≤ 2 ulp of r).
  const T sin_r = r + ((r * r2) * Horner(kSin, r2) + (r_lo - half_r2 * r_lo));
  const T one_minus = 1.0 - half_r2;
  const T cos_r =
      one_minus + (((1.0 - one_minus) - half_r2) + ((r2 * r2) * Horner(kCos, r2) - r * r_lo));
  // The quadrant k mod 4 from the fraction of k/4 (exact: k/4 is a power-of-two
  // scaling and k/4 − round(k/4) ∈ {0, ±¼, ±½}).
  const T quarter = k * 0.25;
  const T fraction = quarter - math_internal::RoundToInteger(quarter);
  const auto q1 = fraction == 0.25;
  const auto q2 = Abs(fraction) == 0.5;
  const auto q3 = fraction == -0.25;
  // (sin, cos) of k·π/2 + r: q0 (s, c), q1 (c, −s), q2 (−s, −c), q3 (−c, s).
  T s = Select(q1, cos_r, sin_r);
  T c = Select(q1, -sin_r, cos_r);
  s = Select(q3, -cos_r, s);
  c = Select(q3, sin_r, c);
  *sin_x = Select(q2, -sin_r, s);
  *cos_x = Select(q2, -cos_r, c);
}

// ln x (see the header comment).
template <typename T>
T Log(const T& x) {
  using math_internal::Horner;
  constexpr double kLn2Hi = 0x1.62e42feep-1;          // 32 significant bits
  constexpr double kLn2Lo = 0x1.a39ef35793c76p-33;    // ln 2 − kLn2Hi
  constexpr double kSqrtHalf = 0x1.6a09e667f3bcdp-1;  // √½, rounded
  constexpr std::uint64_t kMantissa = 0x000fffffffffffffULL;
  constexpr std::uint64_t kExponentOfOne = 0x3ff0000000000000ULL;
  // R(z)/z = Σ_{n≥1} 2z^{n−1}/(2n + 1), to z¹¹.
  constexpr double kSeries[] = {2.0 / 3,  2.0 / 5,  2.0 / 7,  2.0 / 9,  2.0 / 11, 2.0 / 13,
                                2.0 / 15, 2.0 / 17, 2.0 / 19, 2.0 / 21, 2.0 / 23};
  const auto subnormal = x < 0x1p-1022;
  const T scaled = Select(subnormal, x * 0x1p54, x);
  const auto bits = BitsOf(scaled);
  // Biased exponent e + 1023 as a double: placed in the significand of 2⁵²
  // and 2⁵² subtracted again (exact); m ∈ [1, 2) with the exponent of 1.
  const T biased = FromBits((bits >> 52) | 0x4330000000000000ULL) - 0x1p52;
  T e = biased - Select(subnormal, T(1023.0 + 54.0), T(1023.0));
  T m = FromBits((bits & kMantissa) | kExponentOfOne);
  // m ∈ [√½, √2): halve m ≥ √2 (i.e. m/2 ≥ √½), exactly.
  const auto high = m * 0.5 >= kSqrtHalf;
  m = Select(high, m * 0.5, m);
  e = Select(high, e + 1.0, e);
  const T f = m - 1.0;  // exact (Sterbenz)
  const T s = f / (2.0 + f);
  const T z = s * s;
  const T r = z * Horner(kSeries, z);
  const T half_f2 = 0.5 * f * f;
  const T result = e * kLn2Hi - ((half_f2 - (s * (half_f2 + r) + e * kLn2Lo)) - f);
  // ln 0 = −∞, ln(x < 0) = NaN, ln ∞ = ∞, ln NaN = NaN.
  const T zero_or_less = Select(x == 0.0, T(-HUGE_VAL), T(0.0) * HUGE_VAL);
  return Select(x > 0.0, Select(x < HUGE_VAL, result, x), Select(x <= 0.0, zero_or_less, x));
}

}  // namespace ATLAS_LANES_ISA
}  // namespace atlas::lanes

#endif  // ATLAS_CORE_LANE_MATH_H_
