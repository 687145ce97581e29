// Boost.Odeint's Runge–Kutta steppers on the Euler–Poisson flow augmented
// with the attitude and the variational equations δx' = J(x) δx, so that
// the same stages propagate the tangent vectors (the exact derivative of the
// Runge–Kutta map). The quaternion is projected back to unit length after
// every step.
#ifndef ATLAS_CORE_RUNGE_KUTTA_H_
#define ATLAS_CORE_RUNGE_KUTTA_H_

#include <memory>

#include "core/integrator.h"

namespace atlas {

enum class RungeKuttaMethod { kRk4, kDopri5, kFehlberg78 };

// Thrown by an adaptive method whose step size underflows (a blown-up orbit).
class IntegrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::unique_ptr<Integrator> MakeRungeKuttaIntegrator(RungeKuttaMethod method,
                                                     const IntegratorOptions& options);

}  // namespace atlas

#endif  // ATLAS_CORE_RUNGE_KUTTA_H_
