// The sweep's scaling on this machine: the same small atlas on 1 and 2
// OpenMP threads (the baseline is the 1-thread run in the same binary), and
// the cost of one cell with every layer on and with each layer alone.
// MPI ranks and memory against grid size are measured by
// bench/sweep_scaling.sh, which drives the binary.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "sweep/config/config.h"
#include "sweep/engine/sweep.h"
#include "sweep/evaluation/cell.h"

namespace {

// 2 panels × 8 × 8 cells in tiles of 2 (32 tiles, so 2 threads share them
// evenly), 2 samples of T = 50: about a second of work.
atlas::SweepConfig BenchConfig() {
  atlas::SweepConfig config;
  config.nx = config.ny = 8;
  config.tile = 2;
  config.samples = 2;
  config.time = 50.0;
  return config;
}

void BM_SweepThreads(benchmark::State& state) {
  const atlas::SweepConfig config = BenchConfig();
  atlas::RunOptions options;
  options.out_dir =
      (std::filesystem::temp_directory_path() / ("atlas-sweep-bench-" + std::to_string(::getpid())))
          .string();
  options.threads = static_cast<int>(state.range(0));
  options.progress = false;
  for (auto _ : state) {
    const atlas::RunSummary summary = atlas::RunSweep(config, options);
    if (!summary.complete) state.SkipWithError("sweep incomplete");
  }
  std::filesystem::remove_all(options.out_dir);
  state.SetItemsProcessed(state.iterations() * config.CellCount());
  state.counters["threads"] = static_cast<double>(options.threads);
}
BENCHMARK(BM_SweepThreads)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

// One cell of the default atlas (I = (1, 2.2, 1.5), μ = e1, a generic
// chaotic cell): 0 = every layer, 1 = analytic only, 2 = + balance,
// 3 = + indicators.
void BM_DefaultCell(benchmark::State& state) {
  atlas::SweepConfig config;
  const int layers = static_cast<int>(state.range(0));
  config.balance_layer = layers == 0 || layers == 2;
  config.indicator_layer = layers == 0 || layers == 3;
  atlas::CellEvaluator evaluator(config);
  for (auto _ : state) benchmark::DoNotOptimize(evaluator.Evaluate({.panel = 0, .i = 21, .j = 29}));
}
BENCHMARK(BM_DefaultCell)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

// One cell of the small sweep above (BenchConfig: 2 samples of T = 50, the
// default cell's place on its 8 × 8 grid): 0 = every layer, 1 = the same
// with the indicators off (the orbits for their energy drift alone, through
// the batch as the indicators' are). Switching a layer off must never make
// the cell slower: bench/ratio_table.py prints 1 ÷ 0.
void BM_SmallCellLayers(benchmark::State& state) {
  atlas::SweepConfig config = BenchConfig();
  config.indicator_layer = state.range(0) == 0;
  atlas::CellEvaluator evaluator(config);
  const int i = config.nx * 21 / 30, j = config.ny * 29 / 40;  // the default cell's place
  for (auto _ : state) benchmark::DoNotOptimize(evaluator.Evaluate({.panel = 0, .i = i, .j = j}));
}
BENCHMARK(BM_SmallCellLayers)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// One cell of data/publication.toml (16 orbits of T = 400, every layer),
// the same cell as above: 0 = the orbits one by one (ATLAS_BATCH=off),
// 1 = the ensemble as one batch at the best level. Same bytes, see
// tests/atlas/run_test.cc.
void BM_PublicationCell(benchmark::State& state) {
  atlas::SweepConfig config;
  std::string source, error;
  if (!atlas::LoadSweepConfigFile(ATLAS_SOURCE_DIR "/data/publication.toml", {}, &config, &source,
                                  &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  if (state.range(0) == 0) ::setenv("ATLAS_BATCH", "off", 1);
  atlas::CellEvaluator evaluator(config);  // reads ATLAS_BATCH
  ::unsetenv("ATLAS_BATCH");
  const int i = config.nx * 21 / 30, j = config.ny * 29 / 40;  // the default cell's place
  for (auto _ : state) benchmark::DoNotOptimize(evaluator.Evaluate({.panel = 0, .i = i, .j = j}));
}
BENCHMARK(BM_PublicationCell)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
