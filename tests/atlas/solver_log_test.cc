// Ceres logs through glog, and some of its termination paths log at ERROR
// whatever Solver::Options::logging_type says ("Terminating: Number of
// consecutive invalid steps …"). A sweep's stderr is a batch log: it holds
// the progress lines (none with --quiet) and never a glog line, unless the
// user asks for the solvers' own log with --verbose.
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "tests/atlas/run_atlas.h"

namespace {

using atlas::testing::Result;
using atlas::testing::RunAtlas;
using atlas::testing::TempPath;

// A 2 × 2 sweep at (x, y) = (2.19…, 2.79…) with this tilted μ at h = 1.5,
// one of whose 16 seeded balance starts per cell ends in Ceres'
// "consecutive invalid steps" termination (found by scanning random bodies
// with the starts' Philox streams; the --verbose case below checks that it
// still does). No indicators: the balance layer is what calls Ceres.
constexpr const char* kConfig = R"([grid]
x = [2.1978505384028724, 2.2178505384028724]
y = [2.796450568070838, 2.816450568070838]
nx = 2
ny = 2
[body]
mu = [[0.17180116069020146, 0.6357065077983, -0.8081053782826684]]
[ensemble]
samples = 1
[integration]
time = 5.0
[balance]
starts = 16
[layers]
indicators = false
)";

// glog's line prefix: severity, date (yyyymmdd, or mmdd in older glog),
// time, thread id, file:line].
int GlogLines(const std::string& text) {
  static const std::regex prefix(R"(^[IWEF]\d{4,8} \d\d:\d\d:\d\d\.\d+ +\d+ [^ ]+:\d+\] )");
  std::istringstream lines(text);
  int count = 0;
  for (std::string line; std::getline(lines, line);) count += std::regex_search(line, prefix);
  return count;
}

// `atlas [before] run CONFIG --out DIR --no-render [after]`.
Result Sweep(const std::string& before, const std::string& after, const std::string& name) {
  const std::string config = TempPath(name + ".toml");
  std::ofstream(config) << kConfig;
  return RunAtlas(before + " run " + config + " --out " + TempPath(name) + " --no-render " + after);
}

TEST(SolverLog, VerboseShowsTheCeresTerminationsThisSweepHits) {
  const Result r = Sweep("--verbose", "", "verbose");
  ASSERT_EQ(r.status, 0) << r.err;
  // The control: the sweep does reach a Ceres termination that logs, so
  // the two tests below could fail.
  EXPECT_GE(GlogLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("] Terminating: "), std::string::npos) << r.err;
}

TEST(SolverLog, OrdinarySweepWritesNoGlogLine) {
  const Result r = Sweep("", "", "ordinary");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(GlogLines(r.err), 0) << r.err;
  EXPECT_EQ(r.err.find("Terminating"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("atlas: done: "), std::string::npos) << r.err;  // progress still there
}

TEST(SolverLog, QuietSweepWritesNothingAtAll) {
  const Result r = Sweep("", "--quiet", "quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
}

}  // namespace
