// Integrators of the Euler–Poisson flow behind one interface.
//
// The interface models Boost.Odeint's stepper concept: `order()` and
// `do_step(system, x, t, dt)`, where the system is the Body and x is an Orbit:
// the state (Ω, Γ), optionally the attitude quaternion, and any number of
// tangent vectors δx. Every integrator propagates the tangent vectors by the
// exact derivative of its own discrete map: for the Runge–Kutta methods that
// is the variational equation δx' = J(x) δx integrated by the same stages;
// for the Lie–Poisson splitting it is the product of the substeps' exact
// derivatives (as symplectic N-body codes do for MEGNO).
//
//   atlas::IntegratorOptions options;          // lie_poisson4, dt = 0.01
//   options.name = "dopri5";
//   std::string error;
//   auto integrator = atlas::MakeIntegrator(options, &error);
//   atlas::Orbit orbit(x0, /*num_tangents=*/1);
//   integrator->Advance(body, orbit, 100.0);   // t = 0 → 100, tangents too
//
// Batches: the splitting's substeps are written once, templated on the lane
// type, so that the batched kernel (core/batch.h) advances many orbits in
// SIMD lockstep with the scalar path's arithmetic, bit for bit.
#ifndef ATLAS_CORE_INTEGRATOR_H_
#define ATLAS_CORE_INTEGRATOR_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "core/fixed_steps.h"
#include "core/model.h"

namespace atlas {

using Tangents = Eigen::Matrix<double, 6, Eigen::Dynamic>;

// What an integrator advances.
struct Orbit {
  Orbit() = default;
  explicit Orbit(const State& x0, int num_tangents = 0, bool track_attitude = false);

  double t = 0.0;
  State x = State::Zero();                                // (Ω, Γ)
  bool track_attitude = false;                            // integrate q as well
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // body → space, unit
  Tangents tangents;                                      // δx, one column per tangent vector
};

// Called after every accepted step with the orbit and the step just taken.
using StepObserver = std::function<void(const Orbit& orbit, double h)>;

struct IntegratorOptions {
  std::string name = "lie_poisson4";  // a name from IntegratorTable()
  double dt = 0.01;     // step of the fixed-step methods; first try of the adaptive ones
  double rtol = 1e-10;  // adaptive methods: relative error per step
  double atol = 1e-12;  // adaptive methods: absolute error per step

  bool IsValid(std::string* error) const;
};

// The work limits of every entry point (the commands, the sweep config and
// the Python module), checked before the first step. The most steps one
// orbit may ask for (span/dt): more is a typo in dt or the time (orbit --dt
// 1e-18 would be 10¹⁹ steps). The most orbit steps one computation may ask
// for in all (orbits × span/dt: a sweep's samples of every cell, a section's
// samples, balance's starts): at the 1–2 µs a step of the default
// integrator takes with its tangent vector, 10¹⁴ steps are 3–6 CPU-years.
// For the adaptive methods dt is only the first step; the same bound applies.
inline constexpr double kMaxOrbitSteps = 1e9;
inline constexpr double kMaxCommandSteps = 1e14;

// "1e+19" style (three significant digits), for step counts, limits and
// sizes in messages.
std::string Approx(double value);

// True when one orbit of `time` in steps of `dt` is within kMaxOrbitSteps;
// else false with the one-line reason naming the limit, e.g. "time / dt =
// 10 / 1e-18 = 1e+19 steps, more than the 1e+09 of one orbit".
bool CheckOrbitSteps(double time, double dt, std::string* error);
// True when `orbits` orbits of time/dt steps are within kMaxCommandSteps;
// else false with the reason, `what` naming the orbits ("samples").
bool CheckCommandSteps(double orbits, const std::string& what, double time, double dt,
                       std::string* error);

// The one fixed-step schedule of a span: `steps` equal steps of `h`. Step n
// ends at t0 + n·h (the product, not a running sum, so no rounding piles up).
struct FixedSchedule {
  long steps = 0;
  double h = 0.0;

  static FixedSchedule Over(double span, double dt) {
    const long n = FixedStepCount(span, dt);
    return {n, span / static_cast<double>(n)};
  }
  double TimeAt(double t0, long n) const { return t0 + static_cast<double>(n) * h; }
};

// The fixed-step driver, as odeint's integrate_n_steps: takes the schedule's
// steps with `step(h)` and calls `observe(n)` after step n = 1 … steps; an
// observer returning false stops the run (a blown-up orbit). Returns the
// steps taken. Every fixed-step consumer (the integrators' Advance, the
// indicator engine, the batch) runs its loop through this.
template <typename Stepper, typename Observer>
long IntegrateNSteps(const FixedSchedule& schedule, Stepper&& step, Observer&& observe) {
  for (long n = 1; n <= schedule.steps; ++n) {
    step(schedule.h);
    if (!observe(n)) return n;
  }
  return schedule.steps;
}

class Integrator {
 public:
  virtual ~Integrator() = default;

  virtual std::string_view name() const = 0;
  virtual int order() const = 0;

  // One step of length dt from orbit.t (odeint's do_step, system = body).
  // Adaptive methods take it without error control.
  virtual void do_step(const Body& body, Orbit& orbit, double dt) = 0;

  // Advances the orbit by exactly `span` ≥ 0. Fixed-step methods take
  // the steps of FixedSchedule::Over(span, dt); adaptive ones control the
  // error and land on t + span. The observer, if any, sees every accepted step.
  virtual void Advance(const Body& body, Orbit& orbit, double span,
                       const StepObserver* observer = nullptr) = 0;

  // Fixed-step methods: the schedule's steps, exactly (the caller owns the
  // schedule, e.g. the indicator engine between its events). Adaptive
  // methods throw std::logic_error.
  virtual void AdvanceSteps(const Body& body, Orbit& orbit, const FixedSchedule& schedule,
                            const StepObserver* observer = nullptr) = 0;

  // Forgets per-orbit state (the adaptive step size) before a new orbit.
  virtual void Reset() {}
};

// A fixed-step method: Advance is its own schedule over the span.
class FixedStepIntegrator : public Integrator {
 public:
  explicit FixedStepIntegrator(double dt) : dt_(dt) {}

  void Advance(const Body& body, Orbit& orbit, double span,
               const StepObserver* observer = nullptr) final {
    if (span <= 0) return;
    const double t0 = orbit.t;
    AdvanceSteps(body, orbit, FixedSchedule::Over(span, dt_), observer);
    orbit.t = t0 + span;  // exactly, not the sum of the steps
  }

 protected:
  double dt_;
};

namespace splitting {
struct SplitPlan;  // core/splitting_kernel.h
}  // namespace splitting

// One row of the registry of integrators (as REBOUND's integrator table):
// everything the rest of the program knows of a method comes from here.
struct IntegratorInfo {
  std::string_view name;
  int order;
  bool adaptive;
  std::string_view description;
  // The scalar entry: the integrator of valid options.
  std::unique_ptr<Integrator> (*make)(const IntegratorOptions& options);
  // The batched entry: the batched kernel's plan of a body (core/batch.h),
  // or null for a method the kernel does not run.
  splitting::SplitPlan (*batch_plan)(const Body& body);
};

// Every integrator, each with its one-line description.
std::span<const IntegratorInfo> IntegratorTable();

// The row of that name, or null.
const IntegratorInfo* FindIntegrator(std::string_view name);

// Null, with a one-line reason in `error`, if the options are not valid.
std::unique_ptr<Integrator> MakeIntegrator(const IntegratorOptions& options, std::string* error);

}  // namespace atlas

#endif  // ATLAS_CORE_INTEGRATOR_H_
