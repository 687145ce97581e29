// atlas render DIR: redraw the atlas figures of a finished result, verified
// against its manifest, without recomputing anything.
#include <cstdio>
#include <filesystem>
#include <string>

#include "atlas/command.h"
#include "atlas/version.h"
#if ATLAS_WITH_RENDER
#include "draw/render_error.h"
#include "figures/atlas_figure.h"
#include "figures/provenance.h"

namespace atlas::cli {
namespace {

struct RenderArguments {
  std::string dir;
  int columns = 3;
  int width = PanelOptions{}.width, height = PanelOptions{}.height;
};

int RunRender(const RenderArguments& args) {
  const std::filesystem::path dir(args.dir);
  if (!std::filesystem::is_directory(dir)) {
    throw UsageError("render: '" + args.dir + "' is not a directory");
  }
  if (!std::filesystem::exists(dir / "manifest.json")) {
    throw UsageError("render: '" + args.dir + "' holds no finished result (no manifest.json; run " +
                     "`atlas run --out " + args.dir + "` first)");
  }
  AtlasRenderOptions options;
  options.columns = args.columns;
  options.panel = PanelOptionsForSize(args.width, args.height);
  std::string error;
  if (!options.panel.IsValid(&error)) throw UsageError("render: " + error);
  if (options.columns < 1) throw UsageError("render: --columns must be at least 1");
  options.metadata = ProvenanceText(SoftwareName(), ConfigDigestOf(dir));
  try {
    const AtlasRenderSummary summary = RenderAtlasDirectory(dir, options);
    for (const std::string& layer : summary.skipped_layers) {
      std::fprintf(stderr, "atlas: note: layer %s was not computed in this result; no panel\n",
                   layer.c_str());
    }
    std::printf("wrote %s and %zu panels in %s\n", summary.written.back().c_str(),
                summary.written.size() - 1, (dir / "panels").c_str());
  } catch (const RenderError& e) {
    throw std::runtime_error(std::string("render: ") + e.what());
  }
  return 0;
}

}  // namespace

Runner AddRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArguments>();
  CLI::App* sub = app.add_subcommand("render", "Draw the figures of a finished result");
  sub->add_option("DIR", args->dir, "Finished result directory (atlas.csv, manifest.json)")->required();
  sub->add_option("--columns", args->columns, "Panels per row of atlas.png")->capture_default_str();
  sub->add_option("--width", args->width, "Width of one panel in pixels")->capture_default_str();
  sub->add_option("--height", args->height, "Height of one panel in pixels")->capture_default_str();
  return [args]() { return RunRender(*args); };
}

}  // namespace atlas::cli

#else  // built with -DATLAS_RENDER=OFF

namespace atlas::cli {

Runner AddRenderCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "render", "Draw the figures of a finished result (not built: ATLAS_RENDER=OFF)");
  sub->allow_extras();
  return []() -> int {
    throw UsageError("render: this atlas was built without rendering (ATLAS_RENDER=OFF)");
  };
}

}  // namespace atlas::cli

#endif
