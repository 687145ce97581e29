// atlas balance: the balanced states of a body, each with what it really is
// (SPEC §2.2, §5), its drift and, if stationary, its stability on the leaf;
// with --energy the Staude rotations at that level, all of them; with
// --family the whole Staude family continued along the cone, as CSV.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "atlas/command.h"
#include "core/balance.h"
#include "core/staude.h"

namespace atlas::cli {
namespace {

struct BalanceArguments {
  std::string inertia, mu;
  std::optional<double> energy;
  std::string family_csv;
  int starts = 32;
  std::uint64_t seed = 1;
  double drift_time = 10.0;
  IntegratorOptions integrator = {.name = "dopri5"};
  bool json = false;
};

nlohmann::json ToJson(const Vec3& v) { return {v[0], v[1], v[2]}; }

nlohmann::json SolutionJson(const BalancedSolution& s) {
  nlohmann::json out;
  out["omega"] = ToJson(s.omega);
  out["gamma"] = ToJson(s.gamma);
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

int RunBalance(const BalanceArguments& args) {
  Body body{ParseVec3(args.inertia, "--inertia"), ParseVec3(args.mu, "--mu")};
  std::string error;
  if (!body.IsValid(&error)) throw UsageError("--inertia/--mu: " + error);
  if (args.energy) RequireFinite(*args.energy, "--energy");
  if (args.starts < 1) throw UsageError("--starts: must be at least 1");
  if (!std::isfinite(args.drift_time) || args.drift_time < 0) {
    throw UsageError("--drift-time: must be finite and non-negative");
  }
  if (!args.integrator.IsValid(&error)) throw UsageError("--integrator: " + error);

  BalanceOptions options;
  options.num_starts = args.starts;
  options.seed = args.seed;
  options.energy = args.energy;
  options.classify.drift_time = args.drift_time;
  options.classify.integrator = args.integrator;
  options.classify.omega_ref = BodyFrequencyScale(body);
  if (!options.IsValid(&error)) throw UsageError(error);

  // Stationary states first: the Staude rotations at the energy (all of
  // them), or without an energy the equilibria; then the multi-start's
  // balanced states that are not among them.
  std::vector<BalancedSolution> solutions;
  std::optional<StaudeSearch> search;
  if (args.energy) {
    StaudeOptions staude;
    staude.seed = args.seed;
    search = StaudeRotationsAtEnergy(body, *args.energy, staude);
    for (const StaudeRotation& r : search->rotations) {
      BalancedSolution s = ClassifyBalanced(body, r.omega, r.gamma, options.classify);
      s.representative = r.representative;
      solutions.push_back(s);
    }
  } else if (body.mu.norm() > 0) {
    const Vec3 down = body.mu.normalized();
    for (const Vec3& gamma : {down, Vec3(-down)}) {
      solutions.push_back(ClassifyBalanced(body, Vec3::Zero(), gamma, options.classify));
    }
  } else {
    // The free top at rest: Γ does not act, one representative for every Γ.
    solutions.push_back(ClassifyBalanced(body, Vec3::Zero(), Vec3::UnitZ(), options.classify));
    solutions.back().representative = true;
  }
  BalanceResult result;
  if (!SolveBalance(body, options, &result, &error)) throw UsageError(error);
  for (const BalancedSolution& s : result.solutions) {
    bool seen = false;
    for (const BalancedSolution& t : solutions) {
      seen |= SameState(s, t, options.classify.omega_ref) ||
              (s.representative && t.representative && s.kind == SolutionKind::kEquilibrium &&
               t.kind == SolutionKind::kEquilibrium);
    }
    if (!seen) solutions.push_back(s);
  }

  std::optional<StaudeFamily> family;
  if (!args.family_csv.empty()) {
    family = ContinueStaudeFamily(body, FamilyOptions());
    if (!WriteStaudeFamilyCsv(*family, args.family_csv, &error)) throw UsageError(error);
  }

  if (args.json) {
    nlohmann::json out;
    out["solutions"] = nlohmann::json::array();
    for (const BalancedSolution& s : solutions) out["solutions"].push_back(SolutionJson(s));
    out["energy"] = args.energy ? nlohmann::json(*args.energy) : nlohmann::json(nullptr);
    out["drift_time"] = args.drift_time;
    out["integrator"] = args.integrator.name;
    out["starts"] = result.starts;
    out["converged"] = result.converged;
    if (search) {
      out["staude_search"] = {{"cone_roots", search->cone_roots},
                              {"multistart_found", search->multistart_found},
                              {"multistart_unmatched", search->multistart_unmatched},
                              {"consistent", search->consistent}};
    }
    if (family) {
      out["family_csv"] = args.family_csv;
      out["stability_changes"] = nlohmann::json::array();
      for (const StabilityChange& c : family->changes) {
        out["stability_changes"].push_back(
            {{"branch", family->branches[c.branch].Describe()}, {"parameter", c.parameter},
             {"omega", c.point.omega}, {"gamma", ToJson(c.point.gamma)},
             {"energy", c.point.energy}, {"stable_above", c.stable_above}});
      }
    }
    std::cout << out.dump(2) << "\n";
    return 0;
  }

  std::printf("balance K_geo(Omega) + K_ext(Gamma) = 0, |Gamma| = 1%s\n",
              args.energy ? ", H = h" : "");
  if (args.energy) std::printf("energy h = %g\n", *args.energy);
  if (search) {
    std::printf("staude rotations: %d from the 1-D count along the cone, %d reached by %d "
                "Ceres starts, %d unmatched (%s)\n",
                search->cone_roots, search->multistart_found, StaudeOptions().num_starts,
                search->multistart_unmatched, search->consistent ? "consistent" : "INCONSISTENT");
  }
  std::printf("balanced states: %d of %d starts converged; drift over t <= %g (%s)\n\n",
              result.converged, result.starts, args.drift_time, args.integrator.name.c_str());
  std::printf("%-13s %-9s %-10s %10s %10s %12s  %-40s %-40s\n", "kind", "stability", "spectrum",
              "drift", "residual", "energy", "omega", "gamma");
  for (const BalancedSolution& s : solutions) {
    const std::string_view kind = SolutionKindName(s.kind);
    const char* stability = !s.spectrum ? "-" : SpectralVerdictName(s.spectrum->verdict).data();
    const char* structure = !s.spectrum ? "-" : SpectrumStructureName(s.spectrum->structure).data();
    std::printf("%-13.*s %-9s %-10s %10.3e %10.3e %12.6g  (% .6e,% .6e,% .6e) (% .6e,% .6e,% .6e)%s\n",
                static_cast<int>(kind.size()), kind.data(), stability, structure, s.drift, s.residual,
                s.energy, s.omega[0], s.omega[1], s.omega[2], s.gamma[0], s.gamma[1], s.gamma[2],
                s.representative ? " *" : "");
  }
  if (std::any_of(solutions.begin(), solutions.end(),
                  [](const BalancedSolution& s) { return s.representative; })) {
    std::printf("* one representative of a continuum related by the body's symmetry\n");
  }
  if (family) {
    std::printf("\nstaude family: %zu points on %zu branches written to %s\n",
                family->points.size(), family->branches.size(), args.family_csv.c_str());
    for (const StabilityChange& c : family->changes) {
      std::printf("stability change on %s at parameter %.12g: omega = %.12g, energy = %.12g, "
                  "%s above\n",
                  family->branches[c.branch].Describe().c_str(), c.parameter, c.point.omega,
                  c.point.energy, c.stable_above ? "stable" : "unstable");
    }
  }
  return 0;
}

}  // namespace

Runner AddBalanceCommand(CLI::App& app) {
  auto args = std::make_shared<BalanceArguments>();
  CLI::App* sub = app.add_subcommand("balance", "Balanced solutions and Staude rotations");
  sub->add_option("--inertia", args->inertia, "Principal moments I1,I2,I3 (> 0)")->required();
  sub->add_option("--mu", args->mu, "Gravity moment arm m1,m2,m3")->required();
  sub->add_option("--energy", args->energy, "Energy level h: the Staude rotations at H = h");
  sub->add_option("--family", args->family_csv, "Write the continued Staude family to FILE.csv");
  sub->add_option("--starts", args->starts, "Seeded Ceres starts of the balance")
      ->capture_default_str();
  sub->add_option("--seed", args->seed, "Seed of the starts")->capture_default_str();
  sub->add_option("--drift-time", args->drift_time, "Integrate t <= T for the drift")
      ->capture_default_str();
  sub->add_option("--integrator", args->integrator.name, "Drift integrator (atlas --list-integrators)")
      ->capture_default_str();
  sub->add_flag("--json", args->json, "Print one JSON object");
  return [args] { return RunBalance(*args); };
}

}  // namespace atlas::cli
