#include "sweep/evaluation/cell.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <vector>

#include "core/counter_rng.h"
#include "core/invariants.h"
#include "core/model.h"
#include "sweep/results/cell_codec.h"

namespace atlas {
namespace {

TEST(Grid, CellCentresSpanTheRanges) {
  SweepConfig config;  // x ∈ [0.1, 3.0] in 30 cells: steps of 0.1
  EXPECT_EQ(GridX(config, 0), 0.1);
  EXPECT_EQ(GridX(config, config.nx - 1), 3.0);
  EXPECT_EQ(GridX(config, 9), 1.0);   // the Lagrange line, exactly
  EXPECT_EQ(GridY(config, 9), 0.5);   // y = 0.05 + 9·0.05: Kovalevskaya
  EXPECT_EQ(GridY(config, 4), 0.25);  // Goryachev–Chaplygin
  const Body body = CellBody(config, {.panel = 0, .i = 9, .j = 9});
  EXPECT_EQ(body.inertia, Vec3(1.0, 1.0, 0.5));
  EXPECT_EQ(body.mu, config.mu[0]);
}

// The default grid's x_i = (i + 1)/10, y_j = (j + 1)/20, so in integers
// X = 10x = i + 1, Y = 20y = j + 1 the triangle inequality reads
// 2X + Y ≥ 20 and |Y − 2X| ≤ 20, with equality on the boundary. Counted by
// hand: x + y = 1 at X = 1…9 (9 cells), y − x = 1 at X = 1…10 (10),
// x − y = 1 at X = 11…30 (20): 39 cells, all physical, and every cell
// agrees with the integer test (the old centres and the strict comparison
// lost 7 of the 39 to rounding).
TEST(Grid, BoundaryCellsOfTheDefaultGridArePhysical) {
  SweepConfig config;
  ASSERT_EQ(config.nx, 30);
  ASSERT_EQ(config.ny, 40);
  int boundary = 0;
  for (int i = 0; i < config.nx; ++i) {
    for (int j = 0; j < config.ny; ++j) {
      const int X = i + 1, Y = j + 1;
      const bool on = 2 * X + Y == 20 || Y - 2 * X == 20 || 2 * X - Y == 20;
      const bool inside = 2 * X + Y > 20 && std::abs(Y - 2 * X) < 20;
      boundary += on ? 1 : 0;
      EXPECT_EQ(IsPhysical(CellBody(config, {.panel = 0, .i = i, .j = j}).inertia), on || inside)
          << "x = " << GridX(config, i) << ", y = " << GridY(config, j);
    }
  }
  EXPECT_EQ(boundary, 39);
}

// Every sample lies on H = h with |Γ| = 1; here h = 0.2 < |μ| = 1, so part
// of the sphere (⟨μ,Γ⟩ ≤ −0.2) is off the surface, where no draw may land.
TEST(DrawSample, LandsOnTheEnergySurface) {
  SweepConfig config;
  config.energy = {0.2};
  const Body body = CellBody(config, {.panel = 0, .i = 3, .j = 7});
  for (int sample = 0; sample < 200; ++sample) {
    const std::optional<State> x = DrawSample(config, body, {.i = 3, .j = 7}, sample);
    ASSERT_TRUE(x.has_value());
    EXPECT_NEAR(x->tail<3>().norm(), 1.0, 1e-15);
    EXPECT_NEAR(Energy(body, x->data()), config.energy[0], 1e-14);  // a few ulps of |H|
    EXPECT_GT(config.energy[0] + body.mu.dot(x->tail<3>()), 0.0);
  }
}

// Ricci of I = (1, 1, 0.5) by Milnor's formulas (core/milnor.h): √(I1I2I3) = √0.5, m1 = m2 =
// I3/(2√0.5) = 0.5/√2, m3 = (2 − 0.5)/(2√0.5) = 1.5/√2; r1 = 2m2m3 = 0.75, r2 = 0.75, r3 = 2m1m2 =
// 0.25, S = 1.75.
TEST(CellEvaluator, AnalyticLayerAtTheKovalevskayaPoint) {
  SweepConfig config;
  config.samples = 1;
  config.time = 1.0;
  CellEvaluator evaluator(config);
  const CellResult cell = evaluator.Evaluate({.panel = 0, .i = 9, .j = 9});
  EXPECT_EQ(CategoryMeaning(Col("regime"), cell.Get(Col("regime"))), "kovalevskaya");
  EXPECT_EQ(cell.Get(Col("physical")), 1);
  EXPECT_NEAR(cell.Get(Col("ricci"), 0), 0.75, 1e-14);
  EXPECT_NEAR(cell.Get(Col("ricci"), 1), 0.75, 1e-14);
  EXPECT_NEAR(cell.Get(Col("ricci"), 2), 0.25, 1e-14);
  EXPECT_NEAR(cell.Get(Col("scalar_curvature")), 1.75, 1e-14);
  // A 4th-order splitting at dt = 0.02, T = 1.
  EXPECT_LT(cell.Get(Col("energy_drift_max")), 1e-6);
}

// A cell's result names its cell: the panel, i and j columns read back as
// the key it was evaluated at (the default config has 2 μ panels on a 30 × 30
// grid), and CellName spells it as messages do.
TEST(CellEvaluator, AResultNamesTheCellItWasEvaluatedAt) {
  SweepConfig config;
  config.samples = 1;
  config.time = 1.0;
  CellEvaluator evaluator(config);
  const CellKey key{.panel = 1, .i = 29, .j = 7};
  EXPECT_EQ(evaluator.Evaluate(key).key(), key);
  EXPECT_EQ(CellName(key), "(panel 1, i 29, j 7)");
}

TEST(CellEvaluator, SameCellGivesTheSameRowOnAnyEvaluator) {
  SweepConfig config;
  config.samples = 2;
  config.time = 5.0;
  CellEvaluator first(config), second(config);
  // A different cell first: engines carry no state over.
  second.Evaluate({.panel = 1, .i = 20, .j = 30});
  EXPECT_EQ(FormatCsvRow(first.Evaluate({.panel = 0, .i = 4, .j = 5})),
            FormatCsvRow(second.Evaluate({.panel = 0, .i = 4, .j = 5})));
}

// The ensemble's per-cell columns are the reductions of its per-sample
// columns: recomputed here from the per-sample values of a real cell.
TEST(CellEvaluator, CellColumnsReduceTheSampleColumns) {
  SweepConfig config;
  config.samples = 5;  // odd and even positions in the quartiles
  config.time = 20.0;
  CellEvaluator evaluator(config);
  const CellResult cell =
      evaluator.Evaluate({.panel = 0, .i = 21, .j = 29});  // generic, chaotic samples
  ASSERT_EQ(cell.Get(Col("n_ok")), 5);
  std::vector<double> mle;
  double sum = 0;
  for (int s = 0; s < 5; ++s) {
    mle.push_back(cell.GetSample(Col("sample_mle"), s));
    sum += mle.back();
    // The initial condition lies on H = h (DrawSample).
    Vec3 omega, gamma;
    for (int k = 0; k < 3; ++k) {
      omega[k] = cell.GetSample(Col("omega_0"), s, k);
      gamma[k] = cell.GetSample(Col("gamma_0"), s, k);
    }
    EXPECT_NEAR(
        Energy(CellBody(config, {.panel = 0, .i = 21, .j = 29}), MakeState(omega, gamma).data()),
        1.5, 1e-13);
  }
  EXPECT_EQ(cell.Get(Col("mle_mean")), sum / 5);  // the same sum, in sample order
  std::sort(mle.begin(), mle.end());
  // Five sorted values: the quartiles are order statistics 1, 2, 3 exactly
  // (positions 0.25·4 = 1, 2, 3), no interpolation.
  EXPECT_EQ(cell.Get(Col("mle_q1")), mle[1]);
  EXPECT_EQ(cell.Get(Col("mle_median")), mle[2]);
  EXPECT_EQ(cell.Get(Col("mle_q3")), mle[3]);
  double squares = 0;
  for (double v : mle) squares += (v - sum / 5) * (v - sum / 5);
  EXPECT_NEAR(cell.Get(Col("mle_std")), std::sqrt(squares / 5), 1e-15);  // population, ddof 0
}

// The intervals of a real cell recomputed from its per-sample values: the
// Wilson bounds from the count of sample_mle > chaos_threshold, the standard
// errors and the bootstrap bounds from the ok values, with the resamples
// drawn here from the cell's stream (core/counter_rng.h) and sorted. The same
// arithmetic in the same order, so the same bits; and the standard error
// within 4 ulps of xarray's std(ddof=1)/√n, whose three roundings (the
// division by n − 1, the two roots, the quotient) differ from √(Σ/(n−1)/n)'s.
TEST(CellEvaluator, IntervalsAreTheirFormulasOnTheSamples) {
  SweepConfig config;
  config.samples = 12;
  config.time = 40.0;
  CellEvaluator evaluator(config);
  const int panel = 1, i = 21, j = 29;  // generic body, regular and chaotic samples
  const CellResult cell = evaluator.Evaluate({.panel = panel, .i = i, .j = j});
  const int n = static_cast<int>(cell.Get(Col("n_ok")));
  ASSERT_EQ(n, 12);
  auto values_of = [&](ColumnId column) {
    std::vector<double> v;
    for (int s = 0; s < n; ++s) v.push_back(cell.GetSample(column, s));
    return v;
  };
  const std::vector<double> mle = values_of(Col("sample_mle"));
  const int chaotic = static_cast<int>(
      std::count_if(mle.begin(), mle.end(), [&](double v) { return v > config.chaos_threshold; }));
  ASSERT_GT(chaotic, 0);  // a mixed cell: neither end of the Wilson interval is a special case
  ASSERT_LT(chaotic, n);
  const double z = 1.959963984540054, z2 = z * z, k = chaotic;
  const double half = z * std::sqrt(k * (n - k) / n + z2 / 4);
  EXPECT_EQ(cell.Get(Col("chaotic_fraction_lower")), (k + z2 / 2 - half) / (n + z2));
  EXPECT_EQ(cell.Get(Col("chaotic_fraction_upper")), (k + z2 / 2 + half) / (n + z2));

  for (const auto& [sample, mean, se] :
       {std::tuple{Col("sample_rqa_det"), Col("rqa_det"), Col("rqa_det_se")},
        std::tuple{Col("sample_rqa_lam"), Col("rqa_lam"), Col("rqa_lam_se")},
        std::tuple{Col("sample_rqa_rte"), Col("rqa_rte"), Col("rqa_rte_se")}}) {
    const std::vector<double> v = values_of(sample);
    double squares = 0;
    for (double x : v) squares += (x - cell.Get(mean)) * (x - cell.Get(mean));
    EXPECT_EQ(cell.Get(se), std::sqrt(squares / (n - 1) / n)) << se.descriptor().name;
    const double xarray = std::sqrt(squares / (n - 1)) / std::sqrt(n);
    EXPECT_NEAR(cell.Get(se), xarray, 4 * std::numeric_limits<double>::epsilon() * xarray);
  }

  // One set of resamples for the three skewed means: B = 1999 of n indices.
  BootstrapStream stream(config.seed, panel, i, j);
  std::vector<int> indices;
  for (int k = 0; k < 1999 * n; ++k) indices.push_back(static_cast<int>(stream.NextIndex(n)));
  for (const auto& [sample, lower, upper] :
       {std::tuple{Col("sample_mle"), Col("mle_mean_lower"), Col("mle_mean_upper")},
        std::tuple{Col("sample_megno"), Col("megno_mean_lower"), Col("megno_mean_upper")},
        std::tuple{Col("sample_fli"), Col("fli_mean_lower"), Col("fli_mean_upper")}}) {
    const std::vector<double> v = values_of(sample);
    std::vector<double> means;
    for (int b = 0; b < 1999; ++b) {
      double sum = 0;
      for (int k = 0; k < n; ++k) sum += v[static_cast<std::size_t>(indices[b * n + k])];
      means.push_back(sum / n);
    }
    std::sort(means.begin(), means.end());
    EXPECT_EQ(cell.Get(lower), means[49]) << lower.descriptor().name;    // rank 50 of 1999
    EXPECT_EQ(cell.Get(upper), means[1949]) << upper.descriptor().name;  // rank 1950
  }
}

// Four samples: the quartile positions 0.75, 1.5, 2.25 interpolate linearly
// (numpy's default), checked on hand-set per-sample values.
TEST(SummarizeEnsemble, QuartilesInterpolateAndSkipSamplesThatAreNotOk) {
  SweepConfig config;
  config.samples = 5;
  CellResult cell(5);
  cell.Set(Col("status"), 0);
  for (ColumnId index : {Col("panel"), Col("i"), Col("j")})
    cell.Set(index, 0);                                 // keys the bootstrap
  const double values[] = {4.0, 1.0, 100.0, 2.0, 3.0};  // sample 2 blew up
  for (int s = 0; s < 5; ++s) {
    cell.SetSample(Col("sample_status"), s, s == 2 ? 1 : 0);
    cell.SetSample(Col("sample_energy_drift"), s, 1e-9 * (s + 1));
    for (ColumnId c : {Col("sample_mle"), Col("sample_fli"), Col("sample_megno"),
                       Col("sample_rqa_det"), Col("sample_rqa_lam"), Col("sample_rqa_rte")}) {
      cell.SetSample(c, s, s == 2 ? CellResult().Get(Col("x")) : values[s]);
    }
  }
  SummarizeEnsemble(config, &cell);
  EXPECT_EQ(cell.Get(Col("n_ok")), 4);
  EXPECT_EQ(cell.Get(Col("n_blowup")), 1);
  EXPECT_EQ(StatusText(cell), "blowup:1/5");
  EXPECT_EQ(cell.Get(Col("mle_mean")), 2.5);             // (4 + 1 + 2 + 3)/4
  EXPECT_EQ(cell.Get(Col("mle_q1")), 1.75);              // 1 + 0.75·(2 − 1)
  EXPECT_EQ(cell.Get(Col("mle_median")), 2.5);           // 2 + 0.5·(3 − 2)
  EXPECT_EQ(cell.Get(Col("mle_q3")), 3.25);              // 3 + 0.25·(4 − 3)
  EXPECT_EQ(cell.Get(Col("mle_std")), std::sqrt(1.25));  // (2.25 + 0.25 + 0.25 + 2.25)/4
  EXPECT_EQ(cell.Get(Col("energy_drift_max")), 5e-9);    // sample 4; sample 2 is not ok
  EXPECT_EQ(cell.Get(Col("chaotic_fraction")), 1.0);     // every MLE > 0.1
  // 4 of 4: Wilson's [n/(n + z²), 1] = [4/7.841458820694125, 1] = [0.5101091635454027, 1],
  // the lower bound within 4 ulps (the roundings of z², z²/2, √(z²/4) and the quotient).
  EXPECT_NEAR(cell.Get(Col("chaotic_fraction_lower")), 0.5101091635454027,
              4 * std::numeric_limits<double>::epsilon());
  EXPECT_EQ(cell.Get(Col("chaotic_fraction_upper")), 1.0);
  // SE of {4, 1, 2, 3}: √(5/3/4) = √(5/12) = 0.6454972243679028, within 2 ulps.
  EXPECT_NEAR(cell.Get(Col("rqa_det_se")), 0.6454972243679028,
              2 * std::numeric_limits<double>::epsilon());
  // The bootstrap means of four of {1, 2, 3, 4} lie in [1, 4], on quarters.
  EXPECT_GE(cell.Get(Col("mle_mean_lower")), 1.0);
  EXPECT_LE(cell.Get(Col("mle_mean_upper")), 4.0);
  EXPECT_EQ(std::fmod(4 * cell.Get(Col("mle_mean_lower")), 1.0), 0.0);
  EXPECT_TRUE(std::isnan(cell.Get(Col("gali_aligned_fraction_lower"))));  // the layer is off

  // The recurrence-time entropy has the same values, so the same mean and quartile.
  EXPECT_EQ(cell.Get(Col("rqa_rte")), 2.5);
  EXPECT_EQ(cell.Get(Col("rqa_rte_q3")), 3.25);
}

}  // namespace
}  // namespace atlas
