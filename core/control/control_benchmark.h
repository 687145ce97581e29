// The GCCT benchmark as a library call: for each rotation δ of the
// precession axis, the manoeuvre along the Staude family of the (2,2,1) top
// (I = (2, 2, 1), μ = (1, 0, 0), θ0 = 20°, T = 20; core/control.h) flown by
// three methods — `gcct` (the paper's law), `optimal` (the minimum-effort
// control by multiple shooting in Ceres, core/optimal_control.h) and
// `baseline` (a linear tracking feedback) — each simulated on the same RK4
// grid and scored with the same metrics. This is what `atlas control`
// prints; the result is a summary in the manner of Ceres' Solver::Summary.
//
//   atlas::ControlBenchmarkOptions options;   // δ = 10°, 30°, 60°, 80 intervals
//   options.deltas_deg = {30};
//   atlas::ControlBenchmark benchmark = atlas::RunControlBenchmark(options);
//   std::puts(benchmark.BriefReport().c_str());
//   // δ = 30°: effort gcct/optimal 24.1, baseline/optimal 13.2; all arrive
//   const atlas::ControlMetrics& m = benchmark.cases[0].Method("gcct").metrics;
//
// The runs (t, x, u on the evaluation grid) are kept for the figures layer's
// control chart (figures/control_chart.h).
#ifndef ATLAS_CORE_CONTROL_BENCHMARK_H_
#define ATLAS_CORE_CONTROL_BENCHMARK_H_

#include <string>
#include <vector>

#include "core/control.h"
#include "core/optimal_control.h"

namespace atlas {

struct ControlBenchmarkOptions {
  std::vector<double> deltas_deg = {10.0, 30.0, 60.0};  // one case each, degrees
  int intervals = 80;          // mesh of the optimal control; divides evaluation_steps
  int evaluation_steps = 800;  // RK4 steps of every method's simulation, dt = T/steps

  // False, with a one-line reason naming the option, unless every θ0 + δ lies
  // strictly inside (−90°, 90°) and intervals divides evaluation_steps.
  bool IsValid(std::string* error) const;
};

struct ControlMethodResult {
  std::string name;  // "gcct", "optimal", "baseline"
  ControlRun run;    // on the evaluation grid
  ControlMetrics metrics;
};

struct ControlCaseResult {
  double delta_deg = 0;
  ControlManoeuvre manoeuvre;
  std::vector<ControlMethodResult> methods;  // gcct, optimal, baseline
  OptimalControlResult optimal;              // the transcription's solve
  // T_kin(target) − T_kin(start): every arriving method's kinetic energy moves
  // at least this much.
  double kinetic_energy_change = 0;

  // The method of that name; throws std::out_of_range for another name.
  const ControlMethodResult& Method(const std::string& name) const;
};

struct ControlBenchmark {
  ControlBenchmarkOptions options;
  std::vector<ControlCaseResult> cases;

  // One line per case: the effort of gcct and baseline over optimal's, and
  // whether all arrive (terminal error below 1e-3).
  std::string BriefReport() const;
  // The table of `atlas control`: every metric of every method, per case.
  std::string FullReport() const;
  // The object of `atlas control --json` (indented by 2).
  std::string ToJson() const;
};

// Throws std::invalid_argument with IsValid's reason (or the manoeuvre's, or
// the optimal control's) for invalid options.
ControlBenchmark RunControlBenchmark(const ControlBenchmarkOptions& options);

}  // namespace atlas

#endif  // ATLAS_CORE_CONTROL_BENCHMARK_H_
