// atlas section: the Poincaré section of an ensemble of orbits on one energy
// surface of one body (sweep/section.h), as a table, JSON or CSV.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "atlas/command.h"
#include "sweep/section.h"
#include "sweep/tiles.h"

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
  bool json = false;
};

int RunSection(SectionArguments args) {
  SectionOptions& options = args.options;
  options.body = {ParseVec3(args.inertia, "--inertia"), ParseVec3(args.mu, "--mu")};
  std::string error;
  if (!options.body.IsValid(&error)) throw UsageError("--inertia/--mu: " + error);
  RequireFinite(options.energy, "--energy");
  const std::vector<double> cell = ParseNumbers(args.cell, "--cell", 2, "i,j");
  if (cell[0] < 0 || cell[1] < 0 || cell[0] != std::floor(cell[0]) ||
      cell[1] != std::floor(cell[1]) || cell[0] > 1 << 20 || cell[1] > 1 << 20) {
    throw UsageError("--cell: expected two non-negative integers i,j, got '" + args.cell + "'");
  }
  options.cell_i = static_cast<int>(cell[0]);
  options.cell_j = static_cast<int>(cell[1]);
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
  if (!args.csv.empty()) WriteFileAtomically(args.csv, section.ToCsv());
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
  sub->add_option("--seed", o.seed, "Key of the sampler")->capture_default_str();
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
  sub->add_option("--csv", args->csv, "Write every crossing to FILE.csv");
  sub->add_flag("--json", args->json, "Print one JSON object (orbits, no crossings)");
  return [args] { return RunSection(*args); };
}

}  // namespace atlas::cli
