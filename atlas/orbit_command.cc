// atlas orbit: integrate one orbit and report its invariants (and, with the
// indicators, its chaos indicators).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "atlas/command.h"
#include "atlas/version.h"
#include "core/indicators.h"
#include "core/integrator.h"
#include "core/orbit_analysis.h"
#include "core/staude.h"
#include "figure_spec/figure_formats.h"
#include "sweep/config/cell_setup.h"
#include "sweep/config/config.h"
#include "sweep/evaluation/orbit_series.h"
#if ATLAS_WITH_RENDER
#include "draw/figure_file.h"
#include "draw/font.h"
#include "figures/provenance.h"
#include "figures/sphere_plot.h"
#endif

namespace atlas::cli {
namespace {

// --indicators' help, from the registry: the rows of "all", then the opt-in ones.
std::string IndicatorsHelp() {
  std::string all, opt_in;
  for (const IndicatorInfo& row : kIndicatorTable) {
    std::string& list = row.in_all ? all : opt_in;
    if (!list.empty()) list += ',';
    list += row.name;
  }
  std::string help = "Comma-separated, of ";
  help += all;
  help += " (all: these, the default) and the opt-in ";
  help += opt_in;
  return help;
}

struct OrbitArguments {
  std::string inertia = "1,1,1", mu = "0,0,0", omega = "1,0,0", gamma = "0,0,1";
  double time = 10.0;
  IntegratorOptions integrator;
  bool json = false;
  std::string plot;  // Γ(t) on the Poisson sphere, if set (.png, .pdf, .svg)
  // Chaos indicators (core/indicators.h): which ones, and their settings.
  std::string indicators = "all";
  IndicatorOptions indicator_options;
  // A sweep config whose ensemble's integrator, steps, time and indicator
  // options replace the flags above (a sample of a result, repeated).
  std::string config;
  // The time series, to FILE.nc or FILE.csv (sweep/evaluation/orbit_series.h), every
  // accepted step or one per output_interval.
  std::string output;
  double output_interval = 0.0;
  // The options of the body, the initial state and T left at their
  // defaults, as "--inertia 1,1,1": said in a note once the orbit ran.
  std::vector<std::string> defaulted;
};

// Γ(t) on the Poisson sphere with the Staude axes of the body at the orbit's
// energy (the directions Γ of the permanent rotations, docs/model.md).
void PlotPoissonSphere(const std::string& path, const Body& body, const State& x0,
                       const std::vector<Vec3>& gamma, double duration) {
#if ATLAS_WITH_RENDER
  SpherePlotData data;
  data.gamma = gamma;
  StaudeOptions staude;
  staude.num_starts = 0;  // the complete 1-D count along the cone suffices here
  const double energy = Energy(body, x0.data());
  for (const StaudeRotation& r : StaudeRotationsAtEnergy(body, energy, staude).rotations) {
    data.staude_axes.push_back(r.gamma);
  }
  char title[256];
  std::snprintf(title, sizeof title, "Γ(t), I = (%g, %g, %g), μ = (%g, %g, %g), H = %.4g",
                body.inertia[0], body.inertia[1], body.inertia[2], body.mu[0], body.mu[1],
                body.mu[2], energy);
  data.title = title;
  data.duration = duration;
  FigureFileOptions file;
  file.metadata = ProvenanceText(SoftwareName(), "none (atlas orbit)");
  file.metadata.push_back({"Title", data.title});
  WriteFigure(path, DrawPoissonSphere(std::make_shared<const Font>(), data), file);
#else
  (void)path, (void)body, (void)x0, (void)gamma, (void)duration;
#endif
}

int RunOrbit(const OrbitArguments& args) {
  if (!args.plot.empty()) CheckPlotPath(args.plot);
  Body body{ParseVec3(args.inertia, "--inertia"), ParseVec3(args.mu, "--mu")};
  std::string error;
  if (!body.IsValid(&error)) throw UsageError(error);
  const Vec3 omega = ParseVec3(args.omega, "--omega");
  const Vec3 gamma = UnitFieldDirection(ParseVec3(args.gamma, "--gamma"));
  if (!(gamma.norm() > 0)) throw UsageError("--gamma: the field direction must not be zero");
  OrbitOptions options;
  if (args.config.empty()) {
    if (!std::isfinite(args.time) || args.time < 0) {
      throw UsageError("--time: must be finite and non-negative");
    }
    if (!args.integrator.IsValid(&error)) throw UsageError("--integrator: " + error);
    options.indicators = args.indicator_options;
    if (!ParseIndicatorList(args.indicators, &options.indicators.indicators, &error)) {
      throw UsageError("--indicators: " + error);
    }
    options.indicators.integrator = args.integrator;
    options.indicators.time = args.time;
  } else {
    // The options of the sweep's ensemble, as its cells build them: the
    // same engine on the same x0 gives the sample's values bit for bit. With
    // ensemble.scale_time its times are in the body's τ at H(x0), which
    // differs from the slice's h by the sampler's rounding: the times agree
    // with the cell's to round-off.
    SweepConfig config;
    std::string source;
    if (!LoadSweepConfigFile(args.config, {}, &config, &source, &error)) throw UsageError(error);
    const State start = MakeState(omega, gamma);
    options.indicators = EnsembleIndicatorOptions(
        config, config.scale_time ? TimeScale(body, Energy(body, start.data())) : 1.0);
  }
  if (!options.IsValid(&error)) throw UsageError(error);  // the step limit among them
  const double time = options.indicators.time;
  const double dt = options.indicators.integrator.dt;
  if (!args.output.empty()) {
    const auto ends_with = [&](const std::string& end) {
      return args.output.size() > end.size() &&
             args.output.compare(args.output.size() - end.size(), end.size(), end) == 0;
    };
    if (!ends_with(".nc") && !ends_with(".csv")) {
      throw UsageError("--output: " + args.output + " must end in .nc (netCDF) or .csv");
    }
    if (!std::isfinite(args.output_interval) || args.output_interval < 0) {
      throw UsageError("--output-interval: must be finite and non-negative");
    }
    // A row per step at most: a shorter interval only repeats the check.
    if (args.output_interval > 0 && args.output_interval < dt) {
      char message[160];
      std::snprintf(message, sizeof message,
                    "--output-interval: %g is shorter than one step (dt = %g); at least dt, or "
                    "0 for every step",
                    args.output_interval, dt);
      throw UsageError(message);
    }
    options.indicators.record_history = true;  // the renormalisation series
  }

  // For --plot: Γ at every step, thinned to at most kMaxPlotPoints.
  const State x0 = MakeState(omega, gamma);
  constexpr std::size_t kMaxPlotPoints = 20000;
  std::vector<Vec3> gamma_path;
  long step = 0, stride = 1;
  if (!args.plot.empty()) {
    const long steps = static_cast<long>(std::ceil(time / options.indicators.integrator.dt));
    stride = std::max(1L, steps / static_cast<long>(kMaxPlotPoints));
    gamma_path.push_back(gamma);
  }
  // The series streams into its temporary file as the steps come.
  std::optional<OrbitSeriesWriter> writer;
  StepObserver record;
  if (!args.output.empty()) {
    writer.emplace(args.output, body, x0, args.output_interval);
    record = writer->Observer();
  }
  const StepObserver observe = [&](const Orbit& o, double h) {
    if (!args.plot.empty() && ++step % stride == 0) gamma_path.push_back(o.x.tail<3>());
    if (record) record(o, h);
  };
  const bool observing = !args.plot.empty() || !args.output.empty();
  const OrbitAnalysis orbit = AnalyseOrbit(body, x0, options, observing ? &observe : nullptr);
  if (!orbit.ok()) throw std::runtime_error("the orbit failed: " + orbit.failure);

  if (!args.plot.empty()) PlotPoissonSphere(args.plot, body, x0, gamma_path, time);
  if (writer) {
    writer->Finish(orbit.indicators.history,
                   {{"title", "one orbit of the heavy rigid body (atlas orbit)"},
                    {"source", "atlas " ATLAS_VERSION},
                    {"regime", orbit.regime},
                    {"inputs", orbit.InputsJson()}});
  }
  // Not a word would leave `atlas orbit` alone looking like a real body's
  // orbit: the note names what was taken as given.
  if (!args.defaulted.empty()) {
    std::string given;
    for (const std::string& option : args.defaulted) given += " " + option;
    std::fprintf(
        stderr, "atlas: note: not given, so taken as%s%s\n", given.c_str(),
        args.inertia == "1,1,1" && args.mu == "0,0,0" ? " (a spherical top, no field)" : "");
  }
  if (args.json) {
    nlohmann::json out = nlohmann::json::parse(orbit.ToJson());
    out["version"] = ATLAS_VERSION;
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << orbit.FullReport();
  }
  return 0;
}

}  // namespace

Runner AddOrbitCommand(CLI::App& app) {
  auto args = std::make_shared<OrbitArguments>();
  CLI::App* sub = app.add_subcommand("orbit", "Integrate one orbit: invariants and indicators");
  // Each left out is named in a note on stderr once the orbit ran.
  const std::vector<CLI::Option*> noted = {
      sub->add_option("--inertia", args->inertia, "Principal moments I1,I2,I3 (> 0)")
          ->capture_default_str(),
      sub->add_option("--mu", args->mu, "Gravity moment arm m1,m2,m3")->capture_default_str(),
      sub->add_option("--omega", args->omega, "Initial angular velocity w1,w2,w3")
          ->capture_default_str(),
      sub->add_option("--gamma", args->gamma, "Initial field direction g1,g2,g3 (normalised)")
          ->capture_default_str(),
      sub->add_option("--time", args->time, "Orbit length T (>= 0)")->capture_default_str()};
  sub->footer(
      "Left out, --inertia, --mu, --omega, --gamma and --time take the defaults above (a "
      "spherical top, no field, for T = 10) and a note on stderr names those taken.");
  sub->add_option("--integrator", args->integrator.name, "See atlas --list-integrators")
      ->capture_default_str();
  sub->add_option("--dt", args->integrator.dt, "Step of the fixed-step integrators")
      ->capture_default_str();
  sub->add_option("--rtol", args->integrator.rtol, "Relative tolerance (adaptive)")
      ->capture_default_str();
  sub->add_option("--atol", args->integrator.atol, "Absolute tolerance (adaptive)")
      ->capture_default_str();
  sub->add_flag("--json", args->json,
                "Print one JSON object: \"inputs\" (every input, enough to run it again), "
                "\"version\" and the results");
  sub->add_option("--output", args->output,
                  "Write the time series (t, omega, gamma, energy and Casimirs with their errors; "
                  "ln|delta|, MEGNO Y and <Y> at every renormalisation) to FILE.nc (netCDF-4, CF) "
                  "or FILE.csv (and FILE.renormalization.csv)");
  sub->add_option("--output-interval", args->output_interval,
                  "Keep one step per this much time in --output (0: every step)")
      ->capture_default_str();
  // Appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on "literal" + string.
  std::string plot_help = "Draw Γ(t) on the Poisson sphere with the body's Staude axes to FILE (";
  plot_help += FigureExtensionList();
  plot_help += ")";
  sub->add_option("--plot", args->plot, plot_help);
  IndicatorOptions& ind = args->indicator_options;
  sub->add_option("--indicators", args->indicators, IndicatorsHelp())->capture_default_str();
  sub->add_option("--tau", ind.renormalization_interval, "Renormalisation interval of the tangents")
      ->capture_default_str();
  sub->add_option("--transient", ind.transient, "Time before the Lyapunov exponents accumulate")
      ->capture_default_str();
  sub->add_option("--rqa-interval", ind.rqa.sample_interval, "RQA: time between samples")
      ->capture_default_str();
  sub->add_option("--rqa-rate", ind.rqa.recurrence_rate, "RQA: target recurrence rate")
      ->capture_default_str();
  sub->add_option_function<double>(
      "--rqa-epsilon",
      [args](double epsilon) {
        args->indicator_options.rqa.threshold = RqaOptions::Threshold::kFixed;
        args->indicator_options.rqa.epsilon = epsilon;
      },
      "RQA: fixed threshold instead of a target rate");
  sub->add_option("--theiler", ind.rqa.theiler_window, "RQA: Theiler window w (|i-j| < w left out)")
      ->capture_default_str();
  sub->add_option("--rqa-min-diagonal", ind.rqa.min_diagonal,
                  "RQA: shortest diagonal line of DET, l_mean, entr (samples)")
      ->capture_default_str();
  sub->add_option("--rqa-min-vertical", ind.rqa.min_vertical,
                  "RQA: shortest vertical line of LAM, TT (samples)")
      ->capture_default_str();
  sub->add_option("--rqa-min-white", ind.rqa.min_white,
                  "RQA: shortest white vertical line counted by rte (samples)")
      ->capture_default_str();
  sub->add_option("--gali-k", ind.gali.k, "GALI_k: number of deviation vectors, 2 to 4")
      ->capture_default_str();
  sub->add_option("--gali-threshold", ind.gali.threshold, "GALI_k below this counts as aligned")
      ->capture_default_str();
  CLI::Option* config =
      sub->add_option("--config", args->config,
                      "Take the integrator, dt, tolerances, time and indicators (MLE, FLI, MEGNO, "
                      "RQA) with their settings from this sweep config's ensemble (e.g. "
                      "DIR/config.toml of a result): with a cell's inertia and mu and a sample's "
                      "omega_0 and gamma_0 it repeats that sample bit for bit");
  for (const char* flag : {"--time", "--integrator", "--dt", "--rtol", "--atol", "--indicators",
                           "--tau", "--transient", "--rqa-interval", "--rqa-rate", "--rqa-epsilon",
                           "--theiler", "--rqa-min-diagonal", "--rqa-min-vertical",
                           "--rqa-min-white", "--gali-k", "--gali-threshold"}) {
    config->excludes(flag);
  }
  return [args, noted, config] {
    args->defaulted.clear();
    for (CLI::Option* option : noted) {
      // With --config the time is the config's, not a default.
      if (option->count() > 0 || (option->get_name() == "--time" && config->count() > 0)) continue;
      args->defaulted.push_back(option->get_name() + " " + option->get_default_str());
    }
    // Only T left out is an ordinary setting, like --dt: no note.
    if (args->defaulted.size() == 1 && args->defaulted[0].rfind("--time ", 0) == 0) {
      args->defaulted.clear();
    }
    return RunOrbit(*args);
  };
}

}  // namespace atlas::cli
