// The exact curves of one atlas panel (core/staude_curves.h) on the default
// 30 × 40 grid of cell centres, beside the baseline: the Staude searches the
// sweep runs at the same 1200 centres (balance.starts = 4 of data/default.toml).
#include <benchmark/benchmark.h>

#include <vector>

#include "core/staude.h"
#include "core/staude_curves.h"

namespace atlas {
namespace {

// The default panels (data/default.toml: μ = e1 and e3 at h = 1.5) and the
// generic μ of the curves' test at h = 3.
const CurvePanel kPanelE1{.mu = Vec3::UnitX(), .energy = 1.5};
const CurvePanel kPanelE3{.mu = Vec3::UnitZ(), .energy = 1.5};
const CurvePanel kPanelGeneric{.mu = Vec3(0.666, 0.685, 0.296).normalized(), .energy = 3.0};

// The sweep's centres of an n-cell axis spanning [lo, hi] (sweep/config/grid.cc).
std::vector<double> Centres(double lo, double hi, int n) {
  std::vector<double> centres;
  for (int k = 0; k < n; ++k) centres.push_back(((n - 1 - k) * lo + k * hi) / (n - 1));
  return centres;
}

void BM_PanelCurves(benchmark::State& state, const CurvePanel& panel) {
  const std::vector<double> xs = Centres(panel.x_min, panel.x_max, 30);
  const std::vector<double> ys = Centres(panel.y_min, panel.y_max, 40);
  PanelCurves found;
  for (auto _ : state) {
    found = TracePanelCurves(panel, xs, ys, CurveOptions());
    benchmark::DoNotOptimize(found.curves.data());
  }
  std::size_t vertices = 0;
  for (const TracedCurve& curve : found.curves) vertices += curve.vertices.size();
  state.counters["curves"] = static_cast<double>(found.curves.size());
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["seeds"] = found.seeds;
}
BENCHMARK_CAPTURE(BM_PanelCurves, default_mu_e1, kPanelE1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PanelCurves, default_mu_e3, kPanelE3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PanelCurves, generic_mu_h3, kPanelGeneric)->Unit(benchmark::kMillisecond);

// The baseline: the sweep's Staude search at every centre of the panel.
void BM_PanelStaudeSearchesBaseline(benchmark::State& state, const CurvePanel& panel) {
  const std::vector<double> xs = Centres(panel.x_min, panel.x_max, 30);
  const std::vector<double> ys = Centres(panel.y_min, panel.y_max, 40);
  StaudeOptions options;
  options.num_starts = 4;  // balance.starts of data/default.toml
  for (auto _ : state) {
    for (double y : ys) {
      for (double x : xs) {
        const StaudeSearch search =
            StaudeRotationsAtEnergy(PanelBody(panel, x, y), panel.energy, options);
        benchmark::DoNotOptimize(search.rotations.data());
      }
    }
  }
}
BENCHMARK_CAPTURE(BM_PanelStaudeSearchesBaseline, default_mu_e1, kPanelE1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PanelStaudeSearchesBaseline, default_mu_e3, kPanelE3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PanelStaudeSearchesBaseline, generic_mu_h3, kPanelGeneric)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace atlas
