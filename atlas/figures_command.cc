// atlas figures [--out DIR] [--from RESULT]: regenerate the paper's Table A7
// (Markdown and LaTeX) and Figure 1 (the schematic atlas over a computed MLE
// layer). Without --from, Figure 1's MLE layer comes from a small built-in
// sweep run into DIR/figure1_sweep (kept, so the figure can be redrawn with
// --from DIR/figure1_sweep).
#include <cstdio>
#include <filesystem>
#include <string>

#include "atlas/command.h"
#include "atlas/version.h"
#if ATLAS_WITH_RENDER
#include "draw/render_error.h"
#include "figures/atlas_figure.h"
#include "figures/paper_figures.h"
#include "figures/provenance.h"
#include "sweep/config.h"
#include "sweep/result.h"
#include "sweep/sweep.h"
#include "sweep/tiles.h"

namespace atlas::cli {
namespace {

// The small built-in sweep behind Figure 1: one μ in the equatorial plane
// (the Kovalevskaya and Goryachev–Chaplygin points are integrable there),
// a coarse grid and short orbits: about 15 s of CPU on one core.
constexpr const char* kFigure1Sweep = R"(
[grid]
x = [0.05, 3.0]
y = [0.05, 2.0]
nx = 36
ny = 24
[body]
mu = [[1.0, 0.0, 0.0]]
[ensemble]
samples = 3
[integration]
time = 60.0
[layers]
balance = false
)";

struct FiguresArguments {
  std::string out = "out/figures";
  std::string from;
};

// Runs the built-in sweep into `dir` and returns it.
std::filesystem::path RunFigure1Sweep(const std::filesystem::path& dir) {
  SweepConfig config;
  std::string error;
  if (!LoadSweepConfig(kFigure1Sweep, "(built-in Figure 1 sweep)", {}, &config, &error)) {
    throw std::runtime_error(error);
  }
  RunOptions options;
  options.out_dir = dir.string();
  // A finished earlier run of this same config is reused as it is.
  options.resume = std::filesystem::exists(dir);
  // DIR is this command's own scratch: an earlier version's built-in sweep
  // there is replaced, not refused.
  options.force = true;
  options.progress = false;
  options.config_source = "(built-in Figure 1 sweep)";
  options.version = VersionString();
  const RunSummary summary = RunSweep(config, options);
  if (!summary.complete) throw std::runtime_error("the Figure 1 sweep did not complete");
  return dir;
}

int RunFigures(const FiguresArguments& args) {
  const std::filesystem::path out(args.out);
  // Validated before anything is written.
  if (!args.from.empty()) {
    VerifiedResult verified;
    std::string problem;
    if (!VerifyResult(args.from, &verified, &problem)) throw UsageError("--from: " + problem);
  }
  std::filesystem::create_directories(out);
  WriteFileAtomically((out / "table_a7.md").string(), TableA7Markdown());
  WriteFileAtomically((out / "table_a7.tex").string(), TableA7Latex());

  const std::filesystem::path result =
      args.from.empty() ? RunFigure1Sweep(out / "figure1_sweep") : std::filesystem::path(args.from);
  try {
    const std::vector<AtlasPanelData> panels = ReadAtlasResult(result);
    const AtlasPanelData& panel = panels.front();
    const auto mle = panel.layers.find("mle_mean");
    if (mle == panel.layers.end()) {
      throw UsageError("--from: '" + result.string() + "' has no MLE layer (indicators off)");
    }
    const Font font;
    auto context = CreateOffscreenContext();
    const RenderedPanel figure = RenderFigure1(*context, font, &mle->second, FormatMu(panel.mu));
    std::vector<PngText> text = ProvenanceText(SoftwareName(), ConfigDigestOf(result));
    text.push_back({"Title", "Figure 1 (regenerated)"});
    text.push_back({"Source", (result / "atlas.csv").string()});
    WritePngAtomically(out / "figure1.png", figure.image, text);
  } catch (const RenderError& e) {
    throw std::runtime_error(std::string("figures: ") + e.what());
  }
  std::printf("wrote %s, %s and %s\n", (out / "table_a7.md").c_str(),
              (out / "table_a7.tex").c_str(), (out / "figure1.png").c_str());
  return 0;
}

}  // namespace

Runner AddFiguresCommand(CLI::App& app) {
  auto args = std::make_shared<FiguresArguments>();
  CLI::App* sub = app.add_subcommand("figures", "Regenerate the paper's Figure 1 and Table A7");
  sub->add_option("--out", args->out, "Directory for table_a7.{md,tex} and figure1.png")
      ->capture_default_str();
  sub->add_option("--from", args->from,
                  "Draw Figure 1 over the MLE layer (first μ panel) of this finished result "
                  "instead of running the built-in sweep");
  return [args]() { return RunFigures(*args); };
}

}  // namespace atlas::cli

#else  // built with -DATLAS_RENDER=OFF

namespace atlas::cli {

Runner AddFiguresCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "figures", "Regenerate the paper's Figure 1 and Table A7 (not built: ATLAS_RENDER=OFF)");
  sub->allow_extras();
  return []() -> int {
    throw UsageError("figures: this atlas was built without rendering (ATLAS_RENDER=OFF)");
  };
}

}  // namespace atlas::cli

#endif
