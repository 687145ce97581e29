// `atlas run [CONFIG.toml] [--out DIR] [--threads N] [--resume] [--shard K/N]
//            [--set key=value]...`: the sweep (SPEC §5).
#include <cstdio>
#include <fstream>
#include <sstream>

#include "atlas/command.h"
#if ATLAS_WITH_RENDER
#include "figures/atlas_figure.h"
#include "figures/provenance.h"
#endif
#include "sweep/config.h"
#include "sweep/mpi_world.h"
#include "sweep/sweep.h"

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
    AtlasRenderOptions options;
    options.metadata = ProvenanceText("atlas " ATLAS_VERSION, ConfigDigestOf(dir));
    RenderAtlasDirectory(dir, options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "atlas: warning: %s: drawing the figures failed (%s); retry with "
                 "`atlas render %s`\n", dir.c_str(), e.what(), dir.c_str());
  }
#endif
}

namespace {

// The file (or the embedded default) plus --set; config errors name file,
// line and key.
SweepConfig LoadConfigOrThrow(const std::string& path, const std::vector<std::string>& overrides,
                              std::string* source) {
  SweepConfig config;
  std::string error;
  if (!LoadSweepConfigFile(path, overrides, &config, source, &error)) throw UsageError(error);
  return config;
}

}  // namespace

Runner AddRunCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("run", "Run the atlas sweep (no CONFIG: the embedded default)");
  struct Args {
    std::string config_path;
    std::vector<std::string> overrides;
    RunOptions options;
    std::string shard;
    bool quiet = false;
    bool no_render = false;
  };
  auto args = std::make_shared<Args>();
  sub->add_option("CONFIG", args->config_path, "Sweep config (TOML); see data/config.md");
  sub->add_option("--out", args->options.out_dir, "Result directory")->capture_default_str();
  sub->add_option("--threads", args->options.threads, "OpenMP threads per rank (0: all cores)");
  sub->add_flag("--resume", args->options.resume,
                "Reuse the verified tiles of an interrupted run in --out");
  sub->add_option("--shard", args->shard, "Compute share K of N (1 <= K <= N) for a job array");
  sub->add_option("--set", args->overrides, "Override a config key, e.g. --set grid.nx=16");
  sub->add_flag("--keep-tiles", args->options.keep_tiles,
                "Keep DIR/tiles after the result is written");
  sub->add_flag("--quiet", args->quiet, "No progress on stderr");
  sub->add_flag("--no-render", args->no_render, "Write atlas.csv and manifest.json only, no PNGs");
  return [args]() -> int {
    std::string source;
    const SweepConfig config = LoadConfigOrThrow(args->config_path, args->overrides, &source);
    RunOptions options = args->options;
    if (!args->shard.empty()) ParseShard(args->shard, &options.shard, &options.shard_count);
    if (options.threads < 0) throw UsageError("--threads: must be >= 0");
    options.config_source = source;
    options.version = ATLAS_VERSION;
    options.progress = !args->quiet;
    World& world = World::Get();
    RunSummary summary;
    try {
      summary = RunSweep(config, options);
    } catch (const std::exception& e) {
      if (world.size() > 1) {
        std::fprintf(stderr, "atlas: error: %s\n", e.what());
        world.Abort(1);
      }
      throw;
    }
    if (summary.interrupted) {
      if (world.IsRoot()) {
        std::fprintf(stderr,
                     "atlas: interrupted with %d of %d tiles done; continue with "
                     "`atlas run … --out %s --resume`\n",
                     summary.tiles_reused + summary.tiles_computed, summary.tiles_total,
                     options.out_dir.c_str());
      }
      return kExitResumable;
    }
    if (world.IsRoot() && !args->quiet) {
      std::fprintf(stderr, "atlas: %s: %d tiles (%d computed, %d reused) in %.1f s, %d thread(s) x %d rank(s)\n",
                   options.shard_count > 1 ? ("shard " + args->shard).c_str() : "done",
                   summary.tiles_total, summary.tiles_computed, summary.tiles_reused,
                   summary.wall_seconds, summary.threads, summary.ranks);
    }
    if (world.IsRoot() && options.shard_count == 1 && !args->no_render) {
      RenderFinishedResult(options.out_dir);
    }
    return 0;
  };
}

}  // namespace atlas::cli
