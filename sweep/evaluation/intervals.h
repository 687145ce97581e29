// The 95 % intervals of a cell's estimates (docs/indicators.md, "Intervals").
//
//   - A fraction k/n of the n ok samples (chaotic_fraction,
//     gali_aligned_fraction) gets its Wilson score interval (Wilson 1927)
//     from k and n alone:
//         (k + z²/2 ± z √(k(n − k)/n + z²/4)) / (n + z²),  z = Φ⁻¹(0.975).
//     Unlike k/n ± z √(p(1 − p)/n) it stays within [0, 1] and has a width at
//     k = 0 and k = n, where an ensemble of 16 often sits.
//   - The mean of an indicator whose values are not skewed gets its
//     standard error s/√n, s² = Σ (x − x̄)²/(n − 1).
//   - The mean of a skewed one (the schema row of its per-sample column says
//     `skewed`: MLE, FLI, MEGNO, where a few chaotic samples lie far above the
//     regular ones) gets the 95 % percentile bootstrap interval of
//     kBootstrapResamples resamples: a symmetric x̄ ± 2 SE would not see that
//     the mean's own distribution is skewed too.
//
// The resamples are drawn from the cell's own Philox stream (core/counter_rng.h,
// BootstrapStream), so an interval is a pure function of (config, panel, i,
// j) and the per-sample values, as every other column: the same bits on any
// thread, rank, shard or resume.
//
//   atlas::Interval w = atlas::WilsonInterval(3, 16);  // [0.0659…, 0.4301…]
//   const std::vector<double> mle_values{0.01, 0.02, 0.35, 0.01}, fli_values{2.1, 2.3, 9.8, 2.0};
//   const std::vector<std::vector<double>> columns{mle_values, fli_values};
//   std::vector<atlas::Interval> b =
//       atlas::BootstrapMeanIntervals(/*seed=*/1, {.panel = 0, .i = 3, .j = 4}, columns);
#ifndef ATLAS_SWEEP_EVALUATION_INTERVALS_H_
#define ATLAS_SWEEP_EVALUATION_INTERVALS_H_

#include <cstdint>
#include <span>
#include <vector>

#include "sweep/config/cell_key.h"

namespace atlas {

// Φ⁻¹(0.975), the normal quantile of a two-sided 95 % interval, to 16
// digits (scipy.stats.norm.ppf(0.975) = 1.959963984540054).
inline constexpr double kNormalQuantile975 = 1.959963984540054;

// B = 1999: (B + 1)·0.025 = 50 is a whole number, so the bounds are order
// statistics of the resampled means (the 50th smallest and the 50th
// largest), with no interpolation (Davison & Hinkley 1997, §5.2.1); and the
// Monte Carlo error of a bound's level, √(0.025·0.975/B), is 0.35 percentage
// points, small beside the sampling error of 16 samples. It costs the
// default atlas 1.3 s of its 41 s of CPU (measured; docs/indicators.md).
inline constexpr int kBootstrapResamples = 1999;
// The 1-based ranks of the bounds among the kBootstrapResamples means.
inline constexpr int kBootstrapLowerRank = (kBootstrapResamples + 1) / 40;                 // 50
inline constexpr int kBootstrapUpperRank = kBootstrapResamples + 1 - kBootstrapLowerRank;  // 1950

struct Interval {
  double lower, upper;
};

// The Wilson score interval of `successes` of `trials` (≥ 1): exactly 0
// below at k = 0 and 1 above at k = n, where the formula's rounding would
// leave a few ulps.
Interval WilsonInterval(int successes, int trials);

// s/√n with s² = squares/(n − 1), from `squares` = Σ (x − x̄)² of n values;
// NaN for n < 2.
double StandardErrorOfMean(double squares, int n);

// The percentile intervals of the means of `columns`, each the n ≥ 2 values
// of the same samples of `cell`, from one set of
// kBootstrapResamples resamples: the k-th index of resample b is the
// (b·n + k)-th BootstrapStream(seed, panel, i, j).NextIndex(n), for every
// column alike. A resample's mean is its values summed in index order over
// n; a column's interval is the kBootstrapLowerRank-th and
// kBootstrapUpperRank-th smallest of its resamples' means. One interval per
// column, in order.
std::vector<Interval> BootstrapMeanIntervals(std::uint64_t seed, const CellKey& cell,
                                             std::span<const std::vector<double>> columns);

}  // namespace atlas

#endif  // ATLAS_SWEEP_EVALUATION_INTERVALS_H_
