#include "sweep/config/grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace atlas {
namespace {

// The double that the decimal (first + k·step)·10^−places reads as, built in
// integers and parsed by strtod (correctly rounded): what ds.sel(x=…) is given.
double DecimalCentre(long first, long step, int k, int places) {
  const long units = first + step * k;
  char text[64];
  std::snprintf(text, sizeof text, "%lde-%d", units, places);
  return std::strtod(text, nullptr);
}

struct DecimalGrid {
  const char* lo;
  const char* hi;
  int n;
  long first, step;  // lo and the spacing in units of 10^−places
  int places;
};

// Centres that are decimals are exactly those decimals' doubles, for several
// ranges and n; the naive lo + k(hi − lo)/(n − 1) misses, e.g., 6 of the 30
// centres of [0.1, 3.0], 4 of the 13 of [1.1, 2.3], 111 of the 300 of
// [0.01, 3.0] (counted with exact rationals).
TEST(GridCentre, DecimalCentresAreExactlyTheirDecimals) {
  const DecimalGrid grids[] = {
      {"0.1", "3.0", 30, 1, 1, 1},    // the default x: x_9 = 1
      {"0.05", "2.0", 40, 5, 5, 2},   // the default y: y_9 = 0.5, y_19 = 1
      {"0.05", "3.0", 60, 5, 5, 2},   //
      {"1.1", "2.3", 13, 11, 1, 1},   //
      {"0.2", "1.8", 9, 2, 2, 1},     //
      {"0.01", "3.0", 300, 1, 1, 2},  //
      {"0.125", "2.5", 20, 125, 125, 3}, {"0.5", "1.5", 3, 5, 5, 1},  // the CI smoke grid
  };
  for (const DecimalGrid& g : grids) {
    const std::array<double, 2> range = {std::strtod(g.lo, nullptr), std::strtod(g.hi, nullptr)};
    for (int k = 0; k < g.n; ++k) {
      EXPECT_EQ(GridCentre(range, g.n, k), DecimalCentre(g.first, g.step, k, g.places))
          << "[" << g.lo << ", " << g.hi << "] in " << g.n << ", k = " << k;
    }
  }
}

TEST(GridCentre, OneCellIsTheMidpoint) {
  EXPECT_EQ(GridCentre({0.3, 0.6}, 1, 0), 0.45);  // a decimal: (0.3 + 0.6)/2, not 0.44999…
  EXPECT_EQ(GridCentre({0.7, 0.7}, 1, 0), 0.7);
}

TEST(GridCentre, OtherCentresAreTheNearestDouble) {
  // [0.1, 0.2] in 4: 2/15 and 1/6 have no decimal end; IEEE division of the
  // exact integers 2 and 15 is the double nearest to 2/15.
  EXPECT_EQ(GridCentre({0.1, 0.2}, 4, 1), 2.0 / 15.0);
  EXPECT_EQ(GridCentre({0.1, 0.2}, 4, 2), 1.0 / 6.0);
  // [1/3 written out, 1] in 3: the ends are whatever doubles they are, and
  // stay exactly so.
  const double third = 1.0 / 3.0;
  EXPECT_EQ(GridCentre({third, 1.0}, 3, 0), third);
  EXPECT_EQ(GridCentre({third, 1.0}, 3, 2), 1.0);
}

TEST(GridCentre, EndsFarApartStillRoundOnce) {
  // 1e-30 has 30 decimal places, past the decimal route: the double-double
  // one gives (1e-30 + 1)/2, whose nearest double is 0.5.
  EXPECT_EQ(GridCentre({1e-30, 1.0}, 3, 1), 0.5);
  EXPECT_EQ(GridCentre({1e-30, 1.0}, 3, 0), 1e-30);
  EXPECT_EQ(GridCentre({1e-20, 1.0}, 3, 1), 0.5);  // the decimal route, 20 places
}

TEST(GridCentre, FineGridIncreasesAndStaysWithinAnUlpOfTheNaiveFormula) {
  // 3·2¹⁵ + 1 cells of [0.1, 3.0], most centres without a decimal end:
  // spacing 2.9e-5, far above an ulp (4.4e-16 at 3), so a slip in the
  // rounding would show as a step back or as a distance from the naive
  // formula (itself within 2 ulps: three roundings) beyond 3 ulps.
  const int n = 3 * (1 << 15) + 1;
  const std::array<double, 2> range = {0.1, 3.0};
  double previous = GridCentre(range, n, 0);
  for (int k = 1; k < n; ++k) {
    const double c = GridCentre(range, n, k);
    ASSERT_GT(c, previous) << k;
    const double naive = range[0] + (range[1] - range[0]) * k / (n - 1);
    ASSERT_LE(std::abs(c - naive), 3 * (std::nextafter(c, 4.0) - c)) << k;
    previous = c;
  }
  EXPECT_EQ(previous, 3.0);
}

}  // namespace
}  // namespace atlas
