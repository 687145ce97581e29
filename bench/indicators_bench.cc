// The indicator engine against straightforward implementations in the same
// binary:
// - MLE of one chaotic orbit over 10⁵ steps (lie_poisson4, dt = 0.01,
//   T = 1000), against a bare Benettin loop on the same integrator
//   (Advance τ = 1, normalise, sum the logs) and against the orbit alone;
// - the sweep's selection on an ensemble, scalar and batched, with and
//   without GALI;
// (RQA of that orbit's states: bench/rqa_bench.cc.)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "core/batch.h"
#include "core/indicators.h"
#include "core/integrator.h"
#include "core/rqa.h"
#include "sweep/config/cell_setup.h"
#include "sweep/config/config.h"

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

// The default sweep's selection, as a cell's evaluator builds it
// (sweep/evaluation/cell.cc): EnsembleIndicatorOptions of the default config
// (MLE, FLI, MEGNO, RQA as data/default.toml sets them; T = 200 at dt = 0.02,
// 10⁴ steps and 1001 samples each) and the energy drift, on 16 orbits of the
// chaotic body: one by one through the scalar engine (level −1) or as one
// batch at a level. ns_per_orbit_step: the whole engine, RQA included.
IndicatorOptions SweepSelection() {
  IndicatorOptions options = EnsembleIndicatorOptions(SweepConfig{});
  options.energy_drift = true;
  return options;
}

void RunEnsemble(benchmark::State& state, const IndicatorOptions& options) {
  const int level = static_cast<int>(state.range(0));
  IndicatorEngine engine(options);
  std::vector<State> x0;
  for (int k = 0; k < 16; ++k) {
    x0.push_back(MakeState({0.5 + 0.01 * k, 0.3, 0.8}, Vec3(0.3, 0.5, -0.8).normalized()));
  }
  BatchOptions batch;
  batch.enabled = level >= 0;
  if (level >= 0) {
    batch.level = static_cast<IsaLevel>(level);
    if (!IsaLevelAvailable(*batch.level)) {
      state.SkipWithError("level not available on this CPU");
      return;
    }
  }
  double mle = 0;
  for (auto _ : state) {
    const std::vector<IndicatorReport> reports = engine.RunBatch(kBody, x0, batch);
    mle = reports[0].mle;
    benchmark::DoNotOptimize(mle);
  }
  state.counters["mle"] = mle;
  const double steps = options.time / options.integrator.dt;
  state.counters["ns_per_orbit_step"] =
      benchmark::Counter(16 * steps * 1e-9, benchmark::Counter::kIsIterationInvariantRate |
                                                benchmark::Counter::kInvert);
}

// Level −1 (the scalar engine) and every batch level.
void EveryLevel(benchmark::internal::Benchmark* b) {
  b->Arg(-1)
      ->Arg(static_cast<int>(IsaLevel::kBaseline))
      ->Arg(static_cast<int>(IsaLevel::kAvx2))
      ->Arg(static_cast<int>(IsaLevel::kAvx512))
      ->Unit(benchmark::kMillisecond);
}

void BM_IndicatorEnsemble(benchmark::State& state) { RunEnsemble(state, SweepSelection()); }
BENCHMARK(BM_IndicatorEnsemble)->Apply(EveryLevel);

// The same with `layers.gali` (GALI_2, k = 2 vectors more): batched since
// GALI's vectors ride in the lanes; before, any level fell back to level −1.
void BM_GaliEnsemble(benchmark::State& state) {
  IndicatorOptions options = SweepSelection();
  options.indicators.Add(Indicator::kGali);
  RunEnsemble(state, options);
}
BENCHMARK(BM_GaliEnsemble)->Apply(EveryLevel);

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

}  // namespace
}  // namespace atlas
