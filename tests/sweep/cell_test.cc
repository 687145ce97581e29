#include "sweep/cell.h"

#include <cmath>

#include <gtest/gtest.h>

#include "sweep/tiles.h"

namespace atlas {
namespace {

TEST(Grid, CellCentresSpanTheRanges) {
  SweepConfig config;  // x ∈ [0.1, 3.0] in 30 cells: steps of 0.1
  EXPECT_EQ(GridX(config, 0), 0.1);
  EXPECT_EQ(GridX(config, config.nx - 1), 3.0);
  EXPECT_NEAR(GridX(config, 9), 1.0, 1e-15);  // the Lagrange line
  EXPECT_NEAR(GridY(config, 9), 0.5, 1e-15);  // y = 0.05 + 9·0.05: Kovalevskaya
  const Body body = CellBody(config, 0, 9, 9);
  EXPECT_NEAR(body.inertia[1], 1.0, 1e-15);
  EXPECT_EQ(body.mu, config.mu[0]);
}

// Every sample lies on H = h with |Γ| = 1; here h = 0.2 < |μ| = 1, so part
// of the sphere (⟨μ,Γ⟩ ≤ −0.2) is off the surface and must be redrawn.
TEST(DrawSample, LandsOnTheEnergySurface) {
  SweepConfig config;
  config.energy = 0.2;
  const Body body = CellBody(config, 0, 3, 7);
  for (int sample = 0; sample < 200; ++sample) {
    const std::optional<State> x = DrawSample(config, body, 3, 7, sample);
    ASSERT_TRUE(x.has_value());
    EXPECT_NEAR(x->tail<3>().norm(), 1.0, 1e-15);
    EXPECT_NEAR(Energy(body, x->data()), config.energy, 1e-14);  // a few ulps of |H|
    EXPECT_GT(config.energy + body.mu.dot(x->tail<3>()), 0.0);
  }
}

// Ricci of I = (1, 1, 0.5) by SPEC §2.4: √(I1I2I3) = √0.5, m1 = m2 = I3/(2√0.5)
// = 0.5/√2, m3 = (2 − 0.5)/(2√0.5) = 1.5/√2; r1 = 2m2m3 = 0.75, r2 = 0.75,
// r3 = 2m1m2 = 0.25, S = 1.75.
TEST(CellEvaluator, AnalyticLayerAtTheKovalevskayaPoint) {
  SweepConfig config;
  config.samples = 1;
  config.time = 1.0;
  CellEvaluator evaluator(config);
  const CellResult cell = evaluator.Evaluate(0, 9, 9);
  EXPECT_EQ(cell.regime, "kovalevskaya");
  EXPECT_TRUE(cell.physical);
  EXPECT_NEAR(cell.ricci[0], 0.75, 1e-14);
  EXPECT_NEAR(cell.ricci[1], 0.75, 1e-14);
  EXPECT_NEAR(cell.ricci[2], 0.25, 1e-14);
  EXPECT_NEAR(cell.scalar_curvature, 1.75, 1e-14);
  EXPECT_LT(cell.energy_drift_max, 1e-6);  // a 4th-order splitting at dt = 0.02, T = 1
}

TEST(CellEvaluator, SameCellGivesTheSameRowOnAnyEvaluator) {
  SweepConfig config;
  config.samples = 2;
  config.time = 5.0;
  CellEvaluator first(config), second(config);
  second.Evaluate(1, 20, 30);  // a different cell first: engines carry no state over
  EXPECT_EQ(FormatCsvRow(first.Evaluate(0, 4, 5)), FormatCsvRow(second.Evaluate(0, 4, 5)));
}

// 24 columns, exactly SPEC §5's, and rows with as many fields.
TEST(Csv, HeaderHasTheSpecColumnsAndRowsMatchIt) {
  const std::string header = CsvHeader();
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 23);
  SweepConfig config;
  config.samples = 1;
  config.time = 1.0;
  CellEvaluator evaluator(config);
  const std::string row = FormatCsvRow(evaluator.Evaluate(0, 0, 0));
  EXPECT_EQ(std::count(row.begin(), row.end(), ','), 23) << row;
}

TEST(Csv, DoublesRoundTrip) {
  CellResult cell;
  cell.x = 0.1 + 0.2;  // 0.30000000000000004: needs 17 digits
  const std::string row = FormatCsvRow(cell);
  const std::size_t start = [&] {
    std::size_t p = 0;
    for (int comma = 0; comma < 6; ++comma) p = row.find(',', p) + 1;
    return p;
  }();
  EXPECT_EQ(std::strtod(row.c_str() + start, nullptr), 0.1 + 0.2);
}

}  // namespace
}  // namespace atlas
