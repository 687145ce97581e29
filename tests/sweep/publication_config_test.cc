// data/publication.toml puts a cell centre on every integrable locus of its
// panels that lies in its plane: the Lagrange lines pass through cells and
// the Kovalevskaya and Goryachev–Chaplygin points are cells, so the atlas
// shows them as the program recognises them, not as neighbours.
#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

#include "core/integrable_cases.h"
#include "sweep/config/config.h"
#include "sweep/config/grid.h"

namespace atlas {
namespace {

SweepConfig Publication() {
  SweepConfig config;
  std::string source, error;
  EXPECT_TRUE(LoadSweepConfigFile(std::string(ATLAS_SOURCE_DIR) + "/data/publication.toml", {},
                                  &config, &source, &error))
      << error;
  return config;
}

std::vector<double> Centres(const std::array<double, 2>& range, int n) {
  std::vector<double> centres;
  for (int k = 0; k < n; ++k) centres.push_back(GridCentre(range, n, k));
  return centres;
}

TEST(PublicationConfig, QuarterHalfOneAndTwoAreCellCentresOnBothAxes) {
  const SweepConfig config = Publication();
  const std::vector<double> x = Centres(config.x, config.nx), y = Centres(config.y, config.ny);
  // Both axes start at 0.05 in steps of 0.025: 1/4, 1/2, 1 and 2 are the
  // centres 8, 18, 38 and 78 ((v − 0.05)/0.025), exactly (GridCentre rounds
  // a decimal centre to the decimal's double).
  const int index[] = {8, 18, 38, 78};
  const double value[] = {0.25, 0.5, 1.0, 2.0};
  for (int k = 0; k < 4; ++k) {
    ASSERT_LT(index[k], config.ny);
    EXPECT_EQ(x[index[k]], value[k]) << "x_" << index[k];
    EXPECT_EQ(y[index[k]], value[k]) << "y_" << index[k];
  }
}

struct Expected {
  std::string name;
  int cells;  // centres on the loci of this case, counted by hand below
};

TEST(PublicationConfig, EveryIntegrableLocusInThePlaneHasItsCellCentres) {
  const SweepConfig config = Publication();
  ASSERT_EQ(config.mu.size(), 3u);
  const std::vector<double> x = Centres(config.x, config.nx), y = Centres(config.y, config.ny);
  // x = 0.05 + 0.025 i (119 centres up to 3.0), y likewise (79, up to 2.0).
  // μ = e1: Lagrange y = x on the 79 centres with i = j; Kovalevskaya (1, ½)
  // and (½, 1); G–C (1, ¼) and (¼, 1); the spherical (1, 1).
  // μ = e3: Lagrange x = 1 on all 79 y; Kovalevskaya (½, 1) and (2, 2); G–C
  // (¼, 1) (its (4, 4) is outside the plane); spherical (1, 1).
  // μ = (0.6, 0, 0.8), in the e1–e3 plane: no Lagrange line, Kovalevskaya
  // (½, 1) and G–C (¼, 1) (e2 is normal to μ), spherical (1, 1).
  const std::vector<std::vector<Expected>> panels = {
      {{"lagrange", 79}, {"kovalevskaya", 2}, {"goryachev_chaplygin", 2}, {"spherical", 1}},
      {{"lagrange", 79}, {"kovalevskaya", 2}, {"goryachev_chaplygin", 1}, {"spherical", 1}},
      {{"lagrange", 0}, {"kovalevskaya", 1}, {"goryachev_chaplygin", 1}, {"spherical", 1}}};
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const std::vector<IntegrableLocus> loci = IntegrableLoci(config.I1, config.mu[p]);
    for (const Expected& expected : panels[p]) {
      int cells = 0;
      for (double xi : x) {
        for (double yj : y) {
          for (const IntegrableLocus& locus : loci) {
            if (locus.name == expected.name && locus.Contains(xi, yj)) {
              ++cells;
              // And the program calls the cell so (the regime column).
              // (1, 1) is spherical on whichever loci pass through it.
              const std::string regime = xi == 1 && yj == 1 ? "spherical" : expected.name;
              EXPECT_EQ(Regime(Body{config.I1 * Vec3(1, xi, yj), config.mu[p]}), regime)
                  << "panel " << p << " (" << xi << ", " << yj << ")";
              break;
            }
          }
        }
      }
      EXPECT_EQ(cells, expected.cells) << "panel " << p << ", " << expected.name;
    }
  }
}

}  // namespace
}  // namespace atlas
