// Poincaré surfaces of section of the Euler–Poisson flow: the points where
// an orbit crosses a hyperplane Σ = {x : ⟨n, x⟩ = c} of the state space
// x = (Ω, Γ) ∈ R⁶ in one direction (⟨n, ẋ⟩ > 0 by default). The default
// plane is Γ₃ = 0 crossed with Γ̇₃ > 0.
//
// A SectionRecorder watches the accepted steps of any integrator (it is a
// step observer, so the orbit and its indicators are those of the same pass)
// and, when s(x) = ⟨n, x⟩ − c changes sign across a step, locates the
// crossing by Hénon's trick (M. Hénon, "On the numerical computation of
// Poincaré maps", Physica D 5, 412, 1982): with s as the independent
// variable the equations become
//
//   dx/ds = f(x) / ⟨n, f(x)⟩,   dt/ds = 1 / ⟨n, f(x)⟩,
//
// and one integration from s(x_k) to s = 0, started at the state before the
// crossing, lands on the plane. It is done here by the 7(8) Fehlberg pair at
// a tolerance of 1e-14 (one or two steps for a crossing inside one step of
// the orbit), and the point is then on the plane to round-off: |s| is a few
// ulp of |x|, and the point is that of the exact flow from x_k, so the
// section is as accurate as the orbit itself.
//
//   atlas::SectionPlane plane;                         // Γ₃ = 0, Γ̇₃ > 0
//   atlas::SectionRecorder section(body, plane);
//   section.Start(x0);
//   atlas::StepObserver observer = section.Observer();
//   integrator->Advance(body, orbit, 1000.0, &observer);
//   for (const atlas::SectionCrossing& c : section.crossings()) std::printf("%g\n", c.t);
#ifndef ATLAS_CORE_POINCARE_H_
#define ATLAS_CORE_POINCARE_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/integrator.h"
#include "core/model.h"

namespace atlas {

struct SectionPlane {
  enum class Direction {
    kIncreasing,  // ⟨n, ẋ⟩ > 0: s goes from negative to non-negative
    kDecreasing,  // ⟨n, ẋ⟩ < 0
    kBoth,
  };

  State normal = State::Unit(5);  // n; the default is Γ₃
  double offset = 0.0;            // c
  Direction direction = Direction::kIncreasing;

  // s(x) = ⟨n, x⟩ − c: the plane is s = 0.
  double Distance(const State& x) const { return normal.dot(x) - offset; }

  // False, with a one-line reason, unless n is finite and non-zero and c finite.
  bool IsValid(std::string* error) const;
};

// "increasing", "decreasing", "both".
std::string_view DirectionName(SectionPlane::Direction direction);
bool ParseDirection(std::string_view name, SectionPlane::Direction* direction);

struct SectionCrossing {
  double t = 0.0;           // time of the crossing
  State x = State::Zero();  // (Ω, Γ) on the plane
};

// Hénon's step from `from` (time t_from) to the plane along the exact flow;
// nothing if the flow is tangent to the plane on the way (⟨n, f⟩ = 0).
std::optional<SectionCrossing> HenonStep(const Body& body, const SectionPlane& plane,
                                         const State& from, double t_from);

class SectionRecorder {
 public:
  SectionRecorder(const Body& body, const SectionPlane& plane);

  // Forgets the crossings and starts a new orbit at x0, time t0.
  void Start(const State& x0, double t0 = 0.0);

  // After every accepted step (StepObserver): the orbit at the end of it.
  void Observe(const Orbit& orbit);

  // An observer calling Observe, for Integrator::Advance and the engines.
  // Valid while this recorder lives.
  StepObserver Observer();

  const std::vector<SectionCrossing>& crossings() const { return crossings_; }
  // Sign changes whose location failed or fell outside their step (the flow
  // grazing the plane): not in crossings().
  int failed() const { return failed_; }

 private:
  Body body_;
  SectionPlane plane_;
  State previous_ = State::Zero();
  double previous_t_ = 0.0;
  double previous_s_ = 0.0;
  std::vector<SectionCrossing> crossings_;
  int failed_ = 0;
};

}  // namespace atlas

#endif  // ATLAS_CORE_POINCARE_H_
