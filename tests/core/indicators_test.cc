#include "core/indicators.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

namespace atlas {
namespace {

State InitialState() { return MakeState({0.5, 0.3, 0.8}, Vec3(0.3, 0.5, -0.8).normalized()); }

// A generic heavy top (no integral beyond energy, area and the Casimir) on
// an orbit in its chaotic sea: λ ≈ 0.13.
const Body kChaoticBody{{1, 2, 3}, {1, 1, 1}};

IndicatorOptions Options(const std::string& list, const std::string& integrator, double time) {
  IndicatorOptions options;
  std::string error;
  EXPECT_TRUE(ParseIndicatorList(list, &options.indicators, &error)) << error;
  options.integrator.name = integrator;
  options.time = time;
  return options;
}

// Exponents over consecutive blocks of `block` time units, from the history
// (one sample per renormalisation, τ = 1).
std::vector<double> BlockExponents(const IndicatorReport& r, double block) {
  std::vector<double> out;
  double start_t = 0, start_growth = 0;
  for (const LyapunovSample& s : r.history) {
    if (s.t - start_t >= block - 1e-9) {
      out.push_back((s.log_growth - start_growth) / (s.t - start_t));
      start_t = s.t;
      start_growth = s.log_growth;
    }
  }
  return out;
}

// Standard error of the mean exponent from its block estimates.
double StandardError(const std::vector<double>& blocks) {
  const double n = static_cast<double>(blocks.size());
  const double mean = std::accumulate(blocks.begin(), blocks.end(), 0.0) / n;
  double sum = 0;
  for (double b : blocks) sum += (b - mean) * (b - mean);
  return std::sqrt(sum / (n - 1) / n);
}

struct IntegrableTop {
  const char* name;
  Body body;
};

class IntegrableTopTest : public ::testing::TestWithParam<IntegrableTop> {};

TEST_P(IntegrableTopTest, MleFallsLikeLogTOverTAndMegnoTendsToTwo) {
  // On an invariant torus tangent vectors grow linearly, |δ(t)| ≈ b t, so
  // λ(t) = ln|δ(t)|/t = (ln t + ln b)/t. The band ln|δ|/ln t ∈ [0.5, 1.5] for
  // t ∈ [100, T] allows |ln b| up to ½ ln 100 = 2.3 (a chaotic orbit, λ ≈ 0.13,
  // leaves it by t = 100: ln|δ| ≈ 13). ⟨Y⟩ → 2 like (ln T)/T; by T = 1000 it
  // is within 0.1.
  // Both with fixed steps and with rkf78's adaptive ones.
  const IntegrableTop& top = GetParam();
  for (const char* integrator : {"lie_poisson4", "rkf78"}) {
    IndicatorOptions options = Options("mle,megno", integrator, 1000);
    options.record_history = true;
    IndicatorEngine engine(options);
    const IndicatorReport r = engine.Run(top.body, InitialState());
    ASSERT_TRUE(r.ok()) << r.failure;
    for (const LyapunovSample& s : r.history) {
      if (s.t < 100) continue;
      const double ratio = s.log_growth / std::log(s.t);
      ASSERT_GT(ratio, 0.5) << top.name << " " << integrator << " at t = " << s.t;
      ASSERT_LT(ratio, 1.5) << top.name << " " << integrator << " at t = " << s.t;
    }
    EXPECT_NEAR(r.megno, 2.0, 0.1) << top.name << " " << integrator;
    EXPECT_LT(r.mle, 1.5 * std::log(1000.0) / 1000.0) << top.name << " " << integrator;
  }
}

INSTANTIATE_TEST_SUITE_P(Tops, IntegrableTopTest,
                         ::testing::Values(IntegrableTop{"euler", Body{{1, 2, 3}, {0, 0, 0}}},
                                           IntegrableTop{"lagrange", Body{{1, 1, 1.5}, {0, 0, 1}}},
                                           IntegrableTop{"kovalevskaya",
                                                         Body{{2, 2, 1}, {1, 0, 0}}}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(ChaoticOrbit, MleIsPositiveAndAgreesBetweenIntegrators) {
  // Two integrators follow different (round-off-separated) orbits of the same
  // chaotic sea, so their finite-time exponents are two samples of one
  // statistic. Its standard error comes from 20 blocks of 100 time units
  // each; the two must agree within 4 combined standard errors.
  std::vector<double> mle, error;
  for (const char* integrator : {"lie_poisson4", "dopri5"}) {
    IndicatorOptions options = Options("mle", integrator, 2000);
    options.record_history = true;
    IndicatorEngine engine(options);
    const IndicatorReport r = engine.Run(kChaoticBody, InitialState());
    ASSERT_TRUE(r.ok()) << r.failure;
    mle.push_back(r.mle);
    error.push_back(StandardError(BlockExponents(r, 100)));
    // Clearly positive: far above the integrable bound ln T / T = 0.0038, and
    // ten standard errors away from 0.
    EXPECT_GT(r.mle, 0.05) << integrator;
    EXPECT_GT(r.mle, 10 * error.back()) << integrator;
  }
  EXPECT_NEAR(mle[0], mle[1], 4 * std::hypot(error[0], error[1]))
      << "lie_poisson4 " << mle[0] << " ± " << error[0] << ", dopri5 " << mle[1] << " ± "
      << error[1];
}

TEST(ChaoticOrbit, MegnoGrowsLikeHalfLambdaTOverTenThousandTimeUnits) {
  // ⟨Y⟩(T) = λT/2 + O(fluctuation of ln|δ| − λt), which here is a few units
  // against λT/2 ≈ 65 (T = 10³) and ≈ 650 (T = 10⁴): ±20 % is ample. Over
  // 10⁴ time units |δ| would reach e^1300, far past overflow, without the
  // renormalisation every τ = 1.
  // Fixed steps and rkf78's adaptive ones alike.
  for (const char* integrator : {"lie_poisson4", "rkf78"}) {
    for (double end : {1e3, 1e4}) {
      IndicatorOptions options = Options("mle,megno,fli", integrator, end);
      options.integrator.dt = 0.02;
      IndicatorEngine engine(options);
      const IndicatorReport r = engine.Run(kChaoticBody, InitialState());
      ASSERT_TRUE(r.ok()) << r.failure;
      ASSERT_TRUE(std::isfinite(r.megno) && std::isfinite(r.fli));
      EXPECT_NEAR(r.megno / (r.mle * end / 2), 1.0, 0.2) << integrator << " T = " << end;
      // FLI is the running maximum of ln|δ| ≈ λT.
      EXPECT_NEAR(r.fli / (r.mle * end), 1.0, 0.1) << integrator << " T = " << end;
    }
  }
}

TEST(ChaoticOrbit, SpectrumHasTheHamiltonianStructure) {
  // (λ, 0, 0, 0, 0, −λ): the flow direction, the energy and the two Casimirs
  // give zeros, and the symplectic leaf pairs λ with −λ. Finite-time zeros
  // and the pairing defect decay like ln T / T (linear growth along the
  // torus-like directions); 2 ln T / T = 0.0076 at T = 2000. The splitting's
  // substeps all have determinant 1, so the sum is 0 to round-off
  // (≈ 1e-16 · √(steps) / T per renormalisation; 1e-12 is generous).
  IndicatorOptions options = Options("lyapunov_spectrum", "lie_poisson4", 2000);
  IndicatorEngine engine(options);
  const IndicatorReport r = engine.Run(kChaoticBody, InitialState());
  ASSERT_TRUE(r.ok()) << r.failure;
  const auto& l = r.lyapunov_spectrum;
  const double zero_tolerance = 2 * std::log(2000.0) / 2000.0;
  EXPECT_GT(l[0], 0.05);
  for (int i = 1; i < 5; ++i) EXPECT_LT(std::abs(l[i]), zero_tolerance) << "λ_" << i + 1;
  EXPECT_LT(std::abs(l[0] + l[5]), zero_tolerance);
  EXPECT_LT(std::abs(std::accumulate(l.begin(), l.end(), 0.0)), 1e-12);
}

TEST(ChaoticOrbit, RungeKuttaSpectrumSumsToZeroWithinItsTolerance) {
  // dopri5's map is volume-preserving only up to its local error (rtol 1e-10):
  // Σλ = (1/T) ln det DΦ_T stays within 1e-8.
  IndicatorOptions options = Options("lyapunov_spectrum", "dopri5", 500);
  IndicatorEngine engine(options);
  const IndicatorReport r = engine.Run(kChaoticBody, InitialState());
  ASSERT_TRUE(r.ok()) << r.failure;
  const auto& l = r.lyapunov_spectrum;
  EXPECT_LT(std::abs(std::accumulate(l.begin(), l.end(), 0.0)), 1e-8);
}

TEST(Megno, AdaptiveStepsAgreeWithTheFixedStepReference) {
  // A Kovalevskaya torus, T = 200: ⟨Y⟩ from rkf78's adaptive steps against
  // the 6th-order splitting at dt = 0.002 (its tangent map is the flow's to
  // O(dt⁶), the MEGNO rule fourth order in dt: ~1e-10 off). The old
  // right-end sum put rkf78 3.8e-3 above this reference, and the splitting
  // itself 3e-4 above at dt = 0.01. Now the bound is the integrators' own
  // accuracy: the rkf78 tangent is good to rtol = 1e-10 per step, which
  // accumulated linearly over at most T/0.02 = 10⁴ steps is 1e-6 in ln|δ|,
  // so in Y and ⟨Y⟩ (measured: 1.2e-9 for rkf78, 4e-10 for dopri5). The
  // atlas's default, lie_poisson4 at dt = 0.02, is fourth order in both the
  // orbit and the rule: 6e-9 measured (the old sum: 7.4e-4).
  const Body body{{2, 2, 1}, {1, 0, 0}};
  const State x0 = MakeState({0.3, 0.2, 0.5}, Vec3(0.6, 0, 0.8));
  auto megno = [&](const std::string& integrator, double dt) {
    IndicatorOptions options = Options("megno", integrator, 200);
    options.integrator.dt = dt;
    options.integrator.rtol = 1e-10;
    options.integrator.atol = 1e-12;
    IndicatorEngine engine(options);
    const IndicatorReport r = engine.Run(body, x0);
    EXPECT_TRUE(r.ok()) << r.failure;
    return r.megno;
  };
  const double reference = megno("lie_poisson6", 0.002);
  EXPECT_NEAR(megno("rkf78", 0.01), reference, 1e-6);
  EXPECT_NEAR(megno("dopri5", 0.01), reference, 1e-6);
  EXPECT_NEAR(megno("lie_poisson6", 0.01), reference, 1e-6);
  EXPECT_NEAR(megno("lie_poisson4", 0.02), reference, 1e-6);
}

TEST(IndicatorEngine, SelectionDoesNotChangeTheFixedStepOrbit) {
  // The schedule of advances is the same whatever is selected, so a
  // fixed-step orbit is bitwise the same and the MLE of one vector equals the
  // first column of the six-vector frame up to the QR's round-off, even on a
  // chaotic orbit (the tangents do not feed back into the state).
  IndicatorEngine all(Options("all", "lie_poisson4", 300));
  IndicatorEngine mle(Options("mle", "lie_poisson4", 300));
  const IndicatorReport a = all.Run(kChaoticBody, InitialState());
  const IndicatorReport m = mle.Run(kChaoticBody, InitialState());
  EXPECT_EQ(a.final_state, m.final_state);
  EXPECT_NEAR(a.mle, m.mle, 1e-10);
  EXPECT_EQ(a.mle, a.lyapunov_spectrum[0]);
  EXPECT_TRUE(std::isnan(m.fli) && std::isnan(m.megno) && std::isnan(m.lyapunov_spectrum[0]));
  EXPECT_EQ(m.rqa.samples, 0);
}

TEST(IndicatorEngine, RunReinitialisesEverything) {
  // A reused engine gives bitwise the same report for the same orbit, also
  // after another orbit in between.
  IndicatorOptions options = Options("all", "dopri5", 50);
  IndicatorEngine engine(options);
  const IndicatorReport first = engine.Run(kChaoticBody, InitialState());
  engine.Run(Body{{2, 2, 1}, {1, 0, 0}}, MakeState({1, 0, 0}, {0, 0, 1}));
  const IndicatorReport again = engine.Run(kChaoticBody, InitialState());
  EXPECT_EQ(first.mle, again.mle);
  EXPECT_EQ(first.lyapunov_spectrum, again.lyapunov_spectrum);
  EXPECT_EQ(first.megno, again.megno);
  EXPECT_EQ(first.fli, again.fli);
  EXPECT_EQ(first.rqa.det, again.rqa.det);
  EXPECT_EQ(first.rqa.epsilon, again.rqa.epsilon);
  EXPECT_EQ(first.final_state, again.final_state);
}

TEST(IndicatorEngine, PeriodicOrbitIsFullyDeterministic) {
  // The spherical free top: Ω = (0, 0, π) constant and Γ turning about e3
  // with period 2 (Γ' = Γ × Ω), i.e. exactly 20 samples of Δs = 0.1. With
  // ε = 0.1 below the chord of one sample (2 sin(π/20) = 0.31), the
  // recurrences are the diagonals k ≡ 0 (mod 20): T = 99 gives n = 991
  // samples, whose longest recurrent offset 980 still leaves a line of 11,
  // so every line is long: det = 1, l_max = 991 − 20.
  IndicatorOptions options = Options("rqa", "lie_poisson4", 99);
  options.rqa.threshold = RqaOptions::Threshold::kFixed;
  options.rqa.epsilon = 0.1;
  options.rqa.sample_interval = 0.1;
  options.rqa.theiler_window = 1;
  options.rqa.min_diagonal = 2;
  IndicatorEngine engine(options);
  const IndicatorReport r =
      engine.Run(Body{{1, 1, 1}, {0, 0, 0}}, MakeState({0, 0, std::numbers::pi}, {1, 0, 0}));
  ASSERT_TRUE(r.ok()) << r.failure;
  EXPECT_EQ(r.rqa.samples, 991);
  EXPECT_EQ(r.rqa.det, 1.0);
  EXPECT_EQ(r.rqa.l_max, 971);
  double recurrent = 0;
  for (int k = 20; k < 991; k += 20) recurrent += 991 - k;
  EXPECT_DOUBLE_EQ(r.rqa.rr, recurrent / (990.0 * 991.0 / 2.0));
}

TEST(IndicatorEngine, SampleCountIsCapped) {
  // T/Δs + 1 = 10 001 samples exceed a cap of 500: Δs widens to T/499.
  IndicatorOptions options = Options("rqa", "dopri5", 100);
  options.rqa.sample_interval = 0.01;
  options.rqa.max_samples = 500;
  IndicatorEngine engine(options);
  const IndicatorReport r = engine.Run(kChaoticBody, InitialState());
  ASSERT_TRUE(r.ok()) << r.failure;
  EXPECT_EQ(r.rqa.samples, 500);
  EXPECT_DOUBLE_EQ(r.rqa_sample_interval, 100.0 / 499.0);
}

TEST(IndicatorEngine, BlownUpOrbitIsReportedNotThrown) {
  // RK4 is stable only for |ω dt| < 2.8; dt = 3 on this orbit amplifies
  // every step until the state overflows, and the report says why instead of
  // returning infinities.
  IndicatorOptions options = Options("mle", "rk4", 3000);
  options.integrator.dt = 3;
  IndicatorEngine engine(options);
  const IndicatorReport r = engine.Run(kChaoticBody, InitialState());
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.failure.find("non-finite"), std::string::npos) << r.failure;
  EXPECT_TRUE(std::isnan(r.mle));
  EXPECT_LT(r.time, 3000);
}

TEST(IndicatorList, ParsesNamesAndRejectsUnknownOnes) {
  IndicatorSet set;
  std::string error;
  ASSERT_TRUE(ParseIndicatorList("mle, rqa", &set, &error)) << error;
  EXPECT_EQ(IndicatorListString(set), "mle,rqa");
  EXPECT_FALSE(set.Has(Indicator::kSpectrum));
  ASSERT_TRUE(ParseIndicatorList("spectrum", &set, &error));
  EXPECT_EQ(IndicatorListString(set), "lyapunov_spectrum");
  ASSERT_TRUE(ParseIndicatorList("all", &set, &error));
  EXPECT_EQ(set, IndicatorSet::All());
  EXPECT_FALSE(ParseIndicatorList("mle,lyapunov", &set, &error));
  EXPECT_NE(error.find("unknown indicator 'lyapunov'"), std::string::npos) << error;
  EXPECT_FALSE(ParseIndicatorList("mle,,fli", &set, &error));
  EXPECT_NE(error.find("empty"), std::string::npos) << error;
  EXPECT_FALSE(ParseIndicatorList("", &set, &error));
}

TEST(IndicatorOptions, RejectsBadValues) {
  std::string error;
  IndicatorOptions options;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  options.transient = options.time;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("transient"), std::string::npos) << error;
  options = IndicatorOptions();
  options.integrator.name = "euler";
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THROW(IndicatorEngine{options}, std::invalid_argument);
  options = IndicatorOptions();
  options.rqa.sample_interval = 1e-300;  // T/Δs = 2e302 samples, far past any long: capped
  EXPECT_TRUE(options.IsValid(&error)) << error;
  options = IndicatorOptions();
  options.time = 0.05;  // one sample (t = 0) at Δs = 0.2: no pair at all
  options.rqa.theiler_window = 2;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("Theiler"), std::string::npos) << error;
}

}  // namespace
}  // namespace atlas
