#include "core/control_benchmark.h"

#include <gtest/gtest.h>

#include <string>

namespace atlas {
namespace {

ControlBenchmarkOptions OneCase() {
  ControlBenchmarkOptions options;
  options.deltas_deg = {10};
  options.intervals = 40;  // a coarse mesh: the solve takes well under a second
  return options;
}

TEST(ControlBenchmark, OptimalNeedsTheLeastEffortAndAllArrive) {
  // All three methods end on the target rotation (terminal error ≤ 1e-3), so
  // the minimum-effort control, being the minimum over such controls (up to
  // the transcription's mesh, which its own RK4 evaluation measures), needs
  // no more ∫|u|² than GCCT or the baseline.
  const ControlBenchmark benchmark = RunControlBenchmark(OneCase());
  ASSERT_EQ(benchmark.cases.size(), 1u);
  const ControlCaseResult& c = benchmark.cases[0];
  ASSERT_EQ(c.methods.size(), 3u);
  for (const ControlMethodResult& m : c.methods) {
    EXPECT_LT(m.metrics.terminal_error, 1e-3) << m.name;
    EXPECT_EQ(m.run.t.size(), 801u) << m.name;  // t_0 … t_800 on the evaluation grid
  }
  EXPECT_TRUE(c.optimal.converged);
  EXPECT_LE(c.Method("optimal").metrics.effort, c.Method("gcct").metrics.effort);
  EXPECT_LE(c.Method("optimal").metrics.effort, c.Method("baseline").metrics.effort);
  EXPECT_NE(benchmark.BriefReport().find("all arrive"), std::string::npos)
      << benchmark.BriefReport();
  EXPECT_THROW(c.Method("pid"), std::out_of_range);
}

TEST(ControlBenchmarkOptions, RejectsBadValuesNamingTheOption) {
  ControlBenchmarkOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  options.deltas_deg = {75};  // θ0 + δ = 95° is past the family's end at 90°
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("--delta"), std::string::npos) << error;
  options = ControlBenchmarkOptions();
  options.intervals = 33;  // 800 steps are not 33 whole intervals
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("--intervals"), std::string::npos) << error;
  EXPECT_THROW(RunControlBenchmark(options), std::invalid_argument);
}

}  // namespace
}  // namespace atlas
