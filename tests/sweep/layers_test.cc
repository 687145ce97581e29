// The layers of a cell against what is known: integrable cells are regular,
// a generic cell is chaotic, and the Staude count is consistent.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sweep/evaluation/cell.h"
#include "sweep/results/cell_codec.h"

namespace atlas {
namespace {

// A 1×1 grid: the cell (x, y) with one μ, the rest default.
SweepConfig OneCellConfig(double x, double y, const Vec3& mu) {
  SweepConfig config;
  config.x = {x, x};
  config.y = {y, y};
  config.nx = config.ny = 1;
  config.mu = {mu};
  return config;
}

// One cell at (x, y) with one μ, 4 samples of T = 200 on H = 1.5.
CellResult EvaluateAt(double x, double y, const Vec3& mu) {
  SweepConfig config = OneCellConfig(x, y, mu);
  config.samples = 4;
  config.time = 200.0;
  CellEvaluator evaluator(config);
  return evaluator.Evaluate({.panel = 0, .i = 0, .j = 0});
}

// The finite-time MLE of a regular orbit decays like ln T / T (the tangent
// grows linearly): ln 200 / 200 = 0.026; twice that allows the prefactor.
const double kRegularMleBound = 2 * std::log(200.0) / 200.0;
// ⟨Y⟩ → 2 on quasi-periodic orbits with an O(1/T) approach (Cincotta–Simó
// 2000); 0.3 at T = 200 with τ = 1 covers the slow tori near separatrices.
constexpr double kMegnoTolerance = 0.3;

TEST(CellLayers, KovalevskayaPointIsRegular) {
  const CellResult cell = EvaluateAt(1.0, 0.5, Vec3(1, 0, 0));  // I = (1, 1, 0.5), μ = e1
  EXPECT_EQ(std::string(CategoryMeaning(Col("regime"), cell.Get(Col("regime")))), "kovalevskaya");
  EXPECT_LT(cell.Get(Col("mle_mean")), kRegularMleBound);
  EXPECT_NEAR(cell.Get(Col("megno_mean")), 2.0, kMegnoTolerance);
  EXPECT_EQ(cell.Get(Col("chaotic_fraction")), 0.0);
  EXPECT_EQ(StatusText(cell), "ok");
}

TEST(CellLayers, LagrangeLineIsRegular) {
  for (double y : {0.7, 1.6}) {  // I = (1, 1, y), μ = e3: both sides of the spherical top
    const CellResult cell = EvaluateAt(1.0, y, Vec3(0, 0, 1));
    EXPECT_EQ(std::string(CategoryMeaning(Col("regime"), cell.Get(Col("regime")))), "lagrange");
    EXPECT_LT(cell.Get(Col("mle_mean")), kRegularMleBound) << "y = " << y;
    EXPECT_NEAR(cell.Get(Col("megno_mean")), 2.0, kMegnoTolerance) << "y = " << y;
    EXPECT_EQ(cell.Get(Col("chaotic_fraction")), 0.0) << "y = " << y;
  }
}

// I = (1, 2.2, 1.5) with μ = e1 is far from every integrable case. Chaos:
// the mean MLE above the default threshold 0.1 (about four times the regular
// bound), and the mean MEGNO far above 2 (it grows like λT/2 ≈ 15 on a
// chaotic orbit). Not in every sample: its phase space is mixed, and of the
// 4 microcanonical draws 3 are chaotic (MLE 0.14–0.19, above the threshold:
// chaotic fraction 3/4 = 0.75) and sample 0 lies on a regular island (MLE
// 0.030, within the regular bound; MEGNO 3.1). The legacy draws of this cell
// happened to be all chaotic.
TEST(CellLayers, GenericCellIsChaotic) {
  const CellResult cell = EvaluateAt(2.2, 1.5, Vec3(1, 0, 0));
  EXPECT_EQ(std::string(CategoryMeaning(Col("regime"), cell.Get(Col("regime")))), "generic");
  EXPECT_GT(cell.Get(Col("mle_mean")), 0.1);
  EXPECT_EQ(cell.Get(Col("chaotic_fraction")), 0.75);
  EXPECT_LT(cell.GetSample(Col("sample_mle"), 0), kRegularMleBound);
  EXPECT_GT(cell.Get(Col("megno_mean")), 5.0);
  EXPECT_GT(cell.Get(Col("fli_mean")), std::log(200.0));  // ln|δ| beyond linear growth
}

// Staude rotations come in pairs ±Ω (the time reversal, with the same
// stability), so both counts are even; and stable ones are among them.
TEST(CellLayers, StaudeCountsArePairedAndOrdered) {
  for (const CellResult& cell :
       {EvaluateAt(1.0, 0.5, Vec3(1, 0, 0)), EvaluateAt(2.2, 1.5, Vec3(1, 0, 0)),
        EvaluateAt(1.0, 0.7, Vec3(0, 0, 1))}) {
    const int rotations = static_cast<int>(cell.Get(Col("n_staude")));
    const int stable = static_cast<int>(cell.Get(Col("n_staude_stable")));
    const std::string regime(CategoryMeaning(Col("regime"), cell.Get(Col("regime"))));
    EXPECT_EQ(rotations % 2, 0) << regime;
    EXPECT_EQ(stable % 2, 0) << regime;
    EXPECT_LE(stable, rotations);
    EXPECT_GT(rotations, 0);  // at h = 1.5 > |μ| every cell has rotations
  }
}

// A Staude rotation at a Hamiltonian–Hopf threshold: the Lagrange top
// I = (1, ¾, ¾) about e1 (the line y = x for μ = e1) spins upright
// (Γ = −e1) at its Maievskii threshold ω² = 4·1·¾/1² = 3, on the level
// H = ½·3 + 1 = 2.5. Its spectrum is a collision the rounding cannot
// resolve (core/balance.h): both senses are counted in n_staude, neither as
// stable, and the status says so.
TEST(CellLayers, UndecidedStabilityIsReportedNotCountedStable) {
  SweepConfig config = OneCellConfig(0.75, 0.75, Vec3(1, 0, 0));
  config.energy = {2.5};
  config.indicator_layer = false;
  CellEvaluator evaluator(config);
  const CellResult cell = evaluator.Evaluate({.panel = 0, .i = 0, .j = 0});
  EXPECT_EQ(std::string(CategoryMeaning(Col("regime"), cell.Get(Col("regime")))), "lagrange");
  const int rotations = static_cast<int>(cell.Get(Col("n_staude")));
  ASSERT_GE(rotations, 2);
  EXPECT_EQ(cell.Get(Col("n_staude_undecided")), 2.0);
  EXPECT_TRUE(HasFlag(cell.Get(Col("status")), "balance_undecided_stability"));
  EXPECT_NE(StatusText(cell).find("balance:undecided_stability=2/" + std::to_string(rotations)),
            std::string::npos)
      << StatusText(cell);
  EXPECT_LE(cell.Get(Col("n_staude_stable")), rotations - 2);
}

}  // namespace
}  // namespace atlas

namespace atlas {
namespace {

// Classical RK4 is stable only for ω·dt ≲ 2.8; at dt = 0.8 the faster of
// the 8 samples (|Ω| up to ~3 at H = 1.5) blow up and the slower survive.
// Each blown-up sample is counted in the status and left out of the means;
// the cell still reports the others.
TEST(CellLayers, BlownUpSamplesAreCountedAndTheCellGoesOn) {
  SweepConfig config = OneCellConfig(2.2, 1.5, Vec3(1, 0, 0));
  config.samples = 8;
  config.integrator = "rk4";
  config.dt = 0.8;
  config.time = 50.0;
  config.renormalization_interval = 2.4;  // multiples of dt keep the steps whole
  config.rqa_sample_interval = 2.4;
  CellEvaluator evaluator(config);
  const CellResult cell = evaluator.Evaluate({.panel = 0, .i = 0, .j = 0});
  ASSERT_EQ(StatusText(cell).rfind("blowup:", 0), 0u) << StatusText(cell);
  const int blown_up = std::stoi(StatusText(cell).substr(7));
  EXPECT_GT(blown_up, 0);
  EXPECT_LT(blown_up, 8) << "every sample blew up: the test needs a smaller dt";
  EXPECT_EQ(StatusText(cell), "blowup:" + std::to_string(blown_up) + "/8");
  EXPECT_TRUE(std::isfinite(cell.Get(Col("mle_mean"))));
  EXPECT_LE(cell.Get(Col("energy_drift_max")), config.blowup_energy_drift);  // only survivors count
}

}  // namespace
}  // namespace atlas
