// The OFLI layer of the sweep, opt-in: off by default, with no column in the
// result; when on, its columns hold the engine's OFLI of the cell's own
// samples, and every other value keeps its bits (fixed step).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "core/indicators.h"
#include "sweep/config/config.h"
#include "sweep/config/result_schema.h"
#include "sweep/evaluation/cell.h"
#include "sweep/results/cell_codec.h"

namespace atlas {
namespace {

// 1 panel of 4 × 4 cells, 3 samples of T = 40, the balance layer off (it
// does not touch the ensemble), and `more`, as a user's --set would give it.
SweepConfig Small(const std::vector<std::string>& more = {}) {
  std::vector<std::string> set = {"grid.nx=4", "grid.ny=4", "ensemble.samples=3",
                                  "integration.time=40", "layers.balance=false"};
  set.insert(set.end(), more.begin(), more.end());
  SweepConfig config;
  std::string error;
  EXPECT_TRUE(LoadSweepConfig("", "small.toml", set, &config, &error)) << error;
  return config;
}

TEST(OfliLayer, OffByDefaultHasNoColumnInTheResult) {
  const SweepConfig config = Small();
  EXPECT_FALSE(config.ofli_layer);
  EXPECT_EQ(LayerState(config, "ofli"), "off");
  EXPECT_FALSE(ResultColumnsOf(config).Has(Layer::kOfli));
  CellEvaluator evaluator(config);
  const CellResult cell = evaluator.Evaluate({.panel = 0, .i = 1, .j = 2});
  EXPECT_FALSE(cell.columns().Has(Col("ofli_mean")));
  EXPECT_TRUE(std::isnan(cell.GetSample(Col("sample_ofli"), 0)));
  EXPECT_EQ(CsvHeader(cell.columns()).find("ofli"), std::string::npos);
}

TEST(OfliLayer, ItsColumnsAreTheEnginesOfliOfTheCellsSamples) {
  CellEvaluator without(Small());
  const CellResult a = without.Evaluate({.panel = 0, .i = 1, .j = 2});
  const SweepConfig config = Small({"layers.ofli=true"});
  EXPECT_EQ(LayerState(config, "ofli"), "on");
  CellEvaluator with(config);
  const CellResult b = with.Evaluate({.panel = 0, .i = 1, .j = 2});
  ASSERT_TRUE(b.columns().Has(Col("ofli_mean")));
  ASSERT_EQ(b.Get(Col("n_ok")), 3);  // every sample ok: the mean is over all three
  // The engine on its own, OFLI alone selected, on each of the cell's
  // samples (drawn as the sweep draws them): what `atlas orbit --indicators
  // ofli` runs. At a fixed step OFLI's vector is a column of its own, so the
  // selection does not move its bits.
  IndicatorOptions options = EnsembleIndicatorOptions(config);
  options.indicators = IndicatorSet::None().Add(Indicator::kOfli);
  IndicatorEngine engine(options);
  const Body body = CellBody(config, {.panel = 0, .i = 1, .j = 2});
  double sum = 0;
  for (int s = 0; s < config.samples; ++s) {
    const std::optional<State> x0 = DrawSample(config, body, {.i = 1, .j = 2}, s);
    ASSERT_TRUE(x0.has_value());
    const IndicatorReport report = engine.Run(body, *x0);
    ASSERT_TRUE(report.ok()) << report.failure;
    EXPECT_EQ(b.GetSample(Col("sample_ofli"), s), report.ofli) << s;
    EXPECT_GE(report.ofli, 0.0) << s;  // OFLI(0) = 0 and a sup over the steps
    sum += report.ofli;                // in sample order, as the cell sums
    // The other indicators keep their bits.
    EXPECT_EQ(a.GetSample(Col("sample_mle"), s), b.GetSample(Col("sample_mle"), s)) << s;
    EXPECT_EQ(a.GetSample(Col("sample_fli"), s), b.GetSample(Col("sample_fli"), s)) << s;
  }
  EXPECT_EQ(b.Get(Col("ofli_mean")), sum / 3);
  // The bootstrap of every skewed mean shares one set of resamples, so
  // adding OFLI's leaves the others' bounds as they were.
  for (ColumnId c : {Col("mle_mean"), Col("mle_mean_upper"), Col("fli_mean_lower"),
                     Col("megno_mean_upper"), Col("rqa_rte"), Col("chaotic_fraction")}) {
    EXPECT_EQ(a.Get(c), b.Get(c)) << c.descriptor().name;
  }
  EXPECT_LE(b.Get(Col("ofli_mean_lower")), b.Get(Col("ofli_mean")));
  EXPECT_GE(b.Get(Col("ofli_mean_upper")), b.Get(Col("ofli_mean")));
  // The row of atlas.csv: the default columns and then OFLI's 7.
  EXPECT_EQ(CsvHeader(b.columns()),
            CsvHeader(ResultColumns()) +
                ",ofli_mean,ofli_std,ofli_q1,ofli_median,ofli_q3,ofli_mean_lower,ofli_mean_upper");
  const std::string row = FormatCsvRow(b);
  EXPECT_EQ(std::count(row.begin(), row.end(), ',') + 1, CsvColumnCount(ResultColumns()) + 7);
  // In a tile: those 7 doubles, and sample_ofli (8 bytes) per sample.
  EXPECT_EQ(EncodedCellSize(3, b.columns()) - EncodedCellSize(3, ResultColumns()), 7 * 8 + 3 * 8u);
}

TEST(OfliLayer, NeedsTheIndicatorLayer) {
  SweepConfig config;
  std::string error;
  EXPECT_FALSE(LoadSweepConfig("[layers]\nindicators = false\nofli = true\n", "mine.toml", {},
                               &config, &error));
  EXPECT_NE(error.find("layers.ofli"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  EXPECT_TRUE(LoadSweepConfig("", "mine.toml", {"layers.ofli=true"}, &config, &error)) << error;
  EXPECT_TRUE(config.ofli_layer);
  EXPECT_TRUE(ResultColumnsOf(config).Has(Col("sample_ofli")));
  EXPECT_FALSE(ResultColumnsOf(config).Has(Col("sample_gali")));  // each opt-in layer alone
}

}  // namespace
}  // namespace atlas
