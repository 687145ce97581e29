// atlas control as a user meets it: the JSON fields README.md documents, one-line
// errors with nothing on stdout, and the PNG of --plot.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/atlas/run_atlas.h"

namespace {

using atlas::testing::ExpectOneLineError;
using atlas::testing::Result;
using atlas::testing::RunAtlas;
using atlas::testing::Slurp;
using atlas::testing::TempPath;

TEST(ControlCli, JsonHasEveryMethodAndMetricAndAllArrive) {
  // One δ and a coarse mesh keep this under a second.
  const Result r = RunAtlas("control --delta 10 --intervals 40 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  ASSERT_EQ(out["cases"].size(), 1u);
  const nlohmann::json& c = out["cases"][0];
  EXPECT_EQ(c["delta_deg"].get<double>(), 10.0);
  for (const char* method : {"gcct", "optimal", "baseline"}) {
    const nlohmann::json& m = c["methods"][method];
    for (const char* key : {"terminal_error", "effort", "peak_u", "smoothness",
                            "kinetic_energy_deviation", "max_balance_residual"}) {
      ASSERT_TRUE(m.contains(key)) << method << "." << key;
      EXPECT_GE(m[key].get<double>(), 0.0)
          << method << "." << key;  // norms and integrals of squares
    }
    EXPECT_LT(m["terminal_error"].get<double>(), 1e-3)
        << method;  // the benchmark's arrival tolerance
    // Every method ends on the target, so its kinetic-energy excursion is at
    // least the change the target imposes, ½(sec θ + cos θ) from 20° to 30°.
    EXPECT_GE(m["kinetic_energy_deviation"].get<double>(),
              c["kinetic_energy_change"].get<double>() - 1e-6)
        << method;
  }
  EXPECT_TRUE(c["methods"]["optimal"]["converged"].get<bool>());
}

TEST(ControlCli, BadInputGivesOneLineErrorAndNothingOnStdout) {
  for (const char* arguments : {"control --delta 75", "control --delta nan",
                                "control --intervals 33", "control --intervals 0"}) {
    const Result r = RunAtlas(arguments);
    EXPECT_NE(r.status, 0) << arguments;
    EXPECT_TRUE(r.out.empty()) << arguments;
    EXPECT_TRUE(atlas::testing::IsOneLineError(r.err)) << arguments << ": " << r.err;
  }
}

TEST(ControlCli, PlotWritesAPng) {
  if (!ATLAS_WITH_RENDER) {
    ExpectOneLineError("control --delta 10 --plot " + TempPath("c.png"), "without rendering");
    return;
  }
  ExpectOneLineError("control --delta 10 --plot " + TempPath("c.txt"),
                     "unknown figure format '.txt'");
  const std::string path = TempPath("control_plot.png");
  const Result r = RunAtlas("control --delta 10 --intervals 40 --plot " + path);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string png = Slurp(path);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");  // the signature \x89 P N G
  std::filesystem::remove(path);
}

}  // namespace
