// The sweep's [indicators] rqa_* keys are the RQA of its indicator engine.
#include <gtest/gtest.h>

#include "core/rqa.h"
#include "sweep/cell.h"
#include "sweep/config.h"

namespace atlas {
namespace {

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
