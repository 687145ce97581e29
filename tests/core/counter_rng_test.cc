#include "core/counter_rng.h"

#include <gtest/gtest.h>

#include <cmath>

namespace atlas {
namespace {

// Known-answer vectors of Philox4x32-10 from the Random123 distribution
// (kat_vectors, Salmon et al. 2011): zero, all-ones and the digits of π.
TEST(Philox4x32, MatchesRandom123KnownAnswers) {
  EXPECT_EQ(Philox4x32({0, 0, 0, 0}, {0, 0}),
            (PhiloxCounter{0x6627e8d5u, 0xe169c58du, 0xbc57ac4cu, 0x9b00dbd8u}));
  EXPECT_EQ(
      Philox4x32({0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu}, {0xffffffffu, 0xffffffffu}),
      (PhiloxCounter{0x408f276du, 0x41c83b0eu, 0xa20bc7c6u, 0x6d5451fdu}));
  EXPECT_EQ(
      Philox4x32({0x243f6a88u, 0x85a308d3u, 0x13198a2eu, 0x03707344u}, {0xa4093822u, 0x299f31d0u}),
      (PhiloxCounter{0xd16cfe09u, 0x94fdccebu, 0x5001e420u, 0x24126ea1u}));
}

TEST(SampleStream, IsAPureFunctionOfSeedCellAndSample) {
  SampleStream a(7, 3, 4, 5), b(7, 3, 4, 5);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(a.NextUniform(), b.NextUniform());
  // Changing any one coordinate of the key changes the stream.
  const double first = SampleStream(7, 3, 4, 5).NextUniform();
  EXPECT_NE(first, SampleStream(8, 3, 4, 5).NextUniform());
  EXPECT_NE(first, SampleStream(7, 4, 4, 5).NextUniform());
  EXPECT_NE(first, SampleStream(7, 3, 5, 5).NextUniform());
  EXPECT_NE(first, SampleStream(7, 3, 4, 6).NextUniform());
  // The high word of a 64-bit seed matters too.
  EXPECT_NE(first, SampleStream(7 + (1ull << 32), 3, 4, 5).NextUniform());
}

TEST(UnitInterval, CoversZeroToJustBelowOne) {
  EXPECT_EQ(UnitInterval(0), 0.0);
  // All 53 bits set: 1 − 2⁻⁵³, the largest double below 1.
  EXPECT_EQ(UnitInterval(~0ull), 1.0 - 0x1.0p-53);
}

// Moments of the uniform distribution on S²: E[n] = 0, E[n nᵀ] = 1/3·Id.
// With N samples the standard error of a component mean is √(1/(3N)); of a
// mean of z², √((E z⁴ − 1/9)/N) = √((1/5 − 1/9)/N) = √(4/(45N)); of a mean
// of xy, √(E x²y²/N) = √(1/(15N)). Five standard errors: a false alarm has
// probability below 10⁻⁵ per moment (and the stream is fixed anyway).
TEST(SampleStream, IsUniformOnTheSphereByItsMoments) {
  const int n = 200000;
  Vec3 mean = Vec3::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  double max_norm_error = 0;
  for (int k = 0; k < n; ++k) {
    const Vec3 v =
        SampleStream(1, static_cast<std::uint32_t>(k % 100), static_cast<std::uint32_t>(k / 100), 0)
            .NextOnSphere();
    max_norm_error = std::fmax(max_norm_error, std::fabs(v.norm() - 1.0));
    mean += v;
    second += v * v.transpose();
  }
  mean /= n;
  second /= n;
  EXPECT_LT(max_norm_error, 1e-15);  // a few ulps of 1
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(mean[a], 0.0, 5 * std::sqrt(1.0 / (3.0 * n))) << "component " << a;
    EXPECT_NEAR(second(a, a), 1.0 / 3.0, 5 * std::sqrt(4.0 / (45.0 * n))) << "component " << a;
    for (int b = a + 1; b < 3; ++b) {
      EXPECT_NEAR(second(a, b), 0.0, 5 * std::sqrt(1.0 / (15.0 * n))) << a << "," << b;
    }
  }
}

// Archimedes: the area of a zone of S² is proportional to its height, so
// the fraction of points with z in the top tenth [0.8, 1] is 1/10, with
// binomial standard error √(0.1·0.9/N).
TEST(SampleStream, PutsAreaProportionalShareInAPolarCap) {
  const int n = 100000;
  int in_cap = 0;
  for (int k = 0; k < n; ++k) {
    SampleStream stream(3, 0, 0, static_cast<std::uint32_t>(k));
    if (stream.NextOnSphere()[2] >= 0.8) ++in_cap;
  }
  EXPECT_NEAR(static_cast<double>(in_cap) / n, 0.1, 5 * std::sqrt(0.09 / n));
}

}  // namespace
}  // namespace atlas
