// The indicator engine against straightforward implementations in the same
// binary:
// - MLE of one chaotic orbit over 10⁵ steps (lie_poisson4, dt = 0.01,
//   T = 1000), against a bare Benettin loop on the same integrator
//   (Advance τ = 1, normalise, sum the logs) and against the orbit alone;
// - RQA of n = 1000 and 10 000 states sampled from that orbit, against the
//   double loop over pairs with one byte per pair and per-diagonal and
//   per-column scans (fixed ε for both, so the work is the same), plus the
//   engine's target-rate threshold (naive: sort all distances, n = 1000 only).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/indicators.h"
#include "core/integrator.h"
#include "core/rqa.h"

namespace atlas {
namespace {

const Body kBody{{1, 2, 3}, {1, 1, 1}};  // generic heavy top, λ ≈ 0.13 on this orbit

State InitialState() { return MakeState({0.5, 0.3, 0.8}, Vec3(0.3, 0.5, -0.8).normalized()); }

void BM_IndicatorEngineMle(benchmark::State& state) {
  IndicatorOptions options;
  options.indicators = IndicatorSet::None().Add(Indicator::kMle);
  options.time = 1000;  // 10⁵ steps of 0.01
  IndicatorEngine engine(options);
  double mle = 0;
  for (auto _ : state) {
    mle = engine.Run(kBody, InitialState()).mle;
    benchmark::DoNotOptimize(mle);
  }
  state.counters["mle"] = mle;
  state.counters["ns_per_step"] = benchmark::Counter(
      1e5 * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_IndicatorEngineMle)->Unit(benchmark::kMillisecond);

// The straightforward Benettin loop: advance τ = 1, normalise, sum ln |δ|.
void BM_PlainBenettinMle(benchmark::State& state) {
  IntegratorOptions options;  // lie_poisson4, dt = 0.01
  std::string error;
  auto integrator = MakeIntegrator(options, &error);
  double mle = 0;
  for (auto _ : state) {
    Orbit orbit(InitialState(), 1);
    orbit.tangents.col(0).setConstant(1.0 / std::sqrt(6.0));
    double sum = 0;
    for (int k = 0; k < 1000; ++k) {
      integrator->Advance(kBody, orbit, 1.0);
      const double norm = orbit.tangents.col(0).norm();
      sum += std::log(norm);
      orbit.tangents.col(0) /= norm;
    }
    mle = sum / 1000;
    benchmark::DoNotOptimize(mle);
  }
  state.counters["mle"] = mle;
}
BENCHMARK(BM_PlainBenettinMle)->Unit(benchmark::kMillisecond);

void BM_OrbitWithoutTangents(benchmark::State& state) {
  IntegratorOptions options;
  std::string error;
  auto integrator = MakeIntegrator(options, &error);
  for (auto _ : state) {
    Orbit orbit(InitialState());
    integrator->Advance(kBody, orbit, 1000.0);
    benchmark::DoNotOptimize(orbit.x);
  }
}
BENCHMARK(BM_OrbitWithoutTangents)->Unit(benchmark::kMillisecond);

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
  RqaOptions options;
  options.threshold = RqaOptions::Threshold::kFixed;
  options.epsilon = FixedEpsilon(points);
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

// The default threshold: the exact 5 % quantile (sampled bracket + one pass).
void BM_RqaBitMatrixTargetRate(benchmark::State& state) {
  const Eigen::MatrixXd points = SampledStates(static_cast<int>(state.range(0)));
  RqaOptions options;  // target rate 5 %
  RqaAnalyzer analyzer;
  for (auto _ : state) {
    RqaResult r = analyzer.Analyze(points, options);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_RqaBitMatrixTargetRate)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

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

}  // namespace
}  // namespace atlas
