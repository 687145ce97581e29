// The elementary functions of the batched kernels, for plain doubles and for
// lanes (core/lanes.h), so that the scalar path and every batch lane compute
// the same bits on every instruction-set level:
//
//  - Log(x): the project's own natural logarithm, branch-free polynomial code
//    (+, −, ×, ÷ and bit operations only, in one fixed order, no FMA), used
//    for ln |δ| of the tangent vector by the scalar engine
//    (core/indicators/lyapunov.cc) and by the batch (core/orbit_lanes.h) alike: the
//    C library's log is a call per lane, which cost a sweep's batch as much
//    as the step's free rotation. Measured against a long double reference
//    (tests/core/lane_math_test.cc, 10⁶ arguments each): max error 0.81 ulp
//    over [1/2, 2], where the renormalised tangent's norm lives (7.6 % of
//    the results there are not the correctly rounded one, which the C
//    library's log nearly always is), 0.72 ulp over [1e-300, 1e300] and
//    0.50 ulp within 2⁻²⁰ of 1. A deliberate change of the results' last
//    bits (MLE, FLI, MEGNO), see BENCHMARKS.md.
//  - SinCos(x): the project's own sine and cosine (Cody–Waite reduction,
//    Taylor polynomials on [−π/4, π/4], the quadrant picked without
//    branches), for the step's rotation angles of 1/4 and more
//    (core/splitting_kernel.h), which at small inertia ratios are common:
//    the C library's took 18 % of a publication cell, a call per lane.
//    Measured against long double (tests/core/lane_math_test.cc, 10⁶
//    arguments each): max 0.71 ulp on [−π/4, π/4], 0.72 up to |x| = 1e5,
//    0.50 near multiples of π/2; mean error as small as the C library's,
//    which matters more here than the largest (a bias turns every rotation
//    into a drift of |Γ|). Arguments beyond 1e5, ∞, NaN and the rare ones
//    within 2^-30 of a multiple of π/2 take LibmSinCos (below), lane by
//    lane. A deliberate change of every orbit's last bits, see BENCHMARKS.md.
//  - LibmSinCos(x): the C library's sine and cosine lane by lane: lane k is
//    bitwise the scalar call for lane k, since the library picks its own
//    code once per process by the CPU, whatever the caller was compiled for
//    (nothing is built with -ffast-math).
//
//   double s, c;
//   atlas::lanes::SinCos(1.2, &s, &c);       // sin 1.2, cos 1.2, ≤ 1 ulp
//   using T = atlas::lanes::Lanes<atlas::lanes::Vector4, 2>;  // core/lanes.h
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
    return EstrinPart<B, half>(c, powers) +
           EstrinPart<B + half, L - half>(c, powers) * powers[level];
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
  constexpr double kLn2Hi = 0x1.62e42feep-1;        // 6.93147180369123816490e-01
  constexpr double kLn2Lo = 0x1.a39ef35793c76p-33;  // ln 2 − kLn2Hi
  constexpr std::uint64_t kMantissa = 0x000fffffffffffffULL;
  constexpr std::uint64_t kOne = 0x3ff0000000000000ULL;  // the exponent field of 1.0
  constexpr std::uint64_t kSqrt2Carry =
      0x00095f6400000000ULL;  // mantissa ≥ √2's carries into bit 52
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

// sin(hi + lo) and cos(hi + lo) for |hi| ≤ 0.8, |lo| ≤ ulp(hi) (the reduced
// argument), z = hi²:
//   sin = hi + (hi z S(z) + lo cos hi),  S(z) = Σ_{n≥1} (−1)ⁿ zⁿ⁻¹/(2n+1)!,
//   cos = w + (((1 − w) − z/2) + (z² C(z) − lo sin hi)),  w = 1 − z/2,
// (in the order below),
//         C(z) = Σ_{n≥2} (−1)ⁿ zⁿ⁻²/(2n)!.
// Taylor to x¹⁷ and x¹⁸: at |hi| = 0.8 the first omitted terms, x¹⁹/19! and
// x²⁰/20!, are 1.7e-19 and 7e-21 of the result (below 0.002 ulp; to x¹⁶
// only, cos had a truncation bias of +0.002 ulp on average near π/4). The
// large term comes last (hi; w, whose rounding error (1 − w) − z/2
// recovers exactly, by Sterbenz's lemma), so the result is one rounding
// plus small parts: ≤ 1 ulp (measured in tests/core/lane_math_test.cc).
template <typename T>
void ReducedSinCos(const T& hi, const T& lo, T* sin_r, T* cos_r) {
  constexpr double kS[] = {-1.0 / 6,
                           1.0 / 120,
                           -1.0 / 5040,
                           1.0 / 362880,
                           -1.0 / 39916800,
                           1.0 / 6227020800.0,
                           -1.0 / 1307674368000.0,
                           1.0 / 355687428096000.0};
  constexpr double kC[] = {1.0 / 24,
                           -1.0 / 720,
                           1.0 / 40320,
                           -1.0 / 3628800,
                           1.0 / 479001600.0,
                           -1.0 / 87178291200.0,
                           1.0 / 20922789888000.0,
                           -1.0 / 6402373705728000.0};
  // 1/6 and 1/24 are not doubles: their rounding errors, 9.3e-18 and
  // 2.3e-18, are a fixed bias of x³/6 and x⁴/24 otherwise (0.016 ulp on
  // average near π/4, enough to drift |Γ| by 1e-11 over 10⁶ steps of
  // rotations by ~0.4). Added to an already rounded term they would round
  // away (each is under half its ulp), so they join the small parts that
  // are summed before the one rounding that matters: for sin, the exact
  // errors of hi z S and of hi + hi z S (Fast2Sum, |hi| ≥ |hi z S|); for
  // cos, the exact (1 − w) − z/2.
  constexpr double kSixthLo = 0x1.5555555555555p-57;         // 1/6 − double(1/6)
  constexpr double kTwentyFourthLo = 0x1.5555555555555p-59;  // 1/24 − double(1/24)
  const T z = hi * hi;
  const T half_z = 0.5 * z;
  const T hi_z = hi * z;
  const T bracket = Estrin(kS, z);
  const T tail = hi_z * bracket;
  const T sum = hi + tail;
  const T sum_error = tail - (sum - hi);
  // The tail's own rounding error, exactly (Dekker's product, no FMA):
  // left in, its correlation with the final rounding biased the mean by
  // −0.007 ulp near π/4.
  auto split = [](const T& v, T* high, T* low) {
    const T scaled = 134217729.0 * v;  // 2^27 + 1: Veltkamp's split into 26 + 27 bits
    *high = scaled - (scaled - v);
    *low = v - *high;
  };
  // a b − fl(a b), exactly.
  auto product_error = [&](const T& a, const T& b, const T& ab) {
    T a_hi, a_lo, b_hi, b_lo;
    split(a, &a_hi, &a_lo);
    split(b, &b_hi, &b_lo);
    return (((a_hi * b_hi - ab) + a_hi * b_lo) + a_lo * b_hi) + a_lo * b_lo;
  };
  const T tail_error = product_error(hi_z, bracket, tail);
  // sin(hi + lo) = sin hi + lo cos hi and cos(hi + lo) = cos hi − lo sin hi
  // with cos hi to z²/24 and sin hi as sum: lo is no random error (hi is
  // x − kπ/2 rounded, and every x of a binade shares its grid, so lo nearly
  // repeats), and lo z³/720 is below 1e-4 ulp.
  const T w = 1.0 - half_z;
  const T z2 = z * z;
  *sin_r = sum + ((sum_error + tail_error) + (lo * (w + z2 * (1.0 / 24)) - hi_z * kSixthLo));
  // cos as sin: w + z² C, with the exact errors of z = hi², of z² C and of
  // the sum, and the exact (1 − w) − z/2 (Sterbenz), summed first.
  const T z_error = product_error(hi, hi, z);
  const T cos_bracket = Estrin(kC, z);
  const T cos_tail = z2 * cos_bracket;
  const T cos_sum = w + cos_tail;
  const T cos_sum_error = cos_tail - (cos_sum - w);
  const T small =
      (((1.0 - w) - half_z) + (cos_sum_error + product_error(z2, cos_bracket, cos_tail))) +
      ((z2 * kTwentyFourthLo - sum * lo) - 0.5 * z_error);
  *cos_r = cos_sum + small;
}

// sin x and cos x, the project's own (the step's rotation angles of 1/4 and
// more, core/splitting_kernel.h), the same bits for double and every lane
// width and level: |x| ≤ π/4 directly; otherwise x = k π/2 + (hi + lo),
// k = round(2x/π), by Cody and Waite's reduction with π/2 in three parts,
// C1 and C2 of 33 bits (k C1 and k C2 exact for |k| < 2^20, x − k C1 exact
// by Sterbenz's lemma), C3 to 53 more (π/2 − C1 − C2 − C3 ≈ 1e-37), the
// sum kept as a double-double (TwoSum), then the quadrant k mod 4 picks
// ±sin/±cos without branches. For |x| ≤ 1e5 (|k| < 2^16) the reduction's
// absolute error is below 1e-31, i.e. below 2^-70 relative wherever
// |hi| ≥ 2^-30; the lanes outside (|x| > 1e5, ∞, NaN, and x within 2^-30 of
// a nonzero multiple of π/2: rare) take the C library's sine and cosine.
template <typename T>
void SinCos(const T& x, T* sin_x, T* cos_x) {
  constexpr double kPiOver4 = 0x1.921fb54442d18p-1;
  constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
  constexpr double kC1 = 0x1.921fb544p+0;        // π/2 to 33 bits
  constexpr double kC2 = 0x1.0b4611a6p-34;       // the next 33 bits
  constexpr double kC3 = 0x1.3198a2e037073p-69;  // the next 53
  constexpr double kShifter = 0x1.8p52;          // x + 1.5·2^52 − 1.5·2^52 rounds to an integer
  constexpr double kReducedRange = 1e5;
  constexpr double kTinyReduced = 0x1p-30;
  const auto direct = Abs(x) <= kPiOver4;
  T s, c;
  if (AllOf(direct)) {
    ReducedSinCos(x, T(0.0), &s, &c);
  } else {
    const T shifted = x * kTwoOverPi + kShifter;
    const T k = shifted - kShifter;
    // x − k C1 and k C2 exact; TwoSum of their difference, then − k C3.
    const T t = x - k * kC1;
    const T p = k * kC2;
    const T r = t - p;
    const T back = r - t;
    const T e = (t - (r - back)) + (-p - back);
    const T y = e - k * kC3;
    const T hi = r + y;
    const T lo = (r - hi) + y;
    T rs, rc;
    ReducedSinCos(Select(direct, x, hi), Select(direct, T(0.0), lo), &rs, &rc);
    // Quadrant k mod 4 (the low bits of the shifted sum; 1.5·2^52 ≡ 0 mod 4):
    // sin x = sin r, cos r, −sin r, −cos r and cos x = cos r, −sin r, −cos r, sin r.
    const auto quadrant = BitsOf(Select(direct, T(kShifter), shifted));
    const auto swap = NonZero(quadrant & 1);
    s = FromBits(BitsOf(Select(swap, rc, rs)) ^ ((quadrant & 2) << 62));
    c = FromBits(BitsOf(Select(swap, rs, rc)) ^ (((quadrant + 1) & 2) << 62));
    const Mask<T> in_range = Abs(x) <= kReducedRange;
    const Mask<T> tiny = Abs(hi) < kTinyReduced;
    const Mask<T> reduced_badly = (!in_range) | ((!direct) & tiny);
    if (AnyOf(reduced_badly)) {
      T ls, lc;
      LibmSinCos(x, &ls, &lc);
      s = Select(reduced_badly, ls, s);
      c = Select(reduced_badly, lc, c);
    }
  }
  // sin(±0) = ±0 (the polynomial's sum would give +0 for −0).
  *sin_x = Select(x == 0.0, x, s);
  *cos_x = c;
}

}  // namespace ATLAS_LANES_ISA
}  // namespace atlas::lanes

#endif  // ATLAS_CORE_LANE_MATH_H_
