// `atlas plan [CONFIG.toml] [--set key=value]... [--cells N] [--threads N]`:
// a dry run that counts cells and tiles and estimates the CPU time by timing
// a few cells.
#include <omp.h>

#include <cstdio>

#include "atlas/command.h"
#include "sweep/config.h"
#include "sweep/sweep.h"

namespace atlas::cli {

Runner AddPlanCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("plan", "Estimate cells, tiles and CPU time of a sweep");
  struct Args {
    std::string config_path;
    std::vector<std::string> overrides;
    int timed_cells = 6;
    int threads = 0;
  };
  auto args = std::make_shared<Args>();
  sub->add_option("CONFIG", args->config_path, "Sweep config (TOML); none: the embedded default");
  sub->add_option("--set", args->overrides, "Override a config key, e.g. --set grid.nx=16");
  sub->add_option("--cells", args->timed_cells, "How many cells to time")->capture_default_str();
  sub->add_option("--threads", args->threads, "Threads to assume for the wall time (0: all cores)");
  return [args]() -> int {
    if (args->timed_cells < 1) throw UsageError("--cells: must be >= 1");
    if (args->threads < 0) throw UsageError("--threads: must be >= 0");
    SweepConfig config;
    std::string source, error;
    if (!LoadSweepConfigFile(args->config_path, args->overrides, &config, &source, &error)) {
      throw UsageError(error);
    }
    const PlanEstimate plan = EstimatePlan(config, args->timed_cells);
    const int threads = args->threads > 0 ? args->threads : omp_get_num_procs();
    std::printf("config         %s\n", source.c_str());
    std::printf("panels         %d\n", plan.panels);
    std::printf("cells          %lld (%d x %d per panel)\n", static_cast<long long>(plan.cells),
                config.nx, config.ny);
    std::printf("tiles          %d (%d x %d cells)\n", plan.tiles, config.tile, config.tile);
    std::printf("orbits         %lld (%d per cell, T = %g)\n",
                static_cast<long long>(plan.cells) * config.samples, config.samples, config.time);
    std::printf("per cell       %.4g s (mean of %d timed cells)\n", plan.seconds_per_cell,
                plan.timed_cells);
    std::printf("cpu time       %.4g s\n", plan.cpu_seconds);
    std::printf("wall time      %.4g s on %d thread(s)\n", plan.cpu_seconds / threads, threads);
    return 0;
  };
}

}  // namespace atlas::cli
