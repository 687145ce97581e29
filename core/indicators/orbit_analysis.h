// One orbit, analysed: what `atlas orbit` prints, as a library call. One
// pass of the indicator engine (core/indicators.h) integrates the orbit and
// computes the chosen indicators, while an observer follows every invariant
// that holds for the body (core/invariants.h). The result is a summary in
// the manner of Ceres' Solver::Summary: fields, a one-line BriefReport(), the
// table of FullReport(), and ToJson(), the object of `atlas orbit --json`.
//
//   atlas::Body body{{2, 2, 1}, {1, 0, 0}};           // the Kovalevskaya top
//   atlas::OrbitOptions options;                      // all five indicators
//   options.indicators.time = 100;
//   options.indicators.integrator.name = "lie_poisson6";
//   atlas::OrbitAnalysis orbit =
//       atlas::AnalyseOrbit(body, atlas::MakeState({0.3, 0.2, 0.5}, {0.6, 0, 0.8}), options);
//   if (orbit.ok()) std::puts(orbit.BriefReport().c_str());
//   // kovalevskaya, lie_poisson6, T = 100: mle 1.2e-02 fli 4.2 megno 2.01, max drift 3e-13
//
// With options.indicators.record_history set, orbit.indicators.Series() is
// the convergence of the indicators: MLE(t), FLI(t), MEGNO(t) (and GALI(t))
// at every renormalisation and at T, the last entry the reported value.
//
// The numbers depend only on (body, x0, options): `atlas orbit`, `atlas
// section`, the sweep's cells and the Python module all call this engine,
// and for the same options they give the same bits.
#ifndef ATLAS_CORE_ORBIT_ANALYSIS_H_
#define ATLAS_CORE_ORBIT_ANALYSIS_H_

#include <string>
#include <vector>

#include "core/indicators.h"
#include "core/invariants.h"
#include "core/model.h"

namespace atlas {

struct OrbitOptions {
  // Which indicators, the integrator and its steps, the time T and the
  // indicators' settings. T = 0 is allowed here: no indicators, the
  // invariants at x0.
  IndicatorOptions indicators;
  double case_tolerance = kDefaultCaseTolerance;  // recognition of the integrable cases

  bool IsValid(std::string* error) const;
};

struct OrbitAnalysis {
  Body body;
  State initial_state = State::Zero();
  OrbitOptions options;    // as given: with body and initial_state, all the run's inputs
  std::string regime;      // Regime(body): "kovalevskaya", "generic", …
  std::string integrator;  // its name
  double time = 0.0;       // T asked for
  // Every invariant that holds for the body, in the order of AllInvariants().
  std::vector<InvariantMonitor::Track> invariants;
  IndicatorReport indicators;  // computed = None when T = 0
  State final_state = State::Zero();
  std::string failure;  // empty, or why the orbit stopped

  bool ok() const { return failure.empty(); }
  // One line: regime, integrator, T, the indicators computed, the worst drift.
  std::string BriefReport() const;
  // The report of `atlas orbit`: final state, the invariant table, the indicators.
  std::string FullReport() const;
  // The inputs, as the object "inputs" of ToJson: inertia, mu, omega_0,
  // gamma_0, time, the integrator (name, dt, rtol, atol), the indicators and
  // every setting of theirs, case_tolerance — enough to run the orbit again.
  std::string InputsJson() const;
  // The object of `atlas orbit --json` (indented by 2): "inputs" and the results.
  std::string ToJson() const;
};

// The indicator fields of `atlas orbit --json` as one JSON object (indicators,
// mle, lyapunov_spectrum, fli, megno, megno_y, gali, rqa: the list of
// docs/indicators.md); those not computed are null.
// ToJson embeds exactly these, so that every caller reports the same fields.
std::string IndicatorReportJson(const IndicatorReport& report);

// Integrates x0 for options.indicators.time. Invalid options throw
// std::invalid_argument (with IsValid's reason); a failing orbit (blow-up)
// is reported in `failure`. The optional observer sees every accepted step
// of the same pass (e.g. a SectionRecorder, or a trajectory sampler).
OrbitAnalysis AnalyseOrbit(const Body& body, const State& x0, const OrbitOptions& options,
                           const StepObserver* observer = nullptr);

// Γ as given when it is a unit vector to round-off (|‖Γ‖ − 1| ≤ 1e-14, a
// few dozen ulp: the sampler's Γ is within a few), otherwise normalised, so
// that a state printed with 17 digits by the sweep or by `atlas section` is
// used bit for bit (normalising it again would move its last bits). Γ = 0
// stays 0 (invalid).
Vec3 UnitFieldDirection(const Vec3& gamma);

}  // namespace atlas

#endif  // ATLAS_CORE_ORBIT_ANALYSIS_H_
