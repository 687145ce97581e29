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
#include <benchmark/benchmark.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/integrator.h"
#include "core/rqa.h"
#include "tests/core/rqa_oracle.h"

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

// The straightforward RQA, the tests' oracle (tests/core/rqa_oracle.h): one
// byte per pair, a double loop for the matrix, a walk along every diagonal
// and down every column for the diagonal, vertical and white lines.
RecurrenceLines NaiveLines(const Eigen::MatrixXd& points, double epsilon, int w) {
  return testing::NaiveLines(testing::ByteRecurrenceMatrix(points, epsilon, w), w);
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

// The line count as it was before it read the upper triangle alone, the
// baseline of BM_RqaStageLines and part of PreviousTargetRate: the full
// symmetric matrix, row by row, three masked row copies (the Theiler band
// cleared), the diagonals' starts and ends from the rows shifted by one bit,
// the vertical and white lines as the runs of each full row (= column).
RecurrenceLines FullMatrixLines(const RecurrenceMatrix& matrix, int w) {
  const int n = matrix.size();
  const int words = matrix.words_per_row();
  RecurrenceLines lines;
  lines.diagonal.assign(n + 1, 0);
  lines.vertical.assign(n + 1, 0);
  lines.white.assign(n + 1, 0);
  const std::int64_t off_window = std::max(n - w, 0);
  lines.admissible_pairs = off_window * (off_window + 1) / 2;
  auto clear_bits = [](std::uint64_t* row, int begin, int end) {
    for (int c = begin; c < end; ++c) row[c / 64] &= ~(std::uint64_t{1} << (c % 64));
  };
  std::vector<std::uint64_t> buffer(3 * static_cast<std::size_t>(words), 0);
  std::uint64_t* previous = buffer.data();
  std::uint64_t* current = previous + words;
  std::uint64_t* next = current + words;
  auto load = [&](int i, std::uint64_t* out) {
    std::copy(matrix.Row(i), matrix.Row(i) + words, out);
    clear_bits(out, std::max(i - w + 1, 0), std::min(i + w, n));
  };
  load(0, next);
  std::vector<int> start_row(n, 0);
  for (int i = 0; i < n; ++i) {
    std::swap(previous, current);
    std::swap(current, next);
    if (i + 1 < n) {
      load(i + 1, next);
    } else {
      std::fill(next, next + words, 0);
    }
    // Runs of the full row i (= column i); a gap across the band is not a white line.
    int start = 0, last_end = -1;
    for (int wd = 0; wd < words; ++wd) {
      const std::uint64_t word = current[wd];
      if (word == 0) continue;
      const std::uint64_t carry_in = wd > 0 ? current[wd - 1] >> 63 : 0;
      const std::uint64_t carry_out = wd + 1 < words ? current[wd + 1] << 63 : 0;
      std::uint64_t starts = word & ~((word << 1) | carry_in);
      std::uint64_t ends = word & ~((word >> 1) | carry_out);
      while ((starts | ends) != 0) {
        const int s = starts != 0 ? std::countr_zero(starts) : 64;
        const int e = ends != 0 ? std::countr_zero(ends) : 64;
        if (s <= e) {
          start = wd * 64 + s;
          if (last_end >= 0 && !(last_end <= i && i < start)) ++lines.white[start - last_end];
          starts &= starts - 1;
        } else {
          last_end = wd * 64 + e + 1;
          ++lines.vertical[last_end - start];
          ends &= ends - 1;
        }
      }
    }
    if (i + 1 >= n) continue;
    for (int wd = (i + 1) / 64; wd < words; ++wd) {
      const std::uint64_t upper = wd == (i + 1) / 64 ? ~0ull << ((i + 1) % 64) : ~0ull;
      const std::uint64_t here = current[wd] & upper;
      if (here == 0) continue;
      const std::uint64_t before = (previous[wd] << 1) | (wd > 0 ? previous[wd - 1] >> 63 : 0);
      const std::uint64_t after = (next[wd] >> 1) | (wd + 1 < words ? next[wd + 1] << 63 : 0);
      const std::uint64_t starts = here & ~before;
      const std::uint64_t ends = here & ~after;
      lines.recurrences += std::popcount(here);
      lines.diagonal[1] += std::popcount(starts & ends);
      for (std::uint64_t b = starts & ~ends; b != 0; b &= b - 1) {
        start_row[wd * 64 + std::countr_zero(b) - i] = i;
      }
      for (std::uint64_t e = ends & ~starts; e != 0; e &= e - 1) {
        ++lines.diagonal[i - start_row[wd * 64 + std::countr_zero(e) - i] + 1];
      }
    }
  }
  return lines;
}

// The target-rate RQA as it was before the word kernel, the baseline of
// BM_RqaTargetRate: a bracket of ε² from sampled pairs (±6σ of the
// binomial count around the quantile, as the analyzer had it before it
// narrowed to ±4σ), then per row the squared distances into a buffer and
// one branch per pair — below the
// bracket set the bit, inside keep the distance and the pair — then
// nth_element over the pairs kept, their bits, the symmetrisation and the
// full-matrix line count (FullMatrixLines).
class PreviousTargetRate {
 public:
  const RecurrenceLines& lines() const { return lines_; }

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
            1) -
        1;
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
    const auto high_rank =
        std::min<std::int64_t>(static_cast<std::int64_t>(s * q + spread), samples - 1);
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
    lines_ = FullMatrixLines(matrix_, w);
    RqaResult r =
        RqaMeasures(lines_, options.min_diagonal, options.min_vertical, options.min_white);
    r.epsilon = std::sqrt(epsilon2);
    return r;
  }

 private:
  std::vector<double> coordinates_, distances_, sampled_, candidates_, selection_;
  std::vector<std::pair<int, int>> pairs_;
  RecurrenceMatrix matrix_;
  RecurrenceLines lines_;
};

// Every output, bit for bit.
bool SameResult(const RqaResult& a, const RqaResult& b) {
  return a.samples == b.samples && a.epsilon == b.epsilon && a.rr == b.rr && a.det == b.det &&
         a.l_mean == b.l_mean && a.l_max == b.l_max && a.entr == b.entr && a.lam == b.lam &&
         a.tt == b.tt && a.rte == b.rte;
}

bool SameLines(const RecurrenceLines& a, const RecurrenceLines& b) {
  return a.diagonal == b.diagonal && a.vertical == b.vertical && a.white == b.white &&
         a.recurrences == b.recurrences && a.admissible_pairs == b.admissible_pairs;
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
  PreviousTargetRate previous;
  if (!SameResult(r, previous.Analyze(points, options)) ||
      !SameLines(analyzer.lines(), previous.lines())) {
    state.SkipWithError("the target-rate RQA differs from the previous implementation");
  }
  state.counters["det"] = r.det;
  state.counters["rte"] = r.rte;
}
BENCHMARK(BM_RqaTargetRate)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

// The same analysis with the row kernel's distance bound switched off
// (every pair computed): the baseline of the bound alone.
void BM_RqaTargetRateUnbounded(benchmark::State& state) {
  const Eigen::MatrixXd points = SampledStates(static_cast<int>(state.range(0)));
  const RqaOptions options;
  RqaAnalyzer analyzer, bounded;
  analyzer.set_distance_bounds(false);
  RqaResult r;
  for (auto _ : state) {
    r = analyzer.Analyze(points, options);
    benchmark::DoNotOptimize(r);
  }
  if (!SameResult(r, bounded.Analyze(points, options)) ||
      !SameLines(analyzer.lines(), bounded.lines())) {
    state.SkipWithError("the bound changed the result");
  }
  state.counters["skipped"] = static_cast<double>(bounded.skipped_lane_groups());
}
BENCHMARK(BM_RqaTargetRateUnbounded)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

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
  if (!SameLines(lines, FullMatrixLines(matrix, 5))) {
    state.SkipWithError("the upper-triangle count differs from the full-matrix one");
  }
}
BENCHMARK(BM_RqaStageLines)->Unit(benchmark::kMillisecond);

// Its baseline: the full-matrix count (the matrix symmetric, as BuildMatrix leaves it).
void BM_RqaStageLinesFullMatrix(benchmark::State& state) {
  const Eigen::MatrixXd points = SampledStates(10000);
  RqaAnalyzer analyzer;
  RecurrenceMatrix matrix;
  analyzer.BuildMatrix(points, analyzer.RecurrenceRateThreshold(points, 0.05, 5), 5, &matrix);
  for (auto _ : state) benchmark::DoNotOptimize(FullMatrixLines(matrix, 5).recurrences);
}
BENCHMARK(BM_RqaStageLinesFullMatrix)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace atlas
