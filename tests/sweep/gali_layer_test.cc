// The optional GALI layer of the sweep: off by default, and when on it adds
// its columns without moving any other value by a bit (fixed step).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "sweep/cell.h"
#include "sweep/config.h"

namespace atlas {
namespace {

SweepConfig Small() {
  SweepConfig config;
  config.nx = 4;
  config.ny = 4;
  config.samples = 3;
  config.time = 40;
  config.balance_layer = false;
  return config;
}

TEST(GaliLayer, OffByDefaultLeavesItsColumnsMissing) {
  const SweepConfig config = Small();
  EXPECT_FALSE(config.gali_layer);
  CellEvaluator evaluator(config);
  const CellResult cell = evaluator.Evaluate(0, 1, 2);
  EXPECT_TRUE(std::isnan(cell.Get(Col("gali_aligned_fraction"))));
  EXPECT_TRUE(std::isnan(cell.GetSample(Col("sample_gali"), 0)));
  EXPECT_EQ(LayerState(config, "gali"), "off");
}

TEST(GaliLayer, AddsItsColumnsAndChangesNothingElse) {
  // lie_poisson4: GALI's vectors are columns of their own in the same tangent
  // map, so every other value of the cell is the same double.
  SweepConfig config = Small();
  CellEvaluator without(config);
  const CellResult a = without.Evaluate(0, 1, 2);
  config.gali_layer = true;
  config.gali_k = 3;
  CellEvaluator with(config);
  const CellResult b = with.Evaluate(0, 1, 2);
  for (int s = 0; s < config.samples; ++s) {
    EXPECT_EQ(a.GetSample(Col("sample_mle"), s), b.GetSample(Col("sample_mle"), s));
    EXPECT_EQ(a.GetSample(Col("sample_megno"), s), b.GetSample(Col("sample_megno"), s));
    EXPECT_EQ(a.GetSample(Col("sample_rqa_det"), s), b.GetSample(Col("sample_rqa_det"), s));
    const double gali = b.GetSample(Col("sample_gali"), s);
    EXPECT_GE(gali, 0.0);  // a volume of unit vectors: in [0, 1]
    EXPECT_LE(gali, 1.0);
    const double t = b.GetSample(Col("sample_gali_alignment_time"), s);
    EXPECT_GT(t, 0.0);
    EXPECT_LE(t, config.time);
  }
  EXPECT_EQ(a.Get(Col("mle_mean")), b.Get(Col("mle_mean")));
  const double fraction = b.Get(Col("gali_aligned_fraction"));
  EXPECT_GE(fraction, 0.0);
  EXPECT_LE(fraction, 1.0);
  // The fraction counts samples aligned before T (n_ok = 3: multiples of 1/3).
  EXPECT_NEAR(fraction * 3, std::round(fraction * 3), 1e-12);
  EXPECT_EQ(LayerState(config, "gali"), "on");
}

TEST(GaliLayer, NeedsTheIndicatorLayerAndAValidK) {
  SweepConfig config;
  std::string error;
  const std::string text = "[layers]\nindicators = false\ngali = true\n";
  EXPECT_FALSE(LoadSweepConfig(text, "mine.toml", {}, &config, &error));
  EXPECT_NE(error.find("layers.gali"), std::string::npos) << error;
  EXPECT_FALSE(LoadSweepConfig("", "mine.toml", {"indicators.gali_k=5"}, &config, &error));
  EXPECT_NE(error.find("indicators.gali_k"), std::string::npos) << error;
  EXPECT_TRUE(LoadSweepConfig("", "mine.toml", {"layers.gali=true"}, &config, &error)) << error;
  EXPECT_TRUE(config.gali_layer);
}

}  // namespace
}  // namespace atlas
