#include "sweep/section.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "sweep/cell.h"

namespace atlas {
namespace {

SectionOptions Small(const Body& body) {
  SectionOptions options;
  options.body = body;
  options.samples = 3;
  options.orbit.indicators.time = 60;
  return options;
}

TEST(Section, OrbitsAreThoseOfAnalyseOrbitBitForBit) {
  // The recorder only watches the pass: every orbit of the section is the
  // orbit AnalyseOrbit gives alone from the same draw, to the last bit.
  const SectionOptions options = Small({{1, 1.7, 0.6}, {0.3, -0.2, 0.9}});
  const SectionResult section = ComputeSection(options);
  ASSERT_EQ(section.orbits.size(), 3u);
  SweepConfig sampler;
  sampler.energy = options.energy;
  sampler.seed = options.seed;
  for (const SectionOrbit& orbit : section.orbits) {
    ASSERT_TRUE(orbit.on_surface);
    const std::optional<State> x0 = DrawSample(sampler, options.body, 0, 0, orbit.sample);
    ASSERT_TRUE(x0);
    EXPECT_EQ(orbit.orbit.initial_state, *x0);
    const OrbitAnalysis alone = AnalyseOrbit(options.body, *x0, options.orbit);
    EXPECT_EQ(orbit.orbit.final_state, alone.final_state);
    EXPECT_EQ(orbit.orbit.indicators.mle, alone.indicators.mle);
    EXPECT_EQ(orbit.orbit.indicators.fli, alone.indicators.fli);
    EXPECT_GT(orbit.crossings.size(), 0u);
  }
}

TEST(Section, OfACellHasTheCellsOrbitsExactly) {
  // SectionOptionsForCell redoes the cell's ensemble: the same draws and the
  // same engine options, so every sample's initial state, MLE, FLI and MEGNO
  // are the cell's per-sample values to the last bit, and so (summed in
  // sample order) is the cell's mle_mean.
  SweepConfig config;
  config.nx = 4;
  config.ny = 4;
  config.samples = 3;
  config.time = 30;
  CellEvaluator evaluator(config);
  const CellResult cell = evaluator.Evaluate(0, 2, 1);
  ASSERT_EQ(StatusText(cell), "ok");
  const SectionResult section = ComputeSection(SectionOptionsForCell(config, 0, 2, 1));
  ASSERT_EQ(section.orbits.size(), 3u);
  double mle = 0;
  for (const SectionOrbit& orbit : section.orbits) {
    const int s = orbit.sample;
    const State& x0 = orbit.orbit.initial_state;
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(x0[k], cell.GetSample(Col("omega_0"), s, k));
      EXPECT_EQ(x0[3 + k], cell.GetSample(Col("gamma_0"), s, k));
    }
    EXPECT_EQ(orbit.orbit.indicators.mle, cell.GetSample(Col("sample_mle"), s));
    EXPECT_EQ(orbit.orbit.indicators.fli, cell.GetSample(Col("sample_fli"), s));
    EXPECT_EQ(orbit.orbit.indicators.megno, cell.GetSample(Col("sample_megno"), s));
    mle += orbit.orbit.indicators.mle;
  }
  EXPECT_EQ(mle / 3, cell.Get(Col("mle_mean")));
}

TEST(Section, CsvHasARowPerCrossing) {
  const SectionResult section = ComputeSection(Small({{2, 2, 1}, {1, 0, 0}}));
  const std::string csv = section.ToCsv();
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line,
            "sample,crossing,t,omega_1,omega_2,omega_3,gamma_1,gamma_2,gamma_3,mle,fli,megno");
  int rows = 0;
  while (std::getline(lines, line)) {
    ++rows;
    // Γ3 = 0 to round-off in column 9 (gamma_3), printed to 17 digits.
    std::istringstream fields(line);
    std::string field;
    for (int column = 0; column < 9; ++column) std::getline(fields, field, ',');
    EXPECT_LT(std::abs(std::stod(field)), 1e-15) << line;
  }
  EXPECT_EQ(rows, section.CrossingCount());
  EXPECT_GT(rows, 10);  // 3 orbits × 60 time units, Γ turning every few
}

TEST(SectionOptions, RejectsBadValues) {
  SectionOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  options.energy = -2;  // below −|μ| = −1: no state has H = h
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("energy"), std::string::npos) << error;
  options = SectionOptions();
  options.samples = 0;
  EXPECT_FALSE(options.IsValid(&error));
  options = SectionOptions();
  options.plane.normal.setZero();
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("normal"), std::string::npos) << error;
}

}  // namespace
}  // namespace atlas
