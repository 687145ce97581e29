// The Staude rotations of one sweep cell at one energy, beside the cell's
// orbits (the baseline: 8 orbits × 200 time units, lie_poisson4 at dt 0.01
// with one tangent vector, as the sweep integrates them for the MLE).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "core/balance.h"
#include "core/energy_surface_sampler.h"
#include "core/integrator.h"
#include "core/staude.h"

namespace atlas {
namespace {

// A generic cell of the default atlas panel: I = (1, x, y) at (1.3, 0.7),
// μ = (1, 0, 0), h = 1.5 (data/default.toml); and a body with a generic μ.
const Body kCell{{1.0, 1.3, 0.7}, {1.0, 0.0, 0.0}};
const Body kGeneric{{1.0, 2.0, 3.0}, {0.3, -0.5, 0.8}};
constexpr double kEnergy = 1.5;

void BM_StaudeRotationsAtEnergy(benchmark::State& state, const Body& body, int starts) {
  StaudeOptions options;
  options.num_starts = starts;
  int found = 0;
  for (auto _ : state) {
    const StaudeSearch search = StaudeRotationsAtEnergy(body, kEnergy, options);
    found = static_cast<int>(search.rotations.size());
    benchmark::DoNotOptimize(found);
  }
  state.counters["rotations"] = found;
}
BENCHMARK_CAPTURE(BM_StaudeRotationsAtEnergy, cell_cone_only, kCell, 0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StaudeRotationsAtEnergy, cell_default_16_starts, kCell, 16)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StaudeRotationsAtEnergy, generic_cone_only, kGeneric, 0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StaudeRotationsAtEnergy, generic_default_16_starts, kGeneric, 16)
    ->Unit(benchmark::kMicrosecond);

void BM_ContinueStaudeFamily(benchmark::State& state) {
  for (auto _ : state) {
    const StaudeFamily family = ContinueStaudeFamily(kGeneric, FamilyOptions());
    benchmark::DoNotOptimize(family.points.data());
  }
}
BENCHMARK(BM_ContinueStaudeFamily)->Unit(benchmark::kMillisecond);

// The baseline: what the sweep spends on the same cell's orbits, drawn by
// the sweep's sampler (the microcanonical measure, seed 1, cell (0, 0)).
void BM_CellOrbitsBaseline(benchmark::State& state) {
  auto integrator = MakeIntegrator({"lie_poisson4", 0.01, 1e-10, 1e-12}, nullptr);
  const EnsembleSampler sampler{EnsembleMeasure::kMicrocanonical, kEnergy};
  for (auto _ : state) {
    for (int sample = 0; sample < 8; ++sample) {
      // h = 1.5 > −|μ| = −1: the energy surface is not empty, every draw lands.
      Orbit orbit(*sampler.Draw(kCell, /*seed=*/1, /*i=*/0, /*j=*/0, sample), /*num_tangents=*/1);
      orbit.tangents.setOnes();
      integrator->Reset();
      integrator->Advance(kCell, orbit, 200.0);
      benchmark::DoNotOptimize(orbit.x.data());
    }
  }
}
BENCHMARK(BM_CellOrbitsBaseline)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace atlas
