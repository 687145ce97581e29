// `atlas balance` as a user meets it: one-line errors, nothing on stdout for
// bad input, and the JSON fields README.md documents.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/atlas/run_atlas.h"

namespace {

using atlas::testing::Result;
using atlas::testing::RunAtlas;
using atlas::testing::Slurp;
using atlas::testing::TempPath;

TEST(BalanceCli, BadInputGivesOneLineErrorAndNothingOnStdout) {
  const std::array<std::pair<const char*, const char*>, 9> cases = {{
      {"balance --inertia 1,-2,3 --mu 0,0,1", "I2"},
      {"balance --inertia 0,1,1 --mu 0,0,1", "I1"},
      {"balance --inertia 1,2,3 --mu 0,nan,1", "--mu"},
      {"balance --inertia 1,2,3", "--mu"},
      {"balance --inertia 1,2,3 --mu 0,0,1 --energy inf", "--energy"},
      {"balance --inertia 1,2,3 --mu 0,0,1 --starts 0", "--starts"},
      {"balance --inertia 1,2,3 --mu 0,0,1 --drift-time -1", "--drift-time"},
      {"balance --inertia 1,2,3 --mu 0,0,1 --integrator leapfrog", "leapfrog"},
      {"balance --inertia 1,2,3 --mu 0,0,1 --starts 1 --family /nonexistent/f.csv",
       "/nonexistent/f.csv"},
  }};
  for (const auto& [arguments, named] : cases) {
    atlas::testing::ExpectOneLineError(arguments, named);
  }
}

TEST(BalanceCli, JsonListsTheKovalevskayaRotationsAndTheDriftingBalances) {
  const Result r =
      RunAtlas("balance --inertia 2,2,1 --mu 1,0,0 --energy 1.5 --json --starts 4 --drift-time 1");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  int staude = 0, instantaneous = 0;
  for (const auto& s : out.at("solutions")) {
    for (const char* key : {"omega", "gamma", "residual", "stationary", "kind", "drift",
                            "stability", "eigenvalues"}) {
      EXPECT_TRUE(s.contains(key)) << key;
    }
    const std::string kind = s.at("kind");
    if (kind == "staude") {
      ++staude;
      EXPECT_TRUE(s.at("stationary").get<bool>());
      EXPECT_EQ(s.at("eigenvalues").size(), 4u);     // the leaf's, Casimir zeros removed
      EXPECT_EQ(s.at("eigenvalues")[0].size(), 2u);  // [re, im]
      // At h = 1.5 only the axis e1 (hand count in tests/core/staude_test.cc):
      // Γ = −e1 with ω² = 0.5 and Γ = e1 with ω² = 2.5 (H = ω² ∓ 1).
      const double gamma1 = s.at("gamma")[0];
      const double omega1 = s.at("omega")[0];
      EXPECT_NEAR(std::abs(gamma1), 1.0, 1e-12);
      EXPECT_NEAR(omega1 * omega1, gamma1 > 0 ? 2.5 : 0.5, 1e-12);
      EXPECT_LT(s.at("drift").get<double>(), 1e-9);  // a fixed point: round-off only
    } else {
      ASSERT_EQ(kind, "instantaneous");
      ++instantaneous;
      EXPECT_FALSE(s.at("stationary").get<bool>());
      EXPECT_TRUE(s.at("stability").is_null());  // not a fixed point: no linear stability
      EXPECT_GT(s.at("drift").get<double>(), 1e-2);
    }
  }
  EXPECT_EQ(staude, 4);
  EXPECT_GE(instantaneous, 1);
  EXPECT_TRUE(out.at("staude_search").at("consistent").get<bool>());
}

}  // namespace

namespace {

TEST(BalanceCli, JsonSaysWhenTheSpectrumIsDefective) {
  // I = (1, ½, 5/4), μ = e1, h = 1.5: the rotations Ω = ±e1, Γ = −e1 (H = ½ + 1)
  // have the double real pair λ = ±1 with a Jordan block (derivation in
  // tests/core/balance_test.cc): unstable, "defective"; the other rotations
  // of that level are simple.
  const Result r = RunAtlas(
      "balance --inertia 1,0.5,1.25 --mu 1,0,0 --energy 1.5 --json --starts 2 --drift-time 0");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  int defective = 0;
  for (const auto& s : out.at("solutions")) {
    if (s.at("kind") != "staude") {
      EXPECT_TRUE(s.at("spectrum").is_null());
      continue;
    }
    const std::string spectrum = s.at("spectrum");
    EXPECT_TRUE(spectrum == "simple" || spectrum == "semisimple" || spectrum == "defective");
    const bool axis = std::abs(s.at("gamma")[0].get<double>() + 1.0) < 1e-12 &&
                      std::abs(std::abs(s.at("omega")[0].get<double>()) - 1.0) < 1e-12;
    if (axis) {
      ++defective;
      EXPECT_EQ(spectrum, "defective");
      EXPECT_EQ(s.at("stability"), "unstable");
      EXPECT_LT(s.at("spectral_separation").get<double>(), 1e-7);
    }
  }
  EXPECT_EQ(defective, 2);  // both senses of rotation
}

TEST(BalanceCli, FamilyCsvHasEveryBranchOfTheKovalevskayaCone) {
  const std::string csv = TempPath("balance_family.csv");
  const Result r = RunAtlas(
      "balance --inertia 2,2,1 --mu 1,0,0 --starts 1 --drift-time 0 --json --family " + csv);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(csv);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line.rfind("branch,type,parameter,omega,", 0), 0u);
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  // μ = e1 has one pole (λ = I1 = I2 = 2): pencil branches (−∞, 2) and (2, ∞)
  // (the axis e1, Γ = ∓e1); e3 ⊥ μ adds the eigenspace branch λ = I3 = 1 with
  // σ = ±1 (θ ≷ 0, the benchmark family): 4 branches × 400 points (FamilyOptions default).
  EXPECT_EQ(rows, 4 * 400);
  const nlohmann::json out = nlohmann::json::parse(r.out);
  EXPECT_TRUE(out.at("stability_changes").is_array());
  std::remove(csv.c_str());
}

}  // namespace
