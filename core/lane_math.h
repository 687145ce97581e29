// The elementary functions of the batched kernels, for plain doubles and for
// lanes (core/lanes.h), so that the scalar path and every batch lane compute
// the same bits on every instruction-set level:
//
//  - Log(x): the project's own natural logarithm, branch-free polynomial code
//    (+, −, ×, ÷ and bit operations only, in one fixed order, no FMA), used
//    for ln |δ| of the tangent vector by the scalar engine
//    (core/lyapunov.cc) and by the batch (core/orbit_lanes.h) alike: the
//    C library's log is a call per lane, which cost a sweep's batch as much
//    as the step's free rotation. Measured against a long double reference
//    (tests/core/lane_math_test.cc, 10⁶ arguments each): max error 0.81 ulp
//    over [1/2, 2], where the renormalised tangent's norm lives (7.6 % of
//    the results there are not the correctly rounded one, which the C
//    library's log nearly always is), 0.72 ulp over [1e-300, 1e300] and
//    0.50 ulp within 2⁻²⁰ of 1. A deliberate change of the results' last
//    bits (MLE, FLI, MEGNO), see BENCHMARKS.md.
//  - LibmSinCos(x): the C library's sine and cosine lane by lane, for the
//    rotation angles of 1/4 and more (core/splitting_kernel.h), which the
//    step takes rarely: lane k is bitwise the scalar call for lane k, since
//    the library picks its own code once per process by the CPU, whatever
//    the caller was compiled for (nothing is built with -ffast-math).
//
//   double s, c;
//   atlas::lanes::LibmSinCos(1.2, &s, &c);   // std::sin(1.2), std::cos(1.2)
//   T l = atlas::lanes::Log(T(10.0));        // ln 10 in every lane, ≤ 1 ulp
#ifndef ATLAS_CORE_LANE_MATH_H_
#define ATLAS_CORE_LANE_MATH_H_

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "core/lanes.h"

namespace atlas::lanes {
inline namespace ATLAS_LANES_ISA {

// f applied lane by lane (for double, f itself).
template <typename F>
double EachLane(double x, F f) {
  return f(x);
}
template <typename V, int P, typename F>
Lanes<V, P> EachLane(const Lanes<V, P>& x, F f) {
  double v[Lanes<V, P>::kWidth];
  x.Store(v);
  for (double& e : v) e = f(e);
  return Lanes<V, P>::Load(v);
}

// c[0] + c[1] x + … + c[N−1] x^{N−1} by Horner's rule: N − 1 multiplies
// and adds, all in one dependency chain.
template <typename T, std::size_t N>
T Horner(const double (&c)[N], const T& x) {
  T sum = c[N - 1];
  for (std::size_t k = N - 1; k-- > 0;) sum = sum * x + c[k];
  return sum;
}

// Σ_{i<L} c[B+i] x^i, split at the largest power of two below L:
// low + high · x^half, x^(2^l) = powers[l].
template <std::size_t B, std::size_t L, typename T, std::size_t N>
T EstrinPart(const double (&c)[N], const T* powers) {
  if constexpr (L == 1) {
    return T(c[B]);
  } else if constexpr (L == 2) {
    return c[B] + c[B + 1] * powers[0];
  } else {
    constexpr std::size_t half = std::bit_floor(L - 1);
    constexpr int level = std::countr_zero(half);
    return EstrinPart<B, half>(c, powers) + EstrinPart<B + half, L - half>(c, powers) * powers[level];
  }
}

// The polynomial of Horner above by Estrin's scheme: pairs c[2i] + c[2i+1] x,
// then pairs of those in x², then in x⁴, …; a chain of ⌈log₂ N⌉
// multiply-adds instead of N − 1, for ⌈log₂ N⌉ − 1 more multiplies (the
// powers of x, which polynomials in the same x share: the compiler computes
// them once). Its rounding is Horner's only where the leading term
// dominates, hence SmallTail below for the step's series
// (core/splitting_kernel.h), whose Horner chains were the batched step's
// latency.
template <typename T, std::size_t N>
T Estrin(const double (&c)[N], const T& x) {
  static_assert(N >= 1);
  constexpr int levels = N <= 2 ? 1 : std::countr_zero(std::bit_floor(N - 1)) + 1;
  T powers[levels];
  powers[0] = x;
  for (int l = 1; l < levels; ++l) powers[l] = powers[l - 1] * powers[l - 1];
  return EstrinPart<0, N>(c, powers);
}

// c[0] + x · (c[1] + c[2] x + …), the bracket by Estrin's scheme: for a
// series whose terms fall fast (|x| small), the bracket's rounding errors
// are scaled by x, so the result is c[0] + tail rounded once, as accurate
// as Horner's, with the chain of Estrin's.
template <typename T, std::size_t N>
T SmallTail(const double (&c)[N], const T& x) {
  static_assert(N >= 2);
  double tail[N - 1];
  for (std::size_t i = 1; i < N; ++i) tail[i - 1] = c[i];
  return c[0] + x * Estrin(tail, x);
}

// ln x. Write x = 2^k (1 + f) with 1 + f in [√2/2, √2) (subnormals scaled by
// 2^54 first), s = f/(2 + f), so ln(1 + f) = 2 artanh s = 2s + s R(s²) with
// R(z) = Σ_{n≥1} 2zⁿ/(2n+1); |s| ≤ 0.1716, z ≤ 0.0295, and the ten terms to
// z¹⁰ leave a truncation below 6e-19 relative. The result is assembled as
//   k ln2_hi − ((f²/2 − (s (f²/2 + R) + k ln2_lo)) − f),
// since s f = (f²/2)(1 − s) makes 2s = f − s f = f − f²/2 + s f²/2: the large
// terms k ln2_hi (ln 2 to 32 bits, exact times any k) and f come
// last, the small corrections first (the classical arrangement of
// Cody & Waite and of fdlibm's e_log). 0 → −∞, ∞ → ∞, x < 0 and NaN → NaN.
template <typename T>
T Log(const T& x) {
  // 2/(2n+1), n = 1…10.
  constexpr double kR[] = {2.0 / 3,  2.0 / 5,  2.0 / 7,  2.0 / 9,  2.0 / 11,
                           2.0 / 13, 2.0 / 15, 2.0 / 17, 2.0 / 19, 2.0 / 21};
  constexpr double kLn2Hi = 0x1.62e42feep-1;          // 6.93147180369123816490e-01
  constexpr double kLn2Lo = 0x1.a39ef35793c76p-33;    // ln 2 − kLn2Hi
  constexpr std::uint64_t kMantissa = 0x000fffffffffffffULL;
  constexpr std::uint64_t kOne = 0x3ff0000000000000ULL;  // the exponent field of 1.0
  constexpr std::uint64_t kSqrt2Carry = 0x00095f6400000000ULL;  // mantissa ≥ √2's carries into bit 52
  constexpr std::uint64_t kBit52 = 0x0010000000000000ULL;
  const auto subnormal = x < 0x1p-1022;
  const T scaled = Select(subnormal, x * 0x1p54, x);
  const auto bits = BitsOf(scaled);
  const auto mantissa = bits & kMantissa;
  // carry = 2^52 if the mantissa is at least √2's: then 1 + f = mantissa/2.
  const auto carry = (mantissa + kSqrt2Carry) & kBit52;
  const T normalised = FromBits(mantissa | (carry ^ kOne));
  // k + 1023 + 2^52 as a double (exact: all below 2^53), then k.
  const T biased = FromBits(((bits >> 52) + (carry >> 52)) | 0x4330000000000000ULL);
  const T k = (biased - (0x1p52 + 1023.0)) - Select(subnormal, T(54.0), T(0.0));
  const T f = normalised - 1.0;
  const T s = f / (2.0 + f);
  const T z = s * s;
  const T r = z * Horner(kR, z);
  const T half_f2 = 0.5 * f * f;
  const T result = k * kLn2Hi - ((half_f2 - (s * (half_f2 + r) + k * kLn2Lo)) - f);
  // Outside (0, ∞): 0 → −∞, ∞ → ∞, negative and NaN → NaN.
  const T special = Select(x == 0.0, T(-HUGE_VAL), Select(x == HUGE_VAL, x, T(NAN)));
  return Select((x > 0.0) & (x < HUGE_VAL), result, special);
}

template <typename T>
void LibmSinCos(const T& x, T* sin_x, T* cos_x) {
  *sin_x = EachLane(x, [](double v) { return std::sin(v); });
  *cos_x = EachLane(x, [](double v) { return std::cos(v); });
}

}  // namespace ATLAS_LANES_ISA
}  // namespace atlas::lanes

#endif  // ATLAS_CORE_LANE_MATH_H_
