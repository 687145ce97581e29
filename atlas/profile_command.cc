// atlas profile: one body over a range of energies (sweep/evaluation/profile.h):
// f(h), ⟨MLE⟩(h) and the Staude counts with their intervals and the onset
// of chaos, as a table, JSON, CSV or netCDF, and drawn as a figure
// (figures/profile_figure.h).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "atlas/command.h"
#include "atlas/version.h"
#include "figure_spec/figure_formats.h"
#include "files/atomic_file.h"
#include "sweep/config/config.h"
#include "sweep/evaluation/profile.h"
#if ATLAS_WITH_RENDER
#include "draw/figure_file.h"
#include "draw/font.h"
#include "draw/render_error.h"
#include "figures/profile_figure.h"
#include "figures/provenance.h"
#endif

namespace atlas::cli {
namespace {

struct ProfileArguments {
  std::string inertia = "2,2,1", mu = "1,0,0";
  std::string energy;  // "a,b,c" or "from:to:count"; empty: the config's axis
  std::string spacing = "linear";
  bool relative = false;
  std::string cell = "0,0";
  int panel = 0;
  std::string config_path;
  std::vector<std::string> overrides;
  // Each a --set of its config key when given.
  std::string seed, samples, time, dt, integrator;
  std::string csv;
  std::string output;  // FILE.nc
  std::string figure;  // FILE.png, .pdf or .svg
  bool json = false;
  const CLI::Option* spacing_option = nullptr;
};

bool EndsWith(const std::string& text, const std::string& end) {
  return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
}

// The config of --config (none: the embedded default) with the --set
// overrides and then those of --seed, --samples, --time, --dt, --integrator.
SweepConfig LoadProfileConfig(const ProfileArguments& args) {
  std::vector<std::string> overrides = args.overrides;
  const std::pair<const char*, const std::string*> keyed[] = {
      {"ensemble.seed=", &args.seed},
      {"ensemble.samples=", &args.samples},
      {"integration.time=", &args.time},
      {"integration.dt=", &args.dt},
      {"integration.integrator=", &args.integrator}};
  for (const auto& [key, value] : keyed) {
    if (value->empty()) continue;
    std::string set = key;
    set += *value;
    overrides.push_back(set);
  }
  SweepConfig config;
  std::string source, error;
  if (!LoadSweepConfigFile(args.config_path, overrides, &config, &source, &error)) {
    throw UsageError(error);
  }
  return config;
}

int RunProfile(const ProfileArguments& args) {
  if (args.spacing != "linear" && args.spacing != "log") {
    throw UsageError("--spacing: expected linear or log, got '" + args.spacing + "'");
  }
  if (!args.output.empty() && !EndsWith(args.output, ".nc")) {
    throw UsageError("--output: the file must end in .nc (netCDF-4), got '" + args.output + "'");
  }
#if ATLAS_WITH_RENDER
  if (!args.figure.empty()) {
    try {
      FigureFormatOf(args.figure);
    } catch (const RenderError& e) {
      throw UsageError(std::string("--figure: ") + e.what());
    }
  }
#else
  if (!args.figure.empty()) {
    throw UsageError("--figure " + args.figure +
                     ": this atlas was built without rendering (ATLAS_RENDER=OFF)");
  }
#endif
  ProfileOptions options;
  options.config = LoadProfileConfig(args);
  options.body = {ParseVec3(args.inertia, "--inertia"), ParseVec3(args.mu, "--mu")};
  std::string error;
  if (!options.body.IsValid(&error)) throw UsageError("--inertia/--mu: " + error);
  if (args.energy.empty()) {
    if (args.spacing_option->count() > 0) {
      throw UsageError("--spacing: only with a range --energy FROM:TO:COUNT");
    }
    // The config's own axis, read as it reads it.
    options.energies = options.config.energy;
    options.relative = options.config.energy_relative || args.relative;
  } else {
    if (!ParseProfileEnergies(args.energy, args.spacing, "--energy", &options.energies, &error)) {
      throw UsageError(error);
    }
    options.relative = args.relative;
  }
  const std::vector<double> cell = ParseNumbers(args.cell, "--cell", 2, "i,j");
  if (cell[0] < 0 || cell[1] < 0 || cell[0] != std::floor(cell[0]) ||
      cell[1] != std::floor(cell[1]) || cell[0] > 1 << 20 || cell[1] > 1 << 20) {
    throw UsageError("--cell: expected two non-negative integers i,j, got '" + args.cell + "'");
  }
  if (args.panel < 0 || args.panel > 1 << 10) {
    throw UsageError("--panel: expected an integer from 0 to 1024, got " +
                     std::to_string(args.panel));
  }
  options.cell = {
      .panel = args.panel, .i = static_cast<int>(cell[0]), .j = static_cast<int>(cell[1])};
  if (!options.IsValid(&error)) throw UsageError(error);

  const ProfileResult profile = ComputeProfile(options);
  // The figure is drawn before anything is written: a profile it cannot
  // draw (no ok sample) leaves no file behind.
#if ATLAS_WITH_RENDER
  std::optional<Drawing> drawing;
  if (!args.figure.empty()) {
    drawing = DrawProfileFigure(std::make_shared<const Font>(), profile).drawing;
  }
#endif
  if (!args.csv.empty()) WriteFileAtomically(args.csv, profile.ToCsv());
  if (!args.output.empty()) {
    WriteProfileNetcdf(args.output, profile, {{"source", "atlas " ATLAS_VERSION}});
  }
#if ATLAS_WITH_RENDER
  if (drawing) {
    FigureFileOptions file;
    file.metadata = ProvenanceText(SoftwareName(), "none (atlas profile)");
    file.metadata.push_back({"Title", "Energy profile (atlas profile)"});
    WriteFigure(args.figure, *drawing, file);
  }
#endif
  std::cout << (args.json ? profile.ToJson() + "\n" : profile.Report());
  return 0;
}

}  // namespace

Runner AddProfileCommand(CLI::App& app) {
  auto args = std::make_shared<ProfileArguments>();
  CLI::App* sub = app.add_subcommand(
      "profile",
      "One body over a range of energies: chaotic fraction, <MLE>, Staude counts, chaos onset");
  sub->add_option("--inertia", args->inertia, "Principal moments I1,I2,I3 (> 0)")
      ->capture_default_str();
  sub->add_option("--mu", args->mu, "Gravity moment arm m1,m2,m3")->capture_default_str();
  sub->add_option("--energy", args->energy,
                  "Energies: a list H1,H2,... (increasing) or a range FROM:TO:COUNT (both ends "
                  "included, spaced by --spacing); default: the config's ensemble.energy");
  args->spacing_option =
      sub->add_option("--spacing", args->spacing, "Spacing of a range: linear or log")
          ->capture_default_str();
  sub->add_flag("--relative", args->relative,
                "Read the energies as (h + |mu|)/|mu|, as ensemble.energy_relative does");
  sub->add_option("--seed", args->seed, "Key of the sampler (ensemble.seed)")
      ->check(SeedValidator());
  sub->add_option("--cell", args->cell,
                  "Sampler stream i,j: the draws of atlas cell (i, j) with this seed")
      ->capture_default_str();
  sub->add_option("--panel", args->panel,
                  "The cell's panel, the rest of the bootstrap's key (seed, panel, i, j)")
      ->capture_default_str();
  sub->add_option("--config", args->config_path,
                  "Sweep config (TOML) whose ensemble, integration, indicators, analysis and "
                  "layers settings to use; none: the embedded default");
  sub->add_option("--set", args->overrides,
                  "Override a config key, e.g. --set ensemble.samples=64");
  sub->add_option("--samples", args->samples, "Orbits per energy (--set ensemble.samples)");
  sub->add_option("--time", args->time, "Orbit length T (--set integration.time)");
  sub->add_option("--dt", args->dt, "Step of the fixed-step integrators (--set integration.dt)");
  sub->add_option("--integrator", args->integrator,
                  "See atlas --list-integrators (--set integration.integrator)");
  sub->add_option("--csv", args->csv, "Write a row per energy to FILE.csv");
  sub->add_option(
      "--output", args->output,
      "Write the profile to FILE.nc (netCDF-4: dimension energy, the onset as scalars)");
  // Appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on "literal" + string.
  std::string figure_help = "Draw f(h), <MLE>(h) and the Staude counts to FILE";
  figure_help += FigureExtensionList();
  sub->add_option("--figure", args->figure, figure_help);
  sub->add_flag("--json", args->json, "Print one JSON object (an array per column)");
  return [args] { return RunProfile(*args); };
}

}  // namespace atlas::cli
