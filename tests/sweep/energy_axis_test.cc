// The energy axis: its keys, its slices' energies and samples, the onset
// over a body's slices, and a stacked sweep's files.
#include "sweep/config/energy_axis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/counter_rng.h"
#include "core/energy_surface_sampler.h"
#include "core/invariants.h"
#include "sweep/config/cell_setup.h"
#include "sweep/config/config.h"
#include "sweep/evaluation/cell.h"
#include "sweep/evaluation/onset.h"

namespace atlas {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

SweepConfig Load(const std::string& text) {
  SweepConfig config;
  std::string error;
  EXPECT_TRUE(LoadSweepConfig(text, "test.toml", {}, &config, &error)) << error;
  return config;
}

std::string LoadError(const std::string& text) {
  SweepConfig config;
  std::string error;
  EXPECT_FALSE(LoadSweepConfig(text, "test.toml", {}, &config, &error));
  return error;
}

TEST(EnergyAxis, OneValueListOrRange) {
  EXPECT_EQ(Load("[ensemble]\nenergy = 0.5\n").energy, std::vector<double>{0.5});
  EXPECT_EQ(Load("[ensemble]\nenergy = [-0.5, 0.5, 2]\n").energy,
            (std::vector<double>{-0.5, 0.5, 2.0}));
  // A linear range's values are exact decimals where they are decimals: 0.1
  // to 0.5 in steps of 0.1 reads as the five doubles of "0.1" … "0.5" (the
  // naive 0.1 + k·0.1 gives 0.30000000000000004 for the third).
  EXPECT_EQ(Load("[ensemble]\nenergy = { from = 0.1, to = 0.5, count = 5 }\n").energy,
            (std::vector<double>{0.1, 0.2, 0.3, 0.4, 0.5}));
  // A logarithmic one: the ends exactly; the middle of 0.1 … 10 in 3 is 1 to
  // the rounding of log(0.1) and exp (a couple of ulps).
  const std::vector<double> log =
      Load("[ensemble]\nenergy = { from = 0.1, to = 10, count = 3, spacing = \"log\" }\n").energy;
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log[0], 0.1);
  EXPECT_NEAR(log[1], 1.0, 4 * std::numeric_limits<double>::epsilon());
  EXPECT_EQ(log[2], 10.0);
}

TEST(EnergyAxis, CanonicalTextKeepsTheFormAndTheDefaultHash) {
  for (const char* energy :
       {"1.5", "[0.5, 1.5]", "{ from = 0.5, to = 2.5, count = 5, spacing = \"log\" }"}) {
    const SweepConfig config = Load(std::string("[ensemble]\nenergy = ") + energy + "\n");
    const std::string text = CanonicalToml(config);
    EXPECT_NE(text.find(std::string("\nenergy = ") + energy + "\n"), std::string::npos) << text;
    EXPECT_EQ(CanonicalToml(Load(text)), text);
  }
  // The keys added with the axis have no line at their defaults, so a result
  // written before them keeps its config hash (and --resume, render, merge
  // still take it).
  const std::string text = CanonicalToml(SweepConfig{});
  EXPECT_EQ(text.find("energy_relative"), std::string::npos) << text;
  EXPECT_EQ(text.find("[analysis]"), std::string::npos) << text;
  const std::string relative =
      CanonicalToml(Load("[ensemble]\nenergy_relative = true\nenergy = [0.5, 2]\n"));
  EXPECT_NE(relative.find("energy_relative = true\n"), std::string::npos) << relative;
}

TEST(EnergyAxis, BadAxesAreRefusedNamingTheProblem) {
  EXPECT_NE(LoadError("[ensemble]\nenergy = [1.0, 0.5]\n").find("must increase"),
            std::string::npos);
  EXPECT_NE(LoadError("[ensemble]\nenergy = []\n").find("expected 1 to 4096 energies, got 0"),
            std::string::npos);
  EXPECT_NE(LoadError("[ensemble]\nenergy = { from = 1, to = 2, count = 1 }\n")
                .find("count: expected an integer in [2, 4096]"),
            std::string::npos);
  EXPECT_NE(LoadError("[ensemble]\nenergy = { from = 0, to = 2, count = 3, spacing = \"log\" }\n")
                .find("spacing \"log\" needs from > 0"),
            std::string::npos);
  EXPECT_NE(LoadError("[ensemble]\nenergy = { from = 1, to = 2 }\n")
                .find("a range needs from, to and count"),
            std::string::npos);
  EXPECT_NE(LoadError("[ensemble]\nenergy = \"high\"\n")
                .find("expected a number, an array of numbers or a range"),
            std::string::npos);
  // The lowest slice h = −1.5 is below −|μ| = −1 of panel 0 (panel 1's −2
  // would take it): panel 0 is named, with the line of ensemble.energy.
  const std::string empty =
      LoadError("[body]\nmu = [[1, 0, 0], [0, 0, 2]]\n[ensemble]\nenergy = [-1.5, 1]\n");
  EXPECT_NE(empty.find("test.toml:4: key 'ensemble.energy': the lowest slice, -1.5, must exceed "
                       "-|mu| = -1.0 of panel 0"),
            std::string::npos)
      << empty;
  // Relative energies need |μ| > 0 on every panel.
  const std::string free_top = LoadError(
      "[body]\nmu = [[1, 0, 0], [0, 0, 0]]\n[ensemble]\nenergy_relative = true\nenergy = [0.5, "
      "1]\n");
  EXPECT_NE(free_top.find("panel 1 has mu = 0"), std::string::npos) << free_top;
  EXPECT_NE(LoadError("[ensemble]\nenergy = [0.5, 1]\n[render]\nslice = 2\n")
                .find("must be below the 2 slice(s)"),
            std::string::npos);
}

TEST(EnergyAxis, SliceEnergiesAbsoluteOrRelative) {
  const SweepConfig absolute =
      Load("[body]\nmu = [[1, 0, 0], [0, 0, 2]]\n[ensemble]\nenergy = [-0.5, 1]\n");
  EXPECT_EQ(absolute.CellCount(), 2 * 2 * 30 * 40);  // panels × slices × nx × ny
  EXPECT_EQ(SliceEnergy(absolute, {.panel = 1, .energy = 1}), 1.0);
  // (h + |μ|)/|μ| = 1.5 is h = 0.5·|μ|: 0.5 on panel 0, 1 on panel 1 (|μ| = 2).
  const SweepConfig relative = Load(
      "[body]\nmu = [[1, 0, 0], [0, 0, 2]]\n[ensemble]\nenergy_relative = true\nenergy = [0.5, "
      "1.5]\n");
  EXPECT_EQ(SliceEnergy(relative, {.panel = 0, .energy = 1}), 0.5);
  EXPECT_EQ(SliceEnergy(relative, {.panel = 1, .energy = 1}), 1.0);
  EXPECT_EQ(SliceEnergy(relative, {.panel = 1, .energy = 0}), -1.0);  // (0.5 − 1)·2
}

// A sample uses the same four uniforms at every slice (common random
// numbers): each slice's draw is MicrocanonicalState of the one stream
// (seed, i, j, sample), on its own surface H = h.
TEST(EnergyAxis, SamplesShareTheirUniformsAcrossSlices) {
  const SweepConfig config = Load("[ensemble]\nenergy = [-0.5, 0.5, 4]\n");
  const CellKey cell{.panel = 0, .i = 3, .j = 7};
  const Body body = CellBody(config, cell);
  for (int sample = 0; sample < 4; ++sample) {
    SampleStream stream(config.seed, 3, 7, static_cast<std::uint32_t>(sample));
    std::array<double, 4> u;
    for (double& value : u) value = stream.NextUniform();
    for (int e = 0; e < config.EnergyCount(); ++e) {
      const CellKey slice{.panel = 0, .energy = e, .i = 3, .j = 7};
      const std::optional<State> x = DrawSample(config, body, slice, sample);
      ASSERT_TRUE(x);
      const State expected = MicrocanonicalState(body, config.energy[e], u);
      EXPECT_EQ(*x, expected) << "sample " << sample << ", slice " << e;
      // 16 ulp of the largest term, as the sampler's tests bound it: K|n|² and
      // ⟨μ,Γ⟩ each carry a handful of roundings of numbers at most |h| + |μ|.
      const double round_off = 16 * std::numeric_limits<double>::epsilon() *
                               (std::fabs(config.energy[e]) + body.mu.norm() + 1.0);
      EXPECT_NEAR(Energy(body, x->data()), config.energy[e], round_off);
    }
  }
}

TEST(ChaosOnset, InterpolatesTheLowerBoundsCrossing) {
  // L crosses f0 = 0.1 between h = 1 (L = 0.05) and h = 2 (L = 0.25): at
  // 1 + (0.1 − 0.05)/(0.25 − 0.05) = 1.25. U crosses between h = 0 (0.08)
  // and h = 1 (0.3): at 0 + (0.1 − 0.08)/(0.3 − 0.08) = 1/11.
  const std::vector<SliceFraction> slices{
      {.energy = 0, .fraction = 0.0, .lower = 0.0, .upper = 0.08},
      {.energy = 1, .fraction = 0.15, .lower = 0.05, .upper = 0.3},
      {.energy = 2, .fraction = 0.5, .lower = 0.25, .upper = 0.75},
      {.energy = 3, .fraction = 0.3, .lower = 0.12, .upper = 0.55}};
  const Onset onset = ChaosOnset(slices, 0.1);
  EXPECT_EQ(onset.status, "found");
  EXPECT_DOUBLE_EQ(onset.energy, 1.25);
  EXPECT_DOUBLE_EQ(onset.energy_lower, 1.0 / 11.0);
  EXPECT_EQ(onset.peak_energy, 2.0);  // f = 0.5 is the largest
  EXPECT_EQ(onset.peak_fraction, 0.5);
}

TEST(ChaosOnset, AtTheLowestSliceNeverAndMissingSlices) {
  const std::vector<SliceFraction> chaotic{
      {.energy = 0.5, .fraction = 0.6, .lower = 0.4, .upper = 0.8},
      {.energy = 1.0, .fraction = 0.6, .lower = 0.4, .upper = 0.8}};
  const Onset lowest = ChaosOnset(chaotic, 0.1);
  EXPECT_EQ(lowest.status, "at_lowest");
  EXPECT_EQ(lowest.energy, 0.5);
  EXPECT_EQ(lowest.energy_lower, 0.5);
  EXPECT_EQ(lowest.peak_energy, 0.5);  // a tie: the lowest slice
  // k = 0 of 16 has the Wilson interval [0, 0.194]: never established.
  const std::vector<SliceFraction> regular{
      {.energy = 0, .fraction = 0, .lower = 0, .upper = 0.194},
      {.energy = 1, .fraction = 0, .lower = 0, .upper = 0.194}};
  const Onset never = ChaosOnset(regular, 0.1);
  EXPECT_EQ(never.status, "never");
  EXPECT_TRUE(std::isnan(never.energy));
  EXPECT_TRUE(std::isnan(never.energy_lower));
  EXPECT_EQ(never.peak_fraction, 0.0);
  // A slice with no ok sample is skipped: the crossing is interpolated from
  // h = 0 to h = 2, (0.1 − 0)/(0.3 − 0)·2 = 2/3.
  const std::vector<SliceFraction> gap{
      {.energy = 0, .fraction = 0, .lower = 0, .upper = 0.2},
      {.energy = 1, .fraction = kNaN, .lower = kNaN, .upper = kNaN},
      {.energy = 2, .fraction = 0.5, .lower = 0.3, .upper = 0.7}};
  EXPECT_DOUBLE_EQ(ChaosOnset(gap, 0.1).energy, 2.0 / 3.0);
}

TEST(ChaosOnset, CountsTheBlownUpSlicesItRestsOn) {
  // The onset is found at slice 1 (L = 0.28 > 0.1): it rests on slices 0 and
  // 1, of which 0 blew up; slice 2, all of its samples blown up (no
  // fraction), is above it: 1 of 3 under the onset, 2 of 3 in all.
  const std::vector<SliceFraction> found{
      {.energy = 0, .fraction = 0, .lower = 0, .upper = 0.19, .blowup = true},
      {.energy = 1, .fraction = 0.5, .lower = 0.28, .upper = 0.72},
      {.energy = 2, .fraction = kNaN, .lower = kNaN, .upper = kNaN, .blowup = true}};
  const Onset onset = ChaosOnset(found, 0.1);
  EXPECT_EQ(onset.status, "found");
  EXPECT_EQ(onset.onset_blowup_slices, 1);
  EXPECT_EQ(onset.blowup_slices, 2);
  // Never: the onset rests on every slice, so both blown-up ones count.
  const std::vector<SliceFraction> never{
      {.energy = 0, .fraction = 0, .lower = 0, .upper = 0.19},
      {.energy = 1, .fraction = 0, .lower = 0, .upper = 0.19, .blowup = true},
      {.energy = 2, .fraction = kNaN, .lower = kNaN, .upper = kNaN, .blowup = true}};
  EXPECT_EQ(ChaosOnset(never, 0.1).onset_blowup_slices, 2);
  // At the lowest slice: it rests on slice 0 alone, which did not blow up.
  const std::vector<SliceFraction> lowest{
      {.energy = 0, .fraction = 0.6, .lower = 0.4, .upper = 0.8},
      {.energy = 1, .fraction = 0.6, .lower = 0.4, .upper = 0.8, .blowup = true}};
  EXPECT_EQ(ChaosOnset(lowest, 0.1).onset_blowup_slices, 0);
  EXPECT_EQ(ChaosOnset(lowest, 0.1).blowup_slices, 1);
}

// Chaos lives between the hanging equilibrium and the free top: three
// bodies of the energy example (data/energy.toml: μ = e₁, (h + |μ|)/|μ| from
// 0.1 to 10 in six log steps, T = 200) at 64 samples per slice. The generic
// body (1.75, 0.75) has f = 0 at the lowest slice, at most half its peak at
// the highest, and chaos between; the two near-integrable ones, (1.125, 1)
// beside the Lagrange line and the spherical top and (1, 0.625) beside
// Kovalevskaya's (1, 0.5), peak below it. These are the samples' verdict:
// a change that contradicts it is to be reported with its numbers.
TEST(EnergyAxis, ChaosRisesAndFallsAlongTheAxisOfAGenericBody) {
  SweepConfig config;
  std::string source, error;
  ASSERT_TRUE(LoadSweepConfigFile(std::string(ATLAS_SOURCE_DIR) + "/data/energy.toml",
                                  {"ensemble.samples=64", "body.mu=[[1.0, 0.0, 0.0]]"}, &config,
                                  &source, &error))
      << error;
  CellEvaluator evaluator(config);
  auto profile = [&](double x, double y) {
    const int i = static_cast<int>(std::lround((x - config.x[0]) / 0.125));  // grid step 0.125
    const int j = static_cast<int>(std::lround((y - config.y[0]) / 0.125));
    EXPECT_EQ(GridX(config, i), x);
    EXPECT_EQ(GridY(config, j), y);
    std::vector<SliceFraction> slices;
    for (int e = 0; e < config.EnergyCount(); ++e) {
      const CellKey cell{.panel = 0, .energy = e, .i = i, .j = j};
      slices.push_back(SliceFractionOf(evaluator.Evaluate(cell), SliceEnergy(config, cell)));
    }
    return slices;
  };
  const std::vector<SliceFraction> generic = profile(1.75, 0.75);
  const Onset onset = ChaosOnset(generic, config.onset_fraction);
  EXPECT_EQ(generic.front().fraction, 0.0);
  EXPECT_GT(onset.peak_fraction, 0.0);
  EXPECT_LE(generic.back().fraction, onset.peak_fraction / 2);
  EXPECT_EQ(onset.status, "found");
  for (const auto& [x, y] : {std::pair{1.125, 1.0}, std::pair{1.0, 0.625}}) {
    const Onset near = ChaosOnset(profile(x, y), config.onset_fraction);
    EXPECT_LT(near.peak_fraction, onset.peak_fraction) << "(" << x << ", " << y << ")";
  }
}

// The Goryachev–Chaplygin body (1, ¼) with μ = e₁ is integrable on the leaf
// ⟨IΩ, Γ⟩ = 0 alone, a null set of the flow's invariant measure, so it is
// left out of the bodies that must be regular at every slice: on its energy
// surface a large share of the orbits is chaotic. Its cell (i = 9, j = 4) of
// the default grid at h = 1.5 with 64 samples was measured outside this
// project at 0.45; that value lies in the cell's 95 % Wilson interval (the
// seed is fixed, so this is one deterministic draw), and the interval's lower
// end is above analysis.onset_fraction: chaos is established there.
TEST(EnergyAxis, GoryachevChaplyginIsChaoticOffItsLeaf) {
  SweepConfig config = Load("[ensemble]\nsamples = 64\n");
  ASSERT_EQ(GridX(config, 9), 1.0);
  ASSERT_EQ(GridY(config, 4), 0.25);
  ASSERT_EQ(config.mu[0], Vec3(1, 0, 0));
  ASSERT_EQ(config.energy, std::vector<double>{1.5});
  const CellResult cell = CellEvaluator(config).Evaluate({.panel = 0, .energy = 0, .i = 9, .j = 4});
  ASSERT_EQ(cell.Get(Col("n_ok")), 64);
  const double lower = cell.Get(Col("chaotic_fraction_lower"));
  const double upper = cell.Get(Col("chaotic_fraction_upper"));
  EXPECT_LE(lower, 0.45) << "chaotic_fraction " << cell.Get(Col("chaotic_fraction"));
  EXPECT_GE(upper, 0.45) << "chaotic_fraction " << cell.Get(Col("chaotic_fraction"));
  EXPECT_GT(lower, config.onset_fraction);
}

}  // namespace
}  // namespace atlas
