#include "sweep/evaluation/intervals.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/counter_rng.h"

namespace atlas {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// 3 chaotic of 16 samples, by hand with z = 1.959963984540054:
//   z² = 3.841458820694125, k + z²/2 = 4.920729410347063,
//   k(n − k)/n + z²/4 = 39/16 + 0.960364705173531 = 3.397864705173531,
//   its root 1.843329787415570, times z: 3.612859994964392, n + z² = 19.841458820694125,
//   lower = (4.920729410347063 − 3.612859994964392)/19.841458820694125 = 0.0659159907142814,
//   upper = (4.920729410347063 + 3.612859994964392)/19.841458820694125 = 0.4300888096197414.
// (40-digit decimal arithmetic gives the same to the digits written.) The
// centre and the half-width each carry about 2 ulps of rounding (z², the
// divisions, the sum, the root, the product); the upper bound is within 4
// ulps; the lower bound's difference 1.31 of 4.92 and 3.61 scales that error
// by (4.92 + 3.61)/1.31 ≈ 6.5, so within 16 ulps.
TEST(WilsonInterval, ThreeOfSixteenByHand) {
  const Interval w = WilsonInterval(3, 16);
  EXPECT_NEAR(w.lower, 0.0659159907142814, 16 * kEps * 0.0659159907142814);
  EXPECT_NEAR(w.upper, 0.4300888096197414, 4 * kEps * 0.4300888096197414);
  EXPECT_LT(w.lower, 3.0 / 16);  // the estimate lies inside
  EXPECT_GT(w.upper, 3.0 / 16);
}

// At k = n the formula reads (n + z²/2 − z·z/2)/(n + z²) = n/(n + z²) below
// and 1 above: 4/(4 + z²) = 0.5101091635454027 (by hand; 40 digits agree).
// At k = 0 it is 0 below and z²/(n + z²) above, exactly 1 − the other.
TEST(WilsonInterval, EndsOfTheRangeAreExact) {
  const Interval all = WilsonInterval(4, 4);
  EXPECT_EQ(all.upper, 1.0);
  EXPECT_NEAR(all.lower, 0.5101091635454027, 4 * kEps);
  const Interval none = WilsonInterval(0, 4);
  EXPECT_EQ(none.lower, 0.0);
  EXPECT_NEAR(none.upper, 1 - 0.5101091635454027, 4 * kEps);
  // One sample: the interval of 1 of 1 is [1/(1 + z²), 1] = [0.2065…, 1].
  EXPECT_NEAR(WilsonInterval(1, 1).lower, 1 / (1 + kNormalQuantile975 * kNormalQuantile975),
              4 * kEps);
}

// The Wilson interval of k of n mirrors that of n − k: lower(k) = 1 −
// upper(n − k), within the few ulps of the two roundings of each bound.
TEST(WilsonInterval, MirrorsAtTheComplement) {
  for (int k = 0; k <= 16; ++k) {
    const Interval w = WilsonInterval(k, 16), mirror = WilsonInterval(16 - k, 16);
    EXPECT_NEAR(w.lower, 1 - mirror.upper, 4 * kEps) << k;
    EXPECT_LE(w.lower, k / 16.0);
    EXPECT_GE(w.upper, k / 16.0);
  }
}

TEST(WilsonInterval, RefusesCountsOutsideTheTrials) {
  EXPECT_THROW(WilsonInterval(3, 0), std::logic_error);
  EXPECT_THROW(WilsonInterval(5, 4), std::logic_error);
  EXPECT_THROW(WilsonInterval(-1, 4), std::logic_error);
}

// {1, 2, 3, 4}: mean 2.5, Σ (x − 2.5)² = 2.25 + 0.25 + 0.25 + 2.25 = 5,
// s² = 5/3, SE = √(5/3/4) = √(5/12) = 0.6454972243679028 (40 digits agree);
// within 2 ulps (two roundings before the root, which halves them).
TEST(StandardErrorOfMean, OfOneToFourByHand) {
  EXPECT_NEAR(StandardErrorOfMean(5.0, 4), 0.6454972243679028, 2 * kEps);
  EXPECT_TRUE(std::isnan(StandardErrorOfMean(0.0, 1)));  // no spread of one
}

// The documented layout: key (seed low word, seed high word), counter
// (i, j, 2³¹ + panel, block), two 64-bit words per block, index ⌊w·n/2⁶⁴⌋.
TEST(BootstrapStream, IsThePhiloxBlockOfItsDocumentedCounter) {
  const std::uint64_t seed = 0x0000000500000007ull;  // both key words non-zero
  BootstrapStream stream(seed, /*panel=*/1, /*i=*/3, /*j=*/4);
  for (std::uint32_t block = 0; block < 3; ++block) {
    const PhiloxCounter words = Philox4x32({3, 4, 0x80000001u, block}, {7, 5});
    for (int half = 0; half < 2; ++half) {
      const std::uint64_t w =
          (static_cast<std::uint64_t>(words[2 * half]) << 32) | words[2 * half + 1];
      // ⌊w·16/2⁶⁴⌋ = ⌊w/2⁶⁰⌋: the word's top 4 bits.
      const auto expected = static_cast<std::uint32_t>(w >> 60);
      EXPECT_EQ(stream.NextIndex(16), expected) << block << " " << half;
    }
  }
}

TEST(BootstrapStream, DependsOnEveryPartOfItsKey) {
  auto first = [](std::uint64_t seed, std::uint32_t panel, std::uint32_t i, std::uint32_t j) {
    // n = 2³¹: the index is the word's top 31 bits, so two streams that agree are the same.
    return BootstrapStream(seed, panel, i, j).NextIndex(0x80000000u);
  };
  const std::uint32_t base = first(7, 0, 3, 4);
  EXPECT_EQ(base, first(7, 0, 3, 4));
  EXPECT_NE(base, first(8, 0, 3, 4));
  EXPECT_NE(base, first(7, 1, 3, 4));
  EXPECT_NE(base, first(7, 0, 4, 4));
  EXPECT_NE(base, first(7, 0, 3, 5));
  EXPECT_NE(base, first(7 + (1ull << 32), 0, 3, 4));
}

// Pearson's χ² of 32000 indices in {0, …, 15} (2000 expected per index),
// fixed seed 1 and cell (0, 3, 4): 15 degrees of freedom, and at α = 0.001
// the critical value is 37.70 (a table of χ²₁₅).
TEST(BootstrapStream, IndicesAreUniformByPearsonsChiSquare) {
  BootstrapStream stream(1, 0, 3, 4);
  std::vector<int> counts(16, 0);
  for (int k = 0; k < 32000; ++k) ++counts[stream.NextIndex(16)];
  double chi2 = 0;
  for (int c : counts) chi2 += (c - 2000.0) * (c - 2000.0) / 2000.0;
  EXPECT_LT(chi2, 37.70);
}

// The intervals recomputed here from the stream itself: the resamples drawn
// resample by resample, the k-th index of each taken by both columns, each
// mean summed in draw order, all of them sorted (not selected), the 50th
// smallest and the 50th largest: the same bits.
TEST(BootstrapMeanIntervals, AreTheRankedResampledMeansOfTheStream) {
  const std::vector<double> values{0.02, 0.03, 0.025, 0.31, 0.018, 0.027, 0.29, 0.022};
  // A second column of the same 8 samples: its own values, the same resamples.
  const std::vector<double> other{5.1, 4.9, 5.3, 12.0, 5.0, 4.8, 11.5, 5.2};
  const int n = static_cast<int>(values.size());
  BootstrapStream stream(11, 1, 5, 6);
  std::vector<double> means, other_means;
  for (int b = 0; b < 1999; ++b) {  // B = 1999 resamples
    double sum = 0, other_sum = 0;
    for (int k = 0; k < n; ++k) {
      const std::uint32_t index = stream.NextIndex(n);
      sum += values[index];
      other_sum += other[index];
    }
    means.push_back(sum / n);
    other_means.push_back(other_sum / n);
  }
  std::sort(means.begin(), means.end());
  std::sort(other_means.begin(), other_means.end());
  const std::vector<std::vector<double>> columns{values, other};
  const std::vector<Interval> got =
      BootstrapMeanIntervals(11, {.panel = 1, .i = 5, .j = 6}, columns);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].lower, means[49]);    // rank 50 = (1999 + 1)·0.025
  EXPECT_EQ(got[0].upper, means[1949]);  // rank 1950: the 50th largest
  EXPECT_EQ(got[1].lower, other_means[49]);
  EXPECT_EQ(got[1].upper, other_means[1949]);
  // A column alone draws the same resamples as beside another.
  const std::vector<std::vector<double>> alone{values};
  const std::vector<Interval> single =
      BootstrapMeanIntervals(11, {.panel = 1, .i = 5, .j = 6}, alone);
  EXPECT_EQ(single[0].lower, got[0].lower);
  EXPECT_EQ(single[0].upper, got[0].upper);
  // Every resampled mean lies within the values' range, and this skewed set's
  // interval is skewed too: longer above its mean than below.
  const double mean = 0.742 / 8;  // Σ values = 0.742
  EXPECT_GE(got[0].lower, 0.018);
  EXPECT_LE(got[0].upper, 0.31);
  EXPECT_GT(got[0].upper - mean, mean - got[0].lower);
}

TEST(BootstrapMeanIntervals, RefusesColumnsOfUnequalOrTooFewValues) {
  const std::vector<std::vector<double>> unequal{{1, 2, 3, 4}, {1, 2, 3}};
  EXPECT_THROW(BootstrapMeanIntervals(1, {.panel = 0, .i = 0, .j = 0}, unequal), std::logic_error);
  const std::vector<std::vector<double>> one{{1}};  // one value has no spread to resample
  EXPECT_THROW(BootstrapMeanIntervals(1, {.panel = 0, .i = 0, .j = 0}, one), std::logic_error);
  const std::vector<std::vector<double>> four{{1, 2, 3, 4}};
  EXPECT_THROW(BootstrapMeanIntervals(1, {.panel = 0, .i = -1, .j = 0}, four),
               std::logic_error);  // no such cell
}

}  // namespace
}  // namespace atlas
