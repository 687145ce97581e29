#include "core/poincare.h"

#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <exception>
#include <vector>

namespace atlas {
namespace {

namespace odeint = boost::numeric::odeint;
// (Ω, Γ, t); a vector, as in core/integrators/runge_kutta.cc (odeint's copies of
// fixed-size arrays trip GCC's maybe-uninitialized).
using Extended = std::vector<double>;

// Hénon's system: s is the independent variable, dx/ds = f/⟨n,f⟩, dt/ds = 1/⟨n,f⟩.
struct HenonSystem {
  const Body* body;
  const SectionPlane* plane;

  void operator()(const Extended& x, Extended& dxds, double /*s*/) const {
    double f[6];
    EulerPoissonRhs(*body, x.data(), f);
    double rate = 0;  // ds/dt = ⟨n, f⟩
    for (int i = 0; i < 6; ++i) rate += plane->normal[i] * f[i];
    for (int i = 0; i < 6; ++i) dxds[i] = f[i] / rate;
    dxds[6] = 1.0 / rate;
  }
};

// Tolerance of the step in s: the crossing is wanted to round-off, and the
// 7(8) pair reaches it in a step or two over the span of one orbit step.
constexpr double kHenonTolerance = 1e-14;

bool Crosses(SectionPlane::Direction direction, double before, double after) {
  const bool up = before < 0 && after >= 0;
  const bool down = before > 0 && after <= 0;
  switch (direction) {
    case SectionPlane::Direction::kIncreasing:
      return up;
    case SectionPlane::Direction::kDecreasing:
      return down;
    case SectionPlane::Direction::kBoth:
      return up || down;
  }
  return false;
}

}  // namespace

bool SectionPlane::IsValid(std::string* error) const {
  const char* problem = nullptr;
  if (!normal.allFinite()) {
    problem = "the normal must be finite";
  } else if (!(normal.squaredNorm() > 0)) {
    problem = "the normal must not be zero";
  } else if (!std::isfinite(offset)) {
    problem = "the offset must be finite";
  }
  if (problem != nullptr && error != nullptr) *error = std::string("section plane: ") + problem;
  return problem == nullptr;
}

std::string_view DirectionName(SectionPlane::Direction direction) {
  switch (direction) {
    case SectionPlane::Direction::kIncreasing:
      return "increasing";
    case SectionPlane::Direction::kDecreasing:
      return "decreasing";
    case SectionPlane::Direction::kBoth:
      return "both";
  }
  return "";
}

bool ParseDirection(std::string_view name, SectionPlane::Direction* direction) {
  for (auto d : {SectionPlane::Direction::kIncreasing, SectionPlane::Direction::kDecreasing,
                 SectionPlane::Direction::kBoth}) {
    if (name == DirectionName(d)) {
      *direction = d;
      return true;
    }
  }
  return false;
}

std::optional<SectionCrossing> HenonStep(const Body& body, const SectionPlane& plane,
                                         const State& from, double t_from) {
  Extended x(7);
  for (int i = 0; i < 6; ++i) x[i] = from[i];
  x[6] = t_from;
  const double s0 = plane.Distance(from);
  const HenonSystem system{&body, &plane};
  try {
    if (s0 != 0) {
      auto stepper = odeint::make_controlled(kHenonTolerance, kHenonTolerance,
                                             odeint::runge_kutta_fehlberg78<Extended>());
      odeint::integrate_adaptive(stepper, system, x, s0, 0.0, -s0);
    }
  } catch (const std::exception&) {
    return std::nullopt;  // the step size underflowed: ⟨n, f⟩ → 0 on the way
  }
  SectionCrossing crossing;
  for (int i = 0; i < 6; ++i) crossing.x[i] = x[i];
  crossing.t = x[6];
  // One Newton step on what the integration left of s (≈ 1e-16): first order
  // in a residual at round-off is exact to round-off.
  const double s = plane.Distance(crossing.x);
  if (s != 0) {
    State f;
    EulerPoissonRhs(body, crossing.x.data(), f.data());
    const double rate = plane.normal.dot(f);
    crossing.x -= (s / rate) * f;
    crossing.t -= s / rate;
  }
  if (!crossing.x.allFinite() || !std::isfinite(crossing.t)) return std::nullopt;
  return crossing;
}

SectionRecorder::SectionRecorder(const Body& body, const SectionPlane& plane)
    : body_(body), plane_(plane) {}

void SectionRecorder::Start(const State& x0, double t0) {
  previous_ = x0;
  previous_t_ = t0;
  previous_s_ = plane_.Distance(x0);
  crossings_.clear();
  failed_ = 0;
}

void SectionRecorder::Observe(const Orbit& orbit) {
  const double s = plane_.Distance(orbit.x);
  if (Crosses(plane_.direction, previous_s_, s)) {
    const std::optional<SectionCrossing> crossing =
        HenonStep(body_, plane_, previous_, previous_t_);
    // A crossing outside the step means the flow grazed the plane (s not
    // monotonic over the step): not a transversal crossing to report.
    const double slack = 1e-9 * std::abs(orbit.t - previous_t_);
    if (crossing && crossing->t >= previous_t_ - slack && crossing->t <= orbit.t + slack) {
      crossings_.push_back(*crossing);
    } else {
      ++failed_;
    }
  }
  previous_ = orbit.x;
  previous_t_ = orbit.t;
  previous_s_ = s;
}

StepObserver SectionRecorder::Observer() {
  return [this](const Orbit& orbit, double) { Observe(orbit); };
}

}  // namespace atlas
