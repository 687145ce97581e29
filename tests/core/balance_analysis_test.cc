#include "core/balance_analysis.h"

#include <gtest/gtest.h>

#include <string>

namespace atlas {
namespace {

TEST(BalanceAnalysis, WithoutAnEnergyTheEquilibriaComeFirst) {
  // A generic heavy top: the stationary states at rest are Γ = ±μ/|μ| with
  // Ω = 0 — hanging (Γ = μ̂, the potential −⟨μ,Γ⟩ at its minimum: stable)
  // and upright (its maximum: a saddle, unstable) — then whatever else the
  // multi-start finds, none of which repeats them.
  const Body body{{1, 2, 3}, {0.6, 0, 0.8}};
  BalanceAnalysisOptions options;
  options.starts = 8;
  const BalanceAnalysis balance = AnalyseBalance(body, options);
  ASSERT_GE(balance.solutions.size(), 2u);
  const Vec3 down = body.mu.normalized();
  for (int k = 0; k < 2; ++k) {
    const BalancedSolution& s = balance.solutions[k];
    EXPECT_EQ(s.kind, SolutionKind::kEquilibrium);
    EXPECT_EQ(s.omega, Vec3::Zero());
    EXPECT_EQ(s.gamma, k == 0 ? down : Vec3(-down));
    ASSERT_TRUE(s.spectrum.has_value());
    EXPECT_EQ(s.spectrum->verdict, k == 0 ? SpectralVerdict::kStable : SpectralVerdict::kUnstable);
  }
  for (std::size_t k = 2; k < balance.solutions.size(); ++k) {
    EXPECT_NE(balance.solutions[k].kind, SolutionKind::kEquilibrium) << "solution " << k;
  }
  EXPECT_EQ(balance.starts, 8);
  EXPECT_FALSE(balance.staude_search.has_value());
  EXPECT_FALSE(balance.family.has_value());
}

TEST(BalanceAnalysis, AtAnEnergyEveryStaudeRotationLeadsAndStaysPut) {
  // With h the Staude rotations of the complete count come first, one
  // solution each, every one stationary: its measured drift is the
  // integrator's error over t ≤ 10 (dopri5, rtol 1e-10), far below 1e-6.
  const Body body{{2, 2, 1}, {1, 0, 0}};
  BalanceAnalysisOptions options;
  options.energy = 1.5;
  options.starts = 8;
  const BalanceAnalysis balance = AnalyseBalance(body, options);
  ASSERT_TRUE(balance.staude_search.has_value());
  const std::size_t rotations = balance.staude_search->rotations.size();
  ASSERT_GE(rotations, 1u);
  ASSERT_GE(balance.solutions.size(), rotations);
  for (std::size_t k = 0; k < rotations; ++k) {
    const BalancedSolution& s = balance.solutions[k];
    EXPECT_TRUE(s.stationary) << "rotation " << k;
    EXPECT_LT(s.drift, 1e-6) << "rotation " << k;
    EXPECT_NEAR(s.energy, 1.5, 1e-9) << "rotation " << k;
  }
  EXPECT_NE(balance.BriefReport().find("at H = 1.5"), std::string::npos) << balance.BriefReport();
}

TEST(BalanceAnalysisOptions, RejectsBadValues) {
  BalanceAnalysisOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  options.starts = 0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("starts"), std::string::npos) << error;
  options = BalanceAnalysisOptions();
  options.integrator.name = "leapfrog";
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("leapfrog"), std::string::npos) << error;
  EXPECT_THROW(AnalyseBalance(Body{{1, -1, 1}, {0, 0, 0}}, BalanceAnalysisOptions()),
               std::invalid_argument);
}

}  // namespace
}  // namespace atlas
