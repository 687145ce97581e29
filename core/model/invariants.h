// First integrals of the uncontrolled Euler–Poisson flow. Each invariant is
// reported only where it holds; the integrable cases behind the last four are
// recognised in every assignment of the body axes (core/integrable_cases.h),
// and their integrals are evaluated in the case's own frame, where the
// symmetry axis is e3 and μ lies on e1 (Kovalevskaya, Goryachev–Chaplygin)
// or e3 (Lagrange). So the body (6, 6, 3) with μ = (0, 2, 0) is a
// Kovalevskaya top whose integral is |(ω1'+iω2')² + (2/3)(γ1'+iγ2')|² with
// ω' = (ω2, −ω1, ω3), the body frame turned by −90° about e3.
//
//   auto names = atlas::HoldingInvariants(body, x);   // {"energy", ...}
//   double k = atlas::EvaluateInvariant(atlas::Invariant::kKovalevskaya, body, x);
#ifndef ATLAS_CORE_INVARIANTS_H_
#define ATLAS_CORE_INVARIANTS_H_

#include <span>
#include <string_view>
#include <vector>

#include "core/integrable_cases.h"
#include "core/model.h"

namespace atlas {

enum class Invariant {
  kEnergy,   // H = ½⟨IΩ,Ω⟩ − ⟨μ,Γ⟩, always
  kCasimir,  // ⟨Γ,Γ⟩, always
  kArea,     // ⟨IΩ,Γ⟩, always
  kEuler,    // ⟨IΩ,IΩ⟩, μ = 0
  // In the case frame (primes dropped), with c = μ's component on e1:
  kLagrange,           // ω3, I1 = I2 and μ ∥ e3
  kKovalevskaya,       // |(ω1+iω2)² + (c/I3)(γ1+iγ2)|², I1 = I2 = 2I3, μ = (c,0,0)
  kGoryachevChaplygin  // ω3(ω1²+ω2²) + (c/I3)ω1γ3, I1 = I2 = 4I3, μ = (c,0,0), area 0
};

// The integrable case whose integral `invariant` is (kGeneric for energy,
// casimir and area, kEuler for euler).
IntegrableCase CaseOf(Invariant invariant);

// Every invariant, in the order of docs/model.md ("First integrals").
std::span<const Invariant> AllInvariants();
std::string_view InvariantName(Invariant invariant);

// The invariant's value at x: for lagrange, kovalevskaya and
// goryachev_chaplygin in the frame of that case if the body is it
// (FindCaseFrame), else in the body frame as written above.
double EvaluateInvariant(Invariant invariant, const Body& body, const State& x,
                         double tolerance = kDefaultCaseTolerance);

// True where the invariant is a first integral of this body; the
// Goryachev–Chaplygin one also needs area 0 on this orbit (`x`), judged with
// `tolerance` relative to |IΩ|.
bool InvariantHolds(Invariant invariant, const Body& body, const State& x,
                    double tolerance = kDefaultCaseTolerance);
std::vector<Invariant> HoldingInvariants(const Body& body, const State& x,
                                         double tolerance = kDefaultCaseTolerance);

// Follows every invariant that holds at x0 along an orbit: its initial and
// latest value and the largest |value − initial| seen.
class InvariantMonitor {
 public:
  struct Track {
    Invariant invariant;
    double initial, final, max_abs_drift;
  };

  InvariantMonitor(const Body& body, const State& x0, double tolerance = kDefaultCaseTolerance);
  void Observe(const State& x);
  const std::vector<Track>& tracks() const { return tracks_; }

 private:
  const Body& body_;
  std::vector<Track> tracks_;
  std::vector<CaseFrame> frames_;  // per track: the frame its integral is evaluated in
};

// Real bodies satisfy the triangle inequality I_i ≤ I_j + I_k, the boundary
// (flat bodies) included: within 4ε·ΣI, so that a body meant to be on it,
// such as (1, 0.3, 0.7), is not lost to the rounding of its moments.
bool IsPhysical(const Vec3& inertia);

}  // namespace atlas

#endif  // ATLAS_CORE_INVARIANTS_H_
