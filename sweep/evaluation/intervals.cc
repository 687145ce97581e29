#include "sweep/evaluation/intervals.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/counter_rng.h"

namespace atlas {

Interval WilsonInterval(int successes, int trials) {
  if (trials < 1 || successes < 0 || successes > trials) {
    throw std::logic_error("WilsonInterval: " + std::to_string(successes) + " of " +
                           std::to_string(trials));
  }
  const double k = successes, n = trials, z = kNormalQuantile975, z2 = z * z;
  const double centre = k + z2 / 2;
  const double half = z * std::sqrt(k * (n - k) / n + z2 / 4);
  // At k = 0 the lower bound is (z²/2 − z·√(z²/4))/(n + z²) = 0 exactly; so,
  // by symmetry, is 1 − the upper bound at k = n.
  return {successes == 0 ? 0.0 : (centre - half) / (n + z2),
          successes == trials ? 1.0 : (centre + half) / (n + z2)};
}

double StandardErrorOfMean(double squares, int n) {
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  return std::sqrt(squares / static_cast<double>(n - 1) / static_cast<double>(n));
}

std::vector<Interval> BootstrapMeanIntervals(std::uint64_t seed, const CellKey& cell,
                                             std::span<const std::vector<double>> columns) {
  const std::size_t n = columns.empty() ? 0 : columns[0].size();
  if (n < 2 || cell.panel < 0 || cell.i < 0 || cell.j < 0) {
    std::string message = "BootstrapMeanIntervals: no resamples of ";
    message += std::to_string(n);
    message += " values of cell ";
    message += CellName(cell);
    throw std::logic_error(message);
  }
  for (const std::vector<double>& values : columns) {
    if (values.size() != n) {
      throw std::logic_error("BootstrapMeanIntervals: columns of " + std::to_string(n) + " and " +
                             std::to_string(values.size()) + " values");
    }
  }
  BootstrapStream stream(seed, static_cast<std::uint32_t>(cell.panel),
                         static_cast<std::uint32_t>(cell.i), static_cast<std::uint32_t>(cell.j));
  const std::size_t resamples = kBootstrapResamples;
  std::vector<double> means(columns.size() * resamples);  // column-major
  std::vector<double> sums(columns.size());
  for (std::size_t b = 0; b < resamples; ++b) {
    std::fill(sums.begin(), sums.end(), 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t index = stream.NextIndex(static_cast<std::uint32_t>(n));
      for (std::size_t c = 0; c < columns.size(); ++c) sums[c] += columns[c][index];
    }
    for (std::size_t c = 0; c < columns.size(); ++c) {
      means[c * resamples + b] = sums[c] / static_cast<double>(n);
    }
  }
  std::vector<Interval> intervals;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    // Two selections instead of a sort: the order statistics are the same.
    const auto first = means.begin() + static_cast<std::ptrdiff_t>(c * resamples);
    const auto last = first + static_cast<std::ptrdiff_t>(resamples);
    const auto lower = first + (kBootstrapLowerRank - 1);
    const auto upper = first + (kBootstrapUpperRank - 1);
    std::nth_element(first, lower, last);
    std::nth_element(lower + 1, upper, last);
    intervals.push_back({*lower, *upper});
  }
  return intervals;
}

}  // namespace atlas
