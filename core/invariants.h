// First integrals of the uncontrolled Euler–Poisson flow and recognition of
// the integrable cases (SPEC §1). Each invariant is reported only where it
// holds; the ratios of the moments are compared with a relative tolerance.
//
//   auto names = atlas::HoldingInvariants(body, x);   // {"energy", ...}
//   double k = atlas::EvaluateInvariant(atlas::Invariant::kKovalevskaya, body, x);
#ifndef ATLAS_CORE_INVARIANTS_H_
#define ATLAS_CORE_INVARIANTS_H_

#include <span>
#include <string_view>
#include <vector>

#include "core/model.h"

namespace atlas {

inline constexpr double kDefaultCaseTolerance = 1e-9;

enum class Invariant {
  kEnergy,             // H = ½⟨IΩ,Ω⟩ − ⟨μ,Γ⟩, always
  kCasimir,            // ⟨Γ,Γ⟩, always
  kArea,               // ⟨IΩ,Γ⟩, always
  kEuler,              // ⟨IΩ,IΩ⟩, μ = 0
  kLagrange,           // ω3, I1 = I2 and μ ∥ e3
  kKovalevskaya,       // |(ω1+iω2)² + (c/I3)(γ1+iγ2)|², I1 = I2 = 2I3, μ = (c,0,0)
  kGoryachevChaplygin  // ω3(ω1²+ω2²) + (c/I3)ω1γ3, I1 = I2 = 4I3, μ = (c,0,0), area 0
};

// Every invariant, in the order of SPEC §1.
std::span<const Invariant> AllInvariants();
std::string_view InvariantName(Invariant invariant);

double EvaluateInvariant(Invariant invariant, const Body& body, const State& x);

// True where the invariant is a first integral of this body; the
// Goryachev–Chaplygin one also needs area 0 on this orbit (`x`), judged with
// `tolerance` relative to |IΩ|.
bool InvariantHolds(Invariant invariant, const Body& body, const State& x,
                    double tolerance = kDefaultCaseTolerance);
std::vector<Invariant> HoldingInvariants(const Body& body, const State& x,
                                         double tolerance = kDefaultCaseTolerance);

// The body's regime: "spherical" (I1 = I2 = I3), "euler" (μ = 0),
// "kovalevskaya", "goryachev_chaplygin", "lagrange" (cases of SPEC §1), else
// "generic". An integrable case names the body with its μ; "physical" is a
// separate question (IsPhysical).
std::string_view Regime(const Body& body, double tolerance = kDefaultCaseTolerance);

// Follows every invariant that holds at x0 along an orbit: its initial and
// latest value and the largest |value − initial| seen.
class InvariantMonitor {
 public:
  struct Track {
    Invariant invariant;
    double initial, final, max_abs_drift;
  };

  InvariantMonitor(const Body& body, const State& x0,
                   double tolerance = kDefaultCaseTolerance);
  void Observe(const State& x);
  const std::vector<Track>& tracks() const { return tracks_; }

 private:
  const Body& body_;
  std::vector<Track> tracks_;
};

// Real bodies satisfy the triangle inequality I_i ≤ I_j + I_k.
bool IsPhysical(const Vec3& inertia);

}  // namespace atlas

#endif  // ATLAS_CORE_INVARIANTS_H_
