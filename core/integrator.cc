#include "core/integrator.h"

#include <array>
#include <cmath>
#include <sstream>

#include "core/lie_poisson.h"
#include "core/runge_kutta.h"

namespace atlas {
namespace {

constexpr std::array<IntegratorInfo, 6> kTable = {{
    {"dopri5", 5, true,
     "odeint Dormand-Prince 5(4), adaptive (rtol, atol): reference accuracy at moderate cost"},
    {"rkf78", 8, true,
     "odeint Fehlberg 7(8), adaptive (rtol, atol): reference accuracy for tight tolerances"},
    {"rk4", 4, false, "odeint classical Runge-Kutta 4, fixed step dt: the textbook baseline"},
    {"lie_poisson2", 2, false,
     "Lie-Poisson splitting, Strang composition: keeps |Gamma| and the area to round-off"},
    {"lie_poisson4", 4, false,
     "Lie-Poisson splitting, Yoshida triple jump: the default for long sweeps"},
    {"lie_poisson6", 6, false,
     "Lie-Poisson splitting, Yoshida 7-stage composition: high accuracy at fixed step"},
}};

}  // namespace

Orbit::Orbit(const State& x0, int num_tangents, bool track_attitude_)
    : x(x0), track_attitude(track_attitude_), tangents(Tangents::Zero(6, num_tangents)) {}

bool IntegratorOptions::IsValid(std::string* error) const {
  std::ostringstream message;
  bool known = false;
  for (const IntegratorInfo& info : kTable) known |= info.name == name;
  if (!known) {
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

std::unique_ptr<Integrator> MakeIntegrator(const IntegratorOptions& options,
                                           std::string* error) {
  if (!options.IsValid(error)) return nullptr;
  const std::string_view name = options.name;
  if (name == "dopri5") return MakeRungeKuttaIntegrator(RungeKuttaMethod::kDopri5, options);
  if (name == "rkf78") return MakeRungeKuttaIntegrator(RungeKuttaMethod::kFehlberg78, options);
  if (name == "rk4") return MakeRungeKuttaIntegrator(RungeKuttaMethod::kRk4, options);
  if (name == "lie_poisson2") return MakeLiePoissonIntegrator(2, options.dt);
  if (name == "lie_poisson4") return MakeLiePoissonIntegrator(4, options.dt);
  return MakeLiePoissonIntegrator(6, options.dt);
}

}  // namespace atlas
