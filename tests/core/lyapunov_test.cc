#include "core/lyapunov.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdint>
#include <numeric>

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
// e^{λt}, L = λt, so Y(t) = (2/t)∫₀ᵗ λs ds = λt and ⟨Y⟩(t) = λt/2. The
// step rule is exact for linear L even without the rates. (The right-end sum
// of the old code gave λ(t + h) and λ(t + 3h)/2.)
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
  EXPECT_NEAR(r.megno_y, lambda * end, 1e-10 * end);
  EXPECT_NEAR(r.megno, lambda * end / 2, 1e-10 * end);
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

// The shear flow δ' = Nδ, N = [[0, 1], [0, 0]] (a torus flow with
// action-dependent frequency), from δ(0) = (1, 1)/√2: |δ|² = ((1 + t)² + 1)/2
// and L' = (1 + t)/((1 + t)² + 1). With u = 1 + s,
//   ∫ s L' ds = ∫ (u − 1)u/(u² + 1) du = u − ½ ln(u² + 1) − atan u,
// so S(t) = ∫₀ᵗ s dL = t − ½ ln(((1 + t)² + 1)/2) − atan(1 + t) + π/4 and
// Y = 2S/t exactly; ⟨Y⟩(T) = (1/T)∫₀ᵀ Y by Simpson's rule on 2·10⁵ panels
// (error ~h⁴·max|Y⁽⁴⁾| ≈ 1e-19). The steps are deliberately uneven, from
// 0.02 to 0.3 in a golden-ratio sequence, each the exact map [[1, h], [0, 1]],
// renormalised at the first step past every whole time unit.
double ShearS(double t) {
  return t - 0.5 * std::log(((1 + t) * (1 + t) + 1) / 2) - std::atan(1 + t) + std::atan(1.0);
}

struct UnevenMegno {
  double end, megno_y, megno, old_megno;
};

UnevenMegno ShearMegnoOnUnevenSteps(bool with_rates) {
  LyapunovAccumulator accumulator;
  Eigen::MatrixXd tangents(2, 1);
  accumulator.Start(LyapunovOptions(), tangents);
  auto rate = [&] {
    const Eigen::Vector2d d = tangents.col(0);
    return with_rates ? d[0] * d[1] / d.squaredNorm() : LyapunovAccumulator::kUnknownRate;
  };
  accumulator.SetStartRate(rate());
  // The right-end sum of the old code, kept alongside for contrast.
  double old_sum = 0, old_integral = 0, log_norm = std::log(tangents.norm());
  double t = 0;
  for (int k = 0; t < 100; ++k) {
    const double h = 0.02 + 0.28 * std::fmod(0.6180339887498949 * k, 1.0);
    Eigen::Matrix2d map;
    map << 1, h, 0, 1;
    tangents = map * tangents;
    const double before = std::floor(t);
    t += h;
    accumulator.ObserveStep(t, h, tangents, rate());
    const double now = std::log(tangents.norm());
    old_sum += t * (now - log_norm);
    old_integral += h * 2 * old_sum / t;
    log_norm = now;
    if (std::floor(t) > before) {
      accumulator.Renormalize(t, tangents);
      log_norm = 0;
    }
  }
  const LyapunovResult r = accumulator.Finish(t, tangents);
  return {t, r.megno_y, r.megno, old_integral / t};
}

double ShearMeanMegno(double end) {
  const int panels = 200000;
  const double h = end / panels;
  double sum = 0;
  for (int i = 0; i <= panels; ++i) {
    const double s = i * h;
    const double y = s == 0 ? 0.0 : 2 * ShearS(s) / s;
    sum += (i == 0 || i == panels ? 1 : i % 2 == 1 ? 4 : 2) * y;
  }
  return sum * h / 3 / end;
}

TEST(Megno, ExactForUnevenStepsOnTheShearFlow) {
  const UnevenMegno m = ShearMegnoOnUnevenSteps(true);
  const double reference = ShearMeanMegno(m.end);
  // Fourth order: the Hermite rule's error per step is h⁵|L⁽⁴⁾|/720, with
  // L⁽⁴⁾ = −6(u⁴ − 6u² + 1)/(u² + 1)⁴ (u = 1 + t): ≤ 1.5 and integrable, so
  // summed with h ≤ 0.3 the error in S is ≤ 0.3⁴/720·∫|L⁽⁴⁾| ≈ 1e-5; in
  // Y(T) = 2S/T ≤ 2e-7, and in ⟨Y⟩ (the error of Y(t) is 2δS/t) ≤
  // 2δS(1 + ln T)/T ≈ 1.1e-6. The old right-end sum misses by more than 1e-3
  // on the same steps.
  EXPECT_NEAR(m.megno_y, 2 * ShearS(m.end) / m.end, 2e-7);
  EXPECT_NEAR(m.megno, reference, 1.1e-6);
  EXPECT_GT(std::abs(m.old_megno - reference), 1e-3);
}

TEST(Megno, WithoutRatesTheRuleIsSecondOrder) {
  // No L' from the caller (a bare map): midpoint and trapezoid, error per
  // step h³|L''|/12, summed ≤ 0.3²/12·∫|L''| ≈ 7.5e-3 in S (∫|L''| ≈ 1), so
  // ≤ 2δS(1 + ln T)/T ≈ 8e-4 in ⟨Y⟩ (1.1e-4 measured; the old sum 2.3e-2).
  const UnevenMegno m = ShearMegnoOnUnevenSteps(false);
  const double reference = ShearMeanMegno(m.end);
  EXPECT_LT(std::abs(m.megno - reference), 1e-3);
  EXPECT_LT(std::abs(m.megno - reference), std::abs(m.old_megno - reference));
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
  EXPECT_EQ(internal::StepsPerEvent(1.0, 0.1), 10);  // τ/h = 10 exactly in binary
  EXPECT_EQ(internal::StepsPerEvent(0.26, 0.1), 3);  // round(2.6)
  EXPECT_EQ(internal::StepsPerEvent(0.01, 0.1), 1);  // at least one step between events
  // τ/h = 1e302 is beyond long: clamped to 2⁶², later than any run, not
  // the "every step" that an overflowing lround gave.
  EXPECT_EQ(internal::StepsPerEvent(1e300, 0.01), std::int64_t{1} << 62);
  EXPECT_EQ(internal::TransientEndStep(0.0, 0.1), 0);    // no transient
  EXPECT_EQ(internal::TransientEndStep(5.0, 0.1), 50);   // 5/0.1 rounds to 50 exactly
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
