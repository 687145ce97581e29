// `atlas orbit --config DIR/config.toml` on a sample of a finished sweep
// repeats it: the cell's body, the sample's initial condition from atlas.nc
// and the ensemble's options give that sample's per-sample values in
// atlas.nc to the last bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "sweep/evaluation/cell.h"
#include "sweep/results/result.h"
#include "tests/atlas/run_atlas.h"

namespace {

using atlas::Col;
using atlas::testing::Result;
using atlas::testing::RunAtlas;
using atlas::testing::TempPath;

// %.17g reads back as the same double (and JSON prints doubles in their
// shortest round-trip form), so equal numbers below are equal bits.
std::string Digits17(double a, double b, double c) {
  char text[100];
  std::snprintf(text, sizeof text, "%.17g,%.17g,%.17g", a, b, c);
  return text;
}

// The JSON number of `atlas orbit --json` as a double (null: NaN).
double Number(const nlohmann::json& value) {
  return value.is_null() ? std::nan("") : value.get<double>();
}

TEST(OrbitSampleCli, ConfigRepeatsEverySampleOfASweepBitForBit) {
  // Both default panels (μ ∥ e1 and μ ∥ e3) on 2 × 2 cells — (0.5, 0.5) on
  // e1 is a Lagrange top, (1.7, 0.5) is off the physical region — 3 samples
  // each, T = 30: MLEs from 0.06 to 0.47, on both sides of the chaos
  // threshold, with the default splitting and the ensemble's RQA at a target
  // rate. The balance layer plays no part in the samples.
  const std::string dir = TempPath("orbit-sample");
  const Result run =
      RunAtlas("run --out " + dir + " --quiet --no-render --threads 2 --set 'grid.x=[0.5,1.7]'" +
               " --set grid.nx=2 --set 'grid.y=[0.5,1.3]' --set grid.ny=2" +
               " --set ensemble.samples=3 --set integration.time=30 --set sweep.tile=1" +
               " --set layers.balance=false");
  ASSERT_EQ(run.status, 0) << run.err;
  int repeated = 0;
  for (int panel = 0; panel < 2; ++panel) {
    for (int j = 0; j < 2; ++j) {
      for (int i = 0; i < 2; ++i) {
        atlas::VerifiedResult result;
        const atlas::CellResult cell =
            atlas::LoadResultCell(dir, {.panel = panel, .i = i, .j = j}, &result);
        const atlas::Body body = atlas::CellBody(result.config, {.panel = panel, .i = i, .j = j});
        for (int s = 0; s < cell.samples(); ++s) {
          const auto sample = [&](atlas::ColumnId column, int component = 0) {
            return cell.GetSample(column, s, component);
          };
          ASSERT_EQ(sample(Col("sample_status")), atlas::CategoryCode(Col("sample_status"), "ok"))
              << "panel " << panel << " cell " << i << "," << j << " sample " << s;
          const Result orbit =
              RunAtlas("orbit --config " + dir + "/config.toml --json" + " --inertia " +
                       Digits17(body.inertia[0], body.inertia[1], body.inertia[2]) + " --mu " +
                       Digits17(body.mu[0], body.mu[1], body.mu[2]) + " --omega " +
                       Digits17(sample(Col("omega_0"), 0), sample(Col("omega_0"), 1),
                                sample(Col("omega_0"), 2)) +
                       " --gamma " +
                       Digits17(sample(Col("gamma_0"), 0), sample(Col("gamma_0"), 1),
                                sample(Col("gamma_0"), 2)));
          ASSERT_EQ(orbit.status, 0) << orbit.err;
          const auto o = nlohmann::json::parse(orbit.out);
          const std::string where = "panel " + std::to_string(panel) + " cell " +
                                    std::to_string(i) + "," + std::to_string(j) + " sample " +
                                    std::to_string(s);
          for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(Number(o["initial_state"]["omega"][k]), sample(Col("omega_0"), k)) << where;
            EXPECT_EQ(Number(o["initial_state"]["gamma"][k]), sample(Col("gamma_0"), k)) << where;
          }
          EXPECT_EQ(o["indicators"], "mle,fli,megno,rqa") << where;
          EXPECT_EQ(Number(o["mle"]), sample(Col("sample_mle"))) << where;
          EXPECT_EQ(Number(o["fli"]), sample(Col("sample_fli"))) << where;
          EXPECT_EQ(Number(o["megno"]), sample(Col("sample_megno"))) << where;
          EXPECT_EQ(Number(o["rqa"]["det"]), sample(Col("sample_rqa_det"))) << where;
          EXPECT_EQ(Number(o["rqa"]["lam"]), sample(Col("sample_rqa_lam"))) << where;
          EXPECT_EQ(Number(o["rqa"]["rte"]), sample(Col("sample_rqa_rte"))) << where;
          EXPECT_EQ(Number(o["invariants"]["energy"]["max_abs_drift"]),
                    sample(Col("sample_energy_drift")))
              << where;
          ++repeated;
        }
      }
    }
  }
  EXPECT_EQ(repeated, 2 * 2 * 2 * 3);  // panels × cells × samples, every one compared
  std::system(("rm -rf " + dir).c_str());
}

TEST(OrbitSampleCli, ConfigExcludesTheFlagsItReplaces) {
  // The config sets the integration and the indicators; a flag beside it
  // would be silently ignored, so it is refused.
  atlas::testing::ExpectOneLineError(
      "orbit --config " + std::string(ATLAS_SOURCE_DIR) + "/data/default.toml --time 5", "--time");
  atlas::testing::ExpectOneLineError("orbit --config no/such/config.toml", "no/such/config.toml");
}

}  // namespace
