#include "core/lane_math.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "core/batch.h"
#include "core/batch_internal.h"
#include "core/splitting_kernel.h"

namespace atlas {
namespace {

// Uniform in [lo, hi) from the generator's bits (our own transform, the same
// on every standard library).
double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1p-53);
}

// |got − want| in units of the last place of want (long double reference:
// 64-bit significand, 11 bits beyond double, so the reference's own error is
// below 0.001 ulp of a double).
double UlpError(double got, long double want) {
  const double w = static_cast<double>(want);
  const double ulp = std::nextafter(std::fabs(w), HUGE_VAL) - std::fabs(w);
  return static_cast<double>(std::fabs(static_cast<long double>(got) - want) / ulp);
}

TEST(AngleSinCos, SmallAnglesWithinOneUlpAndLargeOnesTakeTheGeneralPath) {
  // |θ| < 1/4: Taylor to θ¹³ (sin) and θ¹² (cos), truncation < 1e-19; the
  // two roundings of θ·P(θ²) make ≤ 1 ulp. |θ| ≥ 1/4 is the C library's.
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
  for (double theta : {0.25, -0.3, 2.0, 1e3}) {
    double s, c, gs, gc;
    splitting::AngleSinCos(theta, &s, &c);
    gs = std::sin(theta);
    gc = std::cos(theta);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(s), std::bit_cast<std::uint64_t>(gs)) << theta;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(c), std::bit_cast<std::uint64_t>(gc)) << theta;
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
  std::printf("ln: max error %.3f ulp\n", worst);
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
  // Each lane of every level's vectors is the scalar result: the C
  // library's sine and cosine, the project's Log — small and large angles,
  // each quadrant, huge and non-finite values; logarithms of subnormals, 0,
  // negatives, ∞.
  std::mt19937_64 rng(14);
  std::vector<double> x = {
      0.0, -0.0, 0.1,   -0.2,     0.7853981633974483, 1.0, 2.0,      3.0,      4.0, -5.0,
      1e5, -1e5, 1e300, HUGE_VAL, -HUGE_VAL,          NAN, 4.9e-324, 2.2e-308, -1.0};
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
      const double ss = std::sin(x[k]), cc = std::cos(x[k]), ll = lanes::Log(x[k]);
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
