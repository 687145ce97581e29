// ensemble.scale_time: each cell's times in units of its body's time scale
// τ = √(I_min/(2(h + |μ|))), the chaos threshold compared to MLE·τ, and the
// Euler–Poisson scaling symmetry that makes the scaled integration of two
// bodies the same orbit.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/indicators.h"
#include "sweep/config/cell_setup.h"
#include "sweep/config/config.h"
#include "sweep/evaluation/cell.h"

namespace atlas {
namespace {

SweepConfig Load(const std::string& text) {
  SweepConfig config;
  std::string error;
  EXPECT_TRUE(LoadSweepConfig(text, "test.toml", {}, &config, &error)) << error;
  return config;
}

TEST(TimeScale, OfTheKovalevskayaTopAtTheDefaultEnergy) {
  // I = (2, 2, 1), |μ| = 1, h = 1.5: I_min = 1 and h + |μ| = 2.5, so
  // τ = √(1/5) = 0.447213595499957939… (1/√5).
  const Body body{Vec3(2, 2, 1), Vec3(1, 0, 0)};
  EXPECT_DOUBLE_EQ(TimeScale(body, 1.5), 0.44721359549995794);
  // The free top: h + |μ| = h alone; I_min = 0.5, h = 4: τ = √(0.5/8) = 1/4.
  EXPECT_EQ(TimeScale(Body{Vec3(1, 0.5, 2), Vec3(0, 0, 0)}, 4.0), 0.25);
}

TEST(TimeScale, ACellsIsItsBodysAtItsSliceWithTheKeyOnly) {
  SweepConfig config = Load("[ensemble]\nenergy = [0.5, 3]\n");
  const CellKey cell{.panel = 1, .energy = 1, .i = 2, .j = 7};
  EXPECT_EQ(CellTimeScale(config, cell), 1.0);
  config.scale_time = true;
  EXPECT_EQ(CellTimeScale(config, cell), TimeScale(CellBody(config, cell), 3.0));
}

TEST(TimeScale, TheKeyIsLeftOutOfTheCanonicalTextAtItsDefault) {
  // The default config hash of results written before the key holds.
  EXPECT_EQ(CanonicalToml(SweepConfig{}).find("scale_time"), std::string::npos);
  const std::string text = CanonicalToml(Load("[ensemble]\nscale_time = true\n"));
  EXPECT_NE(text.find("scale_time = true\n"), std::string::npos) << text;
  EXPECT_TRUE(Load(text).scale_time);
  EXPECT_NE(ConfigHash(Load(text)), ConfigHash(SweepConfig{}));
  SweepConfig config;
  std::string error;
  EXPECT_FALSE(LoadSweepConfig("[ensemble]\nscale_time = 1\n", "test.toml", {}, &config, &error));
  EXPECT_EQ(error.rfind("test.toml:2: key 'ensemble.scale_time'", 0), 0u) << error;
}

TEST(TimeScale, ReadsEveryTimeOfTheOrbitInItsUnitAndNothingElse) {
  const SweepConfig config = Load(
      "[integration]\ndt = 0.01\ntime = 30\n"
      "[indicators]\ntransient = 5\nrenormalization_interval = 0.5\n"
      "rqa_sample_interval = 0.25\n[layers]\ngali = true\n");
  const double tau = 0.375;  // exact in binary: every product below is exact
  const IndicatorOptions plain = EnsembleIndicatorOptions(config);
  const IndicatorOptions scaled = EnsembleIndicatorOptions(config, tau);
  EXPECT_EQ(scaled.integrator.dt, plain.integrator.dt * tau);
  EXPECT_EQ(scaled.time, 30 * tau);
  EXPECT_EQ(scaled.transient, 5 * tau);
  EXPECT_EQ(scaled.renormalization_interval, 0.5 * tau);
  EXPECT_EQ(scaled.rqa.sample_interval, 0.25 * tau);
  // Dimensionless, or counted in samples or steps: as configured.
  EXPECT_EQ(scaled.integrator.rtol, plain.integrator.rtol);
  EXPECT_EQ(scaled.integrator.atol, plain.integrator.atol);
  EXPECT_EQ(scaled.gali.threshold, plain.gali.threshold);
  EXPECT_EQ(scaled.rqa.recurrence_rate, plain.rqa.recurrence_rate);
  EXPECT_EQ(scaled.rqa.theiler_window, plain.rqa.theiler_window);
  EXPECT_EQ(scaled.rqa.min_diagonal, plain.rqa.min_diagonal);
  EXPECT_EQ(IntegrationOptions(config, tau).dt, 0.01 * tau);
}

TEST(TimeScale, TheScaledOrbitTakesTheConfiguredNumberOfSteps) {
  // T = 20, dt = 0.02: 1000 steps by hand, in units of τ = 1/√5 (irrational,
  // so T·τ / (dt·τ) is 1000 only to rounding) as in the body's own.
  const SweepConfig config = Load("[integration]\ndt = 0.02\ntime = 20\n");
  const Body body{Vec3(2, 2, 1), Vec3(1, 0, 0)};
  const double tau = TimeScale(body, 1.5);
  IndicatorEngine engine(EnsembleIndicatorOptions(config, tau));
  long steps = 0;
  double elapsed = 0;
  const StepObserver count = [&](const Orbit&, double h) {
    ++steps;
    elapsed += h;
  };
  const IndicatorReport report =
      engine.Run(body, MakeState(Vec3(0.3, -0.2, 0.5), Vec3(0, 0.6, 0.8)), &count);
  ASSERT_TRUE(report.ok()) << report.failure;
  EXPECT_EQ(steps, 1000);
  EXPECT_EQ(report.time, 20 * tau);
  EXPECT_NEAR(elapsed, 20 * tau, 1e-12);  // 1000 steps of h summed: rounding only
}

TEST(TimeScale, ASampleIsChaoticWhereItsMleTimesTauExceedsTheThreshold) {
  SweepConfig config;
  config.samples = 3;
  config.scale_time = true;
  config.chaos_threshold = 0.1;
  CellResult cell(config.samples, ResultColumnsOf(config));
  cell.Set(Col("panel"), 0);
  cell.Set(Col("i"), 0);
  cell.Set(Col("j"), 0);
  cell.Set(Col("status"), 0);
  cell.Set(Col("time_scale"), 0.5);
  // MLE·τ = 0.075, 0.125, 0.3: one below 0.1, two above (by MLE alone all
  // three would be: 0.15, 0.25, 0.6 > 0.1).
  const double mles[] = {0.15, 0.25, 0.6};
  for (int s = 0; s < 3; ++s) {
    cell.SetSample(Col("sample_status"), s, CategoryCode(Col("sample_status"), "ok"));
    cell.SetSample(Col("sample_energy_drift"), s, 0.0);
    for (const char* name :
         {"sample_fli", "sample_megno", "sample_rqa_det", "sample_rqa_lam", "sample_rqa_rte"}) {
      cell.SetSample(*FindColumn(name), s, 1.0);
    }
    cell.SetSample(Col("sample_mle"), s, mles[s]);
  }
  SummarizeEnsemble(config, &cell);
  EXPECT_EQ(cell.Get(Col("chaotic_fraction")), 2.0 / 3);
  // The stored exponents stay in the body's time units.
  EXPECT_EQ(cell.Get(Col("mle_mean")), (0.15 + 0.25 + 0.6) / 3);
}

// The Euler–Poisson equations I Ω' = IΩ × Ω + μ × Γ, Γ' = Γ × Ω are mapped
// onto themselves by I → λI, t → √λ t, Ω → Ω/√λ (h and μ kept) and by
// μ, h → c²μ, c²h, t → t/c, Ω → cΩ (I kept), and τ scales as t does. With
// λ = 4 and c = 2 every factor is a power of 2, exact in binary: the scaled
// runs of the three bodies below integrate the same orbit, each step's state
// the other's times 2^k exactly, so their energy drifts — |H(t) − H(0)|, H
// scaled by 1 or c² = 4 — agree bit for bit.
//
// The exponents do not: the tangent vector's length |δ|² = |δΩ|² + |δΓ|²
// adds parts the maps scale differently (δΩ by 1/√λ or c, δΓ by 1), so a
// finite-time MLE·τ differs by the log of a ratio of lengths over T (it
// converges to the same exponent as T → ∞) and a sample near the threshold
// may count as chaotic in one and not the other.
TEST(TimeScale, ScaledBodiesIntegrateTheSameOrbitBitForBit) {
  const std::string common =
      "[grid]\nnx = 3\nny = 3\n[integration]\ntime = 20\n[layers]\nbalance = false\n";
  const SweepConfig base =
      Load(common + "[body]\nmu = [[1, 0, 0]]\n[ensemble]\nsamples = 4\nscale_time = true\n");
  const SweepConfig heavier = Load(
      common + "[body]\nI1 = 4\nmu = [[1, 0, 0]]\n[ensemble]\nsamples = 4\nscale_time = true\n");
  const SweepConfig stronger = Load(common +
                                    "[body]\nmu = [[4, 0, 0]]\n[ensemble]\nsamples = 4\n"
                                    "energy = 6\nscale_time = true\n");
  CellEvaluator a(base), b(heavier), c(stronger);
  int compared = 0;
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) {
      const CellKey key{.panel = 0, .i = i, .j = j};
      const CellResult one = a.Evaluate(key), four_i = b.Evaluate(key), four_mu = c.Evaluate(key);
      const double tau = one.Get(Col("time_scale"));
      EXPECT_EQ(four_i.Get(Col("time_scale")), 2 * tau);
      EXPECT_EQ(four_mu.Get(Col("time_scale")), tau / 2);
      for (int s = 0; s < base.samples; ++s) {
        const double status = one.GetSample(Col("sample_status"), s);
        EXPECT_EQ(four_i.GetSample(Col("sample_status"), s), status);
        EXPECT_EQ(four_mu.GetSample(Col("sample_status"), s), status);
        if (status == CategoryCode(Col("sample_status"), "off_surface")) continue;
        for (int k = 0; k < 3; ++k) {  // the samples too are the same states
          const double omega = one.GetSample(Col("omega_0"), s, k);
          EXPECT_EQ(four_i.GetSample(Col("omega_0"), s, k), omega / 2);
          EXPECT_EQ(four_mu.GetSample(Col("omega_0"), s, k), omega * 2);
          const double gamma = one.GetSample(Col("gamma_0"), s, k);
          EXPECT_EQ(four_i.GetSample(Col("gamma_0"), s, k), gamma);
          EXPECT_EQ(four_mu.GetSample(Col("gamma_0"), s, k), gamma);
        }
        const double drift = one.GetSample(Col("sample_energy_drift"), s);
        EXPECT_EQ(four_i.GetSample(Col("sample_energy_drift"), s), drift);
        EXPECT_EQ(four_mu.GetSample(Col("sample_energy_drift"), s), 4 * drift);
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 0);
  // Without the scaling the heavier body's orbit is half as long in its own
  // time (T/τ halves): another orbit, another drift.
  SweepConfig unscaled = heavier;
  unscaled.scale_time = false;
  CellEvaluator d(unscaled);
  const CellKey key{.panel = 0, .i = 1, .j = 1};
  EXPECT_NE(d.Evaluate(key).Get(Col("energy_drift_max")),
            a.Evaluate(key).Get(Col("energy_drift_max")));
}

TEST(TimeScale, TheScaledEnergyExampleIsTheEnergyExampleInItsOwnTime) {
  SweepConfig plain, scaled;
  std::string source, error;
  ASSERT_TRUE(LoadSweepConfigFile(std::string(ATLAS_SOURCE_DIR) + "/data/energy.toml", {}, &plain,
                                  &source, &error))
      << error;
  ASSERT_TRUE(LoadSweepConfigFile(std::string(ATLAS_SOURCE_DIR) + "/data/energy-scaled.toml", {},
                                  &scaled, &source, &error))
      << error;
  EXPECT_FALSE(plain.scale_time);
  ASSERT_TRUE(scaled.scale_time);
  scaled.scale_time = false;  // all else is the same config
  EXPECT_EQ(CanonicalToml(scaled), CanonicalToml(plain));
}

}  // namespace
}  // namespace atlas
