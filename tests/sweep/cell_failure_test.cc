// A sample whose integration fails is a blown-up sample of its cell, never
// the end of the sweep, whichever layers are on.
#include <gtest/gtest.h>

#include <cmath>

#include "core/indicators.h"
#include "sweep/evaluation/cell.h"
#include "sweep/results/cell_codec.h"

namespace atlas {
namespace {

// dopri5 asked for a relative and absolute error of 1e-300 per step shrinks
// its step below what t + h can represent at once: "step size underflow".
SweepConfig UnreachableTolerance() {
  SweepConfig config;
  config.integrator = "dopri5";
  config.rtol = config.atol = 1e-300;
  config.time = 10;
  config.samples = 2;
  config.balance_layer = false;
  return config;
}

TEST(CellFailure, AnAdaptiveFailureWithIndicatorsOffIsABlownUpSample) {
  SweepConfig config = UnreachableTolerance();
  config.indicator_layer = false;
  CellEvaluator evaluator(config);
  CellResult cell;
  ASSERT_NO_THROW(
      cell = evaluator.Evaluate({.panel = 0, .i = 3, .j = 5}));  // it threw and ended the sweep
  EXPECT_EQ(StatusText(cell), "balance:off;indicators:off;blowup:2/2");
  EXPECT_EQ(cell.Get(Col("n_blowup")), 2);
  EXPECT_TRUE(std::isnan(cell.Get(Col("energy_drift_max"))));  // no sample left to measure
}

TEST(CellFailure, AnAdaptiveFailureWithIndicatorsOnIsABlownUpSample) {
  CellEvaluator evaluator(UnreachableTolerance());
  const CellResult cell = evaluator.Evaluate({.panel = 0, .i = 3, .j = 5});
  EXPECT_EQ(StatusText(cell), "balance:off;blowup:2/2");
}

// The orbit's own failure is reported, not the RQA's complaint that the
// orbit it never finished left too few samples.
TEST(CellFailure, TheOrbitsFailureIsNotOverwrittenByTheRqas) {
  const SweepConfig config = UnreachableTolerance();
  IndicatorEngine engine(EnsembleIndicatorOptions(config));
  const Body body = CellBody(config, {.panel = 0, .i = 3, .j = 5});
  const IndicatorReport report = engine.Run(body, *DrawSample(config, body, {.i = 3, .j = 5}, 0));
  EXPECT_NE(report.failure.find("step size underflow"), std::string::npos) << report.failure;
}

}  // namespace
}  // namespace atlas
