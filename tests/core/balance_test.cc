// The balance solver and its classification (SPEC §2.2), the leaf spectrum.
#include "core/balance.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

namespace atlas {
namespace {

const Body kKovalevskaya{{2, 2, 1}, {1, 0, 0}};  // SPEC §2.1: the (2,2,1) regime

TEST(Balance, ExplicitNonParallelSolutionIsInstantaneousAndDrifts) {
  // Γ = −e3: K_ext = I⁻¹(e1 × −e3) = (0, ½, 0); K_geo(Ω) = (½ω2ω3, −½ω3ω1, 0)
  // balances it for ω2 = 0, ω1ω3 = 1, e.g. Ω = (1, 0, 1), with Γ × Ω = −e2.
  const Vec3 omega(1, 0, 1), gamma(0, 0, -1);
  ASSERT_LT(BalanceResidualNorm(kKovalevskaya, omega, gamma), 1e-15);  // exact in binary
  ClassifyOptions options;
  options.drift_time = 1.0;
  const BalancedSolution s = ClassifyBalanced(kKovalevskaya, omega, gamma, options);
  EXPECT_EQ(s.kind, SolutionKind::kInstantaneous);
  EXPECT_FALSE(s.stationary);
  EXPECT_FALSE(s.spectrum.has_value());
  // Ω'' = I⁻¹ μ × (Γ × Ω) = −e3 at t = 0, so ‖Ω(1) − Ω0‖ ≈ ½: far above 1e-2.
  EXPECT_GT(s.drift, 1e-2);
  EXPECT_NEAR(s.drift, 0.5, 0.1);  // the Taylor estimate, up to the t³ terms
}

TEST(Balance, MultiStartSolutionsWithGammaNotAlongOmegaDrift) {
  BalanceOptions options;
  options.num_starts = 12;
  options.classify.drift_time = 1.0;
  BalanceResult result;
  std::string error;
  ASSERT_TRUE(SolveBalance(kKovalevskaya, options, &result, &error)) << error;
  int instantaneous = 0;
  for (const BalancedSolution& s : result.solutions) {
    EXPECT_LT(s.residual, 1e-9);  // accept_tolerance 1e-10 on rows scaled by ω_ref² = 1
    const double misalignment = s.gamma.cross(s.omega).norm() / std::max(s.omega.norm(), 1e-300);
    if (misalignment > 1e-3) {
      EXPECT_EQ(s.kind, SolutionKind::kInstantaneous);
      EXPECT_GT(s.drift, 1e-2) << "Ω0 = " << s.omega.transpose() << ", Γ0 = " << s.gamma.transpose();
      ++instantaneous;
    }
  }
  // The balance set is 2-dimensional and the Staude part of it 1-dimensional:
  // random starts land off it almost surely.
  EXPECT_GE(instantaneous, result.converged / 2);
  EXPECT_GE(result.converged, 6);  // half of the 12 starts at least
}

TEST(Balance, NearRestStartsLandExactlyOnTheEquilibria) {
  // Ω enters the balance quadratically: a start creeping towards rest is
  // snapped onto Ω = 0, Γ = ±μ/|μ| (or any Γ, once, for the free top).
  for (const Body& body : {kKovalevskaya, Body{{1, 2, 3}, {0, 0, 0}}}) {
    BalanceOptions options;
    options.num_starts = 16;
    options.classify.drift_time = 0.0;
    BalanceResult result;
    std::string error;
    ASSERT_TRUE(SolveBalance(body, options, &result, &error)) << error;
    int rest = 0;
    for (const BalancedSolution& s : result.solutions) {
      // 1e-4 = 10·√accept_tolerance·ω_ref, the snapping radius (ω_ref = 1 here).
      if (s.omega.norm() < 1e-4) {
        EXPECT_TRUE(s.omega.isZero(0.0));
        EXPECT_EQ(s.kind, SolutionKind::kEquilibrium);
        ++rest;
      }
      if (body.mu.isZero(0.0) && !s.omega.isZero(0.0)) {
        // The free top balances only about a principal axis: two components 0.
        int zeros = 0;
        for (int i = 0; i < 3; ++i) zeros += std::abs(s.omega[i]) < 1e-8 * s.omega.norm();
        EXPECT_EQ(zeros, 2) << s.omega.transpose();
        EXPECT_EQ(s.kind, SolutionKind::kStaude);  // Ω(t) ≡ Ω0 whatever Γ
      }
    }
    if (body.mu.isZero(0.0)) {
      EXPECT_LE(rest, 1);  // one representative of the rest states
    }
  }
}

TEST(Balance, AtEnergyEverySolutionHasThatEnergy) {
  BalanceOptions options;
  options.num_starts = 8;
  options.energy = 2.0;
  options.classify.drift_time = 0.0;
  BalanceResult result;
  std::string error;
  ASSERT_TRUE(SolveBalance(kKovalevskaya, options, &result, &error)) << error;
  ASSERT_GE(result.solutions.size(), 1u);
  for (const BalancedSolution& s : result.solutions) {
    EXPECT_NEAR(s.energy, 2.0, 1e-9);  // energy row accepted at 1e-10 of E = 2
  }
}

TEST(Balance, SeededStartsAreReproducibleBitForBit) {
  BalanceOptions options;
  options.num_starts = 4;
  options.classify.drift_time = 0.0;
  BalanceResult a, b;
  std::string error;
  ASSERT_TRUE(SolveBalance(kKovalevskaya, options, &a, &error));
  ASSERT_TRUE(SolveBalance(kKovalevskaya, options, &b, &error));
  ASSERT_EQ(a.solutions.size(), b.solutions.size());
  for (std::size_t k = 0; k < a.solutions.size(); ++k) {
    EXPECT_EQ(a.solutions[k].omega, b.solutions[k].omega);
    EXPECT_EQ(a.solutions[k].gamma, b.solutions[k].gamma);
  }
}

TEST(Balance, BadOptionsAreRefusedWithAReason) {
  BalanceOptions options;
  options.num_starts = 0;
  BalanceResult result;
  std::string error;
  EXPECT_FALSE(SolveBalance(kKovalevskaya, options, &result, &error));
  EXPECT_NE(error.find("num_starts"), std::string::npos);
  Body bad{{1, -1, 1}, {0, 0, 1}};
  EXPECT_FALSE(SolveBalance(bad, BalanceOptions(), &result, &error));
}

TEST(LeafSpectrum, HangingEquilibriumStableUprightUnstable) {
  const Body body{{1, 2, 3}, {0.3, -0.5, 0.8}};
  const Vec3 down = body.mu.normalized();
  // Γ = μ/|μ| is the minimum of the potential −⟨μ, Γ⟩ (centre of mass below
  // the fixed point, Γ pointing along gravity); Γ = −μ/|μ| its maximum.
  const LeafSpectrum hanging = LinearStabilityOnLeaf(body, MakeState(Vec3::Zero(), down));
  const LeafSpectrum upright = LinearStabilityOnLeaf(body, MakeState(Vec3::Zero(), -down));
  EXPECT_TRUE(hanging.stable);
  EXPECT_FALSE(upright.stable);
  EXPECT_LT(hanging.max_abs_real, 1e-12 * hanging.scale);  // exact 0 up to round-off
  EXPECT_GT(upright.max_abs_real, 0.1 * upright.scale);    // a real saddle pair, O(scale)
}

TEST(LeafSpectrum, IsTheFullJacobianSpectrumWithoutTheTwoCasimirZeros) {
  // A Staude rotation of the (2,2,1) top (SPEC §6, θ = 30°): the 6×6
  // spectrum must be the leaf's four eigenvalues and two zeros.
  const double theta = M_PI / 6, rho = 1.0 / std::sqrt(std::cos(theta));
  const Vec3 e(std::cos(theta), 0, std::sin(theta));
  const State x = MakeState(rho * e, -e);
  const LeafSpectrum leaf = LinearStabilityOnLeaf(kKovalevskaya, x);
  Eigen::EigenSolver<Jacobian> full(EulerPoissonJacobian(kKovalevskaya, x));
  std::vector<std::complex<double>> remaining(full.eigenvalues().data(),
                                              full.eigenvalues().data() + 6);
  for (const std::complex<double>& lambda : leaf.eigenvalues) {
    auto nearest = std::min_element(remaining.begin(), remaining.end(),
                                    [&](auto a, auto b) { return std::abs(a - lambda) < std::abs(b - lambda); });
    EXPECT_LT(std::abs(*nearest - lambda), 1e-7 * leaf.scale);  // √ε: the zeros may be a 2×2 block
    remaining.erase(nearest);
  }
  ASSERT_EQ(remaining.size(), 2u);
  for (const auto& zero : remaining) EXPECT_LT(std::abs(zero), 1e-7 * leaf.scale);
}

}  // namespace
}  // namespace atlas
