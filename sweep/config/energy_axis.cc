#include "sweep/config/energy_axis.h"

#include <cmath>

#include "sweep/config/grid.h"

namespace atlas {

std::vector<double> EnergyRangeValues(const EnergyRange& range) {
  std::vector<double> values(static_cast<std::size_t>(range.count));
  const int last = range.count - 1;
  for (int k = 0; k <= last; ++k) {
    if (!range.logarithmic) {
      values[k] = GridCentre({range.from, range.to}, range.count, k);
    } else if (k == 0 || k == last) {
      values[k] = k == 0 ? range.from : range.to;
    } else {
      const double log_from = std::log(range.from), log_to = std::log(range.to);
      values[k] = std::exp(log_from + (log_to - log_from) * k / last);
    }
  }
  return values;
}

double AbsoluteEnergy(double value, bool relative, double mu_norm) {
  return relative ? (value - 1) * mu_norm : value;
}

}  // namespace atlas
