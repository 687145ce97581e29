// atlas orbit: integrate one orbit and report its invariants (and, with the
// indicators, its chaos indicators).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "atlas/command.h"
#include "core/integrator.h"
#include "core/invariants.h"

namespace atlas::cli {
namespace {

struct OrbitArguments {
  std::string inertia = "1,1,1", mu = "0,0,0", omega = "1,0,0", gamma = "0,0,1";
  double time = 10.0;
  IntegratorOptions integrator;
  bool json = false;
};

nlohmann::json ToJson(const Vec3& v) { return {v[0], v[1], v[2]}; }

int RunOrbit(const OrbitArguments& args) {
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

  Orbit orbit(MakeState(omega, gamma));
  InvariantMonitor monitor(body, orbit.x);
  const StepObserver observe = [&](const Orbit& o, double) { monitor.Observe(o.x); };
  integrator->Advance(body, orbit, args.time, &observe);
  if (!orbit.x.allFinite()) throw std::runtime_error("the orbit blew up (non-finite state)");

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
  return [args] { return RunOrbit(*args); };
}

}  // namespace atlas::cli
