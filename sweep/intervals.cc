#include "sweep/intervals.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sweep/rng.h"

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

BootstrapResamples::BootstrapResamples(std::uint64_t seed, int panel, int i, int j, int n) : n_(n) {
  if (n < 1 || panel < 0 || i < 0 || j < 0) {
    throw std::logic_error("BootstrapResamples: no resamples of " + std::to_string(n) +
                           " values of cell (" + std::to_string(panel) + ", " + std::to_string(i) +
                           ", " + std::to_string(j) + ")");
  }
  BootstrapStream stream(seed, static_cast<std::uint32_t>(panel), static_cast<std::uint32_t>(i),
                         static_cast<std::uint32_t>(j));
  indices_.resize(static_cast<std::size_t>(kBootstrapResamples) * static_cast<std::size_t>(n));
  for (std::uint32_t& index : indices_) index = stream.NextIndex(static_cast<std::uint32_t>(n));
}

std::span<const std::uint32_t> BootstrapResamples::Resample(int b) const {
  return std::span<const std::uint32_t>(indices_).subspan(
      static_cast<std::size_t>(b) * static_cast<std::size_t>(n_), static_cast<std::size_t>(n_));
}

Interval BootstrapMeanInterval(std::span<const double> values,
                               const BootstrapResamples& resamples) {
  if (values.size() != static_cast<std::size_t>(resamples.n()) || values.size() < 2) {
    throw std::logic_error("BootstrapMeanInterval: " + std::to_string(values.size()) +
                           " values, resamples of " + std::to_string(resamples.n()));
  }
  std::vector<double> means(kBootstrapResamples);
  for (int b = 0; b < kBootstrapResamples; ++b) {
    double sum = 0.0;
    for (std::uint32_t index : resamples.Resample(b)) sum += values[index];
    means[static_cast<std::size_t>(b)] = sum / resamples.n();
  }
  // Two selections instead of a sort: the order statistics are the same.
  const auto lower = means.begin() + (kBootstrapLowerRank - 1);
  const auto upper = means.begin() + (kBootstrapUpperRank - 1);
  std::nth_element(means.begin(), lower, means.end());
  std::nth_element(lower + 1, upper, means.end());
  return {*lower, *upper};
}

}  // namespace atlas
