// `atlas merge DIR... --out DIR`: joins the shards of a job array into one
// result, refusing a set that is incomplete or mixes configurations.
#include <cstdio>

#include "atlas/command.h"
#include "atlas/version.h"
#include "sweep/engine/sweep.h"

namespace atlas::cli {

Runner AddMergeCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("merge", "Join shards into one result");
  struct Args {
    std::vector<std::string> shard_dirs;
    std::string out_dir;
    bool no_render = false;
    bool force = false;
  };
  auto args = std::make_shared<Args>();
  sub->add_option("DIR", args->shard_dirs, "Shard result directories (from run --shard K/N)")
      ->required();
  sub->add_option("--out", args->out_dir, "Directory of the merged result")->required();
  sub->add_flag("--no-render", args->no_render, "Write atlas.csv and manifest.json only, no PNGs");
  sub->add_flag("--force", args->force,
                "Write into an --out holding foreign files (kept) or another config's result "
                "(replaced)");
  return [args]() -> int {
    try {
      MergeShards(args->shard_dirs, args->out_dir, VersionString(), args->force);
    } catch (const std::runtime_error& e) {
      throw UsageError(e.what());
    }
    std::fprintf(stderr, "atlas: merged %zu shards into %s\n", args->shard_dirs.size(),
                 args->out_dir.c_str());
    if (!args->no_render) RenderFinishedResult(args->out_dir);
    return 0;
  };
}

}  // namespace atlas::cli
