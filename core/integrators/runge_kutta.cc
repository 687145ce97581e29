#include "core/runge_kutta.h"

#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace atlas {
namespace {

namespace odeint = boost::numeric::odeint;
using Buffer = std::vector<double>;

// The augmented state: [Ω Γ | q (w, x, y, z) if tracked | δx_1 | … | δx_k].
struct Layout {
  bool attitude;
  int tangents;
  int tangent_offset() const { return attitude ? 10 : 6; }
  std::size_t size() const { return tangent_offset() + 6 * tangents; }
};

// The odeint system sys(x, dxdt, t).
struct AugmentedSystem {
  const Body* body;
  Layout layout;

  void operator()(const Buffer& x, Buffer& dxdt, double /*t*/) const {
    EulerPoissonRhs(*body, x.data(), dxdt.data());
    if (layout.attitude) {
      // q' = ½ q ⊗ (0, Ω).
      const Eigen::Quaterniond q(x[6], x[7], x[8], x[9]);
      const Eigen::Quaterniond w(0, x[0], x[1], x[2]);
      const Eigen::Quaterniond dq = q * w;
      dxdt[6] = 0.5 * dq.w();
      dxdt[7] = 0.5 * dq.x();
      dxdt[8] = 0.5 * dq.y();
      dxdt[9] = 0.5 * dq.z();
    }
    if (layout.tangents > 0) {
      Eigen::Matrix<double, 6, 6, Eigen::RowMajor> jac;
      EulerPoissonJacobian(*body, x.data(), jac.data());
      const int offset = layout.tangent_offset();
      Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic>> delta(x.data() + offset, 6,
                                                                       layout.tangents);
      Eigen::Map<Eigen::Matrix<double, 6, Eigen::Dynamic>> ddelta(dxdt.data() + offset, 6,
                                                                  layout.tangents);
      ddelta.noalias() = jac * delta;
    }
  }
};

Layout LayoutOf(const Orbit& orbit) {
  return {orbit.track_attitude, static_cast<int>(orbit.tangents.cols())};
}

void Pack(const Orbit& orbit, Buffer& buffer) {
  const Layout layout = LayoutOf(orbit);
  buffer.resize(layout.size());
  std::copy(orbit.x.data(), orbit.x.data() + 6, buffer.begin());
  if (layout.attitude) {
    buffer[6] = orbit.q.w();
    buffer[7] = orbit.q.x();
    buffer[8] = orbit.q.y();
    buffer[9] = orbit.q.z();
  }
  std::copy(orbit.tangents.data(), orbit.tangents.data() + 6 * layout.tangents,
            buffer.begin() + layout.tangent_offset());
}

void Unpack(const Buffer& buffer, Orbit& orbit) {
  const Layout layout = LayoutOf(orbit);
  std::copy(buffer.begin(), buffer.begin() + 6, orbit.x.data());
  if (layout.attitude) {
    orbit.q = Eigen::Quaterniond(buffer[6], buffer[7], buffer[8], buffer[9]).normalized();
  }
  std::copy(buffer.begin() + layout.tangent_offset(), buffer.end(), orbit.tangents.data());
}

class FixedRungeKutta final : public FixedStepIntegrator {
 public:
  explicit FixedRungeKutta(double dt) : FixedStepIntegrator(dt) {}
  std::string_view name() const override { return "rk4"; }
  int order() const override { return 4; }

  void do_step(const Body& body, Orbit& orbit, double dt) override {
    Pack(orbit, buffer_);
    stepper_.do_step(AugmentedSystem{&body, LayoutOf(orbit)}, buffer_, orbit.t, dt);
    Unpack(buffer_, orbit);
    orbit.t += dt;
  }

  void AdvanceSteps(const Body& body, Orbit& orbit, const FixedSchedule& schedule,
                    const StepObserver* observer) override {
    const double t0 = orbit.t;
    const AugmentedSystem system{&body, LayoutOf(orbit)};
    Pack(orbit, buffer_);
    IntegrateNSteps(
        schedule, [&](double h) { stepper_.do_step(system, buffer_, orbit.t, h); },
        [&](long n) {
          orbit.t = schedule.TimeAt(t0, n);
          if (orbit.track_attitude || observer != nullptr) {
            Unpack(buffer_, orbit);  // projects q to unit length
            if (orbit.track_attitude) Pack(orbit, buffer_);
            if (observer != nullptr) (*observer)(orbit, schedule.h);
          }
          return true;
        });
    Unpack(buffer_, orbit);
    orbit.t = schedule.TimeAt(t0, schedule.steps);
  }

 private:
  odeint::runge_kutta4<Buffer> stepper_;
  Buffer buffer_;
};

template <typename ErrorStepper>
class AdaptiveRungeKutta final : public Integrator {
 public:
  AdaptiveRungeKutta(std::string_view name, int order, const IntegratorOptions& options)
      : name_(name),
        order_(order),
        first_dt_(options.dt),
        controlled_(odeint::make_controlled(options.atol, options.rtol, ErrorStepper())) {}

  std::string_view name() const override { return name_; }
  int order() const override { return order_; }
  void Reset() override { dt_ = 0; }

  void AdvanceSteps(const Body&, Orbit&, const FixedSchedule&, const StepObserver*) override {
    throw std::logic_error(std::string(name_) + " is adaptive: it has no fixed schedule");
  }

  void do_step(const Body& body, Orbit& orbit, double dt) override {
    Pack(orbit, buffer_);
    if constexpr (requires { controlled_.stepper().reset(); }) controlled_.stepper().reset();
    controlled_.stepper().do_step(AugmentedSystem{&body, LayoutOf(orbit)}, buffer_, orbit.t, dt);
    Unpack(buffer_, orbit);
    orbit.t += dt;
  }

  void Advance(const Body& body, Orbit& orbit, double span, const StepObserver* observer) override {
    if (span <= 0) return;
    const double t_end = orbit.t + span;
    const AugmentedSystem system{&body, LayoutOf(orbit)};
    if (dt_ <= 0) dt_ = first_dt_;
    Pack(orbit, buffer_);
    ResetDerivative();
    double t = orbit.t;
    // The last step is clipped to land on t_end; within 4 ulp counts as there.
    const double arrival = t_end - 4 * std::numeric_limits<double>::epsilon() * std::abs(t_end);
    while (t < arrival) {
      const bool clipped = dt_ >= t_end - t;
      double dt = clipped ? t_end - t : dt_;
      const double t_before = t;
      while (controlled_.try_step(system, buffer_, t, dt) == odeint::fail) {
        if (!(dt > 1e-14 * std::max(1.0, std::abs(t)))) {
          std::ostringstream message;
          message << name_ << ": step size underflow at t = " << t << " (the orbit blew up)";
          throw IntegrationError(message.str());
        }
      }
      // try_step leaves the suggested next step in dt; a clipped step's
      // suggestion only reflects the clipping.
      if (!clipped) dt_ = dt;
      if (t >= arrival) t = t_end;
      Unpack(buffer_, orbit);
      orbit.t = t;
      if (orbit.track_attitude) {
        Pack(orbit, buffer_);  // the projected quaternion
        ResetDerivative();
      }
      if (observer != nullptr) (*observer)(orbit, t - t_before);
    }
  }

 private:
  // The FSAL steppers keep the derivative of the last step; it is stale once
  // the state is changed from outside.
  void ResetDerivative() {
    if constexpr (requires { controlled_.reset(); }) controlled_.reset();
  }
  std::string_view name_;
  int order_;
  double first_dt_;
  double dt_ = 0;
  odeint::controlled_runge_kutta<ErrorStepper> controlled_;
  Buffer buffer_;
};

}  // namespace

std::unique_ptr<Integrator> MakeRungeKuttaIntegrator(RungeKuttaMethod method,
                                                     const IntegratorOptions& options) {
  switch (method) {
    case RungeKuttaMethod::kRk4:
      return std::make_unique<FixedRungeKutta>(options.dt);
    case RungeKuttaMethod::kDopri5:
      return std::make_unique<AdaptiveRungeKutta<odeint::runge_kutta_dopri5<Buffer>>>("dopri5", 5,
                                                                                      options);
    case RungeKuttaMethod::kFehlberg78:
      return std::make_unique<AdaptiveRungeKutta<odeint::runge_kutta_fehlberg78<Buffer>>>(
          "rkf78", 8, options);
  }
  return nullptr;
}

}  // namespace atlas
