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
// The resamples are drawn from the cell's own Philox stream (sweep/rng.h,
// BootstrapStream), so an interval is a pure function of (config, panel, i,
// j) and the per-sample values, as every other column: the same bits on any
// thread, rank, shard or resume.
//
//   atlas::Interval w = atlas::WilsonInterval(3, 16);  // [0.0659…, 0.4301…]
//   atlas::BootstrapResamples resamples(/*seed=*/1, /*panel=*/0, /*i=*/3, /*j=*/4, /*n=*/16);
//   atlas::Interval b = atlas::BootstrapMeanInterval(mle_values, resamples);
#ifndef ATLAS_SWEEP_INTERVALS_H_
#define ATLAS_SWEEP_INTERVALS_H_

#include <cstdint>
#include <span>
#include <vector>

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

// The kBootstrapResamples resamples of n values of cell (panel, i, j): the
// k-th index of resample b is the (b·n + k)-th index of
// BootstrapStream(seed, panel, i, j).NextIndex(n).
class BootstrapResamples {
 public:
  BootstrapResamples(std::uint64_t seed, int panel, int i, int j, int n);

  int n() const { return n_; }
  // Resample b's n indices.
  std::span<const std::uint32_t> Resample(int b) const;

 private:
  int n_;
  std::vector<std::uint32_t> indices_;  // kBootstrapResamples × n, resample-major
};

// The percentile interval of the mean of `values` (n of them, the
// resamples' n ≥ 2): each resample's mean, its values summed in index order
// and divided by n, and the kBootstrapLowerRank-th smallest and
// kBootstrapUpperRank-th smallest of those means.
Interval BootstrapMeanInterval(std::span<const double> values, const BootstrapResamples& resamples);

}  // namespace atlas

#endif  // ATLAS_SWEEP_INTERVALS_H_
