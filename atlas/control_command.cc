// atlas control: the GCCT benchmark of SPEC §6 — GCCT, the minimum-effort
// control (Ceres) and a linear baseline moving the Staude rotation of the
// (2,2,1) top from θ0 = 20° to θ0 + δ in T = 20, with the same metrics.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "atlas/command.h"
#include "core/control.h"
#include "core/optimal_control.h"
#if ATLAS_WITH_RENDER
#include "figures/control_chart.h"
#endif

namespace atlas::cli {
namespace {

constexpr int kEvaluationSteps = 800;  // RK4 dt = T/800 = 0.025 for every method

struct ControlArguments {
  std::optional<double> delta_deg;  // unset: all of SPEC §6's 10°, 30°, 60°
  int intervals = 80;               // mesh of the optimal control
  bool json = false;
  std::string plot;
};

struct MethodResult {
  std::string name;
  ControlRun run;
  ControlMetrics metrics;
};

struct CaseResult {
  double delta_deg = 0;
  ControlManoeuvre manoeuvre;
  std::vector<MethodResult> methods;  // gcct, optimal, baseline
  OptimalControlResult optimal;
};

CaseResult RunCase(double delta_deg, int intervals) {
  CaseResult c;
  c.delta_deg = delta_deg;
  c.manoeuvre.delta_deg = delta_deg;
  c.manoeuvre.steps = kEvaluationSteps;
  if (!(std::abs(c.manoeuvre.theta0_deg + delta_deg) < 90)) {
    throw UsageError("--delta: θ0 + δ must lie strictly between −90° and 90° (θ0 = 20°)");
  }
  std::string error;
  if (!c.manoeuvre.IsValid(&error)) throw UsageError(error);
  OptimalControlOptions options;
  options.intervals = intervals;
  options.substeps = kEvaluationSteps / intervals;
  if (!SolveMinimumEffort(c.manoeuvre, options, &c.optimal, &error)) throw UsageError(error);

  const GcctController gcct(c.manoeuvre);
  const PiecewiseLinearController optimal(c.manoeuvre.duration, c.optimal.torque_nodes);
  const BaselineController baseline(c.manoeuvre);
  const std::pair<const char*, const Controller*> laws[] = {
      {"gcct", &gcct}, {"optimal", &optimal}, {"baseline", &baseline}};
  for (const auto& [name, law] : laws) {
    MethodResult m;
    m.name = name;
    m.run = SimulateControlled(c.manoeuvre, law);
    m.metrics = MeasureControl(c.manoeuvre, m.run);
    c.methods.push_back(std::move(m));
  }
  return c;
}

double RequiredKineticEnergyChange(const ControlManoeuvre& m) {
  return KineticEnergy(m.body, FamilyOmega(m.body, m.theta1())) -
         KineticEnergy(m.body, FamilyOmega(m.body, m.theta0()));
}

nlohmann::json MetricsJson(const ControlMetrics& m) {
  return {{"terminal_error", m.terminal_error},
          {"effort", m.effort},
          {"effort_pre", m.effort_pre},
          {"effort_mix", m.effort_mix},
          {"peak_u", m.peak_u},
          {"smoothness", m.smoothness},
          {"kinetic_energy_deviation", m.kinetic_energy_deviation},
          {"max_balance_residual", m.max_balance_residual}};
}

void PrintJson(const std::vector<CaseResult>& cases, int intervals) {
  nlohmann::json out;
  out["manoeuvre"] = {{"inertia", {2, 2, 1}},      {"mu", {1, 0, 0}},
                      {"theta0_deg", 20.0},        {"duration", 20.0},
                      {"rk4_steps", kEvaluationSteps}, {"optimal_mesh_intervals", intervals}};
  out["cases"] = nlohmann::json::array();
  for (const CaseResult& c : cases) {
    nlohmann::json entry;
    entry["delta_deg"] = c.delta_deg;
    entry["kinetic_energy_change"] = RequiredKineticEnergyChange(c.manoeuvre);
    for (const MethodResult& m : c.methods) entry["methods"][m.name] = MetricsJson(m.metrics);
    nlohmann::json& opt = entry["methods"]["optimal"];
    opt["converged"] = c.optimal.converged;
    opt["kkt_stationarity"] = c.optimal.kkt_stationarity;
    opt["effort_gradient"] = c.optimal.effort_gradient;
    opt["constraint_violation"] = c.optimal.constraint_violation;
    opt["transcribed_effort"] = c.optimal.effort;
    opt["solver"] = c.optimal.solver_report;
    out["cases"].push_back(entry);
  }
  std::cout << out.dump(2) << "\n";
}

void PrintTable(const std::vector<CaseResult>& cases, int intervals) {
  std::printf("GCCT benchmark (SPEC §6): I = (2, 2, 1), μ = (1, 0, 0), θ0 = 20°, T = 20,\n"
              "RK4 dt = %.3g; optimal: multiple shooting, %d intervals, Ceres\n",
              20.0 / kEvaluationSteps, intervals);
  for (const CaseResult& c : cases) {
    std::printf("\nδ = %g°   (T_kin(target) − T_kin(start) = %.4g)\n", c.delta_deg,
                RequiredKineticEnergyChange(c.manoeuvre));
    std::printf("%-9s %14s %12s %12s %12s %12s %12s %10s\n", "method", "terminal_err", "effort",
                "effort/opt", "peak_u", "smoothness", "ke_dev", "balance");
    const double optimal_effort = c.methods[1].metrics.effort;
    for (const MethodResult& m : c.methods) {
      const ControlMetrics& x = m.metrics;
      std::printf("%-9s %14.3e %12.4e %12.3f %12.4e %12.4e %12.4e %10.3e\n", m.name.c_str(),
                  x.terminal_error, x.effort, x.effort / optimal_effort, x.peak_u, x.smoothness,
                  x.kinetic_energy_deviation, x.max_balance_residual);
    }
    std::printf("optimal: %s, ‖∇L‖∞ = %.2e (‖∇effort‖∞ = %.2e), ‖c‖∞ = %.2e\n",
                c.optimal.converged ? "converged" : "NOT converged", c.optimal.kkt_stationarity,
                c.optimal.effort_gradient, c.optimal.constraint_violation);
  }
}

int RunControl(const ControlArguments& args) {
  if (!args.plot.empty() && !ATLAS_WITH_RENDER) {
    throw UsageError("--plot: this atlas was built without rendering (ATLAS_RENDER=OFF)");
  }
  std::vector<double> deltas = {10.0, 30.0, 60.0};
  if (args.delta_deg.has_value()) deltas = {RequireFinite(*args.delta_deg, "--delta")};
  if (args.intervals < 1 || kEvaluationSteps % args.intervals != 0) {
    throw UsageError("--intervals: must divide " + std::to_string(kEvaluationSteps) +
                     " (the RK4 steps of the evaluation), e.g. 40, 50, 80, 100");
  }
  std::vector<CaseResult> cases;
  for (double delta : deltas) cases.push_back(RunCase(delta, args.intervals));
  if (!args.plot.empty()) {
#if ATLAS_WITH_RENDER
    std::vector<ControlChartCase> chart;
    for (const CaseResult& c : cases) {
      ControlChartCase& column = chart.emplace_back();
      column.manoeuvre = c.manoeuvre;
      for (const MethodResult& m : c.methods) column.methods.push_back({m.name, m.run});
    }
    WriteControlChart(args.plot, chart,
                      {{"Software", "atlas " ATLAS_VERSION}, {"Title", "GCCT benchmark"}});
#endif
  }
  if (args.json) {
    PrintJson(cases, args.intervals);
  } else {
    PrintTable(cases, args.intervals);
  }
  return 0;
}

}  // namespace

Runner AddControlCommand(CLI::App& app) {
  auto args = std::make_shared<ControlArguments>();
  CLI::App* sub = app.add_subcommand("control", "The GCCT control benchmark (SPEC §6)");
  sub->add_option("--delta", args->delta_deg,
                  "Rotation δ of the precession axis, degrees (default: 10, 30 and 60)");
  sub->add_option("--intervals", args->intervals,
                  "Mesh intervals of the optimal control (divides 800)")
      ->capture_default_str();
  sub->add_flag("--json", args->json, "Print one JSON object");
  sub->add_option("--plot", args->plot,
                  "Also draw u, kinetic energy and balance residual against t to FILE.png");
  return [args] { return RunControl(*args); };
}

}  // namespace atlas::cli
