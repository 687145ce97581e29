// `atlas orbit` with the chaos indicators: the JSON fields of SPEC §5, the
// --indicators selection, and one-line errors for bad indicator settings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/atlas/run_atlas.h"

namespace {

using atlas::testing::Result;
using atlas::testing::RunAtlas;
using atlas::testing::Slurp;
using atlas::testing::TempPath;

// The generic chaotic top of the core tests (λ ≈ 0.13).
const char* kChaotic =
    "orbit --inertia 1,2,3 --mu 1,1,1 --omega 0.5,0.3,0.8 --gamma 0.3,0.5,-0.8 --json";

TEST(OrbitIndicatorsCli, JsonHasEveryIndicatorField) {
  const Result r = RunAtlas(std::string(kChaotic) + " --time 300");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto out = nlohmann::json::parse(r.out);
  ASSERT_TRUE(out["mle"].is_number());
  ASSERT_EQ(out["lyapunov_spectrum"].size(), 6u);
  // The spectrum's first exponent is the MLE (the same column 0), and the
  // splitting's spectrum sums to 0 to round-off.
  double sum = 0;
  for (const auto& l : out["lyapunov_spectrum"]) sum += l.get<double>();
  EXPECT_LT(std::abs(sum), 1e-12);
  EXPECT_EQ(out["lyapunov_spectrum"][0].get<double>(), out["mle"].get<double>());
  // A chaotic orbit: λ well above the integrable ln T / T = 0.019 at T = 300.
  EXPECT_GT(out["mle"].get<double>(), 0.05);
  EXPECT_TRUE(out["fli"].is_number());
  EXPECT_GT(out["megno"].get<double>(), 4.0);  // ≈ λT/2 ≈ 20, far from 2
  for (const char* key : {"rr", "det", "lam", "l_mean", "l_max", "entr", "tt", "rte"}) {
    EXPECT_TRUE(out["rqa"][key].is_number()) << key;
  }
  // Default target rate 5 %: ⌈0.05 M⌉/M of the M = 1496·1497/2 pairs outside
  // the default Theiler window w = 5 (no ties among continuous distances).
  EXPECT_NEAR(out["rqa"]["rr"].get<double>(), 0.05, 1e-6);
  EXPECT_EQ(out["rqa"]["samples"].get<int>(), 1501);  // T/Δs + 1, Δs = 0.2
}

TEST(OrbitIndicatorsCli, SelectionLeavesTheOthersNull) {
  const Result r = RunAtlas(std::string(kChaotic) + " --time 50 --indicators mle");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto out = nlohmann::json::parse(r.out);
  EXPECT_TRUE(out["mle"].is_number());
  EXPECT_TRUE(out["lyapunov_spectrum"].is_null());
  EXPECT_TRUE(out["fli"].is_null());
  EXPECT_TRUE(out["megno"].is_null());
  EXPECT_TRUE(out["rqa"].is_null());
  EXPECT_EQ(out["indicators"], "mle");
  // The invariants are still watched in the same pass.
  EXPECT_TRUE(out["invariants"].contains("energy"));
}

TEST(OrbitIndicatorsCli, SelectionDoesNotChangeTheOrbit) {
  // Fixed-step schedule: the same steps whatever is selected, so the final
  // state and the MLE agree (the MLE to the QR's round-off).
  const Result all = RunAtlas(std::string(kChaotic) + " --time 100");
  const Result mle = RunAtlas(std::string(kChaotic) + " --time 100 --indicators mle");
  ASSERT_EQ(all.status, 0) << all.err;
  ASSERT_EQ(mle.status, 0) << mle.err;
  const auto a = nlohmann::json::parse(all.out), m = nlohmann::json::parse(mle.out);
  EXPECT_EQ(a["final_state"], m["final_state"]);
  EXPECT_NEAR(a["mle"].get<double>(), m["mle"].get<double>(), 1e-10);
}

TEST(OrbitIndicatorsCli, BadIndicatorSettingsGiveOneLineErrors) {
  const std::pair<const char*, const char*> cases[] = {
      {"orbit --indicators mle,chaos", "chaos"},       {"orbit --indicators ,", "empty"},
      {"orbit --time 10 --transient 20", "transient"}, {"orbit --rqa-rate 1.5", "recurrence_rate"},
      {"orbit --tau 0", "renormalization_interval"},   {"orbit --theiler 0", "theiler"},
  };
  for (const auto& [arguments, named] : cases) {
    atlas::testing::ExpectOneLineError(arguments, named);
  }
}

}  // namespace
