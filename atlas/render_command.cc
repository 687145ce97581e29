// atlas render DIR [--set render.key=value]...: redraw the figures of a
// finished result, verified against its manifest, without recomputing
// anything; --set changes how they are drawn (the [render] keys of
// data/config.md).
#include <cstdio>
#include <filesystem>
#include <string>

#include "atlas/command.h"
#include "atlas/version.h"
#if ATLAS_WITH_RENDER
#include "draw/render_error.h"
#include "figures/atlas_figure.h"
#include "figures/provenance.h"
#include "files/owned_files.h"
#include "sweep/results/run_directory.h"

namespace atlas::cli {
namespace {

struct RenderArguments {
  std::string dir;
  std::vector<std::string> overrides;
};

int RunRender(const RenderArguments& args) {
  const std::filesystem::path dir(args.dir);
  if (!std::filesystem::is_directory(dir)) {
    throw UsageError("render: '" + args.dir + "' is not a directory");
  }
  if (!std::filesystem::exists(dir / kManifestFileName)) {
    throw UsageError("render: '" + args.dir + "' holds no finished result (no manifest.json; run " +
                     "`atlas run --out " + args.dir + "` first)");
  }
  // Refused by the open helper's rule (and in its words) before the lock
  // file is made: a directory that holds no readable manifest is left as it
  // was.
  if (std::string why; !IsReadableRegularFile((dir / kManifestFileName).string(), &why)) {
    throw UsageError("render: " + why);
  }
  for (const std::string& assignment : args.overrides) {
    if (assignment.rfind("render.", 0) != 0) {
      throw UsageError("render: --set " + assignment +
                       ": only [render] keys change a finished result's figures");
    }
  }
  // Locked, as a run locks it: no other process writes its figures or its
  // result meanwhile, and what a killed render left half-written (its
  // temporaries, by their one name) can be removed.
  const DirectoryLock::Handle lock = DirectoryLock::Acquire(args.dir);
  RemoveStaleTemporaries(args.dir);
  try {
    AtlasFigureOptions options = AtlasFigureOptionsFromResult(dir, args.overrides);
    options.metadata = ProvenanceText(SoftwareName(), ConfigDigestOf(dir));
    const AtlasRenderSummary summary = RenderAtlasDirectory(dir, options);
    for (const std::string& layer : summary.skipped_layers) {
      std::fprintf(stderr, "atlas: note: layer %s was not computed in this result; no panel\n",
                   layer.c_str());
    }
    WarnKeptFigures(summary);
    std::printf("wrote %zu files: %s and the panels in %s", summary.written.size(),
                summary.written.back().c_str(), (dir / kPanelsFolderName).c_str());
    if (!summary.removed.empty()) {
      std::printf("; removed the previous render's %zu others", summary.removed.size());
    }
    std::printf("\n");
  } catch (const RenderError& e) {
    throw std::runtime_error(std::string("render: ") + e.what());
  }
  return 0;
}

}  // namespace

void WarnKeptFigures(const AtlasRenderSummary& summary) {
  for (const KeptFigure& kept : summary.kept) {
    std::fprintf(stderr, "atlas: warning: %s: %s; kept (%s no longer lists it)\n",
                 OneLine(kept.path.string()).c_str(), kept.why.c_str(), kFigureListFile);
  }
}

Runner AddRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArguments>();
  CLI::App* sub = app.add_subcommand("render", "Draw the figures of a finished result");
  sub->add_option("DIR", args->dir, "Finished result directory (atlas.csv, manifest.json)")
      ->required();
  sub->add_option("--set", args->overrides,
                  "Override a [render] key, e.g. --set render.width=180mm (see data/config.md)");
  return [args]() { return RunRender(*args); };
}

}  // namespace atlas::cli

#else  // built with -DATLAS_RENDER=OFF

namespace atlas::cli {

Runner AddRenderCommand(CLI::App& app) {
  return AddCommandBuiltWithoutRendering(app, "render", "Draw the figures of a finished result");
}

}  // namespace atlas::cli

#endif
