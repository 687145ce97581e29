// RQA of a sampled orbit against baselines measured in the same binary:
// - the fixed-ε bit matrix against the double loop over pairs with one byte
//   per pair and per-diagonal and per-column scans (the same work);
// - the target-rate RQA (the default: the exact ε of a 5 % recurrence rate)
//   against the previous implementation of that path, kept below as the
//   baseline (one row of distances in a buffer, then a branch per pair), at
//   n = 1000 and 10 000, each checked to give the same ε and histograms;
// - the stages of the target-rate RQA alone (threshold, matrix, lines);
// - the naive target rate (sort all M distances, n = 1000 only).
// Points: states (Ω, Γ) of a chaotic orbit of a generic top every Δs = 0.1.
//
//   build/bin/atlas_bench --benchmark_filter=Rqa --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true   (one command line)
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/integrator.h"
#include "core/rqa.h"

namespace atlas {
namespace {

const Body kBody{{1, 2, 3}, {1, 1, 1}};  // generic heavy top, λ ≈ 0.13 on this orbit

State InitialState() { return MakeState({0.5, 0.3, 0.8}, Vec3(0.3, 0.5, -0.8).normalized()); }

// States (Ω, Γ) of the chaotic orbit every Δs = 0.1.
Eigen::MatrixXd SampledStates(int n) {
  IntegratorOptions options;
  std::string error;
  auto integrator = MakeIntegrator(options, &error);
  Orbit orbit(InitialState());
  Eigen::MatrixXd points(6, n);
  for (int j = 0; j < n; ++j) {
    points.col(j) = orbit.x;
    integrator->Advance(kBody, orbit, 0.1);
  }
  return points;
}

// The straightforward RQA: one byte per pair, a double loop for the matrix,
// a scan along every diagonal and down every column for the lines.
RecurrenceLines NaiveLines(const Eigen::MatrixXd& points, double epsilon, int w) {
  const int n = static_cast<int>(points.cols());
  std::vector<std::uint8_t> r(static_cast<std::size_t>(n) * n, 0);
  const double e2 = epsilon * epsilon;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (std::abs(i - j) < w) continue;
      double d2 = 0;
      for (int c = 0; c < 6; ++c)
        d2 += (points(c, i) - points(c, j)) * (points(c, i) - points(c, j));
      r[static_cast<std::size_t>(i) * n + j] = d2 <= e2;
    }
  }
  RecurrenceLines lines;
  lines.diagonal.assign(n + 1, 0);
  lines.vertical.assign(n + 1, 0);
  lines.admissible_pairs = static_cast<std::int64_t>(n - w) * (n - w + 1) / 2;
  for (int k = w; k < n; ++k) {
    int run = 0;
    for (int i = 0; i + k < n; ++i) {
      if (r[static_cast<std::size_t>(i) * n + i + k]) {
        ++run;
        ++lines.recurrences;
      } else if (run > 0) {
        ++lines.diagonal[run];
        run = 0;
      }
    }
    if (run > 0) ++lines.diagonal[run];
  }
  for (int j = 0; j < n; ++j) {
    int run = 0;
    for (int i = 0; i < n; ++i) {
      if (r[static_cast<std::size_t>(i) * n + j]) {
        ++run;
      } else if (run > 0) {
        ++lines.vertical[run];
        run = 0;
      }
    }
    if (run > 0) ++lines.vertical[run];
  }
  return lines;
}

// ε of a 5 % recurrence rate for the sampled orbit, computed once per n.
double FixedEpsilon(const Eigen::MatrixXd& points) {
  RqaAnalyzer analyzer;
  return analyzer.RecurrenceRateThreshold(points, 0.05, 1);
}

void BM_RqaBitMatrix(benchmark::State& state) {
  const Eigen::MatrixXd points = SampledStates(static_cast<int>(state.range(0)));
  RqaOptions options;  // the naive count's settings: w = 1, l_min = v_min = 2
  options.threshold = RqaOptions::Threshold::kFixed;
  options.epsilon = FixedEpsilon(points);
  options.theiler_window = 1;
  options.min_diagonal = 2;
  options.min_vertical = 2;
  options.min_white = 1;
  RqaAnalyzer analyzer;
  RqaResult r;
  for (auto _ : state) {
    r = analyzer.Analyze(points, options);
    benchmark::DoNotOptimize(r);
  }
  // The same answer as the naive count, or the comparison means nothing.
  const RqaResult naive = RqaMeasures(NaiveLines(points, options.epsilon, 1), 2, 2, 1);
  if (naive.det != r.det || naive.lam != r.lam || naive.rr != r.rr) {
    state.SkipWithError("bit-matrix RQA differs from the naive count");
  }
  state.counters["det"] = r.det;
  state.counters["matrix_MB"] = static_cast<double>(analyzer.matrix().bytes()) / 1e6;
}
BENCHMARK(BM_RqaBitMatrix)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_RqaNaiveBytes(benchmark::State& state) {
  const Eigen::MatrixXd points = SampledStates(static_cast<int>(state.range(0)));
  const double epsilon = FixedEpsilon(points);
  RqaResult r;
  for (auto _ : state) {
    r = RqaMeasures(NaiveLines(points, epsilon, 1), 2, 2, 1);
    benchmark::DoNotOptimize(r);
  }
  state.counters["det"] = r.det;
  state.counters["matrix_MB"] = static_cast<double>(points.cols() * points.cols()) / 1e6;
}
BENCHMARK(BM_RqaNaiveBytes)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

// Naive target rate: store and partially sort all M distances (n = 1000: 4 MB;
// n = 10⁴ would need 400 MB, so it is not run).
void BM_RqaNaiveTargetRate(benchmark::State& state) {
  const Eigen::MatrixXd points = SampledStates(static_cast<int>(state.range(0)));
  const int n = static_cast<int>(points.cols());
  for (auto _ : state) {
    std::vector<double> d;
    d.reserve(static_cast<std::size_t>(n) * (n - 1) / 2);
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) d.push_back((points.col(i) - points.col(j)).norm());
    }
    const std::size_t k = static_cast<std::size_t>(std::ceil(0.05 * static_cast<double>(d.size())));
    std::nth_element(d.begin(), d.begin() + (k - 1), d.end());
    RqaResult r = RqaMeasures(NaiveLines(points, d[k - 1], 1), 2, 2, 1);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_RqaNaiveTargetRate)->Arg(1000)->Unit(benchmark::kMillisecond);


// The target-rate RQA as it was before the word kernel, the baseline of
// BM_RqaTargetRate: a bracket of ε² from sampled pairs (as the analyzer
// does, ±6σ of the binomial count around the quantile), then per row the
// squared distances into a buffer and one branch per pair — below the
// bracket set the bit, inside keep the distance and the pair — then
// nth_element over the pairs kept, their bits, and the same symmetrisation
// and line count.
class PreviousTargetRate {
 public:
  RqaResult Analyze(const Eigen::MatrixXd& points, const RqaOptions& options) {
    const int dim = static_cast<int>(points.rows());
    const int n = static_cast<int>(points.cols());
    const int w = options.theiler_window;
    coordinates_.resize(static_cast<std::size_t>(dim) * n);
    for (int c = 0; c < dim; ++c) {
      for (int j = 0; j < n; ++j) coordinates_[static_cast<std::size_t>(c) * n + j] = points(c, j);
    }
    const std::int64_t m = static_cast<std::int64_t>(n - w) * (n - w + 1) / 2;
    const std::int64_t rank =
        std::max<std::int64_t>(
            static_cast<std::int64_t>(std::ceil(options.recurrence_rate * static_cast<double>(m))),
            1) - 1;
    // The bracket.
    const std::int64_t samples = std::clamp<std::int64_t>(m / 32, 1 << 12, 1 << 16);
    std::mt19937_64 engine(n);
    std::uniform_int_distribution<int> index(0, n - 1);
    sampled_.clear();
    while (static_cast<std::int64_t>(sampled_.size()) < samples) {
      const int i = index(engine), j = index(engine);
      if (std::abs(i - j) >= w) sampled_.push_back((points.col(i) - points.col(j)).squaredNorm());
    }
    const double s = static_cast<double>(samples), q = static_cast<double>(rank) / m;
    const double spread = 6 * std::sqrt(s * q * (1 - q)) + 1;
    const auto low_rank = std::max<std::int64_t>(static_cast<std::int64_t>(s * q - spread), 0);
    const auto high_rank = std::min<std::int64_t>(static_cast<std::int64_t>(s * q + spread),
                                                  samples - 1);
    std::nth_element(sampled_.begin(), sampled_.begin() + low_rank, sampled_.end());
    const double low = sampled_[low_rank];
    std::nth_element(sampled_.begin(), sampled_.begin() + high_rank, sampled_.end());
    const double high = sampled_[high_rank];
    // The pass.
    matrix_.Resize(n);
    distances_.resize(n);
    candidates_.clear();
    pairs_.clear();
    std::int64_t below = 0;
    for (int i = 0; i + w < n; ++i) {
      double* d = distances_.data();
      for (int c = 0; c < dim; ++c) {
        const double* x = coordinates_.data() + static_cast<std::size_t>(c) * n;
        for (int j = i + w; j < n; ++j) {
          const double t = x[j] - x[i];
          d[j] = c == 0 ? t * t : d[j] + t * t;
        }
      }
      std::uint64_t* row = matrix_.Row(i);
      for (int j = i + w; j < n; ++j) {
        if (d[j] < low) {
          row[j / 64] |= std::uint64_t{1} << (j % 64);
          ++below;
        } else if (d[j] <= high) {
          candidates_.push_back(d[j]);
          pairs_.push_back({i, j});
        }
      }
    }
    if (rank < below || rank >= below + static_cast<std::int64_t>(candidates_.size())) {
      return RqaResult{};  // the bracket missed: the benchmark reports it
    }
    selection_ = candidates_;
    std::nth_element(selection_.begin(), selection_.begin() + (rank - below), selection_.end());
    const double epsilon2 = selection_[rank - below];
    for (std::size_t p = 0; p < pairs_.size(); ++p) {
      if (candidates_[p] <= epsilon2) {
        matrix_.Row(pairs_[p].first)[pairs_[p].second / 64] |= std::uint64_t{1}
                                                                << (pairs_[p].second % 64);
      }
    }
    matrix_.SymmetrizeFromUpper();
    CountRecurrenceLines(matrix_, w, &lines_);
    RqaResult r = RqaMeasures(lines_, options.min_diagonal, options.min_vertical,
                              options.min_white);
    r.epsilon = std::sqrt(epsilon2);
    return r;
  }

 private:
  std::vector<double> coordinates_, distances_, sampled_, candidates_, selection_;
  std::vector<std::pair<int, int>> pairs_;
  RecurrenceMatrix matrix_;
  RecurrenceLines lines_;
};

bool SameResult(const RqaResult& a, const RqaResult& b) {
  return a.epsilon == b.epsilon && a.rr == b.rr && a.det == b.det && a.lam == b.lam &&
         a.rte == b.rte && a.l_max == b.l_max && a.entr == b.entr && a.tt == b.tt;
}

// The default RQA (target rate 5 %, w = 5, the study's line minima).
void BM_RqaTargetRate(benchmark::State& state) {
  const Eigen::MatrixXd points = SampledStates(static_cast<int>(state.range(0)));
  const RqaOptions options;
  RqaAnalyzer analyzer;
  RqaResult r;
  for (auto _ : state) {
    r = analyzer.Analyze(points, options);
    benchmark::DoNotOptimize(r);
  }
  if (!SameResult(r, PreviousTargetRate().Analyze(points, options))) {
    state.SkipWithError("the target-rate RQA differs from the previous implementation");
  }
  state.counters["det"] = r.det;
  state.counters["rte"] = r.rte;
}
BENCHMARK(BM_RqaTargetRate)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_RqaTargetRatePrevious(benchmark::State& state) {
  const Eigen::MatrixXd points = SampledStates(static_cast<int>(state.range(0)));
  const RqaOptions options;
  PreviousTargetRate previous;
  RqaResult r;
  for (auto _ : state) {
    r = previous.Analyze(points, options);
    benchmark::DoNotOptimize(r);
  }
  if (r.samples == 0) state.SkipWithError("the sampled bracket missed");
}
BENCHMARK(BM_RqaTargetRatePrevious)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

// The stages of BM_RqaTargetRate at n = 10⁴: the exact ε alone (its own
// pass, no matrix), the matrix at that ε (fixed-ε build), the line count.
void BM_RqaStageThreshold(benchmark::State& state) {
  const Eigen::MatrixXd points = SampledStates(10000);
  RqaAnalyzer analyzer;
  for (auto _ : state) benchmark::DoNotOptimize(analyzer.RecurrenceRateThreshold(points, 0.05, 5));
}
BENCHMARK(BM_RqaStageThreshold)->Unit(benchmark::kMillisecond);

void BM_RqaStageMatrix(benchmark::State& state) {
  const Eigen::MatrixXd points = SampledStates(10000);
  RqaAnalyzer analyzer;
  const double epsilon = analyzer.RecurrenceRateThreshold(points, 0.05, 5);
  RecurrenceMatrix matrix;
  for (auto _ : state) {
    analyzer.BuildMatrix(points, epsilon, 5, &matrix);
    benchmark::DoNotOptimize(matrix.Row(0));
  }
}
BENCHMARK(BM_RqaStageMatrix)->Unit(benchmark::kMillisecond);

void BM_RqaStageLines(benchmark::State& state) {
  const Eigen::MatrixXd points = SampledStates(10000);
  RqaAnalyzer analyzer;
  RecurrenceMatrix matrix;
  analyzer.BuildMatrix(points, analyzer.RecurrenceRateThreshold(points, 0.05, 5), 5, &matrix);
  RecurrenceLines lines;
  for (auto _ : state) {
    CountRecurrenceLines(matrix, 5, &lines);
    benchmark::DoNotOptimize(lines.recurrences);
  }
}
BENCHMARK(BM_RqaStageLines)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace atlas
