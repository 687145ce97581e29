// The ensemble's samplers: the initial conditions of a cell, drawn from the
// counter-based stream of (seed, i, j, sample) (core/counter_rng.h) on the energy
// surface H = h. Which law they follow is `ensemble.measure`:
//
// - "microcanonical" (the default): the flow's invariant measure on the
//   energy surface, δ(H − h) dM dΓ on |Γ| = 1 (M = IΩ). Γ has the density
//   ∝ √(h + ⟨μ, Γ⟩) on the sphere and, given Γ, M = √(2(h + ⟨μ, Γ⟩)) I^{1/2} n
//   with n uniform on S². Four uniforms per sample, inverse transform, no
//   rejection, so a sample uses the same uniforms at every energy.
// - "leaf": the invariant measure of one symplectic leaf ⟨M, Γ⟩ = ℓ
//   (`ensemble.area`), δ(H − h) δ(⟨M, Γ⟩ − ℓ) dM dΓ. Γ has the density
//   ∝ ⟨IΓ, Γ⟩^{−1/2} where h + ⟨μ, Γ⟩ ≥ ℓ²/(2⟨IΓ, Γ⟩) and, given Γ, M lies on
//   the ellipse H = h of the plane ⟨M, Γ⟩ = ℓ, uniform in the angle of the
//   coordinates that make it a circle. Γ is drawn by rejection.
// - "legacy": the sampler of the atlas before these: Γ uniform on S², Ω along
//   a uniform direction scaled onto H = h, both drawn again where
//   h + ⟨μ, Γ⟩ ≤ 0. Not invariant under the flow; kept so that old results
//   reproduce bit for bit.
//
// docs/model.md derives both invariant samplers.
//
//   atlas::EnsembleSampler sampler{atlas::EnsembleMeasure::kMicrocanonical, /*energy=*/1.5};
//   std::optional<atlas::State> x0 = sampler.Draw(body, /*seed=*/1, /*i=*/3, /*j=*/4,
//   /*sample=*/0);
#ifndef ATLAS_CORE_ENERGY_SURFACE_SAMPLER_H_
#define ATLAS_CORE_ENERGY_SURFACE_SAMPLER_H_

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/counter_rng.h"
#include "core/model.h"

namespace atlas {

enum class EnsembleMeasure { kMicrocanonical, kLeaf, kLegacy };

// "microcanonical", "leaf", "legacy", in that order.
std::vector<std::string> EnsembleMeasureNames();
std::string_view EnsembleMeasureName(EnsembleMeasure measure);
std::optional<EnsembleMeasure> EnsembleMeasureFromName(std::string_view name);

// The draws of the rejection samplers (leaf, legacy) are bounded: with a
// surface of positive measure the chance of a hit per draw is positive, and
// this many misses in a row mean it is a sliver too thin to sample.
inline constexpr int kMaxDrawAttempts = 10000;

struct EnsembleSampler {
  EnsembleMeasure measure = EnsembleMeasure::kMicrocanonical;
  double energy = 1.5;  // h
  double area = 0.0;    // ℓ of the leaf measure (unused by the others)

  // Sample `sample` of cell (i, j): a state with H = h (to round-off), and
  // ⟨M, Γ⟩ = ℓ on the leaf. Nothing where the surface is empty (h ≤ −|μ|,
  // or a leaf that misses it) or no draw landed within kMaxDrawAttempts.
  std::optional<State> Draw(const Body& body, std::uint64_t seed, int i, int j, int sample) const;
};

// The microcanonical sample of four uniforms in [0, 1): u[0] the quantile of
// s = ⟨μ̂, Γ⟩, u[1] Γ's azimuth about μ̂, u[2] and u[3] the point n of S²
// (SphereFromUniforms). Requires h > −|μ|.
State MicrocanonicalState(const Body& body, double energy, const std::array<double, 4>& u);

// The legacy law's draw of Γ and the direction d of Ω from a stream: two
// points uniform on S² (NextOnSphere), Γ's first. The legacy sampler draws
// with it, and so do the seeded starts of the balance and Staude searches.
struct LegacyDirections {
  Vec3 gamma;
  Vec3 direction;
};
LegacyDirections DrawLegacyDirections(PhiloxWordStream& stream);

// The legacy law's state at a given Γ and direction d of Ω (both unit):
// Ω = |Ω| d with |Ω| = √(2(h + ⟨μ, Γ⟩)/⟨Id, d⟩), so that H = h. Nothing where
// h + ⟨μ, Γ⟩ ≤ 0 (no kinetic energy left at this Γ). The legacy sampler
// places its draws with it, and so do the seeded starts of the balance and
// Staude searches (core/balance.h, core/staude.h) theirs.
std::optional<State> LegacyStateAt(const Body& body, double energy, const Vec3& gamma,
                                   const Vec3& direction);

// The leaf's state at a given Γ (|Γ| = 1): M = ℓ IΓ/⟨IΓ, Γ⟩ + v on the
// ellipse H = h of the plane ⟨M, Γ⟩ = ℓ, at the angle 2π·u_angle of the
// coordinates that whiten it (in the frame CompleteFrame(Γ) of the plane,
// by the Cholesky factor of its metric). Nothing where Γ is outside
// the leaf's region h + ⟨μ, Γ⟩ ≥ ℓ²/(2⟨IΓ, Γ⟩).
std::optional<State> LeafStateAt(const Body& body, double energy, double area, const Vec3& gamma,
                                 double u_angle);

// The legacy sampler's draw of `sample` of cell (i, j) moved onto the leaf
// ⟨M, Γ⟩ = ℓ (`area`) of H = h, as `atlas section --area` takes it whatever
// the measure but "leaf": the legacy draw's Γ and direction d of Ω, then, in
// the kinetic metric ⟨a, b⟩_I = ⟨Ia, b⟩, Ω = (ℓ/|Γ|²_I) Γ + w with w along
// d's part I-orthogonal to Γ and |w|²_I = 2(h + ⟨μ, Γ⟩) − ℓ²/|Γ|²_I. A draw
// where that is negative (the leaf misses H = h at this Γ) is drawn again, as
// one with h + ⟨μ, Γ⟩ ≤ 0 is, so Γ is the legacy sweep's wherever its draw
// fits the leaf. Not the leaf's invariant measure (that is "leaf"). Nothing
// after kMaxDrawAttempts draws.
std::optional<State> DrawLegacyOnLeaf(const Body& body, double energy, double area,
                                      std::uint64_t seed, int i, int j, int sample);

// An orthonormal pair (a, b) completing the unit vector `axis` to a
// right-handed frame (a, b, axis), a fixed function of the axis.
std::array<Vec3, 2> CompleteFrame(const Vec3& axis);

}  // namespace atlas

#endif  // ATLAS_CORE_ENERGY_SURFACE_SAMPLER_H_
