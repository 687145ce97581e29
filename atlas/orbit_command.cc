// atlas orbit: integrate one orbit and report its invariants (and, with the
// indicators, its chaos indicators).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "atlas/command.h"
#include "core/indicators.h"
#include "core/integrator.h"
#include "core/invariants.h"
#include "core/staude.h"
#if ATLAS_WITH_RENDER
#include "draw/font.h"
#include "draw/offscreen_context.h"
#include "draw/png_io.h"
#include "figures/provenance.h"
#include "figures/sphere_plot.h"
#endif

namespace atlas::cli {
namespace {

struct OrbitArguments {
  std::string inertia = "1,1,1", mu = "0,0,0", omega = "1,0,0", gamma = "0,0,1";
  double time = 10.0;
  IntegratorOptions integrator;
  bool json = false;
  std::string plot;  // PNG of Γ(t) on the Poisson sphere, if set
  // Chaos indicators (core/indicators.h): which ones, and their settings.
  std::string indicators = "all";
  IndicatorOptions indicator_options;
};

nlohmann::json ToJson(const Vec3& v) { return {v[0], v[1], v[2]}; }

// A number, or null where the indicator was not asked for.
nlohmann::json NumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

// The indicator fields of SPEC §5; the ones not computed are null.
void AddIndicators(const IndicatorReport& r, nlohmann::json& out) {
  out["indicators"] = IndicatorListString(r.computed);
  out["mle"] = NumberOrNull(r.mle);
  out["lyapunov_spectrum"] = nullptr;
  if (r.computed.Has(Indicator::kSpectrum)) {
    out["lyapunov_spectrum"] = nlohmann::json::array();
    for (double l : r.lyapunov_spectrum) out["lyapunov_spectrum"].push_back(NumberOrNull(l));
  }
  out["fli"] = NumberOrNull(r.fli);
  out["megno"] = NumberOrNull(r.megno);
  out["rqa"] = nullptr;
  if (r.computed.Has(Indicator::kRqa)) {
    out["rqa"] = {{"rr", r.rqa.rr},         {"det", r.rqa.det},     {"lam", r.rqa.lam},
                  {"l_mean", r.rqa.l_mean}, {"l_max", r.rqa.l_max}, {"entr", r.rqa.entr},
                  {"tt", r.rqa.tt},         {"epsilon", r.rqa.epsilon},
                  {"samples", r.rqa.samples}, {"sample_interval", r.rqa_sample_interval}};
  }
}

void PrintIndicators(const IndicatorReport& r) {
  std::printf("\nindicators  %s\n", IndicatorListString(r.computed).c_str());
  if (r.computed.Has(Indicator::kMle)) std::printf("mle         % .6e\n", r.mle);
  if (r.computed.Has(Indicator::kSpectrum)) {
    std::printf("spectrum   ");
    for (double l : r.lyapunov_spectrum) std::printf(" % .6e", l);
    std::printf("\n");
  }
  if (r.computed.Has(Indicator::kFli)) std::printf("fli         % .6e\n", r.fli);
  if (r.computed.Has(Indicator::kMegno)) std::printf("megno       % .6e  (<Y>)\n", r.megno);
  if (r.computed.Has(Indicator::kRqa)) {
    std::printf("rqa         rr %.4f det %.4f lam %.4f l_mean %.3f l_max %d entr %.4f tt %.3f\n",
                r.rqa.rr, r.rqa.det, r.rqa.lam, r.rqa.l_mean, r.rqa.l_max, r.rqa.entr, r.rqa.tt);
    std::printf("            n = %d samples every %g, eps = %.6g\n", r.rqa.samples,
                r.rqa_sample_interval, r.rqa.epsilon);
  }
}

// Γ(t) on the Poisson sphere with the Staude axes of the body at the orbit's
// energy (the directions Γ of the permanent rotations, SPEC §2.2).
void PlotPoissonSphere(const std::string& path, const Body& body, const State& x0,
                       const std::vector<Vec3>& gamma) {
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
  auto context = CreateOffscreenContext();
  const Font font;
  WritePngAtomically(path, RenderPoissonSphere(*context, font, data),
                     ProvenanceText("atlas " ATLAS_VERSION, "none (atlas orbit)"));
#else
  (void)path, (void)body, (void)x0, (void)gamma;
#endif
}

int RunOrbit(const OrbitArguments& args) {
  if (!args.plot.empty() && !ATLAS_WITH_RENDER) {
    throw UsageError("--plot: this atlas was built without rendering (ATLAS_RENDER=OFF)");
  }
  Body body{ParseVec3(args.inertia, "--inertia"), ParseVec3(args.mu, "--mu")};
  std::string error;
  if (!body.IsValid(&error)) throw UsageError(error);
  const Vec3 omega = ParseVec3(args.omega, "--omega");
  Vec3 gamma = ParseVec3(args.gamma, "--gamma");
  if (!(gamma.norm() > 0)) throw UsageError("--gamma: the field direction must not be zero");
  gamma.normalize();  // Γ is the unit direction of the field
  if (!std::isfinite(args.time) || args.time < 0) {
    throw UsageError("--time: must be finite and non-negative");
  }
  auto integrator = MakeIntegrator(args.integrator, &error);
  if (!integrator) throw UsageError("--integrator: " + error);
  IndicatorOptions indicator_options = args.indicator_options;
  if (!ParseIndicatorList(args.indicators, &indicator_options.indicators, &error)) {
    throw UsageError("--indicators: " + error);
  }
  indicator_options.integrator = args.integrator;
  indicator_options.time = args.time;
  const bool with_indicators = args.time > 0;  // T = 0: nothing to measure
  if (with_indicators && !indicator_options.IsValid(&error)) throw UsageError(error);

  Orbit orbit(MakeState(omega, gamma));
  InvariantMonitor monitor(body, orbit.x);
  // For --plot: Γ at every step, thinned to at most kMaxPlotPoints.
  constexpr std::size_t kMaxPlotPoints = 20000;
  std::vector<Vec3> gamma_path;
  long step = 0, stride = 1;
  if (!args.plot.empty()) {
    const long steps = static_cast<long>(std::ceil(args.time / args.integrator.dt));
    stride = std::max(1L, steps / static_cast<long>(kMaxPlotPoints));
    gamma_path.push_back(orbit.x.tail<3>());
  }
  const StepObserver observe = [&](const Orbit& o, double) {
    monitor.Observe(o.x);
    if (!args.plot.empty() && ++step % stride == 0) gamma_path.push_back(o.x.tail<3>());
  };
  IndicatorReport indicators;
  if (with_indicators) {
    // One pass: the engine integrates, the observer watches the invariants.
    IndicatorEngine engine(indicator_options);
    indicators = engine.Run(body, orbit.x, &observe);
    if (!indicators.ok()) throw std::runtime_error("the orbit failed: " + indicators.failure);
    orbit.x = indicators.final_state;
  } else {
    integrator->Advance(body, orbit, args.time, &observe);
  }
  if (!orbit.x.allFinite()) throw std::runtime_error("the orbit blew up (non-finite state)");

  if (!args.plot.empty()) PlotPoissonSphere(args.plot, body, MakeState(omega, gamma), gamma_path);

  const std::string_view regime = Regime(body);
  if (args.json) {
    nlohmann::json out;
    out["regime"] = regime;
    out["integrator"] = integrator->name();
    out["time"] = args.time;
    for (const auto& track : monitor.tracks()) {
      out["invariants"][std::string(InvariantName(track.invariant))] = {
          {"initial", track.initial}, {"final", track.final},
          {"max_abs_drift", track.max_abs_drift}};
    }
    out["final_state"] = {{"omega", ToJson(orbit.x.head<3>())},
                          {"gamma", ToJson(orbit.x.tail<3>())}};
    AddIndicators(indicators, out);
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::printf("regime      %.*s\n", static_cast<int>(regime.size()), regime.data());
  std::printf("integrator  %.*s, T = %g\n", static_cast<int>(integrator->name().size()),
              integrator->name().data(), args.time);
  std::printf("final Ω     % .15e % .15e % .15e\n", orbit.x[0], orbit.x[1], orbit.x[2]);
  std::printf("final Γ     % .15e % .15e % .15e\n\n", orbit.x[3], orbit.x[4], orbit.x[5]);
  std::printf("%-20s %23s %23s %12s\n", "invariant", "initial", "final", "max |drift|");
  for (const auto& track : monitor.tracks()) {
    const std::string_view name = InvariantName(track.invariant);
    std::printf("%-20.*s % 23.15e % 23.15e %12.3e\n", static_cast<int>(name.size()), name.data(),
                track.initial, track.final, track.max_abs_drift);
  }
  if (with_indicators) PrintIndicators(indicators);
  return 0;
}

}  // namespace

Runner AddOrbitCommand(CLI::App& app) {
  auto args = std::make_shared<OrbitArguments>();
  CLI::App* sub = app.add_subcommand("orbit", "Integrate one orbit: invariants and indicators");
  sub->add_option("--inertia", args->inertia, "Principal moments I1,I2,I3 (> 0)")
      ->capture_default_str();
  sub->add_option("--mu", args->mu, "Gravity moment arm m1,m2,m3")->capture_default_str();
  sub->add_option("--omega", args->omega, "Initial angular velocity w1,w2,w3")
      ->capture_default_str();
  sub->add_option("--gamma", args->gamma, "Initial field direction g1,g2,g3 (normalised)")
      ->capture_default_str();
  sub->add_option("--time", args->time, "Orbit length T (>= 0)")->capture_default_str();
  sub->add_option("--integrator", args->integrator.name, "See atlas --list-integrators")
      ->capture_default_str();
  sub->add_option("--dt", args->integrator.dt, "Step of the fixed-step integrators")
      ->capture_default_str();
  sub->add_option("--rtol", args->integrator.rtol, "Relative tolerance (adaptive)")
      ->capture_default_str();
  sub->add_option("--atol", args->integrator.atol, "Absolute tolerance (adaptive)")
      ->capture_default_str();
  sub->add_flag("--json", args->json, "Print one JSON object");
  sub->add_option("--plot", args->plot,
                  "Draw Γ(t) on the Poisson sphere with the body's Staude axes to FILE.png");
  IndicatorOptions& ind = args->indicator_options;
  sub->add_option("--indicators", args->indicators,
                  "Comma-separated: mle,lyapunov_spectrum,fli,megno,rqa or all")
      ->capture_default_str();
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
  return [args] { return RunOrbit(*args); };
}

}  // namespace atlas::cli
