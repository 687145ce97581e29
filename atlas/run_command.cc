// `atlas run [CONFIG.toml] [--out DIR] [--threads N] [--resume] [--force]
//            [--shard K/N] [--set key=value]...`: the sweep.
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "atlas/command.h"
#include "atlas/version.h"
#if ATLAS_WITH_RENDER
#include "figures/atlas_figure.h"
#include "figures/provenance.h"
#endif
#include "sweep/config/config.h"
#include "sweep/engine/mpi_world.h"
#include "sweep/engine/stop_signal.h"
#include "sweep/engine/sweep.h"
#include "sweep/results/run_directory.h"

namespace atlas::cli {
namespace {

// "K/N" → (K, N), 1 ≤ K ≤ N.
void ParseShard(const std::string& text, int* shard, int* count) {
  const std::size_t slash = text.find('/');
  std::size_t used_k = 0, used_n = 0;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    *shard = std::stoi(text.substr(0, slash), &used_k);
    *count = std::stoi(text.substr(slash + 1), &used_n);
  } catch (const std::exception&) {
    used_k = 0;
  }
  if (used_k == 0 || used_k != slash || used_n != text.size() - slash - 1 || *count < 1 ||
      *shard < 1 || *shard > *count) {
    throw UsageError("--shard: expected K/N with 1 <= K <= N, got '" + text + "'");
  }
}

}  // namespace

void RenderFinishedResult(const std::string& dir) {
#if !ATLAS_WITH_RENDER
  std::fprintf(stderr, "atlas: note: %s: no figures, this atlas was built without rendering\n",
               dir.c_str());
#else
  try {
    // A run holds DIR already (the lock is shared in the process); a merge
    // has released its --out by now.
    const DirectoryLock::Handle lock = DirectoryLock::Acquire(dir);
    AtlasFigureOptions options = AtlasFigureOptionsFromResult(dir);
    options.metadata = ProvenanceText(SoftwareName(), ConfigDigestOf(dir));
    WarnKeptFigures(RenderAtlasDirectory(dir, options));
  } catch (const std::exception& e) {
    std::fprintf(stderr,
                 "atlas: warning: %s: drawing the figures failed (%s); retry with "
                 "`atlas render %s`\n",
                 dir.c_str(), e.what(), dir.c_str());
  }
#endif
}

namespace {

// The thread count a run will use: --threads (0: OMP_NUM_THREADS or all the
// CPUs), at most one per CPU this process may run on. More would only share
// those CPUs, each with its own integrators and RQA buffers: a job step that
// got fewer CPUs than it asked for (srun without --cpus-per-task) runs on
// what it has, saying so in one line, rather than failing.
int ThreadsToUse(int requested) {
  if (requested < 0) throw UsageError("--threads: must be >= 0");
  // The CPUs this process may run on: omp_get_num_procs counts (in libgomp)
  // its affinity mask, which Slurm's --cpus-per-task, taskset and mpirun's
  // binding narrow, not the machine's CPUs; as `atlas plan` counts them.
  const int available = std::max(1, omp_get_num_procs());
  const int threads = requested > 0 ? requested : omp_get_max_threads();
  if (threads <= available) return requested;
  const std::string what = requested > 0 ? "--threads " + std::to_string(requested)
                                         : "OMP_NUM_THREADS=" + std::to_string(threads);
  std::fprintf(stderr,
               "atlas: warning: %s, but this process may run on %d CPU(s) (its affinity: "
               "Slurm's --cpus-per-task, taskset); using %d thread(s)\n",
               what.c_str(), available, available);
  return available;
}

// The command that continues this run: the same words, --resume added,
// --force dropped (DIR is this run's now).
std::string ResumeCommand() {
  std::vector<std::string> words = Invocation();
  if (words.empty()) words = {"atlas", "run"};
  words.erase(std::remove(words.begin() + 1, words.end(), std::string("--force")), words.end());
  if (std::find(words.begin() + 1, words.end(), std::string("--resume")) == words.end()) {
    words.push_back("--resume");
  }
  std::string line;
  for (const std::string& word : words) line += (line.empty() ? "" : " ") + ShellQuote(word);
  return line;
}

// CONFIG (or the embedded default) plus --set; with --resume and no CONFIG,
// the config of DIR's own run. Errors name file, line and key.
SweepConfig LoadRunConfig(const std::string& path, const RunOptions& options,
                          const std::vector<std::string>& overrides, std::string* source) {
  SweepConfig config;
  std::string error;
  const bool loaded = path.empty() && options.resume
                          ? LoadDirectoryConfig(options.out_dir, overrides, &config, source, &error)
                          : LoadSweepConfigFile(path, overrides, &config, source, &error);
  if (!loaded) throw UsageError(error);
  return config;
}

}  // namespace

Runner AddRunCommand(CLI::App& app) {
  CLI::App* sub =
      app.add_subcommand("run", "Run the atlas sweep (no CONFIG: the embedded default)");
  struct Args {
    std::string config_path;
    std::vector<std::string> overrides;
    RunOptions options;
    std::string shard;
    bool quiet = false;
    bool no_render = false;
  };
  auto args = std::make_shared<Args>();
  sub->add_option("CONFIG", args->config_path,
                  "Sweep config (TOML), see data/config.md; none: the embedded default, or with "
                  "--resume the config of the run in --out");
  sub->add_option("--out", args->options.out_dir, "Result directory")->capture_default_str();
  sub->add_option("--threads", args->options.threads,
                  "OpenMP threads per rank (0: all CPUs; more than this process may run on are "
                  "reduced to those, with a warning)");
  sub->add_flag("--resume", args->options.resume,
                "Continue the run in --out: reuse its verified tiles (and, with no CONFIG, its "
                "config)");
  sub->add_flag("--force", args->options.force,
                "Write into --out even if it holds another config's result (which is removed) "
                "or files no run writes (which are kept)");
  CLI::Option* shard_option =
      sub->add_option("--shard", args->shard, "Compute share K of N (1 <= K <= N) for a job array");
  sub->add_option("--set", args->overrides, "Override a config key, e.g. --set grid.nx=16");
  sub->add_flag("--keep-tiles", args->options.keep_tiles,
                "Keep DIR/tiles after the result is written");
  sub->add_option("--grace", args->options.stop_grace_seconds,
                  "After SIGINT/SIGTERM, the longest wait in seconds for the tiles in flight "
                  "before exiting 75 anyway")
      ->capture_default_str();
  sub->add_flag("--quiet", args->quiet, "No progress or resume notes on stderr");
  sub->add_flag("--no-render", args->no_render, "Write atlas.csv and manifest.json only, no PNGs");
  return [args, shard_option]() -> int {
    // From the first instant, a signal exits 75 with the resume hint (every
    // file is written atomically): the hint is set before the handlers that
    // print it; MPI's start-up may install handlers of its own, so they are
    // installed again after it.
    const std::string resume_hint = "continue with `" + ResumeCommand() + "`";
    SetStopMessage("atlas: interrupted; " + resume_hint);
    InstallStopHandlers();
    World& world = World::Get();
    InstallStopHandlers();
    RunOptions options = args->options;
    // Given at all, it must be K/N: an empty --shard '' is no shard of anything.
    if (shard_option->count() > 0) ParseShard(args->shard, &options.shard, &options.shard_count);
    options.threads = ThreadsToUse(options.threads);
    if (!(options.stop_grace_seconds >= 0) || options.stop_grace_seconds > 86400) {
      throw UsageError("--grace: must be between 0 and 86400 seconds");
    }
    std::string source;
    const SweepConfig config = LoadRunConfig(args->config_path, options, args->overrides, &source);
    options.config_source = source;
    options.version = VersionString();
    options.progress = !args->quiet;
    std::string error;
    if (!options.IsValid(&error)) throw UsageError(error);
    // What does not fit in memory or on disk is refused before it starts.
    const std::string storage = StorageProblem(config, options);
    if (!storage.empty()) throw UsageError(storage);
    RunSummary summary;
    DirectoryLock::Handle lock;  // held through the drawing of the figures
    try {
      if (world.IsRoot()) {
        // Refused before the lock file is created: a refusal writes nothing.
        const std::string foreign =
            ForeignContents(options.out_dir, config, options.shard, options.shard_count);
        if (!foreign.empty() && !options.force) throw UsageError(foreign);
        lock = DirectoryLock::Acquire(options.out_dir);
      }
      summary = RunSweep(config, options);
    } catch (const std::exception& e) {
      if (world.size() > 1) {
        std::fprintf(stderr, "atlas: error: %s\n", OneLine(e.what()).c_str());
        world.Abort(1);
      }
      throw;
    }
    if (summary.interrupted) {
      if (world.IsRoot()) {
        std::fprintf(stderr, "atlas: interrupted with %d of %d tiles done; %s\n",
                     summary.tiles_reused + summary.tiles_computed, summary.tiles_total,
                     resume_hint.c_str());
      }
      return kExitResumable;
    }
    if (world.IsRoot() && !args->quiet) {
      std::fprintf(
          stderr,
          "atlas: %s: %d tiles (%d computed, %d reused) in %.1f s, %d thread(s) x %d rank(s)\n",
          options.shard_count > 1 ? ("shard " + args->shard).c_str() : "done", summary.tiles_total,
          summary.tiles_computed, summary.tiles_reused, summary.wall_seconds, summary.threads,
          summary.ranks);
      // Each slice's worst integration error, over every sample that ran
      // (the manifest's `slices`): how far to trust its panels.
      for (const SliceDrift& slice : summary.slices) {
        std::fprintf(stderr,
                     "atlas: panel %d, h = %g: energy drift at most %.3g over %lld samples, "
                     "%lld over integration.blowup_energy_drift = %g\n",
                     slice.panel, slice.energy_absolute, slice.drift_max,
                     static_cast<long long>(slice.samples),
                     static_cast<long long>(slice.over_drift), config.blowup_energy_drift);
      }
    }
    if (world.IsRoot() && options.shard_count == 1 && !args->no_render) {
      RenderFinishedResult(options.out_dir);
    }
    return 0;
  };
}

}  // namespace atlas::cli
