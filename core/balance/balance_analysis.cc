#include "core/balance_analysis.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/report_format.h"

namespace atlas {
namespace {

nlohmann::json Vec3Json(const Vec3& v) { return {v[0], v[1], v[2]}; }

nlohmann::json SolutionJson(const BalancedSolution& s) {
  nlohmann::json out;
  out["omega"] = Vec3Json(s.omega);
  out["gamma"] = Vec3Json(s.gamma);
  out["residual"] = s.residual;
  out["energy"] = s.energy;
  out["stationary"] = s.stationary;
  out["kind"] = SolutionKindName(s.kind);
  out["drift"] = s.drift;
  out["representative"] = s.representative;
  // Linear stability is a property of a stationary state; an instantaneous
  // balance is not one, so it has none (null, no eigenvalues). "undecided"
  // where the spectrum cannot tell (a collision within its resolution), and
  // "spectrum" says whether it is simple, semisimple or defective.
  out["stability"] = nullptr;
  out["spectrum"] = nullptr;
  out["spectral_separation"] = nullptr;
  out["eigenvalues"] = nlohmann::json::array();
  if (s.spectrum) {
    out["stability"] = SpectralVerdictName(s.spectrum->verdict);
    out["spectrum"] = SpectrumStructureName(s.spectrum->structure);
    out["spectral_separation"] = s.spectrum->separation;
    for (const auto& lambda : s.spectrum->eigenvalues) {
      out["eigenvalues"].push_back({lambda.real(), lambda.imag()});
    }
  }
  return out;
}

bool SameState(const BalancedSolution& a, const BalancedSolution& b, double omega_ref) {
  const double tolerance = 1e-7 * (1.0 + a.omega.norm() / omega_ref);
  return (MakeState(a.omega, a.gamma) - MakeState(b.omega, b.gamma)).cwiseAbs().maxCoeff() <=
         tolerance;
}

BalanceOptions SolveOptions(const Body& body, const BalanceAnalysisOptions& options) {
  BalanceOptions solve;
  solve.num_starts = options.starts;
  solve.seed = options.seed;
  solve.energy = options.energy;
  solve.classify.drift_time = options.drift_time;
  solve.classify.integrator = options.integrator;
  solve.classify.omega_ref = BodyFrequencyScale(body);
  return solve;
}

}  // namespace

bool BalanceAnalysisOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = "balance: " + message;
    return false;
  };
  std::string inner;
  if (energy && !std::isfinite(*energy)) return fail("energy must be finite");
  if (starts < 1) return fail("starts must be at least 1");
  if (starts > kMaxBalanceStarts) {
    return fail("starts = " + std::to_string(starts) + " is more than the " +
                std::to_string(kMaxBalanceStarts) + " of one search");
  }
  if (!(std::isfinite(drift_time) && drift_time >= 0)) {
    return fail("drift_time must be finite and non-negative");
  }
  if (!integrator.IsValid(&inner)) return fail("integrator: " + inner);
  // Each start's drift is one orbit of drift_time; the starts together stay
  // within kMaxCommandSteps: at most 10^5 orbits of at most 10^9 steps.
  static_assert(kMaxBalanceStarts * kMaxOrbitSteps <= kMaxCommandSteps);
  if (!CheckOrbitSteps(drift_time, integrator.dt, &inner)) return fail("drift: " + inner);
  return true;
}

BalanceAnalysis AnalyseBalance(const Body& body, const BalanceAnalysisOptions& options) {
  std::string error;
  if (!body.IsValid(&error)) throw std::invalid_argument(error);
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  const BalanceOptions solve = SolveOptions(body, options);
  if (!solve.IsValid(&error)) throw std::invalid_argument(error);

  BalanceAnalysis result;
  result.body = body;
  result.options = options;
  std::vector<BalancedSolution>& solutions = result.solutions;
  // Stationary states first: the Staude rotations at the energy (all of
  // them), or without an energy the equilibria; then the multi-start's
  // balanced states that are not among them.
  if (options.energy) {
    StaudeOptions staude;
    staude.seed = options.seed;
    result.staude_search = StaudeRotationsAtEnergy(body, *options.energy, staude);
    for (const StaudeRotation& r : result.staude_search->rotations) {
      BalancedSolution s = ClassifyBalanced(body, r.omega, r.gamma, solve.classify);
      s.representative = r.representative;
      solutions.push_back(s);
    }
  } else if (body.mu.norm() > 0) {
    const Vec3 down = body.mu.normalized();
    for (const Vec3& gamma : {down, Vec3(-down)}) {
      solutions.push_back(ClassifyBalanced(body, Vec3::Zero(), gamma, solve.classify));
    }
  } else {
    // The free top at rest: Γ does not act, one representative for every Γ.
    solutions.push_back(ClassifyBalanced(body, Vec3::Zero(), Vec3::UnitZ(), solve.classify));
    solutions.back().representative = true;
  }
  BalanceResult multistart;
  if (!SolveBalance(body, solve, &multistart, &error)) throw std::invalid_argument(error);
  result.starts = multistart.starts;
  result.converged = multistart.converged;
  for (const BalancedSolution& s : multistart.solutions) {
    bool seen = false;
    for (const BalancedSolution& t : solutions) {
      seen |= SameState(s, t, solve.classify.omega_ref) ||
              (s.representative && t.representative && s.kind == SolutionKind::kEquilibrium &&
               t.kind == SolutionKind::kEquilibrium);
    }
    if (!seen) solutions.push_back(s);
  }
  if (options.family) result.family = ContinueStaudeFamily(body, FamilyOptions());
  return result;
}

std::string BalanceAnalysis::BriefReport() const {
  int staude = 0, equilibria = 0, instantaneous = 0, stable = 0;
  for (const BalancedSolution& s : solutions) {
    staude += s.kind == SolutionKind::kStaude;
    equilibria += s.kind == SolutionKind::kEquilibrium;
    instantaneous += s.kind == SolutionKind::kInstantaneous;
    stable += s.spectrum && s.spectrum->verdict == SpectralVerdict::kStable;
  }
  std::string out;
  AppendFormat(&out, "balance of I = (%g, %g, %g), mu = (%g, %g, %g)", body.inertia[0],
               body.inertia[1], body.inertia[2], body.mu[0], body.mu[1], body.mu[2]);
  if (options.energy) AppendFormat(&out, " at H = %g", *options.energy);
  AppendFormat(&out, ": %d staude, %d equilibrium, %d instantaneous; %d stable", staude, equilibria,
               instantaneous, stable);
  if (family) AppendFormat(&out, "; family with %zu changes of stability", family->changes.size());
  return out;
}

std::string BalanceAnalysis::FullReport() const {
  std::string out;
  AppendFormat(&out, "balance K_geo(Omega) + K_ext(Gamma) = 0, |Gamma| = 1%s\n",
               options.energy ? ", H = h" : "");
  if (options.energy) AppendFormat(&out, "energy h = %g\n", *options.energy);
  if (staude_search) {
    const StaudeSearch& search = *staude_search;
    AppendFormat(&out,
                 "staude rotations: %d from the 1-D count along the cone, %d reached by %d "
                 "Ceres starts, %d unmatched, %d stalled starts dropped (%s)\n",
                 search.cone_roots, search.multistart_found, StaudeOptions().num_starts,
                 search.multistart_unmatched, search.multistart_dropped,
                 search.consistent ? "consistent" : "INCONSISTENT");
  }
  AppendFormat(&out, "balanced states: %d of %d starts converged; drift over t <= %g (%s)\n\n",
               converged, starts, options.drift_time, options.integrator.name.c_str());
  AppendFormat(&out, "%-13s %-9s %-10s %10s %10s %12s  %-40s %-40s\n", "kind", "stability",
               "spectrum", "drift", "residual", "energy", "omega", "gamma");
  for (const BalancedSolution& s : solutions) {
    const std::string kind(SolutionKindName(s.kind));
    const std::string stability =
        !s.spectrum ? "-" : std::string(SpectralVerdictName(s.spectrum->verdict));
    const std::string structure =
        !s.spectrum ? "-" : std::string(SpectrumStructureName(s.spectrum->structure));
    AppendFormat(&out,
                 "%-13s %-9s %-10s %10.3e %10.3e %12.6g  (% .6e,% .6e,% .6e) (% .6e,% .6e,% "
                 ".6e)%s\n",
                 kind.c_str(), stability.c_str(), structure.c_str(), s.drift, s.residual, s.energy,
                 s.omega[0], s.omega[1], s.omega[2], s.gamma[0], s.gamma[1], s.gamma[2],
                 s.representative ? " *" : "");
  }
  if (std::any_of(solutions.begin(), solutions.end(),
                  [](const BalancedSolution& s) { return s.representative; })) {
    AppendFormat(&out, "* one representative of a continuum related by the body's symmetry\n");
  }
  if (family) {
    AppendFormat(&out, "\nstaude family: %zu points on %zu branches\n", family->points.size(),
                 family->branches.size());
    for (const StabilityChange& c : family->changes) {
      AppendFormat(&out,
                   "stability change on %s at parameter %.12g: omega = %.12g, energy = %.12g, "
                   "%s above\n",
                   family->branches[c.branch].Describe().c_str(), c.parameter, c.point.omega,
                   c.point.energy, c.stable_above ? "stable" : "unstable");
    }
  }
  return out;
}

std::string BalanceAnalysis::ToJson() const {
  nlohmann::json out;
  out["solutions"] = nlohmann::json::array();
  for (const BalancedSolution& s : solutions) out["solutions"].push_back(SolutionJson(s));
  out["energy"] = options.energy ? nlohmann::json(*options.energy) : nlohmann::json(nullptr);
  out["drift_time"] = options.drift_time;
  out["integrator"] = options.integrator.name;
  out["starts"] = starts;
  out["converged"] = converged;
  if (staude_search) {
    out["staude_search"] = {{"cone_roots", staude_search->cone_roots},
                            {"multistart_found", staude_search->multistart_found},
                            {"multistart_unmatched", staude_search->multistart_unmatched},
                            {"multistart_dropped", staude_search->multistart_dropped},
                            {"consistent", staude_search->consistent}};
  }
  if (family) {
    out["stability_changes"] = nlohmann::json::array();
    for (const StabilityChange& c : family->changes) {
      out["stability_changes"].push_back({{"branch", family->branches[c.branch].Describe()},
                                          {"parameter", c.parameter},
                                          {"omega", c.point.omega},
                                          {"gamma", Vec3Json(c.point.gamma)},
                                          {"energy", c.point.energy},
                                          {"stable_above", c.stable_above}});
    }
  }
  return out.dump(2);
}

}  // namespace atlas
