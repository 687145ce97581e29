// atlas balance: the balanced states of a body (core/balance_analysis.h),
// each with what it really is, its drift and, if stationary, its stability
// on the leaf; with --energy the Staude rotations at that level, all of
// them; with --family the whole Staude family continued along the cone, as
// CSV.
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "atlas/command.h"
#include "core/balance_analysis.h"
#include "files/atomic_file.h"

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

  BalanceAnalysisOptions options;
  options.energy = args.energy;
  options.starts = args.starts;
  options.seed = args.seed;
  options.drift_time = args.drift_time;
  options.integrator = args.integrator;
  options.family = !args.family_csv.empty();
  // The work limits (starts, the drift's steps) before any start is solved.
  if (!options.IsValid(&error)) throw UsageError(error);
  const BalanceAnalysis balance = AnalyseBalance(body, options);
  // Whole or not at all: a failed write leaves no half-written family.
  if (balance.family) WriteFileAtomically(args.family_csv, StaudeFamilyCsv(*balance.family));
  if (args.json) {
    nlohmann::json out = nlohmann::json::parse(balance.ToJson());
    if (balance.family) out["family_csv"] = args.family_csv;
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << balance.FullReport();
    if (balance.family) std::cout << "family written to " << args.family_csv << "\n";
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
  sub->add_option("--seed", args->seed, "Seed of the starts")
      ->check(SeedValidator())
      ->capture_default_str();
  sub->add_option("--drift-time", args->drift_time, "Integrate t <= T for the drift")
      ->capture_default_str();
  sub->add_option("--integrator", args->integrator.name,
                  "Drift integrator (atlas --list-integrators)")
      ->capture_default_str();
  sub->add_flag("--json", args->json, "Print one JSON object");
  return [args] { return RunBalance(*args); };
}

}  // namespace atlas::cli
