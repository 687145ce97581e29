#include "core/orbit_analysis.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/report_format.h"

namespace atlas {
namespace {

nlohmann::json Vec3Json(const Vec3& v) { return {v[0], v[1], v[2]}; }

// A number, or null where the indicator was not asked for.
nlohmann::json NumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json StateJson(const State& x) {
  return {{"omega", Vec3Json(x.head<3>())}, {"gamma", Vec3Json(x.tail<3>())}};
}

nlohmann::json InputsObject(const OrbitAnalysis& a) {
  const IndicatorOptions& o = a.options.indicators;
  const bool fixed = o.rqa.threshold == RqaOptions::Threshold::kFixed;
  return {
      {"inertia", Vec3Json(a.body.inertia)},
      {"mu", Vec3Json(a.body.mu)},
      {"omega_0", Vec3Json(a.initial_state.head<3>())},
      {"gamma_0", Vec3Json(a.initial_state.tail<3>())},
      {"time", o.time},
      {"integrator",
       {{"name", o.integrator.name},
        {"dt", o.integrator.dt},
        {"rtol", o.integrator.rtol},
        {"atol", o.integrator.atol}}},
      {"indicators", IndicatorListString(o.indicators)},
      {"renormalization_interval", o.renormalization_interval},
      {"transient", o.transient},
      {"rqa",
       {{"threshold", fixed ? "fixed" : "recurrence_rate"},
        {"epsilon", fixed ? nlohmann::json(o.rqa.epsilon) : nlohmann::json(nullptr)},
        {"recurrence_rate",
         fixed ? nlohmann::json(nullptr) : nlohmann::json(o.rqa.recurrence_rate)},
        {"theiler_window", o.rqa.theiler_window},
        {"min_diagonal", o.rqa.min_diagonal},
        {"min_vertical", o.rqa.min_vertical},
        {"min_white", o.rqa.min_white},
        {"sample_interval", o.rqa.sample_interval},
        {"max_samples", o.rqa.max_samples}}},
      {"gali", {{"k", o.gali.k}, {"threshold", o.gali.threshold}}},
      {"case_tolerance", a.options.case_tolerance},
  };
}

nlohmann::json IndicatorFields(const IndicatorReport& r) {
  nlohmann::json out;
  out["indicators"] = IndicatorListString(r.computed);
  out["mle"] = NumberOrNull(r.mle);
  out["lyapunov_spectrum"] = nullptr;
  if (r.computed.Has(Indicator::kSpectrum)) {
    out["lyapunov_spectrum"] = nlohmann::json::array();
    for (double l : r.lyapunov_spectrum) out["lyapunov_spectrum"].push_back(NumberOrNull(l));
  }
  out["fli"] = NumberOrNull(r.fli);
  // Opt-in and newer than the contract above: present only when asked for.
  if (r.computed.Has(Indicator::kOfli)) out["ofli"] = NumberOrNull(r.ofli);
  out["megno"] = NumberOrNull(r.megno);
  out["megno_y"] = NumberOrNull(r.megno_y);
  out["gali"] = nullptr;
  if (r.computed.Has(Indicator::kGali)) {
    out["gali"] = {{"k", r.gali.k},
                   {"value", r.gali.gali},
                   {"aligned", r.gali.aligned},
                   {"alignment_time", r.gali.alignment_time},
                   {"threshold", r.gali.threshold}};
  }
  out["rqa"] = nullptr;
  if (r.computed.Has(Indicator::kRqa)) {
    out["rqa"] = {{"rr", r.rqa.rr},
                  {"det", r.rqa.det},
                  {"lam", r.rqa.lam},
                  {"l_mean", r.rqa.l_mean},
                  {"l_max", r.rqa.l_max},
                  {"entr", r.rqa.entr},
                  {"tt", r.rqa.tt},
                  {"rte", r.rqa.rte},
                  {"epsilon", r.rqa.epsilon},
                  {"samples", r.rqa.samples},
                  {"sample_interval", r.rqa_sample_interval}};
  }
  return out;
}

}  // namespace

bool OrbitOptions::IsValid(std::string* error) const {
  if (!(std::isfinite(indicators.time) && indicators.time >= 0)) {
    if (error != nullptr) *error = "orbit: time must be finite and non-negative";
    return false;
  }
  if (indicators.time == 0) return indicators.integrator.IsValid(error);
  // The step count first: the indicators' schedules are sized by it.
  std::string why;
  const bool integrator_valid = indicators.integrator.IsValid(nullptr);
  if (integrator_valid && !CheckOrbitSteps(indicators.time, indicators.integrator.dt, &why)) {
    if (error != nullptr) *error = "orbit: " + why;
    return false;
  }
  // A step past the end leaves the orbit one step and the indicators (RQA
  // first) too few samples: the step is the problem, not RQA.
  if (integrator_valid && indicators.integrator.dt > indicators.time) {
    if (error != nullptr) {
      char message[160];
      std::snprintf(message, sizeof message,
                    "orbit: dt = %g is longer than the orbit (time %g); take dt below time",
                    indicators.integrator.dt, indicators.time);
      *error = message;
    }
    return false;
  }
  return indicators.IsValid(error);
}

Vec3 UnitFieldDirection(const Vec3& gamma) {
  const double norm = gamma.norm();
  if (!(norm > 0) || std::abs(norm - 1) <= 1e-14) {
    return gamma;
  }
  return gamma / norm;
}

OrbitAnalysis AnalyseOrbit(const Body& body, const State& x0, const OrbitOptions& options,
                           const StepObserver* observer) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  OrbitAnalysis result;
  result.body = body;
  result.initial_state = x0;
  result.options = options;
  result.regime = std::string(Regime(body, options.case_tolerance));
  result.integrator = options.indicators.integrator.name;
  result.time = options.indicators.time;
  result.final_state = x0;

  InvariantMonitor monitor(body, x0, options.case_tolerance);
  const StepObserver observe = [&](const Orbit& o, double h) {
    monitor.Observe(o.x);
    if (observer != nullptr) (*observer)(o, h);
  };
  if (result.time > 0) {
    // One pass: the engine integrates, the observer watches the invariants.
    IndicatorEngine engine(options.indicators);
    result.indicators = engine.Run(body, x0, &observe);
    result.final_state = result.indicators.final_state;
    result.failure = result.indicators.failure;
  }
  if (result.ok() && !result.final_state.allFinite()) {
    result.failure = "the orbit blew up (non-finite state)";
  }
  result.invariants = monitor.tracks();
  return result;
}

std::string OrbitAnalysis::BriefReport() const {
  std::string out;
  AppendFormat(&out, "%s, %s, T = %g", regime.c_str(), integrator.c_str(), time);
  if (!ok()) {
    AppendFormat(&out, ": FAILED (%s)", failure.c_str());
    return out;
  }
  const IndicatorReport& r = indicators;
  const char* separator = ":";
  auto number = [&](Indicator indicator, const char* name, double value) {
    if (!r.computed.Has(indicator)) return;
    AppendFormat(&out, "%s %s %.4g", separator, name, value);
    separator = ",";
  };
  number(Indicator::kMle, "mle", r.mle);
  number(Indicator::kFli, "fli", r.fli);
  number(Indicator::kOfli, "ofli", r.ofli);
  number(Indicator::kMegno, "megno", r.megno);
  if (r.computed.Has(Indicator::kGali)) {
    AppendFormat(&out, "%s gali_%d %.3g", separator, r.gali.k, r.gali.gali);
    separator = ",";
  }
  if (r.computed.Has(Indicator::kRqa)) {
    AppendFormat(&out, "%s rqa det %.4g", separator, r.rqa.det);
    separator = ",";
  }
  double worst = 0;
  for (const auto& track : invariants) {
    worst = std::max(worst, track.max_abs_drift / std::max(1.0, std::abs(track.initial)));
  }
  AppendFormat(&out, "%s max relative drift of %zu invariants %.2g", separator, invariants.size(),
               worst);
  return out;
}

std::string OrbitAnalysis::FullReport() const {
  std::string out;
  AppendFormat(&out, "regime      %s\n", regime.c_str());
  AppendFormat(&out, "integrator  %s, T = %g\n", integrator.c_str(), time);
  const State& x = final_state;
  AppendFormat(&out, "final Ω     % .15e % .15e % .15e\n", x[0], x[1], x[2]);
  AppendFormat(&out, "final Γ     % .15e % .15e % .15e\n\n", x[3], x[4], x[5]);
  AppendFormat(&out, "%-20s %23s %23s %12s\n", "invariant", "initial", "final", "max |drift|");
  for (const auto& track : invariants) {
    AppendFormat(&out, "%-20s % 23.15e % 23.15e %12.3e\n",
                 std::string(InvariantName(track.invariant)).c_str(), track.initial, track.final,
                 track.max_abs_drift);
  }
  if (time <= 0) return out;
  const IndicatorReport& r = indicators;
  AppendFormat(&out, "\nindicators  %s\n", IndicatorListString(r.computed).c_str());
  if (r.computed.Has(Indicator::kMle)) AppendFormat(&out, "mle         % .6e\n", r.mle);
  if (r.computed.Has(Indicator::kSpectrum)) {
    AppendFormat(&out, "spectrum   ");
    for (double l : r.lyapunov_spectrum) AppendFormat(&out, " % .6e", l);
    AppendFormat(&out, "\n");
  }
  if (r.computed.Has(Indicator::kFli)) AppendFormat(&out, "fli         % .6e\n", r.fli);
  if (r.computed.Has(Indicator::kOfli)) AppendFormat(&out, "ofli        % .6e\n", r.ofli);
  if (r.computed.Has(Indicator::kMegno)) AppendFormat(&out, "megno       % .6e  (<Y>)\n", r.megno);
  if (r.computed.Has(Indicator::kGali)) {
    AppendFormat(&out, "gali_%d      % .6e  (%s at t = %g)\n", r.gali.k, r.gali.gali,
                 r.gali.aligned ? "aligned" : "not aligned", r.gali.alignment_time);
  }
  if (r.computed.Has(Indicator::kRqa)) {
    AppendFormat(
        &out,
        "rqa         rr %.4f det %.4f lam %.4f l_mean %.3f l_max %d entr %.4f tt %.3f rte %.4f\n",
        r.rqa.rr, r.rqa.det, r.rqa.lam, r.rqa.l_mean, r.rqa.l_max, r.rqa.entr, r.rqa.tt, r.rqa.rte);
    AppendFormat(&out, "            n = %d samples every %g, eps = %.6g\n", r.rqa.samples,
                 r.rqa_sample_interval, r.rqa.epsilon);
  }
  return out;
}

std::string OrbitAnalysis::InputsJson() const { return InputsObject(*this).dump(2); }

std::string OrbitAnalysis::ToJson() const {
  nlohmann::json out;
  out["inputs"] = InputsObject(*this);
  out["regime"] = regime;
  out["integrator"] = integrator;
  out["time"] = time;
  out["invariants"] = nlohmann::json::object();
  for (const auto& track : invariants) {
    out["invariants"][std::string(InvariantName(track.invariant))] = {
        {"initial", track.initial}, {"final", track.final}, {"max_abs_drift", track.max_abs_drift}};
  }
  out["initial_state"] = StateJson(initial_state);
  out["final_state"] = StateJson(final_state);
  if (!ok()) out["failure"] = failure;
  out.update(IndicatorFields(indicators));
  return out.dump(2);
}

std::string IndicatorReportJson(const IndicatorReport& report) {
  return IndicatorFields(report).dump();
}

}  // namespace atlas
