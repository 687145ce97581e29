// atlas figures [--out DIR] [--from RESULT]: regenerate the paper's Table A7
// (Markdown and LaTeX) and Figure 1 (the schematic atlas over a computed MLE
// layer) as PNG, PDF and SVG. Without --from, Figure 1's MLE layer comes from
// a small built-in sweep run into DIR/figure1_sweep (kept, so the figure can
// be redrawn with --from DIR/figure1_sweep).
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "atlas/command.h"
#include "atlas/version.h"
#if ATLAS_WITH_RENDER
#include "draw/render_error.h"
#include "figures/paper_figures.h"
#include "figures/provenance.h"
#include "files/atomic_file.h"
#include "files/owned_files.h"
#include "sweep/config/config.h"
#include "sweep/engine/sweep.h"
#include "sweep/results/result.h"

namespace atlas::cli {
namespace {

// Figure 1's own sweep (Figure1SweepConfig) into `dir`; a finished earlier
// run of the same config there is reused as it is.
std::filesystem::path RunFigure1Sweep(const std::filesystem::path& dir) {
  SweepConfig config;
  std::string error;
  if (!LoadSweepConfig(Figure1SweepConfig(), "(built-in Figure 1 sweep)", {}, &config, &error)) {
    throw std::runtime_error(error);
  }
  RunOptions options;
  options.out_dir = dir.string();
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

struct FiguresArguments {
  std::string out = "out/figures";
  std::string from;
};

int RunFigures(const FiguresArguments& args) {
  Figure1Options options;
  options.out_dir = args.out;
  options.from = args.from;
  options.metadata = {{"Software", SoftwareName()}, {"Command line", CommandLine()}};
  if (!args.from.empty()) {
    // A finished result, checked against its manifest before anything is written.
    VerifiedResult verified;
    std::string problem;
    if (!VerifyResult(args.from, &verified, &problem)) throw UsageError("--from: " + problem);
  }
  try {
    MakeOwnDirectory(options.out_dir);
    if (options.from.empty()) options.from = RunFigure1Sweep(options.out_dir / "figure1_sweep");
    // The tables and figures appear together or not at all: a failure (a
    // full disk) leaves an earlier set as it was and no part of this one.
    AtomicFileSet files;
    WriteTableA7(options.out_dir);
    const Figure1Result figure = RegenerateFigure1(options);
    files.Commit();
    std::printf("wrote %s, %s", (options.out_dir / "table_a7.md").c_str(),
                (options.out_dir / "table_a7.tex").c_str());
    for (const std::filesystem::path& path : figure.written) std::printf(", %s", path.c_str());
    std::printf("\n");
  } catch (const RenderError& e) {
    throw std::runtime_error(std::string("figures: ") + e.what());
  }
  return 0;
}

}  // namespace

Runner AddFiguresCommand(CLI::App& app) {
  auto args = std::make_shared<FiguresArguments>();
  CLI::App* sub = app.add_subcommand("figures", "Regenerate the paper's Figure 1 and Table A7");
  sub->add_option("--out", args->out, "Directory for table_a7.{md,tex} and figure1.{png,pdf,svg}")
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
  return AddCommandBuiltWithoutRendering(app, "figures",
                                         "Regenerate the paper's Figure 1 and Table A7");
}

}  // namespace atlas::cli

#endif
