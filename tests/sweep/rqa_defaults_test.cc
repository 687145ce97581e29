// The sweep's RQA and the core's defaults are one choice (docs/rqa-study.md):
// `atlas orbit`, which takes RqaOptions' defaults, computes a default
// sweep's sample with the same recurrence analysis.
#include <gtest/gtest.h>

#include "core/rqa.h"
#include "sweep/config/config.h"
#include "sweep/evaluation/cell.h"

namespace atlas {
namespace {

TEST(RqaDefaults, SweepAndCoreAgree) {
  const RqaOptions sweep = EnsembleIndicatorOptions(SweepConfig{}).rqa;
  const RqaOptions core;
  EXPECT_EQ(sweep.threshold, core.threshold);
  EXPECT_EQ(sweep.recurrence_rate, core.recurrence_rate);
  EXPECT_EQ(sweep.sample_interval, core.sample_interval);
  EXPECT_EQ(sweep.theiler_window, core.theiler_window);
  EXPECT_EQ(sweep.min_diagonal, core.min_diagonal);
  EXPECT_EQ(sweep.min_vertical, core.min_vertical);
  EXPECT_EQ(sweep.min_white, core.min_white);
}

TEST(RqaDefaults, ConfigKeysReachTheEngine) {
  SweepConfig config;
  config.rqa_theiler = 7;
  config.rqa_min_diagonal = 11;
  config.rqa_min_vertical = 3;
  config.rqa_min_white = 4;
  const RqaOptions rqa = EnsembleIndicatorOptions(config).rqa;
  EXPECT_EQ(rqa.theiler_window, 7);
  EXPECT_EQ(rqa.min_diagonal, 11);
  EXPECT_EQ(rqa.min_vertical, 3);
  EXPECT_EQ(rqa.min_white, 4);
}

}  // namespace
}  // namespace atlas
