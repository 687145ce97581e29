#include "core/lane_math.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/batch.h"
#include "core/batch_internal.h"
#include "core/splitting_kernel.h"
#include "tests/core/uniform.h"

namespace atlas {
namespace {

using testing::Uniform;

// |got − want| in units of the last place of want (long double reference:
// 64-bit significand, 11 bits beyond double, so the reference's own error is
// below 0.001 ulp of a double).
double UlpError(double got, long double want) {
  const double w = static_cast<double>(want);
  const double ulp = std::nextafter(std::fabs(w), HUGE_VAL) - std::fabs(w);
  return static_cast<double>(std::fabs(static_cast<long double>(got) - want) / ulp);
}

TEST(AngleSinCos, SmallAnglesWithinOneUlpAndLargeOnesAreTheProjectsSinCos) {
  // |θ| < 1/4: Taylor to θ¹³ (sin) and θ¹² (cos), truncation < 1e-19, the
  // brackets by Estrin's scheme, their rounding scaled by θ² ≤ 1/16: ≤ 1 ulp.
  // |θ| ≥ 1/4 is lanes::SinCos, bit for bit.
  std::mt19937_64 rng(12);
  double worst = 0;
  for (int k = 0; k < 200000; ++k) {
    const double theta = Uniform(rng, -0.25, 0.25);
    double s, c;
    splitting::AngleSinCos(theta, &s, &c);
    worst = std::max({worst, UlpError(s, sinl(static_cast<long double>(theta))),
                      UlpError(c, cosl(static_cast<long double>(theta)))});
  }
  EXPECT_LE(worst, 1.0);
  ::testing::Test::RecordProperty("max_ulp", std::to_string(worst));
  for (double theta : {0.25, -0.3, 2.0, 1e3}) {
    double s, c, gs, gc;
    splitting::AngleSinCos(theta, &s, &c);
    lanes::SinCos(theta, &gs, &gc);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(s), std::bit_cast<std::uint64_t>(gs)) << theta;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(c), std::bit_cast<std::uint64_t>(gc)) << theta;
  }
}

// The largest error of lanes::SinCos against sinl/cosl over the arguments.
double WorstSinCosUlp(const std::vector<double>& xs) {
  double worst = 0;
  for (double x : xs) {
    double s, c;
    lanes::SinCos(x, &s, &c);
    const long double lx = x;
    worst = std::max({worst, UlpError(s, sinl(lx)), UlpError(c, cosl(lx))});
  }
  return worst;
}

TEST(LaneSinCos, WithinOneUlpOfTheLongDoubleSineAndCosine) {
  // The project's own sine and cosine (core/lane_math.h) against sinl/cosl
  // (64-bit significand; their reduction is exact), 10⁶ arguments per range:
  // [−π/4, π/4] (no reduction), |x| ≤ 10 and ≤ 1e5 (Cody–Waite with π/2 in
  // three parts), and within 1e-6 of the multiples kπ/2, k ≤ 1000, where
  // the reduced argument is small and the reduction's accuracy shows.
  // Measured on x86-64: max 0.706 ulp (direct), 0.712 (|x| ≤ 10), 0.715
  // (|x| ≤ 1e5), 0.500 (near kπ/2); a correctly rounded function gives
  // ≤ 0.5, the bound asked is 1 ulp. (The reduction's absolute error,
  // below 1e-31, is 2^-70 of the smallest reduced argument it keeps, 2^-30.)
  constexpr int kPerRange = 1000000;
  std::mt19937_64 rng(18);
  std::vector<double> direct, medium, large, near_axes;
  for (int k = 0; k < kPerRange; ++k) {
    direct.push_back(Uniform(rng, -0.7853981633974483, 0.7853981633974483));
    medium.push_back(Uniform(rng, -10, 10));
    large.push_back(Uniform(rng, -1e5, 1e5));
    const double axis = static_cast<double>(rng() % 1001) * 1.5707963267948966192L;
    near_axes.push_back(axis + Uniform(rng, -1e-6, 1e-6));
  }
  const double worst_direct = WorstSinCosUlp(direct), worst_medium = WorstSinCosUlp(medium),
               worst_large = WorstSinCosUlp(large), worst_near = WorstSinCosUlp(near_axes);
  // Kept in the test's XML report (--gtest_output=xml), not printed.
  for (const auto& [range, worst] : {std::pair{"max_ulp_direct", worst_direct},
                                     {"max_ulp_medium", worst_medium},
                                     {"max_ulp_large", worst_large},
                                     {"max_ulp_near_axes", worst_near}}) {
    ::testing::Test::RecordProperty(range, std::to_string(worst));
  }
  EXPECT_LE(worst_direct, 1.0);
  EXPECT_LE(worst_medium, 1.0);
  EXPECT_LE(worst_large, 1.0);
  EXPECT_LE(worst_near, 1.0);
  // ±0 keep their sign in sin and give cos = 1; the doubles nearest π/2, π
  // and 1e5·π/2 (reduced argument ~1e-17 … 1e-12: the C library's lanes below
  // 2^-30, bitwise) and beyond the reduced range, ∞ and NaN, as the C library.
  double s, c;
  lanes::SinCos(0.0, &s, &c);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(s), std::bit_cast<std::uint64_t>(0.0));
  EXPECT_EQ(c, 1.0);
  lanes::SinCos(-0.0, &s, &c);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(s), std::bit_cast<std::uint64_t>(-0.0));
  EXPECT_EQ(c, 1.0);
  for (double x : {1.5707963267948966, 3.141592653589793, -4.71238898038469, 157079.63267948967,
                   1e5 + 1, -2e5, 1e22, 1e300}) {
    lanes::SinCos(x, &s, &c);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(s), std::bit_cast<std::uint64_t>(std::sin(x))) << x;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(c), std::bit_cast<std::uint64_t>(std::cos(x))) << x;
  }
  for (double x : {HUGE_VAL, -HUGE_VAL, static_cast<double>(NAN)}) {
    lanes::SinCos(x, &s, &c);
    EXPECT_TRUE(std::isnan(s) && std::isnan(c)) << x;
  }
  // The mean error, not only the largest: a fixed bias of sin² + cos² − 1
  // turns each rotation of the step into a drift of |Γ| (with the rounding
  // errors of 1/6 and of a truncated tail left in, the mean was +0.016 ulp
  // on [0.7, 0.75) and drifted |Γ| by 8e-12 over 10⁶ steps). Measured
  // |mean| ≤ 0.0005 ulp of 1 in every band below, as the C library's;
  // asked: below 0.002 (2·10⁵ arguments a band, so the mean's own scatter
  // is ~0.3/√(2·10⁵) ≈ 0.0007).
  for (double band : {0.25, 0.5, 0.7, 1.0, 2.0, 3.0}) {
    long double bias = 0;
    constexpr int kPerBand = 200000;
    for (int k = 0; k < kPerBand; ++k) {
      const double x = Uniform(rng, band, band + 0.05);
      lanes::SinCos(x, &s, &c);
      bias += (static_cast<long double>(s) * s + static_cast<long double>(c) * c - 1) / 0x1p-52L;
    }
    EXPECT_LT(std::fabs(static_cast<double>(bias / kPerBand)), 0.002) << band;
  }
  // Exact quadrant values: sin(kπ/2 + r) for the same small r in the four
  // quadrants, against the long double reference (≤ 1 ulp each).
  for (int k = -8; k <= 8; ++k) {
    const double x = static_cast<double>(k * 1.5707963267948966192L + 0.3L);
    lanes::SinCos(x, &s, &c);
    EXPECT_LE(UlpError(s, sinl(static_cast<long double>(x))), 1.0) << x;
    EXPECT_LE(UlpError(c, cosl(static_cast<long double>(x))), 1.0) << x;
  }
}

TEST(LaneLog, WithinOneUlpOfTheLongDoubleLogarithm) {
  // The project's own ln (core/lane_math.h), against logl: log-uniform over
  // [1e-300, 1e300] (every exponent, subnormals aside), uniform over
  // [1/2, 2] (the tangent's norm between renormalisations, where ln is
  // smallest and the relative error largest) and the hardest band
  // 1 ± 2⁻²⁰. Measured on x86-64 with 10⁶ arguments per range: max 0.81 ulp
  // (on [1/2, 2], near √2/2 where k ln2_hi and the bracket round apart),
  // 0.72 over the wide range, 0.50 near 1; the bound asked is 1 ulp (a
  // correctly rounded function would give ≤ 0.5).
  std::mt19937_64 rng(16);
  double worst = 0;
  for (int k = 0; k < 300000; ++k) {
    const double x = k % 3 == 0   ? std::exp(Uniform(rng, -690, 690))
                     : k % 3 == 1 ? Uniform(rng, 0.5, 2.0)
                                  : 1.0 + Uniform(rng, -0x1p-20, 0x1p-20);
    if (x == 1.0) continue;  // ln 1 = 0 exactly, checked below
    worst = std::max(worst, UlpError(lanes::Log(x), logl(static_cast<long double>(x))));
  }
  EXPECT_LE(worst, 1.0);
  ::testing::Test::RecordProperty("max_ulp", std::to_string(worst));
  // Exact values and the edges: ln 1 = 0, ln 2^k = k ln 2 to the ulp, a
  // subnormal, and the special values as std::log gives them.
  EXPECT_EQ(lanes::Log(1.0), 0.0);
  EXPECT_LE(UlpError(lanes::Log(0x1p-1074), logl(0x1p-1074L)), 1.0);
  EXPECT_LE(UlpError(lanes::Log(1024.0), logl(1024.0L)), 1.0);
  EXPECT_LE(UlpError(lanes::Log(0x1.fffffffffffffp1023), logl(0x1.fffffffffffffp1023L)), 1.0);
  EXPECT_EQ(lanes::Log(0.0), -HUGE_VAL);
  EXPECT_EQ(lanes::Log(-0.0), -HUGE_VAL);
  EXPECT_EQ(lanes::Log(HUGE_VAL), HUGE_VAL);
  EXPECT_TRUE(std::isnan(lanes::Log(-1.0)));
  EXPECT_TRUE(std::isnan(lanes::Log(-HUGE_VAL)));
  EXPECT_TRUE(std::isnan(lanes::Log(NAN)));
}

TEST(LaneMath, EveryLevelComputesTheScalarBits) {
  // Each lane of every level's vectors is the scalar result: the project's
  // SinCos and Log — small and large angles, near and beyond the reduced range,
  // each quadrant, huge and non-finite values; logarithms of subnormals, 0,
  // negatives, ∞.
  std::mt19937_64 rng(14);
  std::vector<double> x = {0.0,
                           -0.0,
                           0.1,
                           -0.2,
                           0.7853981633974483,
                           1.0,
                           2.0,
                           3.0,
                           4.0,
                           -5.0,
                           1e5,
                           -1e5,
                           1e300,
                           HUGE_VAL,
                           -HUGE_VAL,
                           NAN,
                           4.9e-324,
                           2.2e-308,
                           -1.0,
                           1.5707963267948966,
                           3.141592653589793,
                           100001.0,
                           1e22};
  while (x.size() % 64 != 0 || x.size() < 512) {
    const double magnitude = std::exp(Uniform(rng, -20, 20));
    x.push_back(rng() % 2 ? magnitude : -magnitude);
  }
  for (IsaLevel level : AvailableIsaLevels()) {
    const internal::BatchKernel* kernel = internal::KernelOf(level);
    ASSERT_NE(kernel, nullptr);
    const long n = static_cast<long>(x.size());
    std::vector<double> s(n), c(n), l(n);
    kernel->math(x.data(), n, s.data(), c.data(), l.data());
    for (long k = 0; k < n; ++k) {
      double ss, cc;
      lanes::SinCos(x[k], &ss, &cc);
      const double ll = lanes::Log(x[k]);
      EXPECT_EQ(std::bit_cast<std::uint64_t>(s[k]), std::bit_cast<std::uint64_t>(ss))
          << IsaLevelName(level) << " sin " << x[k];
      EXPECT_EQ(std::bit_cast<std::uint64_t>(c[k]), std::bit_cast<std::uint64_t>(cc))
          << IsaLevelName(level) << " cos " << x[k];
      EXPECT_EQ(std::bit_cast<std::uint64_t>(l[k]), std::bit_cast<std::uint64_t>(ll))
          << IsaLevelName(level) << " log " << x[k];
    }
  }
}

}  // namespace
}  // namespace atlas
