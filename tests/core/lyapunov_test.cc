#include "core/lyapunov.h"

#include <cmath>
#include <cstdint>
#include <numeric>

#include <Eigen/LU>
#include <gtest/gtest.h>

namespace atlas {
namespace {

constexpr int kDim = 6;
constexpr double kStep = 0.1;

// A = S diag(e^{λ_i h}) S⁻¹ with a fixed, non-orthogonal S: the linear map
// with exponents λ_i whose eigenvectors are not orthogonal, so the QR frame
// has work to do.
Eigen::MatrixXd LinearMap(const Eigen::VectorXd& exponents, double h) {
  Eigen::MatrixXd s(kDim, kDim);
  for (int i = 0; i < kDim; ++i) {
    for (int j = 0; j < kDim; ++j) s(i, j) = i == j ? 1.0 : 0.4 * std::sin(1.0 + i + 2.0 * j);
  }
  const Eigen::VectorXd growth = (exponents * h).array().exp();
  return s * growth.asDiagonal() * s.inverse();
}

Eigen::VectorXd KnownExponents() {
  Eigen::VectorXd lambda(kDim);
  lambda << 0.5, 0.25, 0.0, -0.2, -0.45, -0.75;  // gaps ≥ 0.2
  return lambda;
}

TangentMapStep Apply(const Eigen::MatrixXd& a) {
  return [a](double, double, Eigen::Ref<Eigen::MatrixXd> tangents) { tangents = a * tangents; };
}

TEST(LyapunovSpectrum, LinearMapExponentsToOneInAMillion) {
  // After a transient of 100 the frame is aligned with the Schur vectors to
  // e^{−gap·100} ≤ e^{−20} ≈ 2e-9, and from then on every step's R has the
  // diagonal e^{λ_i h} up to that: each exponent is exact to far below 1e-6.
  const Eigen::VectorXd lambda = KnownExponents();
  LyapunovOptions options;
  options.num_exponents = kDim;
  options.transient = 100;
  const LyapunovResult r =
      RunTangentMap(Apply(LinearMap(lambda, kStep)), kDim, kStep, 3000, options);
  ASSERT_EQ(r.exponents.size(), 6u);
  EXPECT_NEAR(r.measured_time, 200.0, 1e-9);
  for (int i = 0; i < kDim; ++i) EXPECT_NEAR(r.exponents[i], lambda[i], 1e-6) << "i = " << i;
  // Σλ = ln|det A| / h = Σλ_i exactly, transient or not.
  EXPECT_NEAR(std::accumulate(r.exponents.begin(), r.exponents.end(), 0.0), lambda.sum(), 1e-12);
}

TEST(LyapunovSpectrum, MaximalExponentAloneEqualsTheFirstOfTheSpectrum) {
  // Column 0 is never mixed with the others, so Benettin's single vector and
  // the QR frame's first column grow alike (to round-off in the QR).
  const Eigen::MatrixXd a = LinearMap(KnownExponents(), kStep);
  LyapunovOptions options;
  options.transient = 100;
  const LyapunovResult single = RunTangentMap(Apply(a), kDim, kStep, 3000, options);
  options.num_exponents = kDim;
  const LyapunovResult frame = RunTangentMap(Apply(a), kDim, kStep, 3000, options);
  EXPECT_NEAR(single.mle, 0.5, 1e-6);
  EXPECT_NEAR(single.mle, frame.exponents[0], 1e-12);
  EXPECT_NEAR(single.megno, frame.megno, 1e-9);
  EXPECT_NEAR(single.fli, frame.fli, 1e-9);
}

// e^{λh} times a rotation of three planes: every vector grows exactly like
// e^{λt}, so the discrete MEGNO has a closed form. With t_k = kh:
//   Y(t_n) = (2/t_n) Σ t_k λh = λh(n+1) = λ(t_n + h),
//   ⟨Y⟩(t_n) = (1/t_n) Σ h λ(t_k + h) = λ(t_n + 3h)/2.
Eigen::MatrixXd IsotropicGrowth(double lambda, double h) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(kDim, kDim);
  for (int plane = 0; plane < 3; ++plane) {
    const double angle = 0.3 * (plane + 1);
    a.block<2, 2>(2 * plane, 2 * plane) << std::cos(angle), -std::sin(angle), std::sin(angle),
        std::cos(angle);
  }
  return std::exp(lambda * h) * a;
}

TEST(Megno, ExponentialGrowthOverTenThousandTimeUnitsStaysFinite) {
  // |δ(10⁴)| = e^{10⁴} would overflow a double ~14 times over; the
  // renormalisation every τ = 1 keeps it at most e^1.
  const double lambda = 1.0, end = 1e4;
  const long steps = 100000;
  LyapunovOptions options;
  const LyapunovResult r =
      RunTangentMap(Apply(IsotropicGrowth(lambda, kStep)), kDim, kStep, steps, options);
  // Each step adds ln e^{λh} = 0.1 up to a rounding of 1e-16: relative 1e-10 is ample.
  EXPECT_NEAR(r.mle, lambda, 1e-10);
  EXPECT_NEAR(r.fli, lambda * end, 1e-10 * end);
  EXPECT_NEAR(r.megno_y, lambda * (end + kStep), 1e-10 * end);
  EXPECT_NEAR(r.megno, lambda * (end + 3 * kStep) / 2, 1e-10 * end);
}

TEST(Megno, LinearGrowthTendsToTwo) {
  // The shear δ ↦ (δ1 + hδ2, δ2) is the tangent map of a torus flow with
  // action-dependent frequency: |δ(t)| = |(1 + t, 1)|/√2 grows linearly,
  // λ(T) = ln|δ(T)|/T exactly, and ⟨Y⟩ = 2 − O((ln T)²/T) (≈ 0.0085 at 10⁴).
  Eigen::MatrixXd shear = Eigen::MatrixXd::Identity(2, 2);
  shear(0, 1) = kStep;
  const double end = 1e4;
  const LyapunovResult r = RunTangentMap(Apply(shear), 2, kStep, 100000, LyapunovOptions());
  EXPECT_NEAR(r.mle * end, std::log(std::hypot(1 + end, 1.0) / std::sqrt(2.0)), 1e-9);
  EXPECT_LT(std::abs(r.megno - 2), 2 * std::log(end) * std::log(end) / end);
}

TEST(Lyapunov, TransientOnlyDelaysTheMeasurement) {
  // With the transient longer than the run nothing is measured: NaN, not 0.
  LyapunovOptions options;
  options.transient = 50;
  const LyapunovResult r =
      RunTangentMap(Apply(IsotropicGrowth(1.0, kStep)), kDim, kStep, 400, options);
  EXPECT_TRUE(std::isnan(r.mle));
  EXPECT_EQ(r.measured_time, 0.0);
  // FLI and MEGNO run from t = 0 regardless.
  EXPECT_NEAR(r.fli, 40.0, 1e-9);
}

TEST(FixedStepSchedule, EventsFallOnWholeStepsAndHugeIntervalsMeanNever) {
  EXPECT_EQ(internal::StepsPerEvent(1.0, 0.1), 10);   // τ/h = 10 exactly in binary
  EXPECT_EQ(internal::StepsPerEvent(0.26, 0.1), 3);   // round(2.6)
  EXPECT_EQ(internal::StepsPerEvent(0.01, 0.1), 1);   // at least one step between events
  // τ/h = 1e302 is beyond long: clamped to 2⁶², later than any run, not
  // the "every step" that an overflowing lround gave.
  EXPECT_EQ(internal::StepsPerEvent(1e300, 0.01), std::int64_t{1} << 62);
  EXPECT_EQ(internal::TransientEndStep(0.0, 0.1), 0);  // no transient
  EXPECT_EQ(internal::TransientEndStep(5.0, 0.1), 50);  // 5/0.1 rounds to 50 exactly
  EXPECT_EQ(internal::TransientEndStep(5.01, 0.1), 51);  // the first step at or after it
}

TEST(LyapunovOptions, RejectsBadValues) {
  std::string error;
  LyapunovOptions options;
  EXPECT_TRUE(options.IsValid(&error));
  options.renormalization_interval = 0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("renormalization_interval"), std::string::npos);
  options = LyapunovOptions();
  options.initial_tangent = Eigen::VectorXd::Zero(6);
  EXPECT_FALSE(options.IsValid(&error));
  options = LyapunovOptions();
  options.num_exponents = 7;
  LyapunovAccumulator accumulator;
  Eigen::MatrixXd tangents(6, 7);
  EXPECT_THROW(accumulator.Start(options, tangents), std::invalid_argument);
}

}  // namespace
}  // namespace atlas
