#include "core/lane_math.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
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

struct Range {
  double lo, hi;
};

class SinCosAccuracy : public ::testing::TestWithParam<Range> {};

TEST_P(SinCosAccuracy, WithinOneUlpOfLongDouble) {
  // The bound of core/lane_math.h: ≤ 1 ulp for |x| ≤ 10⁵ (the reduction
  // carries r + r_lo; the polynomials' truncation is below 1e-19).
  std::mt19937_64 rng(11);
  double worst_sin = 0, worst_cos = 0;
  for (int k = 0; k < 250000; ++k) {
    const double x = Uniform(rng, GetParam().lo, GetParam().hi);
    double s, c;
    lanes::SinCos(x, &s, &c);
    worst_sin = std::max(worst_sin, UlpError(s, sinl(static_cast<long double>(x))));
    worst_cos = std::max(worst_cos, UlpError(c, cosl(static_cast<long double>(x))));
  }
  EXPECT_LE(worst_sin, 1.0);
  EXPECT_LE(worst_cos, 1.0);
}

INSTANTIATE_TEST_SUITE_P(Ranges, SinCosAccuracy,
                         ::testing::Values(Range{-0.785, 0.785}, Range{-4, 4}, Range{-100, 100},
                                           Range{-1e5, 1e5}));

TEST(SinCos, SpecialValues) {
  double s, c;
  lanes::SinCos(0.0, &s, &c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
  for (double bad : {HUGE_VAL, -HUGE_VAL, static_cast<double>(NAN)}) {
    lanes::SinCos(bad, &s, &c);
    EXPECT_TRUE(std::isnan(s) && std::isnan(c)) << bad;
  }
}

TEST(AngleSinCos, SmallAnglesWithinOneUlpAndLargeOnesTakeTheGeneralPath) {
  // |θ| < 1/4: Taylor to θ¹³ (sin) and θ¹² (cos), truncation < 1e-19; the
  // two roundings of θ·P(θ²) make ≤ 1 ulp. |θ| ≥ 1/4 is SinCos itself.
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
    lanes::SinCos(theta, &gs, &gc);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(s), std::bit_cast<std::uint64_t>(gs)) << theta;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(c), std::bit_cast<std::uint64_t>(gc)) << theta;
  }
}

TEST(Log, WithinOneUlpOverTheWholeRangeSubnormalsIncluded) {
  // fdlibm's arrangement with the Taylor series of R to z¹¹ (truncation below
  // 1e-19 relative): ≤ 1 ulp. Arguments log-uniform over the normal range,
  // near 1 (where ln x is small and the relative error matters most) and
  // subnormal.
  std::mt19937_64 rng(13);
  double worst = 0;
  for (int k = 0; k < 300000; ++k) {
    double x;
    switch (k % 3) {
      case 0:
        x = std::exp(Uniform(rng, -708, 709));
        break;
      case 1:
        x = Uniform(rng, 0.5, 2.0);
        break;
      default:
        x = std::ldexp(Uniform(rng, 0.5, 1.0), -1030 - static_cast<int>(rng() % 40));
    }
    if (x == 1.0) continue;  // ln 1 = 0 exactly, checked below
    worst = std::max(worst, UlpError(lanes::Log(x), logl(static_cast<long double>(x))));
  }
  EXPECT_LE(worst, 1.0);
}

TEST(Log, SpecialValues) {
  EXPECT_EQ(lanes::Log(1.0), 0.0);
  EXPECT_EQ(lanes::Log(0.0), -HUGE_VAL);
  EXPECT_EQ(lanes::Log(HUGE_VAL), HUGE_VAL);
  EXPECT_TRUE(std::isnan(lanes::Log(-1.0)));
  EXPECT_TRUE(std::isnan(lanes::Log(NAN)));
  // ln 2^k = k ln 2: e·ln2_hi is exact and ln2_lo rounds once.
  for (int k : {-1074, -1022, -1, 1, 1023}) {
    EXPECT_LE(UlpError(lanes::Log(std::ldexp(1.0, k)), k * 0.693147180559945309417232121458L), 0.5)
        << k;
  }
}

TEST(LaneMath, EveryLevelComputesTheScalarBits) {
  // Arguments that take every branch: small and large angles, each quadrant,
  // huge and non-finite values; logarithms of subnormals, 0, negatives, ∞.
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
