#include "figures/colour_scale.h"

#include <gtest/gtest.h>

#include <cmath>

namespace atlas {
namespace {

TEST(Percentile, LinearBetweenOrderStatistics) {
  // Type 7: h = (n − 1)·q/100; [1, 2, 3, 4] at q = 50: h = 1.5 → 2.5;
  // at q = 2: h = 0.06 → 1.06; the ends are the extremes.
  EXPECT_DOUBLE_EQ(Percentile({4, 1, 3, 2}, 50), 2.5);
  EXPECT_DOUBLE_EQ(Percentile({4, 1, 3, 2}, 2), 1.06);
  EXPECT_DOUBLE_EQ(Percentile({4, 1, 3, 2}, 0), 1);
  EXPECT_DOUBLE_EQ(Percentile({4, 1, 3, 2}, 100), 4);
  EXPECT_TRUE(std::isnan(Percentile({}, 50)));
}

TEST(ColourScale, RobustLimitsIgnoreTheExtremeFewAndSayWhere) {
  // 0.00, 0.01, …, 0.99 and one outlier 50 (101 values): the 2nd and 98th
  // percentiles are order statistics h = 100·0.02 = 2 and h = 98, i.e. 0.02
  // and 0.98, far from 50.
  std::vector<double> values;
  for (int k = 0; k < 100; ++k) values.push_back(k / 100.0);
  values.push_back(50);
  const ColourScale s = ChooseColourScale(values, {});
  EXPECT_NEAR(s.lo, 0.02, 1e-15);
  EXPECT_NEAR(s.hi, 0.98, 1e-15);
  EXPECT_TRUE(s.clipped_low && s.clipped_high);
  EXPECT_EQ(s.note, "2\u201398 % of physical cells");
  EXPECT_EQ(s.map, &Viridis());  // one sign: sequential
  EXPECT_FALSE(s.discrete);
}

TEST(ColourScale, DivergingOnlyWhenTheDataChangeSign) {
  const ColourScale positive =
      ChooseColourScale(std::vector<double>{0.7, 1.0, 2.0}, {.percentiles = {0, 100}});
  EXPECT_EQ(positive.map, &Viridis());
  EXPECT_DOUBLE_EQ(positive.lo, 0.7);  // not stretched to 0 or ±2
  EXPECT_DOUBLE_EQ(positive.hi, 2.0);
  const ColourScale signed_ =
      ChooseColourScale(std::vector<double>{-1, 0.5, 3}, {.percentiles = {0, 100}});
  EXPECT_EQ(signed_.map, &CoolWarm());
  EXPECT_DOUBLE_EQ(signed_.lo, -3);  // symmetric: 0 at the neutral centre
  EXPECT_DOUBLE_EQ(signed_.hi, 3);
  EXPECT_DOUBLE_EQ(signed_.Position(0), 0.5);
}

TEST(ColourScale, ConfigLimitsAndColourMapWin) {
  ColourScaleSpec spec;
  spec.limits = std::make_pair(0.0, 0.3);
  spec.colormap = "cool-warm";
  const ColourScale s = ChooseColourScale(std::vector<double>{0.1, 0.5}, spec);
  EXPECT_EQ(s.map, &CoolWarm());
  EXPECT_DOUBLE_EQ(s.lo, 0.0);
  EXPECT_DOUBLE_EQ(s.hi, 0.3);
  EXPECT_TRUE(s.clipped_high);
  EXPECT_EQ(s.note, "limits set in the config");
}

TEST(ColourScale, CountsGetOneBlockPerInteger) {
  const ColourScale s =
      ChooseColourScale(std::vector<double>{2, 5, 3, 2}, {.values = LayerValues::kInteger});
  ASSERT_TRUE(s.discrete);
  EXPECT_EQ(s.levels, (std::vector<double>{2, 3, 4, 5}));  // every integer between, 4 unseen
  // Block k of 4 has its centre at (k + ½)/4 and the map at k/3.
  EXPECT_DOUBLE_EQ(s.Position(3), 1.5 / 4);
  const Rgb c = s.ColourOf(3), want = Viridis().Map(1.0 / 3);
  EXPECT_FLOAT_EQ(c.r, want.r);
  EXPECT_FLOAT_EQ(c.g, want.g);
}

TEST(ColourScale, FractionsOfNSamplesGetNPlusOneBlocks) {
  ColourScaleSpec spec{
      .values = LayerValues::kFraction, .natural_limits = std::make_pair(0.0, 1.0), .samples = 4};
  const ColourScale s = ChooseColourScale(std::vector<double>{0, 0.25, 1, 0.75}, spec);
  ASSERT_TRUE(s.discrete);
  EXPECT_EQ(s.levels, (std::vector<double>{0, 0.25, 0.5, 0.75, 1}));
  EXPECT_EQ(s.note, "of 4 samples per cell");
  // A value that is no k/4 (a cell with a blown-up sample: 1/3): continuous
  // over the fraction's natural [0, 1], no note.
  const ColourScale c = ChooseColourScale(std::vector<double>{0, 1.0 / 3, 1}, spec);
  EXPECT_FALSE(c.discrete);
  EXPECT_DOUBLE_EQ(c.lo, 0);
  EXPECT_DOUBLE_EQ(c.hi, 1);
  EXPECT_EQ(c.note, "");
}

TEST(ColourScale, EveryLevelGetsItsBlockHoweverMany) {
  // The default atlas's 16 samples per cell: the chaotic fraction takes
  // k/16, k = 0…16, so 17 blocks (a cap of 16 levels made it continuous).
  std::vector<double> sixteenths;
  for (int k = 0; k <= 16; k += 2) sixteenths.push_back(k / 16.0);  // every level need not occur
  const ColourScaleSpec fraction{
      .values = LayerValues::kFraction, .natural_limits = std::make_pair(0.0, 1.0), .samples = 16};
  const ColourScale f = ChooseColourScale(sixteenths, fraction);
  ASSERT_TRUE(f.discrete);
  ASSERT_EQ(f.levels.size(), 17u);
  EXPECT_DOUBLE_EQ(f.levels[1], 1.0 / 16);
  EXPECT_EQ(f.note, "of 16 samples per cell");
  // A count from 0 to 40: 41 blocks, one per integer.
  const ColourScale c =
      ChooseColourScale(std::vector<double>{0, 40, 17}, {.values = LayerValues::kInteger});
  ASSERT_TRUE(c.discrete);
  EXPECT_EQ(c.levels.size(), 41u);
  // Limits set in the config: continuous, as they say.
  ColourScaleSpec limited = fraction;
  limited.limits = std::make_pair(0.0, 0.5);
  EXPECT_FALSE(ChooseColourScale(sixteenths, limited).discrete);
}

}  // namespace
}  // namespace atlas
