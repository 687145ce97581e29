#include "sweep/section.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/report_format.h"
#include "sweep/cell.h"

namespace atlas {
namespace {

nlohmann::json Vec3Json(const Vec3& v) { return {v[0], v[1], v[2]}; }
nlohmann::json StateJson(const State& x) {
  return {{"omega", Vec3Json(x.head<3>())}, {"gamma", Vec3Json(x.tail<3>())}};
}
nlohmann::json NumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

// The sampler's view of the options: DrawSample reads the seed and the energy.
SweepConfig SamplerConfig(const SectionOptions& options) {
  SweepConfig config;
  config.seed = options.seed;
  config.energy = options.energy;
  return config;
}

}  // namespace

OrbitOptions SectionOptions::DefaultOrbitOptions() {
  OrbitOptions options;
  options.indicators.indicators = IndicatorSet::None().Add(Indicator::kMle).Add(Indicator::kFli);
  options.indicators.time = 500;
  return options;
}

bool SectionOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  std::string inner;
  if (!body.IsValid(&inner)) return fail("section: " + inner);
  if (!std::isfinite(energy)) return fail("section: energy must be finite");
  // Some draw lands on H = h only if h + ⟨μ, Γ⟩ > 0 somewhere on the sphere.
  if (!(energy > -body.mu.norm())) {
    return fail("section: energy must exceed -|mu| (the lowest potential), or no state has H = h");
  }
  if (samples < 1) return fail("section: samples must be at least 1");
  if (cell_i < 0 || cell_j < 0) return fail("section: the cell indices must be non-negative");
  if (!(orbit.indicators.time > 0)) return fail("section: time must be positive");
  if (!orbit.IsValid(&inner)) return fail(inner);
  if (!plane.IsValid(&inner)) return fail(inner);
  return true;
}

SectionResult ComputeSection(const SectionOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  SectionResult result;
  result.options = options;
  const SweepConfig sampler = SamplerConfig(options);
  SectionRecorder recorder(options.body, options.plane);
  const StepObserver observer = recorder.Observer();
  for (int sample = 0; sample < options.samples; ++sample) {
    SectionOrbit orbit;
    orbit.sample = sample;
    const std::optional<State> x0 =
        DrawSample(sampler, options.body, options.cell_i, options.cell_j, sample);
    if (x0) {
      orbit.on_surface = true;
      recorder.Start(*x0);
      orbit.orbit = AnalyseOrbit(options.body, *x0, options.orbit, &observer);
      orbit.crossings = recorder.crossings();
      orbit.failed_crossings = recorder.failed();
    }
    result.orbits.push_back(std::move(orbit));
  }
  return result;
}

SectionOptions SectionOptionsForCell(const SweepConfig& config, int panel, int i, int j) {
  SectionOptions options;
  options.body = CellBody(config, panel, i, j);
  options.energy = config.energy;
  options.samples = config.samples;
  options.seed = config.seed;
  options.cell_i = i;
  options.cell_j = j;
  options.orbit.indicators = EnsembleIndicatorOptions(config);
  return options;
}

int SectionResult::CrossingCount() const {
  int count = 0;
  for (const SectionOrbit& orbit : orbits) count += static_cast<int>(orbit.crossings.size());
  return count;
}

std::string SectionResult::BriefReport() const {
  const Body& body = options.body;
  std::string out;
  int analysed = 0;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const SectionOrbit& orbit : orbits) {
    if (!orbit.on_surface || !orbit.orbit.ok()) continue;
    ++analysed;
    const double mle = orbit.orbit.indicators.mle;
    if (std::isfinite(mle)) {
      lo = std::min(lo, mle);
      hi = std::max(hi, mle);
    }
  }
  AppendFormat(
      &out, "section %s = %g (%s) of I = (%g, %g, %g), mu = (%g, %g, %g) [%s], H = %g: ", "<n,x>",
      options.plane.offset, std::string(DirectionName(options.plane.direction)).c_str(),
      body.inertia[0], body.inertia[1], body.inertia[2], body.mu[0], body.mu[1], body.mu[2],
      std::string(Regime(body)).c_str(), options.energy);
  AppendFormat(&out, "%d of %d orbits, %d crossings over T = %g", analysed,
               static_cast<int>(orbits.size()), CrossingCount(), options.orbit.indicators.time);
  if (lo <= hi) AppendFormat(&out, ", mle in [%.3g, %.3g]", lo, hi);
  return out;
}

std::string SectionResult::FullReport() const {
  std::string out = BriefReport() + "\n";
  const State& n = options.plane.normal;
  AppendFormat(&out, "plane normal (%g, %g, %g, %g, %g, %g) over (omega, gamma), offset %g\n\n",
               n[0], n[1], n[2], n[3], n[4], n[5], options.plane.offset);
  AppendFormat(&out, "%-6s %-58s %12s %12s %9s\n", "sample", "initial (omega, gamma)", "mle", "fli",
               "crossings");
  for (const SectionOrbit& orbit : orbits) {
    if (!orbit.on_surface) {
      AppendFormat(&out, "%-6d no draw landed on the energy surface\n", orbit.sample);
      continue;
    }
    const State& x = orbit.orbit.initial_state;
    AppendFormat(&out, "%-6d (% .5f,% .5f,% .5f) (% .5f,% .5f,% .5f) % 12.5e % 12.5e %9zu%s\n",
                 orbit.sample, x[0], x[1], x[2], x[3], x[4], x[5], orbit.orbit.indicators.mle,
                 orbit.orbit.indicators.fli, orbit.crossings.size(),
                 orbit.orbit.ok() ? "" : (" FAILED: " + orbit.orbit.failure).c_str());
  }
  return out;
}

std::string SectionResult::ToJson() const {
  nlohmann::json out;
  out["body"] = {{"inertia", Vec3Json(options.body.inertia)},
                 {"mu", Vec3Json(options.body.mu)},
                 {"regime", std::string(Regime(options.body))}};
  out["energy"] = options.energy;
  out["seed"] = options.seed;
  out["cell"] = {options.cell_i, options.cell_j};
  out["integrator"] = options.orbit.indicators.integrator.name;
  out["time"] = options.orbit.indicators.time;
  out["indicators"] = IndicatorListString(options.orbit.indicators.indicators);
  const State& n = options.plane.normal;
  out["plane"] = {{"normal", {n[0], n[1], n[2], n[3], n[4], n[5]}},
                  {"offset", options.plane.offset},
                  {"direction", std::string(DirectionName(options.plane.direction))}};
  out["crossings"] = CrossingCount();
  out["orbits"] = nlohmann::json::array();
  for (const SectionOrbit& orbit : orbits) {
    nlohmann::json entry;
    entry["sample"] = orbit.sample;
    entry["on_surface"] = orbit.on_surface;
    if (orbit.on_surface) {
      const OrbitAnalysis& a = orbit.orbit;
      entry["initial_state"] = StateJson(a.initial_state);
      entry["final_state"] = StateJson(a.final_state);
      entry["mle"] = NumberOrNull(a.indicators.mle);
      entry["fli"] = NumberOrNull(a.indicators.fli);
      entry["megno"] = NumberOrNull(a.indicators.megno);
      entry["crossings"] = orbit.crossings.size();
      entry["failed_crossings"] = orbit.failed_crossings;
      if (!a.ok()) entry["failure"] = a.failure;
    }
    out["orbits"].push_back(entry);
  }
  return out.dump(2);
}

std::string SectionResult::ToCsv() const {
  std::string out =
      "sample,crossing,t,omega_1,omega_2,omega_3,gamma_1,gamma_2,gamma_3,mle,fli,megno\n";
  for (const SectionOrbit& orbit : orbits) {
    const IndicatorReport& r = orbit.orbit.indicators;
    for (std::size_t k = 0; k < orbit.crossings.size(); ++k) {
      const SectionCrossing& c = orbit.crossings[k];
      AppendFormat(&out, "%d,%zu,%.17g", orbit.sample, k, c.t);
      for (int i = 0; i < 6; ++i) AppendFormat(&out, ",%.17g", c.x[i]);
      AppendFormat(&out, ",%.17g,%.17g,%.17g\n", r.mle, r.fli, r.megno);
    }
  }
  return out;
}

}  // namespace atlas
