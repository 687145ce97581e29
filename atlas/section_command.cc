// atlas section: the Poincaré section of an ensemble of orbits on one energy
// surface of one body (sweep/evaluation/section.h), as a table, JSON, CSV or netCDF,
// and drawn as a figure (figures/section_figure.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "atlas/command.h"
#include "atlas/version.h"
#include "figure_spec/figure_formats.h"
#include "files/atomic_file.h"
#include "sweep/evaluation/section.h"
#if ATLAS_WITH_RENDER
#include "draw/figure_file.h"
#include "draw/font.h"
#include "draw/render_error.h"
#include "figures/provenance.h"
#include "figures/section_figure.h"
#endif

namespace atlas::cli {
namespace {

struct SectionArguments {
  std::string inertia = "2,2,1", mu = "1,0,0";
  SectionOptions options;
  std::string cell = "0,0";
  std::string indicators = "mle,fli";
  std::string normal = "0,0,0,0,0,1";
  std::string direction = "increasing";
  std::string csv;
  std::string output;  // FILE.nc
  double area = 0;     // ⟨IΩ, Γ⟩ of every orbit, if --area is given
  const CLI::Option* area_option = nullptr;
  std::string figure;  // FILE.png, .pdf or .svg
  std::string colour = "mle";
  std::string projection = "phi,m_3";
  bool json = false;
};

bool EndsWith(const std::string& text, const std::string& end) {
  return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
}

#if ATLAS_WITH_RENDER
SectionFigureOptions FigureOptions(const SectionArguments& args) {
  SectionFigureOptions options;
  const std::optional<SectionColouring> colour = ParseSectionColouring(args.colour);
  if (!colour) {
    throw UsageError("--colour: expected orbit, mle or fli, got '" + args.colour + "'");
  }
  options.colour_by = *colour;
  const std::size_t comma = args.projection.find(',');
  if (comma == std::string::npos) {
    throw UsageError("--projection: expected two coordinates X,Y, got '" + args.projection + "'");
  }
  options.x = args.projection.substr(0, comma);
  options.y = args.projection.substr(comma + 1);
  std::string error;
  if (!options.IsValid(&error)) throw UsageError("--projection: " + error);
  return options;
}
#endif

int RunSection(SectionArguments args) {
  if (!args.output.empty() && !EndsWith(args.output, ".nc")) {
    throw UsageError("--output: the file must end in .nc (netCDF-4), got '" + args.output + "'");
  }
#if ATLAS_WITH_RENDER
  SectionFigureOptions figure;
  if (!args.figure.empty()) {
    try {
      FigureFormatOf(args.figure);
    } catch (const RenderError& e) {
      throw UsageError(std::string("--figure: ") + e.what());
    }
    figure = FigureOptions(args);
  }
#else
  if (!args.figure.empty()) {
    throw UsageError("--figure " + args.figure +
                     ": this atlas was built without rendering (ATLAS_RENDER=OFF)");
  }
#endif
  SectionOptions& options = args.options;
  if (args.area_option->count() > 0) options.area = RequireFinite(args.area, "--area");
  options.body = {ParseVec3(args.inertia, "--inertia"), ParseVec3(args.mu, "--mu")};
  std::string error;
  if (!options.body.IsValid(&error)) throw UsageError("--inertia/--mu: " + error);
  RequireFinite(options.energy, "--energy");
  const std::vector<double> cell = ParseNumbers(args.cell, "--cell", 2, "i,j");
  if (cell[0] < 0 || cell[1] < 0 || cell[0] != std::floor(cell[0]) ||
      cell[1] != std::floor(cell[1]) || cell[0] > 1 << 20 || cell[1] > 1 << 20) {
    throw UsageError("--cell: expected two non-negative integers i,j, got '" + args.cell + "'");
  }
  options.cell = {.panel = 0, .i = static_cast<int>(cell[0]), .j = static_cast<int>(cell[1])};
  if (!ParseIndicatorList(args.indicators, &options.orbit.indicators.indicators, &error)) {
    throw UsageError("--indicators: " + error);
  }
  const std::vector<double> normal = ParseNumbers(args.normal, "--normal", 6, "n1,...,n6");
  for (int k = 0; k < 6; ++k) options.plane.normal[k] = normal[k];
  if (!ParseDirection(args.direction, &options.plane.direction)) {
    throw UsageError("--direction: expected increasing, decreasing or both, got '" +
                     args.direction + "'");
  }
  if (!options.IsValid(&error)) throw UsageError(error);

  const SectionResult section = ComputeSection(options);
  if (options.area && std::none_of(section.orbits.begin(), section.orbits.end(),
                                   [](const SectionOrbit& o) { return o.on_surface; })) {
    char text[96];
    std::snprintf(text, sizeof text, "%g", *options.area);
    throw UsageError(std::string("--area ") + text + ": no draw of the energy surface H = h " +
                     "has <I omega, gamma> = " + text + " (|area| too large for this energy)");
  }
  // The figure is drawn before anything is written: a section it cannot
  // draw (no crossing) leaves no file behind.
#if ATLAS_WITH_RENDER
  std::optional<Drawing> drawing;
  if (!args.figure.empty()) {
    drawing = DrawSectionFigure(std::make_shared<const Font>(), section, figure).drawing;
  }
#endif
  if (!args.csv.empty()) WriteFileAtomically(args.csv, section.ToCsv());
  if (!args.output.empty()) {
    WriteSectionNetcdf(args.output, section, {{"source", "atlas " ATLAS_VERSION}});
  }
#if ATLAS_WITH_RENDER
  if (drawing) {
    FigureFileOptions file;
    file.metadata = ProvenanceText(SoftwareName(), "none (atlas section)");
    file.metadata.push_back({"Title", "Poincare section (atlas section)"});
    WriteFigure(args.figure, *drawing, file);
  }
#endif
  std::cout << (args.json ? section.ToJson() + "\n" : section.FullReport());
  return 0;
}

}  // namespace

Runner AddSectionCommand(CLI::App& app) {
  auto args = std::make_shared<SectionArguments>();
  SectionOptions& o = args->options;
  IndicatorOptions& ind = o.orbit.indicators;
  CLI::App* sub = app.add_subcommand(
      "section", "Poincaré section of an ensemble of orbits on one energy surface");
  sub->add_option("--inertia", args->inertia, "Principal moments I1,I2,I3 (> 0)")
      ->capture_default_str();
  sub->add_option("--mu", args->mu, "Gravity moment arm m1,m2,m3")->capture_default_str();
  sub->add_option("--energy", o.energy, "Energy h of every orbit")->capture_default_str();
  sub->add_option("--samples", o.samples, "Orbits, drawn as the sweep draws a cell's")
      ->capture_default_str();
  sub->add_option("--seed", o.seed, "Key of the sampler")
      ->check(SeedValidator())
      ->capture_default_str();
  sub->add_option("--cell", args->cell,
                  "Sampler stream i,j: the draws of atlas cell (i, j) with this seed")
      ->capture_default_str();
  sub->add_option("--time", ind.time, "Orbit length T (> 0)")->capture_default_str();
  sub->add_option("--integrator", ind.integrator.name, "See atlas --list-integrators")
      ->capture_default_str();
  sub->add_option("--dt", ind.integrator.dt, "Step of the fixed-step integrators")
      ->capture_default_str();
  sub->add_option("--rtol", ind.integrator.rtol, "Relative tolerance (adaptive)")
      ->capture_default_str();
  sub->add_option("--atol", ind.integrator.atol, "Absolute tolerance (adaptive)")
      ->capture_default_str();
  sub->add_option("--indicators", args->indicators, "Indicators of each orbit, as for atlas orbit")
      ->capture_default_str();
  sub->add_option("--tau", ind.renormalization_interval, "Renormalisation interval of the tangents")
      ->capture_default_str();
  sub->add_option("--normal", args->normal,
                  "Plane normal n over (w1,w2,w3,g1,g2,g3); the plane is <n, x> = offset")
      ->capture_default_str();
  sub->add_option("--offset", o.plane.offset, "Plane offset c")->capture_default_str();
  sub->add_option("--direction", args->direction,
                  "Crossings counted: increasing (<n, x'> > 0), decreasing or both")
      ->capture_default_str();
  args->area_option =
      sub->add_option("--area", args->area,
                      "Put every orbit on the leaf <I omega, gamma> = L (one 2-degree-of-freedom "
                      "system; default: the sweep's draws, whose areas differ)");
  sub->add_option("--csv", args->csv, "Write every crossing to FILE.csv");
  sub->add_option("--output", args->output,
                  "Write the section to FILE.nc (netCDF-4: crossings, orbits, their MLE and FLI)");
  // Appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on "literal" + string.
  std::string figure_help = "Draw the section to FILE";
  figure_help += FigureExtensionList();
  sub->add_option("--figure", args->figure, figure_help);
  sub->add_option("--colour", args->colour,
                  "The figure's colours: mle or fli (of each orbit, on a colour bar) or orbit "
                  "(one colour each)")
      ->capture_default_str();
  sub->add_option("--projection", args->projection,
                  "The figure's axes X,Y: phi (azimuth of gamma), m_1..m_3 (I omega), "
                  "omega_1..omega_3, gamma_1..gamma_3")
      ->capture_default_str();
  sub->add_flag("--json", args->json, "Print one JSON object (orbits, no crossings)");
  return [args] { return RunSection(*args); };
}

}  // namespace atlas::cli
