// The cost of the three control methods of `atlas control` on the δ = 30° manoeuvre
// (800 RK4 steps over T = 20). Baseline in the same binary: the uncontrolled
// system on the same grid, i.e. the cost of the integration alone.
#include <benchmark/benchmark.h>

#include <string>

#include "core/control.h"
#include "core/optimal_control.h"

namespace atlas {
namespace {

ControlManoeuvre Manoeuvre() {
  ControlManoeuvre m;
  m.delta_deg = 30;
  return m;
}

void BM_ControlUncontrolledBaseline(benchmark::State& state) {
  const ControlManoeuvre m = Manoeuvre();
  for (auto _ : state) benchmark::DoNotOptimize(SimulateControlled(m, nullptr).x.back());
}
BENCHMARK(BM_ControlUncontrolledBaseline);

void BM_ControlGcctRun(benchmark::State& state) {
  const ControlManoeuvre m = Manoeuvre();
  const GcctController gcct(m);
  for (auto _ : state) benchmark::DoNotOptimize(SimulateControlled(m, &gcct).x.back());
}
BENCHMARK(BM_ControlGcctRun);

// Includes the 65 LQR solves of the gain table.
void BM_ControlLqrBaselineRun(benchmark::State& state) {
  const ControlManoeuvre m = Manoeuvre();
  for (auto _ : state) {
    const BaselineController baseline(m);
    benchmark::DoNotOptimize(SimulateControlled(m, &baseline).x.back());
  }
}
BENCHMARK(BM_ControlLqrBaselineRun);

void BM_ControlOptimalSolve(benchmark::State& state) {
  const ControlManoeuvre m = Manoeuvre();
  OptimalControlOptions options;
  options.intervals = static_cast<int>(state.range(0));
  options.substeps = m.steps / options.intervals;
  for (auto _ : state) {
    OptimalControlResult result;
    std::string error;
    SolveMinimumEffort(m, options, &result, &error);
    benchmark::DoNotOptimize(result.effort);
  }
}
BENCHMARK(BM_ControlOptimalSolve)->Arg(40)->Arg(80)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace atlas
