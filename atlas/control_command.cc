// atlas control: the GCCT benchmark (core/control_benchmark.h) — GCCT, the
// minimum-effort control (Ceres) and a linear baseline moving the Staude
// rotation of the (2,2,1) top from θ0 = 20° to θ0 + δ in T = 20, with the
// same metrics — as a table or JSON, and with --plot the control chart.
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "atlas/command.h"
#include "atlas/version.h"
#include "core/control_benchmark.h"
#include "figure_spec/figure_formats.h"
#if ATLAS_WITH_RENDER
#include "draw/figure_file.h"
#include "figures/control_chart.h"
#include "figures/provenance.h"
#endif

namespace atlas::cli {
namespace {

struct ControlArguments {
  std::optional<double> delta_deg;  // unset: all of 10°, 30°, 60°
  ControlBenchmarkOptions options;
  bool json = false;
  std::string plot;
};

void WritePlot(const ControlBenchmark& benchmark, const std::string& path) {
#if ATLAS_WITH_RENDER
  std::vector<ControlChartCase> chart;
  for (const ControlCaseResult& c : benchmark.cases) {
    ControlChartCase& column = chart.emplace_back();
    column.manoeuvre = c.manoeuvre;
    for (const ControlMethodResult& m : c.methods) column.methods.push_back({m.name, m.run});
  }
  FigureFileOptions file;
  file.metadata = ProvenanceText(SoftwareName(), "none (atlas control)");
  file.metadata.push_back({"Title", "GCCT benchmark"});
  WriteFigure(path, DrawControlChart(std::make_shared<const Font>(), chart), file);
#else
  (void)benchmark, (void)path;
#endif
}

int RunControl(ControlArguments args) {
  if (!args.plot.empty()) CheckPlotPath(args.plot);
  if (args.delta_deg.has_value()) args.options.deltas_deg = {*args.delta_deg};
  std::string error;
  if (!args.options.IsValid(&error)) throw UsageError(error);
  const ControlBenchmark benchmark = RunControlBenchmark(args.options);
  if (!args.plot.empty()) WritePlot(benchmark, args.plot);
  std::cout << (args.json ? benchmark.ToJson() + "\n" : benchmark.FullReport());
  return 0;
}

}  // namespace

Runner AddControlCommand(CLI::App& app) {
  auto args = std::make_shared<ControlArguments>();
  CLI::App* sub = app.add_subcommand("control", "The GCCT control benchmark");
  sub->add_option("--delta", args->delta_deg,
                  "Rotation δ of the precession axis, degrees (default: 10, 30 and 60)");
  sub->add_option("--intervals", args->options.intervals,
                  "Mesh intervals of the optimal control (divides 800)")
      ->capture_default_str();
  sub->add_flag("--json", args->json, "Print one JSON object");
  // Appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on "literal" + string.
  std::string plot_help = "Also draw u, kinetic energy and balance residual against t to FILE (";
  plot_help += FigureExtensionList();
  plot_help += ")";
  sub->add_option("--plot", args->plot, plot_help);
  return [args] { return RunControl(*args); };
}

}  // namespace atlas::cli
