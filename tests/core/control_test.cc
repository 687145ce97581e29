// The controlled system, the curvature split, the family reference and the
// GCCT and baseline laws (paper §C1–C3; docs/model.md).
#include "core/control.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <string>

#include "core/integrator.h"

namespace atlas {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
const Body kBenchmarkBody{{2, 2, 1}, {1, 0, 0}};  // the benchmark body (docs/model.md)

ControlManoeuvre Manoeuvre(double delta_deg) {
  ControlManoeuvre m;
  m.delta_deg = delta_deg;
  return m;
}

TEST(ControlledSystem, ZeroTorqueIsBitwiseTheCoreRk4) {
  // A generic state (no zero component) so that no signed zero can appear;
  // ControlledRk4Step repeats odeint's runge_kutta4 operation by operation,
  // and u = 0 adds +0 to each Ω' component, which changes no value.
  const State x0 = MakeState(Vec3(0.3, -0.7, 1.1), Vec3(0.48, 0.6, -0.64));
  ControlManoeuvre m;
  m.steps = 1000;
  m.duration = 10;  // dt = 0.01
  std::string error;
  auto rk4 = MakeIntegrator({"rk4", m.dt(), 1e-10, 1e-12}, &error);
  ASSERT_NE(rk4, nullptr) << error;
  Orbit orbit(x0);
  const ZeroController zero;
  const ControlRun with_zero = SimulateControlled(m, &zero, &x0);
  const ControlRun with_null = SimulateControlled(m, nullptr, &x0);
  for (int n = 1; n <= m.steps; ++n) {
    rk4->do_step(m.body, orbit, m.dt());
    ASSERT_EQ(std::memcmp(orbit.x.data(), with_zero.x[n].data(), sizeof(State)), 0) << "step " << n;
    ASSERT_EQ(std::memcmp(orbit.x.data(), with_null.x[n].data(), sizeof(State)), 0) << "step " << n;
  }
}

TEST(ControlledSystem, ZeroTorqueRhsIsBitwiseTheUncontrolledRhs) {
  const State x = MakeState(Vec3(0.3, -0.7, 1.1), Vec3(0.48, 0.6, -0.64));
  const double u[3] = {0, 0, 0};
  State with_u, without_u;
  EulerPoissonRhs(kBenchmarkBody, x.data(), with_u.data(), u);
  EulerPoissonRhs(kBenchmarkBody, x.data(), without_u.data());
  EXPECT_EQ(std::memcmp(with_u.data(), without_u.data(), sizeof(State)), 0);
}

TEST(StaudeFamily, IsBalancedAndStationary) {
  for (double theta_deg : {-60.0, 0.0, 20.0, 50.0, 80.0}) {
    const State x = FamilyState(kBenchmarkBody, theta_deg * kDegree);
    // ρ² cos θ = 1 makes K_geo + K_ext vanish; |Ω| ≤ 2.4 here, so round-off
    // in the products is below 1e-15.
    EXPECT_LT(BalanceResidual(kBenchmarkBody, x).norm(), 1e-15) << theta_deg;
    EXPECT_LT(x.tail<3>().cross(x.head<3>()).norm(), 1e-15) << theta_deg;  // Γ ∥ Ω
    EXPECT_DOUBLE_EQ(x.tail<3>().norm(), 1.0);
  }
  // θ = 60°: cos θ = ½, ρ = √2 (the benchmark's Staude family).
  EXPECT_NEAR(FamilyOmega(kBenchmarkBody, 60 * kDegree).norm(), std::sqrt(2.0), 1e-15);
}

TEST(StaudeFamily, OmegaDerivativeMatchesCentralDifference) {
  const double theta = 0.7, h = 1e-5;
  const Vec3 fd =
      (FamilyOmega(kBenchmarkBody, theta + h) - FamilyOmega(kBenchmarkBody, theta - h)) / (2 * h);
  // Central-difference error ~ h²|Ω'''|/6 ≈ 1e-10, round-off ~ 1e-16/h = 1e-11.
  EXPECT_LT((fd - FamilyOmegaDerivative(kBenchmarkBody, theta)).norm(), 1e-9);
}

TEST(FamilyProfile, ArrivesWithZeroRateAndAcceleration) {
  FamilyProfile p{0.2, 0.5, 20, 0.25};
  EXPECT_DOUBLE_EQ(p.Theta(0), 0.2);
  EXPECT_NEAR(p.Theta(20), 0.7, 1e-15);
  EXPECT_NEAR(p.Theta(19.999999), 0.7, 1e-12);  // θ − θ1 = O((T − t)³) near the end
  EXPECT_EQ(p.Rate(0), 0);
  EXPECT_EQ(p.Rate(20), 0);
  EXPECT_EQ(p.Acceleration(20), 0);
  // Cruise rate δ / (T(1 − ramp)) = 0.5 / 15 on [5, 15].
  EXPECT_NEAR(p.Rate(10), 0.5 / 15, 1e-15);
  // θ' is the derivative of θ: trapezoid over 20000 steps, error ~ 1e-10.
  double integral = 0;
  for (int n = 0; n < 20000; ++n) integral += 0.5e-3 * (p.Rate(n * 1e-3) + p.Rate((n + 1) * 1e-3));
  EXPECT_NEAR(integral, 0.5, 1e-8);
}

TEST(FamilyReference, IsAnExactSolutionWithItsTorque) {
  const ControlManoeuvre m = Manoeuvre(60);
  const GcctController gcct(m);
  for (double t : {1.0, 4.0, 10.0, 17.0}) {
    const FamilyReference ref = ReferenceAt(kBenchmarkBody, gcct.profile(), t);
    const double h = 1e-5;
    const State fd = (ReferenceAt(kBenchmarkBody, gcct.profile(), t + h).x -
                      ReferenceAt(kBenchmarkBody, gcct.profile(), t - h).x) /
                     (2 * h);
    State f;
    EulerPoissonRhs(kBenchmarkBody, ref.x.data(), f.data(), ref.torque.data());
    // Same central-difference budget as above: 1e-9.
    EXPECT_LT((fd - f).norm(), 1e-9) << t;
    EXPECT_LT((fd.head<3>() - ref.omega_rate).norm(), 1e-9) << t;
  }
}

TEST(CurvatureSplit, SumsToTorqueAndIsOrthogonalInKineticMetric) {
  const Vec3 omega(0.4, -1.3, 0.9), u(0.2, 0.5, -0.7);
  const CurvatureSplit split = SplitControl(kBenchmarkBody, omega, u);
  ASSERT_FALSE(split.degenerate);
  EXPECT_LT((split.pre + split.mix - u).norm(), 1e-15);
  double geo[3];
  KGeo(kBenchmarkBody, omega.data(), geo);
  const Vec3 k(geo[0], geo[1], geo[2]);
  const Vec3 pre_curvature = split.pre.cwiseQuotient(kBenchmarkBody.inertia);  // K_c(u_pre)
  const Vec3 mix_curvature = split.mix.cwiseQuotient(kBenchmarkBody.inertia);
  EXPECT_LT(pre_curvature.cross(k).norm(), 1e-15);  // K_c(u_pre) ∈ span{K_geo}
  // ⟨K_c(u_mix), K_geo⟩_I = 0, to round-off of numbers of size 1.
  EXPECT_LT(std::abs(mix_curvature.dot(kBenchmarkBody.inertia.cwiseProduct(k))), 1e-15);
}

TEST(CurvatureSplit, OnTheFamilyPreIsTheE2Torque) {
  // K_geo(Ω_fam) = −½ sin θ e2, so u_pre = (uᵀk / kᵀIk) I k = (0, u2, 0).
  const Vec3 omega = FamilyOmega(kBenchmarkBody, 40 * kDegree);
  const CurvatureSplit split = SplitControl(kBenchmarkBody, omega, Vec3(1, 1, 1));
  EXPECT_LT((split.pre - Vec3(0, 1, 0)).norm(), 1e-15);
  EXPECT_LT((split.mix - Vec3(1, 0, 1)).norm(), 1e-15);
}

TEST(CurvatureSplit, WhereKGeoVanishesAllIsMix) {
  // Ω = e1 and Ω = e3 are principal axes: K_geo = 0, span{K_geo} = {0}.
  for (const Vec3& omega : {Vec3(1, 0, 0), Vec3(0, 0, 2)}) {
    const CurvatureSplit split = SplitControl(kBenchmarkBody, omega, Vec3(0.1, 0.2, 0.3));
    EXPECT_TRUE(split.degenerate);
    EXPECT_EQ(split.pre, Vec3::Zero());
    EXPECT_EQ(split.mix, Vec3(0.1, 0.2, 0.3));
  }
}

TEST(LqrGain, MatchesTheAnalyticDoubleIntegrator) {
  // x'' = u, Q = I, R = 1: P = [[√3, 1], [1, √3]], K = (1, √3).
  Eigen::MatrixXd a(2, 2), b(2, 1);
  a << 0, 1, 0, 0;
  b << 0, 1;
  const Eigen::MatrixXd k =
      LqrGain(a, b, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1));
  ASSERT_EQ(k.size(), 2);
  EXPECT_NEAR(k(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(k(0, 1), std::sqrt(3.0), 1e-12);
}

TEST(LqrGain, RefusesAnUnstabilisablePair) {
  // x1' = x1 is unstable and not reached by u (B = e2): no gain stabilises,
  // so none may be returned, whatever the eigen-solve gives for the Riccati
  // equation (whose solutions here have p11 = −½ < 0: not a Lyapunov proof).
  Eigen::MatrixXd a(2, 2), b(2, 1);
  a << 1, 0, 0, -1;
  b << 0, 1;
  EXPECT_EQ(LqrGain(a, b, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1)).size(),
            0);
}

TEST(ControlManoeuvre, RejectsBodiesWithoutTheFamilyAndBadAngles) {
  std::string error;
  ControlManoeuvre m;
  EXPECT_TRUE(m.IsValid(&error)) << error;
  m.delta_deg = 70;  // θ0 + δ = 90°: ρ = 1/√cos θ is infinite
  EXPECT_FALSE(m.IsValid(&error));
  m = ControlManoeuvre{};
  m.body.mu = Vec3(0, 0, 1);
  EXPECT_FALSE(m.IsValid(&error));
  EXPECT_NE(error.find("mu"), std::string::npos);
  m = ControlManoeuvre{};
  m.body.inertia = Vec3(1, 1, 2);  // I1 < I3: the balance has no real ρ
  EXPECT_FALSE(m.IsValid(&error));
}

class ControlBenchmark : public ::testing::TestWithParam<double> {};

// The benchmark's acceptance: every method within 1e-3 of the target at T.
TEST_P(ControlBenchmark, GcctReachesTheTarget) {
  const ControlManoeuvre m = Manoeuvre(GetParam());
  const GcctController gcct(m);
  const ControlMetrics metrics = MeasureControl(m, SimulateControlled(m, &gcct));
  EXPECT_LT(metrics.terminal_error, 1e-3);
  // Starting on its own reference, only RK4's error (dt = 0.025) moves it off,
  // and the feedback keeps that at the 1e-8 level, far below 1e-3.
  EXPECT_LT(metrics.terminal_error, 1e-6);
}

TEST_P(ControlBenchmark, GcctFeedbackRecoversFromAPerturbedStart) {
  const ControlManoeuvre m = Manoeuvre(GetParam());
  const GcctController gcct(m);
  State start = FamilyState(m.body, m.theta0());
  start += 0.02 * (State() << 1, -1, 1, 0.5, 1, -0.5).finished();
  start.tail<3>().normalize();
  // Error ~ 0.03 decays like (1 + ωn t) e^{−ωn t} with ωn = 1: ~1e-9 at T = 20.
  const ControlMetrics metrics = MeasureControl(m, SimulateControlled(m, &gcct, &start));
  EXPECT_LT(metrics.terminal_error, 1e-3);
}

TEST_P(ControlBenchmark, BaselineReachesTheTarget) {
  const ControlManoeuvre m = Manoeuvre(GetParam());
  const BaselineController baseline(m);
  const ControlMetrics metrics = MeasureControl(m, SimulateControlled(m, &baseline));
  EXPECT_LT(metrics.terminal_error, 1e-3);
}

TEST_P(ControlBenchmark, GcctKeepsTheBalanceResidualOrderOfTheRate) {
  // On the reference the residual is (½ θ' ρ sin θ, 0, 0), largest while
  // cruising at θ'_c = δ / 15 (ramp 0.25 of T = 20): below its value at θ1,
  // and at least its value where the cruise ends, θ1 − θ'_c τ/2 = θ1 − δ/6.
  const ControlManoeuvre m = Manoeuvre(GetParam());
  const GcctController gcct(m);
  const ControlMetrics metrics = MeasureControl(m, SimulateControlled(m, &gcct));
  const double delta = m.delta_deg * kDegree, rate = delta / 15;
  auto residual_at = [&](double theta) {
    return 0.5 * rate * FamilyOmega(m.body, theta).norm() * std::sin(theta);
  };
  // 1e-6: the closed loop stays on the reference to ~1e-8 (test above).
  EXPECT_LE(metrics.max_balance_residual, residual_at(m.theta1()) + 1e-6);
  EXPECT_GE(metrics.max_balance_residual, residual_at(m.theta1() - delta / 6) - 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Deltas, ControlBenchmark, ::testing::Values(10.0, 30.0, 60.0));

}  // namespace
}  // namespace atlas
