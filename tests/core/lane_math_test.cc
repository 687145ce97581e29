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

TEST(LaneMath, EveryLevelComputesTheScalarLibraryBits) {
  // Each lane of every level's vectors is the C library's scalar result:
  // small and large angles, each quadrant, huge and non-finite values;
  // logarithms of subnormals, 0, negatives, ∞.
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
      const double ss = std::sin(x[k]), cc = std::cos(x[k]), ll = std::log(x[k]);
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
