// `atlas plan [CONFIG.toml] [--set key=value]... [--cells N | --cell-seconds S]
//  [--threads N] [--ranks N] [--array-cpus N] [--time-limit D-HH:MM:SS]`: a
// dry run that counts cells and tiles, estimates the CPU time by timing a
// few cells on the run's threads' CPU clocks (or from a given time per cell)
// and the wall time from the share of a core those threads had (on MPI
// ranks, their start-up added, and whether they gain at all), states the
// memory per thread and the bytes on disk, and with --array-cpus suggests a
// Slurm job array for it, as the sbatch line of data/atlas-array.slurm.
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "atlas/command.h"
#include "sweep/config/config.h"
#include "sweep/engine/sweep.h"

namespace atlas::cli {
namespace {

constexpr int kMostTimeLimitDays = 365;
// The most CPUs a node has today is a few hundred; 4096 leaves room.
constexpr int kMostArrayCpus = 4096;
// As many ranks as CPUs: one thread each.
constexpr int kMostRanks = kMostArrayCpus;

// Slurm's time formats: "M", "M:S", "H:M:S", "D-H", "D-H:M", "D-H:M:S".
double ParseSlurmTime(const std::string& text) {
  const UsageError bad("--time-limit: '" + text +
                       "' is not a Slurm time (e.g. 02:00:00, 90 or 1-12:00:00)");
  std::size_t at = 0;
  double days = 0;
  const std::size_t dash = text.find('-');
  std::vector<double> parts;
  auto number = [&](const std::string& field) {
    std::size_t used = 0;
    long value = -1;
    try {
      value = std::stol(field, &used);
    } catch (const std::exception&) {
    }
    if (used != field.size() || field.empty() || value < 0) throw bad;
    return static_cast<double>(value);
  };
  if (dash != std::string::npos) {
    days = number(text.substr(0, dash));
    at = dash + 1;
  }
  const std::string rest = text.substr(at);
  std::size_t begin = 0;
  while (true) {
    const std::size_t colon = rest.find(':', begin);
    parts.push_back(number(rest.substr(begin, colon == std::string::npos ? colon : colon - begin)));
    if (colon == std::string::npos) break;
    begin = colon + 1;
  }
  if (parts.size() > 3) throw bad;
  double seconds = 0;
  if (dash != std::string::npos) {  // D-H[:M[:S]]
    const double scale[] = {3600, 60, 1};
    for (std::size_t k = 0; k < parts.size(); ++k) seconds += parts[k] * scale[k];
  } else if (parts.size() == 1) {  // M
    seconds = 60 * parts[0];
  } else if (parts.size() == 2) {  // M:S
    seconds = 60 * parts[0] + parts[1];
  } else {  // H:M:S
    seconds = 3600 * parts[0] + 60 * parts[1] + parts[2];
  }
  // Past the leading field, minutes and seconds are below 60 and hours below
  // 24 (Slurm's "1-30" or "2:75:00" is a typo, not a limit).
  const bool has_days = dash != std::string::npos;
  for (std::size_t k = has_days ? 0 : 1; k < parts.size(); ++k) {
    if (parts[k] >= (has_days && k == 0 ? 24 : 60)) throw bad;
  }
  seconds += 86400 * days;
  if (!(seconds > 0)) throw UsageError("--time-limit: must be positive");
  // Clusters cap a job at days or weeks; a year is past any of them.
  if (seconds > kMostTimeLimitDays * 86400) {
    throw UsageError("--time-limit: '" + text + "' is more than " +
                     std::to_string(kMostTimeLimitDays) + " days, longer than any cluster allows");
  }
  return seconds;
}

std::string SlurmTime(double seconds) {
  const long s = static_cast<long>(std::ceil(seconds));
  char text[32];
  if (s >= 86400) {
    std::snprintf(text, sizeof text, "%ld-%02ld:%02ld:%02ld", s / 86400, s % 86400 / 3600,
                  s % 3600 / 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "%02ld:%02ld:%02ld", s / 3600, s % 3600 / 60, s % 60);
  }
  return text;
}

}  // namespace

Runner AddPlanCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("plan", "Estimate cells, tiles and CPU time of a sweep");
  struct Args {
    std::string config_path;
    std::vector<std::string> overrides;
    int timed_cells = 16;
    double cell_seconds = 0;
    int threads = 0;
    int ranks = 1;
    int array_cpus = 0;
    std::string time_limit = "02:00:00";
  };
  auto args = std::make_shared<Args>();
  sub->add_option("CONFIG", args->config_path, "Sweep config (TOML); none: the embedded default");
  sub->add_option("--set", args->overrides, "Override a config key, e.g. --set grid.nx=16");
  sub->add_option("--cells", args->timed_cells, "How many cells to time")->capture_default_str();
  sub->add_option("--cell-seconds", args->cell_seconds,
                  "Plan with this CPU time per cell instead of timing cells (e.g. one measured "
                  "on the cluster's nodes)");
  sub->add_option(
      "--threads", args->threads,
      "Threads of the run (per rank): the cells are timed on as many, and the wall time is "
      "theirs (0: all cores, shared out over the ranks)");
  sub->add_option("--ranks", args->ranks,
                  "MPI ranks of the run (`mpirun -np N` on this host): the wall time adds their "
                  "start-up and says whether they gain")
      ->capture_default_str();
  CLI::Option* array_cpus =
      sub->add_option("--array-cpus", args->array_cpus,
                      "Suggest a Slurm job array of tasks with this many CPUs each (1 to 4096)");
  CLI::Option* time_limit_option =
      sub->add_option("--time-limit", args->time_limit,
                      "The array's per-task time limit (Slurm format, at most 365 days)")
          ->capture_default_str();
  return [args, array_cpus, time_limit_option]() -> int {
    if (args->timed_cells < 1) throw UsageError("--cells: must be >= 1");
    if (args->threads < 0) throw UsageError("--threads: must be >= 0");
    if (args->ranks < 1 || args->ranks > kMostRanks) {
      throw UsageError("--ranks: must be from 1 to " + std::to_string(kMostRanks) + ", got " +
                       std::to_string(args->ranks));
    }
    // Given, it asks for an array: a task of no CPUs is none.
    if (array_cpus->count() > 0 && (args->array_cpus < 1 || args->array_cpus > kMostArrayCpus)) {
      throw UsageError("--array-cpus: must be from 1 to " + std::to_string(kMostArrayCpus) +
                       " CPUs per task, got " + std::to_string(args->array_cpus));
    }
    if (time_limit_option->count() > 0 && array_cpus->count() == 0) {
      throw UsageError("--time-limit: only sizes an array; give --array-cpus N with it");
    }
    const double time_limit = ParseSlurmTime(args->time_limit);
    SweepConfig config;
    std::string source, error;
    if (!LoadSweepConfigFile(args->config_path, args->overrides, &config, &source, &error)) {
      throw UsageError(error);
    }
    if (!(args->cell_seconds >= 0) || args->cell_seconds > 1e6) {
      throw UsageError("--cell-seconds: must be between 0 and 1e6 (0: time cells)");
    }
    const bool given = args->cell_seconds > 0;
    const int cores = omp_get_num_procs();
    const int ranks = args->ranks;
    // --threads 0: the cores shared out over the ranks, as the run does.
    const int threads = args->threads > 0 ? args->threads : std::max(1, cores / ranks);
    // The ranks run on this host: their threads are probed together.
    const int workers = ranks * threads;
    const PlanEstimate plan = given ? EstimatePlan(config, args->cell_seconds)
                                    : EstimatePlan(config, args->timed_cells, workers);
    const std::string run_on =
        ranks > 1 ? std::to_string(ranks) + " ranks x " + std::to_string(threads) + " thread(s)"
                  : std::to_string(threads) + " thread(s)";
    char startup[160] = "";
    if (ranks > 1) {
      // A constant, not a probe (MPI_Init in a child would cost as much):
      // the line says where it comes from.
      std::snprintf(startup, sizeof startup,
                    ", the ranks' start-up of %.2g s included (assumed: measured with Open MPI "
                    "4.1 on a 2-core host, BENCHMARKS.md)",
                    plan.rank_startup_seconds);
    }
    std::printf("config         %s\n", source.c_str());
    std::printf("panels         %d\n", plan.panels);
    if (config.HasEnergyAxis()) {
      std::printf("energies       %d slices, %s from %g to %g\n", plan.energies,
                  config.energy_relative ? "(h + |mu|)/|mu|" : "h", config.energy.front(),
                  config.energy.back());
    }
    std::printf("cells          %lld (%d x %d per panel%s)\n", static_cast<long long>(plan.cells),
                config.nx, config.ny, config.HasEnergyAxis() ? " and slice" : "");
    std::printf("tiles          %d (%d x %d cells)\n", plan.tiles, config.tile, config.tile);
    // With ensemble.scale_time T and dt are in each cell's τ: its T differs,
    // its steps T/dt (and so the cost the timed cells measure) do not.
    std::printf("orbits         %lld (%d per cell, T = %g%s)\n",
                static_cast<long long>(plan.cells) * config.samples, config.samples, config.time,
                config.scale_time ? " in units of each cell's time scale" : "");
    const double wall = plan.WallSeconds(threads, cores, ranks);
    if (given) {
      std::printf("per cell       %.4g s CPU (given by --cell-seconds)\n", plan.seconds_per_cell);
      std::printf("cpu time       %.4g s\n", plan.cpu_seconds);
      std::printf("wall time      %.4g s on %s, assuming a free core for each of up to %d%s\n",
                  wall, run_on.c_str(), cores, startup);
    } else {
      // The cells differ (the plane's corners cost more), so the spread is
      // mostly theirs, not the clock's: the standard error says how far the
      // extrapolation can be off.
      if (plan.timed_cells == 1) {
        std::printf("per cell       %.4g s CPU (1 timed cell)\n", plan.seconds_per_cell);
      } else {
        std::printf(
            "per cell       %.4g s CPU (mean of %d timed cells, from %.4g to %.4g s; standard "
            "error %.2g s)\n",
            plan.seconds_per_cell, plan.timed_cells, plan.fastest_cell_seconds,
            plan.slowest_cell_seconds, plan.seconds_per_cell_error);
      }
      const double spread = 2 * plan.seconds_per_cell_error * static_cast<double>(plan.cells);
      if (std::isfinite(spread)) {
        std::printf("cpu time       %.4g s (+/- %.2g s: 2 standard errors of the mean)\n",
                    plan.cpu_seconds, spread);
      } else {
        std::printf("cpu time       %.4g s\n", plan.cpu_seconds);
      }
      PlanEstimate free_cores = plan;
      free_cores.core_share = 0;  // a free core each, up to the host's
      std::printf(
          "wall time      %.4g s on %s, each at the %.2f of a core the probe's %d "
          "thread(s) had (%.4g s with a free core each)%s\n",
          wall, run_on.c_str(), plan.core_share, plan.probe_threads,
          free_cores.WallSeconds(threads, cores, ranks), startup);
    }
    if (ranks > 1) {
      const double one_rank = plan.WallSeconds(threads, cores, 1);
      const double saved = plan.RanksSaveSeconds(threads, cores, ranks);
      if (saved > 0) {
        std::printf(
            "ranks          %d ranks save %.4g s over 1 rank of %d thread(s) (%.4g s), their "
            "start-up of %.2g s paid (1 rank of %d threads does as well without it)\n",
            ranks, saved, threads, one_rank, plan.rank_startup_seconds, workers);
      } else {
        std::printf(
            "ranks          too short to gain from %d ranks: their start-up of %.2g s exceeds "
            "the %.4g s they save over 1 rank of %d thread(s) (%.4g s); run without mpirun\n",
            ranks, plan.rank_startup_seconds, saved + plan.rank_startup_seconds, threads, one_rank);
      }
    }
    const StoragePlan storage = PlanStorage(config);
    constexpr double kMiB = 1 << 20;
    std::printf(
        "memory         %.4g MiB on %s (a tile of %d x %d cells x %.4g KiB at "
        "%d samples: %.4g MiB per thread; then the assembly's band of %d x %d cells%s: "
        "%.4g MiB)\n",
        storage.PeakBytes(workers) / kMiB, run_on.c_str(), storage.tile_ni, storage.tile_nj,
        storage.cell_bytes / 1024, config.samples, storage.tile_bytes / kMiB, config.nx,
        storage.band_nj, storage.onset_bytes > 0 ? " and a panel's onsets" : "",
        storage.assembly_bytes / kMiB);
    std::printf(
        "disk           %.4g MiB (tiles %.4g MiB, atlas.csv and atlas.nc at most %.4g "
        "MiB)\n",
        (storage.tiles_disk_bytes + storage.result_disk_bytes) / kMiB,
        storage.tiles_disk_bytes / kMiB, storage.result_disk_bytes / kMiB);
    if (args->array_cpus > 0) {
      const SlurmArrayPlan array = SuggestSlurmArray(plan, args->array_cpus, time_limit);
      std::printf("slurm array    --array=1-%d --cpus-per-task=%d --time=%s\n", array.shards,
                  array.cpus_per_task, SlurmTime(array.time_limit_seconds).c_str());
      std::printf(
          "               %d shard(s) of about %.4g s wall each (limit: 1.5x that + 60 s + the "
          "%g s of the script's --signal=B:TERM@%g)%s\n",
          array.shards, array.wall_seconds_per_shard, kSlurmSignalLead, kSlurmSignalLead,
          array.fits ? "" : "; does NOT fit the time limit even at one tile per shard");
      // The script's own words: it takes SHARDS and CONFIG from the
      // environment, and --set cannot reach it.
      if (!args->config_path.empty() && args->overrides.empty()) {
        std::printf(
            "sbatch         --array=1-%d --cpus-per-task=%d --time=%s "
            "--export=ALL,SHARDS=%d,CONFIG=%s data/atlas-array.slurm\n",
            array.shards, array.cpus_per_task, SlurmTime(array.time_limit_seconds).c_str(),
            array.shards, ShellQuote(args->config_path).c_str());
      }
    }
    return 0;
  };
}

}  // namespace atlas::cli
