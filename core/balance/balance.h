// Balanced states of the heavy top and the truth about each of them.
//
// The paper's balance (paper §B3; docs/model.md, "Balance") asks for Ω0, Γ0 with
//
//   K_geo(Ω0) + K_ext(Γ0) = 0,   |Γ0| = 1,
//
// which makes Ω' = 0 at t = 0 and no longer: Γ' = Γ × Ω moves Γ unless
// Γ0 ∥ Ω0, and then μ × Γ, hence Ω, drifts. Only two subfamilies stay put:
// the equilibria (Ω = 0, Γ = ±μ/|μ|) and Staude's permanent rotations
// (Γ × Ω = 0, see core/staude.h). This header solves the balance as the paper
// asks — one templated residual, automatic differentiation in Ceres, Γ on the
// unit sphere, seeded multiple starts, de-duplication — and classifies every
// solution as `equilibrium`, `staude` or `instantaneous`, measuring the drift
// max ‖Ω(t) − Ω0‖ by integrating, and the linear stability of the stationary
// ones on their symplectic leaf.
//
//   atlas::Body body{{2, 2, 1}, {1, 0, 0}};
//   atlas::BalanceOptions options;       // 32 seeded starts, drift over t ≤ 10
//   options.energy = 1.5;                // only balanced states with H = 1.5
//   std::string error;
//   atlas::BalanceResult result;
//   if (!atlas::SolveBalance(body, options, &result, &error)) return;  // bad options
//   for (const atlas::BalancedSolution& s : result.solutions) {
//     std::printf("%s, drift %.1e\n", atlas::SolutionKindName(s.kind).data(), s.drift);
//   }
#ifndef ATLAS_CORE_BALANCE_H_
#define ATLAS_CORE_BALANCE_H_

#include <array>
#include <complex>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/integrator.h"
#include "core/model.h"

namespace atlas {

// The one residual of every balance problem, for ceres::AutoDiffCostFunction
// with parameter blocks Ω (3) and Γ (3, on ceres::SphereManifold<3>):
//
//   r[0..2] = (K_geo(Ω) + K_ext(Γ)) / ω_ref²     the balance (docs/model.md)
//   r[3..5] = staude_weight · (Γ × Ω) / ω_ref     a permanent rotation (0 = off)
//   r[6]    = energy_weight · (H(Ω, Γ) − h) / E   the energy level (0 = off)
//
// ω_ref and E only make the rows dimensionless; the zeros do not depend on them.
struct BalanceCostFunctor {
  static constexpr int kNumResiduals = 7;

  Body body;
  double omega_ref = 1.0;      // frequency scale, > 0
  double energy_ref = 1.0;     // energy scale, > 0
  double staude_weight = 0.0;  // 1: also ask Γ × Ω = 0
  double energy_weight = 0.0;  // 1: also ask H = energy
  double energy = 0.0;         // h

  template <typename T>
  bool operator()(const T* omega, const T* gamma, T* residual) const {
    T geo[3], ext[3];
    KGeo(body, omega, geo);
    KExt(body, gamma, ext);
    const double balance_scale = 1.0 / (omega_ref * omega_ref);
    for (int i = 0; i < 3; ++i) residual[i] = (geo[i] + ext[i]) * balance_scale;
    const double staude_scale = staude_weight / omega_ref;
    residual[3] = (gamma[1] * omega[2] - gamma[2] * omega[1]) * staude_scale;
    residual[4] = (gamma[2] * omega[0] - gamma[0] * omega[2]) * staude_scale;
    residual[5] = (gamma[0] * omega[1] - gamma[1] * omega[0]) * staude_scale;
    T x[6] = {omega[0], omega[1], omega[2], gamma[0], gamma[1], gamma[2]};
    residual[6] = (Energy(body, x) - energy) * (energy_weight / energy_ref);
    return true;
  }
};

// |K_geo(Ω) + K_ext(Γ)|: the balance residual in physical units (1/time²).
double BalanceResidualNorm(const Body& body, const Vec3& omega, const Vec3& gamma);

enum class SolutionKind {
  kEquilibrium,    // Ω = 0, Γ = ±μ/|μ|: a fixed point
  kStaude,         // Γ × Ω = 0: a permanent rotation, Ω(t) ≡ Ω0
  kInstantaneous,  // balanced at t = 0 only: Ω drifts
};
std::string_view SolutionKindName(SolutionKind kind);  // "equilibrium", ...

// The linearisation of a stationary state on its symplectic leaf
// {|Γ|² = 1, ⟨IΩ, Γ⟩ = const}. At a fixed point the gradients of both
// Casimirs are left null vectors of the 6×6 Jacobian J (d/dt C ≡ 0), so J maps
// R⁶ into the leaf's tangent space T: J restricted to T (4×4, in an
// orthonormal basis of T) carries the remaining eigenvalues, and the two
// Casimir zeros are removed exactly rather than by picking small eigenvalues.
//
// The restriction A = J|_T is a Hamiltonian vector field's linearisation, so
// its characteristic polynomial is even, λ⁴ + bλ² + c with b = −½ tr A²,
// c = det A: the eigenvalues are ±√z for the two roots z of z² + bz + c.
// Nothing iterates (no QR algorithm that may fail to converge on a Jordan
// block), and the structure is exact: a simple root z < 0 is an imaginary
// pair ±i√−z whose real part is exactly 0, and it stays on the imaginary axis
// under any small perturbation that keeps the structure. What rounding (and
// the accuracy of the stationary state) cannot resolve is a collision: two
// roots z within the resolution of each other (a double pair, possibly a
// Jordan block) or a root at 0. There the verdict is decided only where it is
// certain anyway:
//  - some |Re λ| > tolerance·‖A‖: unstable;
//  - the energy–Casimir function F = H − ν⟨IΩ,Γ⟩ − a|Γ|² (multipliers from
//    ∇H = a∇|Γ|² + ν∇⟨IΩ,Γ⟩ at the fixed point) has a definite Hessian on T:
//    stable (Lyapunov, and every eigenvalue on the imaginary axis; Arnold's
//    energy–Casimir argument), collision or not;
//  - a zero pair forced by a continuous symmetry (the Lagrange top's
//    rotations about its axis move a tilted rotation along a circle of
//    rotations on the same leaf): that pair is exactly 0, the other decides;
//  - otherwise a collision is `undecided` (a Hamiltonian–Hopf threshold, a
//    fold of the family): never guessed.
enum class SpectralVerdict { kStable, kUnstable, kUndecided };
std::string_view SpectralVerdictName(SpectralVerdict verdict);  // "stable", "unstable", "undecided"

// The eigenvalue structure, as resolved at the tolerance.
enum class SpectrumStructure {
  kSimple,      // four distinct eigenvalues
  kSemisimple,  // a repeated eigenvalue, diagonalisable
  kDefective,   // a repeated eigenvalue with a Jordan block: ill-conditioned
};
std::string_view SpectrumStructureName(SpectrumStructure structure);  // "simple", ...

struct LeafSpectrum {
  std::array<std::complex<double>, 4> eigenvalues;  // sorted by (re, im)
  double max_abs_real = 0.0;                        // max |Re λ|
  double scale = 0.0;                               // ‖J|_T‖ (Frobenius), the spectral scale
  SpectralVerdict verdict = SpectralVerdict::kUndecided;
  SpectrumStructure structure = SpectrumStructure::kSimple;
  // min |λ_i − λ_j| / scale over i ≠ j: 0 at a collision; the eigenvalues'
  // own error is ~1e-16/separation (simple) up to ~1e-8 (a Jordan block).
  double separation = 0.0;
  // The energy–Casimir Hessian on the leaf is definite (Lyapunov stable).
  bool definite_energy = false;

  bool stable() const { return verdict == SpectralVerdict::kStable; }
  bool decided() const { return verdict != SpectralVerdict::kUndecided; }
};

// The resolution of the leaf spectrum: real parts |Re λ| ≤ 1e-7·‖J|_T‖ are
// not told from 0, nor are two eigenvalue pairs whose squares z differ by
// less than 4e-7·‖J|_T‖² (then |Re λ| ≤ 1e-7·‖J|_T‖ whichever side of the
// collision the state is). At a double root an error e in the coefficients
// of the polynomial moves z by √e: round-off (~1e-15 relative) and the
// accuracy of the Staude rotations of the one-dimensional root count
// (~1e-16) give ~3e-8, inside the band, so a true collision is recognised as
// one. A state known only to 1e-12 (a Ceres polish) needs a band ≥ √1e-12,
// i.e. a tolerance ≥ 2.5e-7.
inline constexpr double kDefaultStabilityTolerance = 1e-7;

// The spectrum of the linearisation at x, which must be stationary (the
// Casimir argument above holds only at fixed points).
LeafSpectrum LinearStabilityOnLeaf(const Body& body, const State& x,
                                   double tolerance = kDefaultStabilityTolerance);

// The characteristic polynomial λ⁴ + aλ² + b of J|_T, the linearisation on
// the leaf of the stationary state x (see above): a = −½ tr(J|_T²),
// b = det J|_T, in units of 1/time² and 1/time⁴; scale = ‖J|_T‖ (Frobenius).
// The pair roots z = λ² solve z² + az + b = 0: b = 0 puts a pair at 0 (a
// candidate change of stability), a² = 4b with a > 0 makes two imaginary
// pairs collide (a Hamiltonian–Hopf candidate).
struct LeafPolynomial {
  double a = 0.0;
  double b = 0.0;
  double scale = 0.0;
};
LeafPolynomial LeafCharacteristicPolynomial(const Body& body, const State& x);

// One solution of the balance, with what it really is.
struct BalancedSolution {
  Vec3 omega = Vec3::Zero();
  Vec3 gamma = Vec3::Zero();
  double residual = 0.0;  // |K_geo(Ω) + K_ext(Γ)|
  double energy = 0.0;    // H
  SolutionKind kind = SolutionKind::kInstantaneous;
  bool stationary = false;  // Ω(t) ≡ Ω0 for all t: kind is equilibrium or staude
  double drift = 0.0;  // max ‖Ω(t) − Ω0‖ over the accepted steps of t ∈ [0, drift_time]
  std::optional<LeafSpectrum> spectrum;  // stationary solutions only
  // One member of a continuum related by a symmetry of the body (μ = 0, or
  // I1 = I2 with μ ∥ e3 and the like): the rest are its rotations.
  bool representative = false;
};

struct ClassifyOptions {
  // |Ω| ≤ kind_tolerance·ω_ref: an equilibrium; |Γ × Ω| ≤ kind_tolerance·|Ω|:
  // a Staude rotation. Solutions are polished to ~1e-12, so 1e-8 leaves room.
  double kind_tolerance = 1e-8;
  double omega_ref = 1.0;    // frequency scale of the body, > 0 (BodyFrequencyScale)
  double drift_time = 10.0;  // integrate t ∈ [0, drift_time] for the drift, ≥ 0
  IntegratorOptions integrator = {.name = "dopri5"};
  double stability_tolerance = kDefaultStabilityTolerance;

  bool IsValid(std::string* error) const;
};

// √(max(|μ|, tiny)/min I): the natural frequency of the heavy body; 1 for μ = 0.
double BodyFrequencyScale(const Body& body);

// Classifies (Ω, Γ), which should satisfy the balance, and measures its drift.
// For μ = 0 the field does not act: every balanced Ω (a principal axis) stays
// constant whatever Γ, and such a solution is a permanent rotation (`staude`).
BalancedSolution ClassifyBalanced(const Body& body, const Vec3& omega, const Vec3& gamma,
                                  const ClassifyOptions& options);

struct BalanceOptions {
  int num_starts = 32;  // seeded starts (≥ 1)
  // The starts are a pure function of (seed, start index): the seeded
  // stream SeededStream(seed, kSearchStarts, start) (core/counter_rng.h).
  std::uint64_t seed = 1;
  std::optional<double> energy;  // if set, also ask H = energy
  // A start counts when the dimensionless residual rows (BalanceCostFunctor) are
  // all ≤ accept_tolerance after the solve.
  double accept_tolerance = 1e-10;
  // Two solutions are one when max_i |x_a,i − x_b,i| ≤ dedup_tolerance·(1 + |Ω_a|/ω_ref).
  double dedup_tolerance = 1e-7;
  int max_iterations = 200;  // Levenberg–Marquardt iterations per start
  ClassifyOptions classify;  // its omega_ref is set from the body

  bool IsValid(std::string* error) const;
};

struct BalanceResult {
  std::vector<BalancedSolution> solutions;  // distinct, in the order first found
  int starts = 0;                           // starts tried
  int converged = 0;  // starts that reached a solution (before de-duplication)
};

// Multi-start Ceres solve of the balance (and H = h if asked). The balance has
// a 2-dimensional solution set (1-dimensional at fixed energy), so the
// solutions are samples of it; the isolated Staude rotations at an energy are
// found completely by StaudeRotationsAtEnergy (core/staude.h).
bool SolveBalance(const Body& body, const BalanceOptions& options, BalanceResult* result,
                  std::string* error);

namespace internal {

struct PolishedPoint {
  Vec3 omega;
  Vec3 gamma;
  double max_residual;  // max |r_i| of BalanceCostFunctor at the end
};

// Levenberg–Marquardt from (omega, gamma) on R³ × S² (Ceres, autodiff).
PolishedPoint SolveBalanceFrom(const BalanceCostFunctor& residual, const Vec3& omega,
                               const Vec3& gamma, int max_iterations);

// Gauss–Newton on the full system — the residual rows and |Γ|² = 1 on R⁶,
// Γ renormalised after each step — from (omega, gamma), until the step is
// at round-off or after max_iterations steps: quadratic at a regular root,
// linear near a singular one (branches crossing), going nowhere from a point
// that is no root. Returns the iterate of least max residual.
PolishedPoint NewtonPolish(const BalanceCostFunctor& residual, const Vec3& omega, const Vec3& gamma,
                           int max_iterations);

}  // namespace internal
}  // namespace atlas

#endif  // ATLAS_CORE_BALANCE_H_
