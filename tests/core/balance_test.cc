// The balance solver and its classification (docs/model.md, "Balance"), the leaf spectrum.
#include "core/balance.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include "core/integrator.h"

namespace atlas {
namespace {

const Body kKovalevskaya{{2, 2, 1}, {1, 0, 0}};  // the (2,2,1) Kovalevskaya top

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
  options.classify.drift_time = 0.1;  // short enough for the Taylor estimate below
  BalanceResult result;
  std::string error;
  ASSERT_TRUE(SolveBalance(kKovalevskaya, options, &result, &error)) << error;
  int instantaneous = 0;
  for (const BalancedSolution& s : result.solutions) {
    EXPECT_LT(s.residual, 1e-9);  // accept_tolerance 1e-10 on rows scaled by ω_ref² = 1
    const double misalignment = s.gamma.cross(s.omega).norm() / std::max(s.omega.norm(), 1e-300);
    if (misalignment > 1e-3) {
      EXPECT_EQ(s.kind, SolutionKind::kInstantaneous);
      // Balanced, Ω' = 0 at t = 0 and Ω'' = I⁻¹ μ × (Γ × Ω) (as in
      // ExplicitNonParallelSolutionIsInstantaneousAndDrifts), so over t = 0.1
      // Ω moves by ½|Ω''|·0.01 to leading order, the t³ terms a few per cent
      // of it (4 % at the largest |Ω''| of these starts, 6.8): a misaligned
      // solution drifts as fast as its misalignment says (a stationary one's
      // drift is round-off, ~1e-15). Within 10 %.
      const double taylor = 0.5 * 0.01 *
                            kKovalevskaya.mu.cross(s.gamma.cross(s.omega))
                                .cwiseQuotient(kKovalevskaya.inertia)
                                .norm();
      EXPECT_NEAR(s.drift / taylor, 1.0, 0.1)
          << "Ω0 = " << s.omega.transpose() << ", Γ0 = " << s.gamma.transpose();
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
  EXPECT_TRUE(hanging.stable());
  EXPECT_EQ(upright.verdict, SpectralVerdict::kUnstable);
  EXPECT_LT(hanging.max_abs_real, 1e-12 * hanging.scale);  // exact 0 up to round-off
  EXPECT_GT(upright.max_abs_real, 0.1 * upright.scale);    // a real saddle pair, O(scale)
}

TEST(LeafSpectrum, SymmetricHangingTopIsStableThoughItsPairsCollide) {
  // I1 = I2 with μ ∥ e3 hanging at rest: two equal pendulum modes, a double
  // imaginary pair ±i√(m/I1) = ±i — a collision, but at the minimum of the
  // energy on the leaf (Hessian diag(I, m) there): stable, decided.
  const LeafSpectrum s =
      LinearStabilityOnLeaf({{1, 1, 0.5}, {0, 0, 1}}, MakeState(Vec3::Zero(), Vec3::UnitZ()));
  EXPECT_TRUE(s.definite_energy);
  EXPECT_EQ(s.verdict, SpectralVerdict::kStable);
  EXPECT_EQ(s.structure, SpectrumStructure::kSemisimple);
  for (const auto& lambda : s.eigenvalues) {
    EXPECT_EQ(lambda.real(), 0.0);
    EXPECT_NEAR(std::abs(lambda.imag()), 1.0, 1e-12);
  }
}

TEST(LeafSpectrum, IsTheFullJacobianSpectrumWithoutTheTwoCasimirZeros) {
  // A Staude rotation of the (2,2,1) top (the benchmark's θ = 30°): the 6×6
  // spectrum must be the leaf's four eigenvalues and two zeros.
  const double theta = M_PI / 6, rho = 1.0 / std::sqrt(std::cos(theta));
  const Vec3 e(std::cos(theta), 0, std::sin(theta));
  const State x = MakeState(rho * e, -e);
  const LeafSpectrum leaf = LinearStabilityOnLeaf(kKovalevskaya, x);
  Eigen::EigenSolver<Jacobian> full(EulerPoissonJacobian(kKovalevskaya, x));
  std::vector<std::complex<double>> remaining(full.eigenvalues().data(),
                                              full.eigenvalues().data() + 6);
  for (const std::complex<double>& lambda : leaf.eigenvalues) {
    auto nearest = std::min_element(remaining.begin(), remaining.end(), [&](auto a, auto b) {
      return std::abs(a - lambda) < std::abs(b - lambda);
    });
    EXPECT_LT(std::abs(*nearest - lambda), 1e-7 * leaf.scale);  // √ε: the zeros may be a 2×2 block
    remaining.erase(nearest);
  }
  ASSERT_EQ(remaining.size(), 2u);
  for (const auto& zero : remaining) EXPECT_LT(std::abs(zero), 1e-7 * leaf.scale);
}

// Rotation about the axis e1 with Γ = −e1, μ = m e1: in the leaf coordinates
// (δω2, δω3, δγ2, δγ3) the linearisation is X' = BY, Y' = CX for X = (δω2,
// δγ2), Y = (δω3, δγ3), so λ² runs over the eigenvalues z of BC:
//   B = [[ω(I3−I1)/I2, −m/I2], [1, ω]],  C = [[ω(I1−I2)/I3, m/I3], [−1, −ω]]
// (δω2' = (ω(I3−I1)δω3 − mδγ3)/I2, δγ2' = ωδγ3 + δω3, …). For I = (1, ½, c),
// m = ω = 1: det B·det C = 2c·1/(2c) = 1 and tr BC = 2 for every c, so
// z² − 2z + 1 = (z − 1)²: a double real pair λ = ±1 (the body is
// c = ¼). BC − 1 = [[(2c−1)/c, (4c−2)/c], [(1−2c)/(2c), (1−2c)/c]] vanishes
// only at c = ½, so for c ≠ ½ each λ = ±1 is a Jordan block.
State AxisRotation(double omega) { return MakeState({omega, 0, 0}, {-1, 0, 0}); }

// |δ(t)| of the linearised flow, from the difference of two orbits 1e-12
// apart (dopri5 at rtol 1e-13: the difference is resolved to ~1e-3 of
// itself), at t = T/2 and T.
std::pair<double, double> PerturbationGrowth(const Body& body, const State& x0, double span) {
  IntegratorOptions options{"dopri5", 0.01, 1e-13, 1e-16};
  State dx;
  dx << 0.3, -0.5, 0.7, 0.0, 0.4, -0.2;  // a generic direction
  dx *= 1e-12 / dx.norm();
  double at_half = 0, at_end = 0;
  for (double t_end : {0.5 * span, span}) {
    auto a = MakeIntegrator(options, nullptr), b = MakeIntegrator(options, nullptr);
    Orbit base(x0), perturbed(x0 + dx);
    a->Advance(body, base, t_end, nullptr);
    b->Advance(body, perturbed, t_end, nullptr);
    (t_end < span ? at_half : at_end) = (perturbed.x - base.x).norm() / 1e-12;
  }
  return {at_half, at_end};
}

TEST(LeafSpectrum, DoubleRealPairWithAJordanBlockIsUnstableAndSaidDefective) {
  const Body body{{1, 0.5, 1.25}, {1, 0, 0}};  // c = 1.25 in the derivation above
  for (double omega : {1.0, -1.0}) {
    const LeafSpectrum s = LinearStabilityOnLeaf(body, AxisRotation(omega));
    EXPECT_EQ(s.verdict, SpectralVerdict::kUnstable) << omega;
    EXPECT_EQ(s.structure, SpectrumStructure::kDefective) << omega;
    // A Jordan block splits under rounding ε by √ε: λ = ±1 to ~1e-8.
    for (const auto& lambda : s.eigenvalues) {
      EXPECT_NEAR(std::abs(lambda.real()), 1.0, 1e-7) << lambda;
      EXPECT_NEAR(lambda.imag(), 0.0, 1e-7) << lambda;
    }
    EXPECT_LT(s.separation, 1e-7);
  }
  // The integration agrees: between T/2 = 8 and T = 16 a perturbation grows
  // like t·e^{t} (Re λ = 1 with a Jordan block), a rate of
  // 1 + ln 2/8 = 1.09; a stable rotation would give ~0.
  const auto [half, end] = PerturbationGrowth(body, AxisRotation(1.0), 16.0);
  const double rate = std::log(end / half) / 8.0;
  EXPECT_GT(rate, 0.95);
  EXPECT_LT(rate, 1.15);
}

TEST(LeafSpectrum, DoubleRealPairOfTheSymmetricTopIsSemisimple) {
  // c = ½: I = (1, ½, ½) is a Lagrange top about e1 spinning upright below
  // its Maievskii threshold ω² = 4mI⊥/I∥² = 2 (see below): BC = 1, two
  // equal saddles.
  const LeafSpectrum s = LinearStabilityOnLeaf({{1, 0.5, 0.5}, {1, 0, 0}}, AxisRotation(1.0));
  EXPECT_EQ(s.verdict, SpectralVerdict::kUnstable);
  EXPECT_EQ(s.structure, SpectrumStructure::kSemisimple);
  for (const auto& lambda : s.eigenvalues) EXPECT_NEAR(std::abs(lambda.real()), 1.0, 1e-12);
}

TEST(LeafSpectrum, HamiltonianHopfThresholdIsUndecidedNotGuessed) {
  // The Lagrange top I = (1, ¾, ¾) about e1 spinning upright (Γ = −e1, m = 1)
  // at its Maievskii threshold ω² = 4mI⊥/I∥² = 3. In space its two nutation
  // frequencies meet at I∥ω/(2I⊥) = (2/3)ω; in the body, which turns at ω,
  // at ±(2/3 − 1)ω = ∓ω/3: the imaginary pairs collide at ±i/√3 (double, a
  // Jordan block), and on either side of ω = √3 the verdict differs.
  // Rounding cannot tell the side: undecided.
  const Body body{{1, 0.75, 0.75}, {1, 0, 0}};
  const double threshold = std::sqrt(3.0);
  const LeafSpectrum at = LinearStabilityOnLeaf(body, AxisRotation(threshold));
  EXPECT_EQ(at.verdict, SpectralVerdict::kUndecided);
  EXPECT_EQ(at.structure, SpectrumStructure::kDefective);
  EXPECT_FALSE(at.stable());
  for (const auto& lambda : at.eigenvalues) {
    EXPECT_NEAR(std::abs(lambda.imag()), 1 / threshold, 1e-6) << lambda;  // √ε of a Jordan block
  }
  // A resolved distance from the threshold decides (1e-3 relative in ω).
  EXPECT_EQ(LinearStabilityOnLeaf(body, AxisRotation(threshold * 1.001)).verdict,
            SpectralVerdict::kStable);
  EXPECT_EQ(LinearStabilityOnLeaf(body, AxisRotation(threshold * 0.999)).verdict,
            SpectralVerdict::kUnstable);
  // The integration agrees with "not exponentially unstable": a Jordan block
  // on the imaginary axis grows linearly, so doubling the time from 40 to 80
  // about doubles |δ| (an exponential of rate ≥ 0.05 would give ≥ e² = 7.4).
  const auto [half, end] = PerturbationGrowth(body, AxisRotation(threshold), 80.0);
  EXPECT_LT(end / half, 3.0);
  EXPECT_GT(end / half, 1.2);  // and it does grow: secular, not bounded
}

TEST(LeafSpectrum, RotationAboutMuChangesStabilityWhereTheLeafDeterminantVanishes) {
  // The hanging rotation Ω = ωe1, Γ = +e1 of I = (1, x, y), μ = e1 (m = 1)
  // at the default atlas's energy h = ½ω² − m = 1.5, so ω² = 5. With Γ = +e1
  // the derivation above gives B = [[ω(y−1)/x, −1/x], [−1, ω]],
  // C = [[ω(1−x)/y, 1/y], [1, −ω]]: det B·det C = (5(y−1) − 1)(5(x−1) − 1)/(xy)
  // vanishes on the lines x = 1.2 and y = 1.2, where a pair z = λ² passes
  // through 0 and stability changes. The atlas's cell centres x = 1.2 sit on
  // it: a double zero (a Jordan block, tr BC ≠ 0) that no rounding can
  // place on either side, hence undecided there, decided beside it.
  const double omega = std::sqrt(5.0);
  const State hanging = MakeState({omega, 0, 0}, {1, 0, 0});
  // The verdict from the closed form: stable iff both z are real and < 0.
  auto predicted = [omega](double x, double y) {
    const double b11 = omega * (y - 1) / x, b12 = -1 / x, b21 = -1, b22 = omega;
    const double c11 = omega * (1 - x) / y, c12 = 1 / y, c21 = 1, c22 = -omega;
    const double p11 = b11 * c11 + b12 * c21, p12 = b11 * c12 + b12 * c22;
    const double p21 = b21 * c11 + b22 * c21, p22 = b21 * c12 + b22 * c22;
    const double tr = p11 + p22, det = p11 * p22 - p12 * p21;
    const bool stable = tr * tr >= 4 * det && det > 0 && tr < 0;
    return stable ? SpectralVerdict::kStable : SpectralVerdict::kUnstable;
  };
  for (double y : {0.5, 1.5}) {
    for (double x : {1.19, 1.21}) {  // 0.01 off the line: resolved
      const SpectralVerdict v = LinearStabilityOnLeaf({{1, x, y}, {1, 0, 0}}, hanging).verdict;
      EXPECT_EQ(v, predicted(x, y)) << x << ", " << y;
    }
    // Across the line the verdict flips, whichever side is stable.
    EXPECT_NE(predicted(1.19, y), predicted(1.21, y)) << y;
    const LeafSpectrum on = LinearStabilityOnLeaf({{1, 1.2, y}, {1, 0, 0}}, hanging);
    EXPECT_EQ(on.verdict, SpectralVerdict::kUndecided) << y;
    EXPECT_EQ(on.structure, SpectrumStructure::kDefective) << y;
  }
  // The same on the line y = 1.2 (the body with its axes e2, e3 swapped).
  EXPECT_EQ(LinearStabilityOnLeaf({{1, 0.5, 1.2}, {1, 0, 0}}, hanging).verdict,
            SpectralVerdict::kUndecided);
}

TEST(LeafSpectrum, SymmetryZeroPairOfTiltedLagrangeRotationsIsExact) {
  // Every tilted permanent rotation of a Lagrange top lies on a circle of
  // them (turns about the axis e3) on its own leaf: an exact zero pair, so
  // the other pair decides, and nothing is left undecided.
  const Body body{{1, 1, 0.5}, {0, 0, 1}};
  // Γ = e = (sin θ, 0, cos θ), Ω = ωΓ: the balance (ω²IΓ + μ) × Γ = 0 asks
  // (ω² sin θ, 0, ½ω² cos θ + 1) ∥ (sin θ, 0, cos θ), i.e. ω² = 2/cos θ.
  const double theta = 0.4;
  const Vec3 e(std::sin(theta), 0, std::cos(theta));
  const double omega = std::sqrt(2.0 / std::cos(theta));
  const State x = MakeState(omega * e, e);
  State dxdt;
  EulerPoissonRhs(body, x.data(), dxdt.data());
  ASSERT_LT(dxdt.norm(), 1e-14);  // a fixed point
  const LeafSpectrum s = LinearStabilityOnLeaf(body, x);
  EXPECT_TRUE(s.decided());
  int zeros = 0;
  for (const auto& lambda : s.eigenvalues) zeros += lambda == std::complex<double>(0.0, 0.0);
  EXPECT_EQ(zeros, 2);  // exactly, not to round-off
}

// The full Staude system of a body at energy h, as the search builds it.
BalanceCostFunctor StaudeSystem(const Body& body, double h) {
  BalanceCostFunctor f;
  f.body = body;
  f.staude_weight = 1.0;
  f.energy_weight = 1.0;
  f.energy = h;
  return f;  // omega_ref = energy_ref = 1
}

TEST(NewtonPolish, ReachesRoundOffFromNearARegularRoot) {
  // Free top I = (1, 2, 3), h = 1: Ω = ω e3 with ½ I3 ω² = 1, Γ = e3 is an
  // isolated root (Γ × Ω = 0, K_geo = 0 on an axis, K = 0 without μ).
  const Body body{{1, 2, 3}, {0, 0, 0}};
  const double omega = std::sqrt(2.0 / 3.0);
  const internal::PolishedPoint p =
      internal::NewtonPolish(StaudeSystem(body, 1.0), Vec3(1e-3, -2e-3, omega + 1e-3),
                             Vec3(2e-3, 1e-3, 1.0), /*max_iterations=*/20);
  // Quadratic convergence from 2e-3 off: a few steps to the round-off of
  // rows of O(1) terms (a few ε), far below a Levenberg–Marquardt stall's 1e-10.
  EXPECT_LE(p.max_residual, 8 * std::numeric_limits<double>::epsilon());
  // The root itself to round-off of |Ω| ≈ 0.8 (a few ε, the Jacobian being
  // well conditioned on an isolated root).
  EXPECT_LE((p.omega - Vec3(0, 0, omega)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LE((p.gamma - Vec3::UnitZ()).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(NewtonPolish, ReportsTheResidualWhereThereIsNoRoot) {
  // μ = e3, h = −2 < min H = −|μ| = −1: the energy row H − h ≥ 1 everywhere,
  // so no iterate can be at round-off and the search must drop such a start.
  const Body body{{1, 2, 3}, {0, 0, 1}};
  const internal::PolishedPoint p = internal::NewtonPolish(
      StaudeSystem(body, -2.0), Vec3(0.1, 0.2, 0.3), Vec3(0, 0, 1), /*max_iterations=*/100);
  EXPECT_GE(p.max_residual, 1.0);
  EXPECT_TRUE(std::isfinite(p.max_residual));
}

}  // namespace
}  // namespace atlas
