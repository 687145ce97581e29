// One body over a range of energies (sweep/evaluation/profile.h): with an
// atlas cell's body and key it is the sweep's evaluation of that cell at
// every slice, to the last bit; an integrable body never turns chaotic; bad
// options are refused with their reason.
#include "sweep/evaluation/profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "sweep/config/cell_setup.h"
#include "sweep/config/config.h"
#include "sweep/evaluation/cell.h"
#include "sweep/evaluation/onset.h"

namespace atlas {
namespace {

// Three relative slices of two panels, the second with |mu| = 2 so that a
// relative value names a different h on it (h = (e − 1)·2); four samples
// over T = 20 on a 3 × 3 grid: seconds, and both the balance and the
// indicator layers on.
SweepConfig SmallEnergyAxis() {
  SweepConfig config;
  std::string error;
  EXPECT_TRUE(
      LoadSweepConfig("[grid]\nnx = 3\nny = 3\nx = [0.5, 1.5]\ny = [0.25, 1.25]\n"
                      "[body]\nmu = [[1.0, 0.0, 0.0], [0.0, 0.0, 2.0]]\n"
                      "[ensemble]\nsamples = 4\nenergy_relative = true\nenergy = [0.5, 1.5, 6.0]\n"
                      "[integration]\ntime = 20.0\n",
                      "test.toml", {}, &config, &error))
      << error;
  return config;
}

bool SameBits(std::span<const double> a, std::span<const double> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(Profile, OfACellIsTheSweepsEvaluationOfEverySliceBitForBit) {
  // Panel 1 (|mu| = 2: relative values read on its μ) and a cell off the
  // diagonal, so that neither the panel nor (i, j) could be mixed up unseen.
  const SweepConfig config = SmallEnergyAxis();
  const CellKey cell{.panel = 1, .i = 2, .j = 1};
  const ProfileOptions options = ProfileOptionsForCell(config, cell);
  // The body exactly as the grid has it: I1·(1, x, y) at the cell's centre.
  EXPECT_EQ(options.body.inertia,
            (config.I1 * Vec3(1.0, GridX(config, cell.i), GridY(config, cell.j))).eval());
  const ProfileResult profile = ComputeProfile(options);
  ASSERT_EQ(profile.slices.size(), 3u);
  CellEvaluator evaluator(config);
  std::vector<SliceFraction> fractions;
  for (int e = 0; e < 3; ++e) {
    const CellKey slice{.panel = 1, .energy = e, .i = 2, .j = 1};
    const CellResult expected = evaluator.Evaluate(slice);
    CellResult got = profile.slices[static_cast<std::size_t>(e)];
    EXPECT_EQ(profile.energy[static_cast<std::size_t>(e)], SliceEnergy(config, slice));
    // x and y are the body's I2/I1, I3/I1 there, the grid's centres here.
    got.Set(Col("x"), expected.Get(Col("x")));
    got.Set(Col("y"), expected.Get(Col("y")));
    // Every column of the cell and of its samples, NaNs included.
    EXPECT_TRUE(SameBits(got.cell_slots(), expected.cell_slots())) << "slice " << e;
    EXPECT_TRUE(SameBits(got.sample_slots(), expected.sample_slots())) << "slice " << e;
    for (ColumnId column : ProfileColumns()) {
      const double a = profile.Value(column, static_cast<std::size_t>(e));
      const double b = expected.Get(column);
      EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << column.descriptor().name;
    }
    EXPECT_EQ(expected.Get(Col("n_ok")), 4);  // every sample ok: the comparison is of numbers
    fractions.push_back(SliceFractionOf(expected, SliceEnergy(config, slice)));
  }
  // The onset is ChaosOnset over those slices, as the sweep's assembly computes it.
  const Onset onset = ChaosOnset(fractions, config.onset_fraction);
  ASSERT_TRUE(profile.onset);
  EXPECT_EQ(profile.onset->status, onset.status);
  EXPECT_TRUE(profile.onset->energy == onset.energy ||
              (std::isnan(profile.onset->energy) && std::isnan(onset.energy)));
  EXPECT_EQ(profile.onset->peak_energy, onset.peak_energy);
  EXPECT_EQ(profile.onset->peak_fraction, onset.peak_fraction);
}

TEST(Profile, AbsoluteEnergiesAreTheSlicesOfTheSameH) {
  // The relative values 0.5, 1.5, 6 of |mu| = 2 are h = −1, 1, 10 exactly
  // ((e − 1)·2 in binary): given as h, the profile is the same bits.
  const SweepConfig config = SmallEnergyAxis();
  ProfileOptions relative = ProfileOptionsForCell(config, {.panel = 1, .i = 2, .j = 1});
  ProfileOptions absolute = relative;
  absolute.relative = false;
  absolute.energies = {-1.0, 1.0, 10.0};
  const ProfileResult a = ComputeProfile(relative), b = ComputeProfile(absolute);
  EXPECT_EQ(a.energy, b.energy);
  for (std::size_t k = 0; k < 3; ++k) {
    CellResult x = a.slices[k], y = b.slices[k];
    // The configured value differs (e against h); nothing else.
    x.Set(Col("energy"), 0.0);
    y.Set(Col("energy"), 0.0);
    EXPECT_TRUE(SameBits(x.cell_slots(), y.cell_slots())) << k;
    EXPECT_TRUE(SameBits(x.sample_slots(), y.sample_slots())) << k;
  }
}

TEST(Profile, ALagrangeTopIsNeverChaotic) {
  // I = (1, 1, 0.5) with μ on the symmetry axis e3: Lagrange's integrable
  // top, whose every orbit is quasi-periodic. Nothing in the code branches on
  // that: its 8 samples at each of four energies, from near the hanging
  // equilibrium to far above the top one (h = −0.5 … 8), all have a
  // finite-time MLE below the chaos threshold 0.1 at T = 200, so f = 0,
  // every lower Wilson bound is 0 and the onset is "never".
  ProfileOptions options;
  options.body = {{1, 1, 0.5}, {0, 0, 1}};
  options.energies = {-0.5, 0.5, 2.0, 8.0};
  options.config.samples = 8;
  options.config.time = 200;
  const ProfileResult profile = ComputeProfile(options);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(profile.Value(Col("n_ok"), k), 8) << profile.energy[k];
    EXPECT_EQ(profile.Value(Col("chaotic_fraction"), k), 0.0) << profile.energy[k];
    EXPECT_EQ(profile.Value(Col("chaotic_fraction_lower"), k), 0.0) << profile.energy[k];
    EXPECT_LT(profile.Value(Col("mle_mean"), k), 0.1) << profile.energy[k];
  }
  ASSERT_TRUE(profile.onset);
  EXPECT_EQ(profile.onset->status, "never");
  EXPECT_TRUE(std::isnan(profile.onset->energy));
  EXPECT_EQ(profile.onset->peak_fraction, 0.0);
  EXPECT_EQ(profile.onset->peak_energy, -0.5);  // the lowest on a tie
}

TEST(Profile, BadOptionsAreRefusedWithTheirReason) {
  auto reason = [](ProfileOptions options) {
    std::string error;
    EXPECT_FALSE(options.IsValid(&error));
    return error;
  };
  ProfileOptions decreasing;
  decreasing.energies = {1.0, 0.5};
  EXPECT_NE(reason(decreasing).find("must increase, got 0.5 after 1"), std::string::npos);
  ProfileOptions empty;  // |mu| = 1: h = −1 is the hanging equilibrium alone
  empty.energies = {-1.0, 0.5};
  EXPECT_NE(reason(empty).find("must exceed -|mu| = -1"), std::string::npos);
  ProfileOptions relative;
  relative.relative = true;
  relative.energies = {0.0, 1.0};
  EXPECT_NE(reason(relative).find("relative energy, 0, must exceed 0"), std::string::npos);
  ProfileOptions none;
  none.energies = {};
  EXPECT_NE(reason(none).find("no energy"), std::string::npos);
  // 4096 energies × 2²⁰ samples × 5·10⁴ steps (T = 1000, dt = 0.02) =
  // 2.1·10¹⁴, beyond the 10¹⁴ steps of one command, though each orbit is short.
  ProfileOptions huge;
  huge.energies.clear();
  for (int k = 0; k < 4096; ++k) huge.energies.push_back(k);
  huge.config.samples = kMaxSamples;
  huge.config.time = 1000;
  huge.config.dt = 0.02;
  EXPECT_NE(reason(huge).find("energies x samples"), std::string::npos) << reason(huge);
  EXPECT_THROW(ComputeProfile(decreasing), std::invalid_argument);
}

}  // namespace
}  // namespace atlas
