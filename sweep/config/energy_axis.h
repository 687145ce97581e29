// The energy axis of a sweep: the energies h at which every cell's ensemble
// is drawn, one slice of the atlas each. `ensemble.energy` is one value, a
// list, or a range of `count` values from `from` to `to`, both included:
//
//   linear:      h_k = from + k·(to − from)/(count − 1), rounded as the
//                grid's centres are (sweep/config/grid.h), so 0.5 steps are
//                exact decimals;
//   logarithmic: h_k = from·(to/from)^(k/(count − 1)), from and to > 0.
//
// With `ensemble.energy_relative` the values are e = (h + |μ|)/|μ| of each
// panel's μ instead of h: e = 0 is the hanging equilibrium's energy −|μ|,
// e = 1 the energy h = 0, and a panel's slice k is at h = (e_k − 1)·|μ|.
//
//   atlas::EnergyRange range{.from = 0.1, .to = 10, .count = 5, .logarithmic = true};
//   std::vector<double> e = atlas::EnergyRangeValues(range);  // 0.1, 0.316…, 1, 3.16…, 10
//   double h = atlas::AbsoluteEnergy(/*value=*/1.5, /*relative=*/true, /*mu_norm=*/2);  // 1
#ifndef ATLAS_SWEEP_CONFIG_ENERGY_AXIS_H_
#define ATLAS_SWEEP_CONFIG_ENERGY_AXIS_H_

#include <vector>

namespace atlas {

struct EnergyRange {
  double from = 0;
  double to = 0;
  int count = 2;  // at least 2: one energy is a number, not a range
  bool logarithmic = false;
};

// The range's values, from `from` to `to` both exactly.
std::vector<double> EnergyRangeValues(const EnergyRange& range);

// The energy h of a configured value on a panel whose μ has norm `mu_norm`:
// the value itself, or (value − 1)·|μ| when the axis is relative.
double AbsoluteEnergy(double value, bool relative, double mu_norm);

}  // namespace atlas

#endif  // ATLAS_SWEEP_CONFIG_ENERGY_AXIS_H_
