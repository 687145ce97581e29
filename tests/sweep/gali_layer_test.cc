// The optional GALI layer of the sweep: off by default, and when on it adds
// its columns without moving any other value by a bit (fixed step).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sweep/config/config.h"
#include "sweep/evaluation/cell.h"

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
  const CellResult cell = evaluator.Evaluate({.panel = 0, .i = 1, .j = 2});
  EXPECT_TRUE(std::isnan(cell.Get(Col("gali_aligned_fraction"))));
  EXPECT_TRUE(std::isnan(cell.GetSample(Col("sample_gali"), 0)));
  EXPECT_EQ(LayerState(config, "gali"), "off");
}

TEST(GaliLayer, AddsItsColumnsAndChangesNothingElse) {
  // lie_poisson4: GALI's vectors are columns of their own in the same tangent
  // map, so every other value of the cell is the same double.
  SweepConfig config = Small();
  CellEvaluator without(config);
  const CellResult a = without.Evaluate({.panel = 0, .i = 1, .j = 2});
  config.gali_layer = true;
  config.gali_k = 3;
  CellEvaluator with(config);
  const CellResult b = with.Evaluate({.panel = 0, .i = 1, .j = 2});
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
  // The fraction counts aligned samples (n_ok = 3: multiples of 1/3).
  EXPECT_NEAR(fraction * 3, std::round(fraction * 3), 1e-12);
  EXPECT_EQ(LayerState(config, "gali"), "on");
}

TEST(GaliLayer, CountsTheEnginesAlignedFlagNotTheAlignmentTime) {
  // Hand-set samples at T = 59: aligned at T itself (alignment time T, as
  // for a sample never aligned), aligned at t = 20 and risen again (GALI_k(T)
  // = 0.5), never aligned (GALI_k(T) = 0.5 too, above the 1e-12 threshold, as
  // the engine would leave it), and aligned but blown up (not ok: not
  // counted). Counting alignment times < T would give 1/3 (sample 1), and
  // counting GALI_k(T) < 1e-12 also 1/3 (sample 0): only the flag gives 2/3.
  SweepConfig config;
  config.samples = 4;
  config.time = 59;
  config.gali_layer = true;
  CellResult cell(4);
  cell.Set(Col("status"), 0);
  // The cell's place keys the bootstrap of its means (sweep/evaluation/intervals.h).
  cell.Set(Col("panel"), 0);
  cell.Set(Col("i"), 0);
  cell.Set(Col("j"), 0);
  const double alignment_time[] = {59, 20, 59, 10};
  const int aligned[] = {1, 1, 0, 1};
  for (int s = 0; s < 4; ++s) {
    cell.SetSample(Col("sample_status"), s, s == 3 ? 1 : 0);  // 1: blowup
    cell.SetSample(Col("sample_energy_drift"), s, 0.0);
    for (ColumnId c : {Col("sample_mle"), Col("sample_fli"), Col("sample_megno"),
                       Col("sample_rqa_det"), Col("sample_rqa_lam"), Col("sample_rqa_rte")}) {
      cell.SetSample(c, s, 0.0);
    }
    cell.SetSample(Col("sample_gali"), s, s == 1 || s == 2 ? 0.5 : 1e-13);
    cell.SetSample(Col("sample_gali_alignment_time"), s, alignment_time[s]);
    cell.SetSample(Col("sample_gali_aligned"), s, aligned[s]);
  }
  SummarizeEnsemble(config, &cell);
  EXPECT_EQ(cell.Get(Col("n_ok")), 3);
  EXPECT_EQ(cell.Get(Col("gali_aligned_fraction")), 2.0 / 3);  // samples 0 and 1 of 0, 1, 2
  EXPECT_EQ(cell.Get(Col("gali_alignment_time_mean")), (59.0 + 20 + 59) / 3);
}

TEST(GaliLayer, OneCellGali4AlignsSevenOfEight) {
  // The cell of the report that found the miscount: I = (1, 1.5, 1),
  // μ = (0.6, 0, 0.8), GALI_4, T = 59, 8 samples, the rest the defaults.
  // Seven samples align (GALI_4 < 1e-12), one of them only at T = 59, the
  // measurement at the end of the orbit: 7/8, where counting alignment
  // times < T gave 6/8. Those were the draws of the sampler of that time,
  // kept as the legacy measure.
  SweepConfig config;
  config.measure = EnsembleMeasure::kLegacy;
  config.nx = config.ny = 1;
  config.x = {1.5, 1.5};
  config.y = {1.0, 1.0};
  config.mu = {Vec3(0.6, 0, 0.8)};
  config.samples = 8;
  config.time = 59;
  config.balance_layer = false;
  config.gali_layer = true;
  config.gali_k = 4;
  CellEvaluator evaluator(config);
  const CellResult cell = evaluator.Evaluate({.panel = 0, .i = 0, .j = 0});
  ASSERT_EQ(cell.Get(Col("n_ok")), 8);
  int aligned = 0, aligned_at_t = 0;
  for (int s = 0; s < 8; ++s) {
    const bool flag = cell.GetSample(Col("sample_gali_aligned"), s) == 1;
    const double t = cell.GetSample(Col("sample_gali_alignment_time"), s);
    aligned += flag;
    aligned_at_t += flag && t == config.time;
    // Never aligned: GALI_4(T) at or above the threshold.
    if (!flag) {
      EXPECT_GE(cell.GetSample(Col("sample_gali"), s), config.gali_threshold) << s;
    }
  }
  EXPECT_EQ(aligned, 7);
  EXPECT_EQ(aligned_at_t, 1);
  EXPECT_EQ(cell.Get(Col("gali_aligned_fraction")), 0.875);  // 7/8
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
