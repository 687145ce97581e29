#include "core/control_benchmark.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <utility>

#include "core/report_format.h"

namespace atlas {
namespace {

// A method "arrives" when it ends this close to the target rotation.
constexpr double kArrival = 1e-3;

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

ControlCaseResult RunCase(double delta_deg, const ControlBenchmarkOptions& options) {
  ControlCaseResult c;
  c.delta_deg = delta_deg;
  c.manoeuvre.delta_deg = delta_deg;
  c.manoeuvre.steps = options.evaluation_steps;
  std::string error;
  if (!c.manoeuvre.IsValid(&error)) throw std::invalid_argument(error);
  OptimalControlOptions optimal;
  optimal.intervals = options.intervals;
  optimal.substeps = options.evaluation_steps / options.intervals;
  if (!SolveMinimumEffort(c.manoeuvre, optimal, &c.optimal, &error)) {
    throw std::invalid_argument(error);
  }
  const GcctController gcct(c.manoeuvre);
  const PiecewiseLinearController optimal_law(c.manoeuvre.duration, c.optimal.torque_nodes);
  const BaselineController baseline(c.manoeuvre);
  const std::pair<const char*, const Controller*> laws[] = {
      {"gcct", &gcct}, {"optimal", &optimal_law}, {"baseline", &baseline}};
  for (const auto& [name, law] : laws) {
    ControlMethodResult m;
    m.name = name;
    m.run = SimulateControlled(c.manoeuvre, law);
    m.metrics = MeasureControl(c.manoeuvre, m.run);
    c.methods.push_back(std::move(m));
  }
  const ControlManoeuvre& m = c.manoeuvre;
  c.kinetic_energy_change = KineticEnergy(m.body, FamilyOmega(m.body, m.theta1())) -
                            KineticEnergy(m.body, FamilyOmega(m.body, m.theta0()));
  return c;
}

}  // namespace

bool ControlBenchmarkOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  const ControlManoeuvre manoeuvre;
  if (deltas_deg.empty()) return fail("--delta: no rotation δ given");
  for (double delta : deltas_deg) {
    if (!std::isfinite(delta)) return fail("--delta: must be finite");
    if (!(std::abs(manoeuvre.theta0_deg + delta) < 90)) {
      return fail("--delta: θ0 + δ must lie strictly between −90° and 90° (θ0 = 20°)");
    }
  }
  if (evaluation_steps < 1) return fail("evaluation_steps: must be at least 1");
  if (intervals < 1 || evaluation_steps % intervals != 0) {
    return fail("--intervals: must divide " + std::to_string(evaluation_steps) +
                " (the RK4 steps of the evaluation), e.g. 40, 50, 80, 100");
  }
  return true;
}

const ControlMethodResult& ControlCaseResult::Method(const std::string& name) const {
  for (const ControlMethodResult& m : methods) {
    if (m.name == name) return m;
  }
  throw std::out_of_range("no control method '" + name + "'");
}

ControlBenchmark RunControlBenchmark(const ControlBenchmarkOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  ControlBenchmark benchmark;
  benchmark.options = options;
  for (double delta : options.deltas_deg) benchmark.cases.push_back(RunCase(delta, options));
  return benchmark;
}

std::string ControlBenchmark::BriefReport() const {
  std::string out;
  for (const ControlCaseResult& c : cases) {
    const double optimal = c.Method("optimal").metrics.effort;
    bool arrive = true;
    for (const ControlMethodResult& m : c.methods) arrive &= m.metrics.terminal_error < kArrival;
    AppendFormat(&out, "%sδ = %g°: effort gcct/optimal %.3g, baseline/optimal %.3g; %s",
                 out.empty() ? "" : "\n", c.delta_deg, c.Method("gcct").metrics.effort / optimal,
                 c.Method("baseline").metrics.effort / optimal,
                 arrive ? "all arrive" : "NOT all arrive");
  }
  return out;
}

std::string ControlBenchmark::FullReport() const {
  const ControlManoeuvre manoeuvre;
  std::string out;
  AppendFormat(&out,
               "GCCT benchmark: I = (2, 2, 1), μ = (1, 0, 0), θ0 = 20°, T = 20,\n"
               "RK4 dt = %.3g; optimal: multiple shooting, %d intervals, Ceres\n",
               manoeuvre.duration / options.evaluation_steps, options.intervals);
  for (const ControlCaseResult& c : cases) {
    AppendFormat(&out, "\nδ = %g°   (T_kin(target) − T_kin(start) = %.4g)\n", c.delta_deg,
                 c.kinetic_energy_change);
    AppendFormat(&out, "%-9s %14s %12s %12s %12s %12s %12s %10s\n", "method", "terminal_err",
                 "effort", "effort/opt", "peak_u", "smoothness", "ke_dev", "balance");
    const double optimal_effort = c.Method("optimal").metrics.effort;
    for (const ControlMethodResult& m : c.methods) {
      const ControlMetrics& x = m.metrics;
      AppendFormat(&out, "%-9s %14.3e %12.4e %12.3f %12.4e %12.4e %12.4e %10.3e\n", m.name.c_str(),
                   x.terminal_error, x.effort, x.effort / optimal_effort, x.peak_u, x.smoothness,
                   x.kinetic_energy_deviation, x.max_balance_residual);
    }
    AppendFormat(&out, "optimal: %s, ‖∇L‖∞ = %.2e (‖∇effort‖∞ = %.2e), ‖c‖∞ = %.2e\n",
                 c.optimal.converged ? "converged" : "NOT converged", c.optimal.kkt_stationarity,
                 c.optimal.effort_gradient, c.optimal.constraint_violation);
  }
  return out;
}

std::string ControlBenchmark::ToJson() const {
  const ControlManoeuvre manoeuvre;
  nlohmann::json out;
  out["manoeuvre"] = {{"inertia", {2, 2, 1}},
                      {"mu", {1, 0, 0}},
                      {"theta0_deg", manoeuvre.theta0_deg},
                      {"duration", manoeuvre.duration},
                      {"rk4_steps", options.evaluation_steps},
                      {"optimal_mesh_intervals", options.intervals}};
  out["cases"] = nlohmann::json::array();
  for (const ControlCaseResult& c : cases) {
    nlohmann::json entry;
    entry["delta_deg"] = c.delta_deg;
    entry["kinetic_energy_change"] = c.kinetic_energy_change;
    for (const ControlMethodResult& m : c.methods)
      entry["methods"][m.name] = MetricsJson(m.metrics);
    nlohmann::json& opt = entry["methods"]["optimal"];
    opt["converged"] = c.optimal.converged;
    opt["kkt_stationarity"] = c.optimal.kkt_stationarity;
    opt["effort_gradient"] = c.optimal.effort_gradient;
    opt["constraint_violation"] = c.optimal.constraint_violation;
    opt["transcribed_effort"] = c.optimal.effort;
    opt["solver"] = c.optimal.solver_report;
    out["cases"].push_back(entry);
  }
  return out.dump(2);
}

}  // namespace atlas
