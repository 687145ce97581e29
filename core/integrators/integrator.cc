#include "core/integrator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/lie_poisson.h"
#include "core/runge_kutta.h"

namespace atlas {
namespace {

template <RungeKuttaMethod kMethod>
std::unique_ptr<Integrator> MakeRungeKutta(const IntegratorOptions& options) {
  return MakeRungeKuttaIntegrator(kMethod, options);
}

template <int kOrder>
std::unique_ptr<Integrator> MakeLiePoisson(const IntegratorOptions& options) {
  return MakeLiePoissonIntegrator(kOrder, options.dt);
}

template <int kOrder>
splitting::SplitPlan LiePoissonPlan(const Body& body) {
  return SplitPlanFor(body, kOrder);
}

// The registry: name, order, stepping, description, scalar and batched entry.
constexpr std::array<IntegratorInfo, 6> kTable = {{
    {"dopri5", 5, true, "odeint Dormand–Prince 5(4), adaptive (rtol, atol): reference accuracy",
     &MakeRungeKutta<RungeKuttaMethod::kDopri5>, nullptr},
    {"rkf78", 8, true, "odeint Fehlberg 7(8), adaptive (rtol, atol): tight tolerances",
     &MakeRungeKutta<RungeKuttaMethod::kFehlberg78>, nullptr},
    {"rk4", 4, false, "odeint classical Runge–Kutta 4, fixed step dt: the textbook baseline",
     &MakeRungeKutta<RungeKuttaMethod::kRk4>, nullptr},
    {"lie_poisson2", 2, false,
     "Lie–Poisson splitting, Strang composition: keeps |Γ| and the area to round-off",
     &MakeLiePoisson<2>, &LiePoissonPlan<2>},
    {"lie_poisson4", 4, false,
     "Lie–Poisson splitting, Yoshida triple jump: the default of single orbits", &MakeLiePoisson<4>,
     &LiePoissonPlan<4>},
    {"lie_poisson6", 6, false,
     "Lie–Poisson splitting, Yoshida 7-stage composition: the sweep's default (dt = 0.05)",
     &MakeLiePoisson<6>, &LiePoissonPlan<6>},
}};

}  // namespace

Orbit::Orbit(const State& x0, int num_tangents, bool track_attitude_)
    : x(x0), track_attitude(track_attitude_), tangents(Tangents::Zero(6, num_tangents)) {}

std::string Approx(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

bool CheckOrbitSteps(double time, double dt, std::string* error) {
  const double steps = time / dt;
  if (steps <= kMaxOrbitSteps) return true;
  if (error != nullptr) {
    *error = "time / dt = " + Approx(time) + " / " + Approx(dt) + " = " + Approx(steps) +
             " steps, more than the " + Approx(kMaxOrbitSteps) + " of one orbit";
  }
  return false;
}

bool CheckCommandSteps(double orbits, const std::string& what, double time, double dt,
                       std::string* error) {
  const double steps = orbits * std::max(1.0, time / dt);
  if (steps <= kMaxCommandSteps) return true;
  if (error != nullptr) {
    *error = what + " x time / dt = " + Approx(orbits) + " x " + Approx(time / dt) + " = " +
             Approx(steps) + " orbit steps, more than the " + Approx(kMaxCommandSteps) +
             " of one computation (CPU-years)";
  }
  return false;
}

bool IntegratorOptions::IsValid(std::string* error) const {
  std::ostringstream message;
  if (FindIntegrator(name) == nullptr) {
    message << "unknown integrator '" << name << "' (see atlas --list-integrators)";
  } else if (!std::isfinite(dt) || !(dt > 0)) {
    message << "dt = " << dt << " must be positive and finite";
  } else if (!std::isfinite(rtol) || !(rtol > 0) || !std::isfinite(atol) || !(atol >= 0)) {
    message << "rtol = " << rtol << " must be positive and atol = " << atol
            << " non-negative, both finite";
  } else {
    return true;
  }
  if (error) *error = message.str();
  return false;
}

std::span<const IntegratorInfo> IntegratorTable() { return kTable; }

const IntegratorInfo* FindIntegrator(std::string_view name) {
  for (const IntegratorInfo& info : kTable) {
    if (info.name == name) return &info;
  }
  return nullptr;
}

std::unique_ptr<Integrator> MakeIntegrator(const IntegratorOptions& options, std::string* error) {
  if (!options.IsValid(error)) return nullptr;
  return FindIntegrator(options.name)->make(options);
}

}  // namespace atlas
