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

TEST(Section, OfACellAveragesToTheCellsIndicatorsExactly) {
  // SectionOptionsForCell redoes the cell's ensemble: same draws, same
  // engine options, so the mean of its MLEs (summed in sample order, as the
  // cell does) is the cell's mle_mean to the last bit — when every sample
  // counts (status ok: none off the surface or blown up).
  SweepConfig config;
  config.nx = 4;
  config.ny = 4;
  config.samples = 3;
  config.time = 30;
  CellEvaluator evaluator(config);
  const CellResult cell = evaluator.Evaluate(0, 2, 1);
  ASSERT_EQ(cell.status, "ok");
  const SectionResult section = ComputeSection(SectionOptionsForCell(config, 0, 2, 1));
  ASSERT_EQ(section.orbits.size(), 3u);
  double mle = 0, megno = 0, fli = 0;
  for (const SectionOrbit& orbit : section.orbits) {
    mle += orbit.orbit.indicators.mle;
    megno += orbit.orbit.indicators.megno;
    fli += orbit.orbit.indicators.fli;
  }
  EXPECT_EQ(mle / 3, cell.mle_mean);
  EXPECT_EQ(megno / 3, cell.megno_mean);
  EXPECT_EQ(fli / 3, cell.fli_mean);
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
