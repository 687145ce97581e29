// Staude's permanent rotations of the heavy top, all of them, with their
// linear stability: at one energy level, and as the whole one-parameter family.
//
// A Staude rotation keeps Γ fixed in the body with Ω = ωΓ (docs/model.md). The
// balance (ω²IΓ + μ) × Γ = 0 then says ω²IΓ + μ = κΓ, i.e. (with λ = κ/ω²)
//
//   μ = −ω² (I − λ) Γ.                                                   (★)
//
// So Γ lies on Staude's cone det(e, Ie, μ) = 0, and (★) parametrises every
// rotation with ω ≠ 0 by the pencil parameter λ:
//  - λ not an eigenvalue of I: Γ = −n/|n|, ω² = |n|, n = (I − λ)⁻¹μ
//    (n_i = μ_i/(I_i − λ)). λ runs over the intervals between the poles
//    (the I_i with μ_i ≠ 0), each a "pencil" branch; at a pole Γ → a principal
//    axis and ω → ∞; at λ → ±∞, ω → 0 and Γ → ∓μ/|μ| (the equilibria).
//  - λ = I_v an eigenvalue whose eigenspace E is orthogonal to μ (a zero
//    component of μ, or μ = 0): Γ = −p/s + σ√(1 − |p|²/s²) f with
//    p = (I − I_v)⁺μ, f ∈ E a unit vector and s = ω² ≥ |p|, an "eigenspace"
//    branch, energy H = ½ I_v s + (3/2)⟨μ, p⟩/s.
// With ω = 0 only the equilibria Γ = ±μ/|μ| remain. Every Staude rotation is
// on one of these branches (that is the completeness argument), so the
// rotations at energy H = h are the roots of a function of one variable on
// each branch: on a pencil branch they are counted between consecutive
// extrema of H(λ), where H is monotone and a sign change is exactly one root
// (extrema found from sign changes of dH/dλ on a grid dense near the ends and
// refined by TOMS 748); on an eigenspace branch they solve a quadratic. The
// Ceres multi-start of the full system (balance, Γ × Ω = 0, H = h on R³ × S²)
// is then checked against that count: each of its solutions must be one of
// the roots (StaudeSearch::consistent). A converged start matches a root
// within 10·√accept_tolerance (1e-4 by default): where two branches cross,
// the residual grows only quadratically with the distance from the root, so
// a start converges only to √residual. One that matches none is polished by
// Newton on the full system and matched again: near a crossing the residual
// can grow like the cube of the distance, and a start accepted 2–5e-4 from
// any root is a stall, not a root. Still unmatched, it is kept (and
// reported) only if the polish took it to round-off — a root the 1-D count
// missed — and dropped otherwise.
//
//   atlas::Body body{{2, 2, 1}, {1, 0, 0}};
//   atlas::StaudeOptions options;   // 16 seeded Ceres starts as a cross-check
//   atlas::StaudeSearch found = atlas::StaudeRotationsAtEnergy(body, 1.5, options);
//   for (const atlas::StaudeRotation& r : found.rotations) {
//     std::puts(atlas::SpectralVerdictName(r.spectrum.verdict).data());
//   }
//   atlas::StaudeFamily family = atlas::ContinueStaudeFamily(body, {});
//   for (const atlas::StabilityChange& c : family.changes) {
//     std::printf("%g: %s above\n", c.parameter, c.stable_above ? "stable" : "unstable");
//   }
//
// Symmetric bodies (μ = 0 with equal moments, the Lagrange top I1 = I2 with
// μ ∥ e3, a spherical free body) have continua of rotations related by the
// symmetry; one representative of each is returned, flagged as such.
#ifndef ATLAS_CORE_STAUDE_H_
#define ATLAS_CORE_STAUDE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/balance.h"
#include "core/model.h"

namespace atlas {

// det(e, Ie, μ) = ⟨μ, e × Ie⟩: zero exactly on Staude's cone.
double StaudeConeDeterminant(const Body& body, const Vec3& e);

enum class StaudeBranchType { kPencil, kEigenspace };

// One branch of the Staude family (see the header comment).
struct StaudeBranch {
  StaudeBranchType type = StaudeBranchType::kPencil;
  // kPencil: λ ∈ (lower, upper), either end may be ±∞.
  // kEigenspace: s = ω² ∈ (lower, upper = +∞).
  double lower = 0.0;
  double upper = 0.0;
  double eigenvalue = 0.0;  // kEigenspace: I_v
  Vec3 p = Vec3::Zero();    // kEigenspace: (I − I_v)⁺μ
  Vec3 f = Vec3::Zero();    // kEigenspace: the unit direction in E
  int sign = 1;             // kEigenspace: σ
  bool continuum = false;   // dim E ≥ 2: f stands for a circle or sphere of directions

  std::string Describe() const;  // e.g. "pencil lambda in (2, inf)"
};

// Every branch of the body's Staude family, pencil branches first in
// increasing λ. Empty pencil part for μ = 0.
std::vector<StaudeBranch> StaudeBranches(const Body& body);

// The rotation with ω ≥ 0 at `parameter` (λ or s) on a branch; its mirror
// −Ω is the time-reversed rotation, with the negated spectrum and the same
// stability.
struct StaudePoint {
  Vec3 gamma = Vec3::Zero();
  double omega = 0.0;   // ≥ 0, Ω = ω Γ
  double energy = 0.0;  // H
};
StaudePoint EvaluateStaudeBranch(const Body& body, const StaudeBranch& branch, double parameter);

// dH/d(parameter) along a branch: on a pencil branch H(λ) = (3/2)⟨μ, n⟩/|n| +
// ½λ|n|, on an eigenspace branch H(s) = ½ I_v s + (3/2)⟨μ, p⟩/s. Its zeros at
// H = h are the double roots of the cone root function H − h: the folds,
// where two rotations at the energy h are born or die together.
double StaudeBranchEnergySlope(const Body& body, const StaudeBranch& branch, double parameter);

struct StaudeRotation {
  Vec3 omega = Vec3::Zero();
  Vec3 gamma = Vec3::Zero();
  double energy = 0.0;            // H
  double area = 0.0;              // ⟨IΩ, Γ⟩, the leaf
  int branch = -1;                // index into StaudeBranches(body); −1 for an equilibrium
  double parameter = 0.0;         // λ or s on that branch
  bool equilibrium = false;       // Ω = 0
  bool representative = false;    // one of a symmetric continuum
  double cone_residual = 0.0;     // |det(Γ, IΓ, μ)| / (|IΓ| |μ|), 0 for μ = 0
  double balance_residual = 0.0;  // |K_geo(Ω) + K_ext(Γ)|
  LeafSpectrum spectrum;
};

// The most seeded starts of one search: of a Staude search (num_starts
// below), of atlas balance (BalanceAnalysisOptions::starts, each also a drift
// integration) and of the sweep's balance.starts. Each start is a Ceres solve.
inline constexpr int kMaxBalanceStarts = 100000;

struct StaudeOptions {
  int num_starts = 16;          // seeded Ceres starts of the cross-check (0 = none)
  std::uint64_t seed = 1;       // of the starts: SeededStream(seed, kSearchStarts, start)
  int samples_per_branch = 96;  // interior grid of the 1-D root count, plus 13 decades at each end
  // Same rotation when max_i |x_a,i − x_b,i| ≤ dedup_tolerance·(1 + |Ω|/ω_ref).
  double dedup_tolerance = 1e-7;
  double accept_tolerance = 1e-10;  // Ceres start accepted when every residual row is below
  // An equilibrium is at energy h when |h − H_eq| ≤ equilibrium_tolerance·E_ref.
  double equilibrium_tolerance = 1e-12;
  double stability_tolerance = kDefaultStabilityTolerance;

  bool IsValid(std::string* error) const;
};

struct StaudeSearch {
  std::vector<StaudeRotation> rotations;  // all at H = h, both senses of rotation
  int cone_roots = 0;                     // rotations from the 1-D count (incl. equilibria)
  int multistart_found = 0;               // distinct rotations the Ceres starts reached
  // Of those, not among the cone roots even after a Newton polish, and roots
  // to round-off: rotations the 1-D count missed (then added).
  int multistart_unmatched = 0;
  // Starts Ceres accepted that matched no cone root and that Newton could not
  // polish to round-off: stalls near a root (a crossing of branches), dropped.
  int multistart_dropped = 0;
  bool consistent = true;  // multistart_unmatched == 0
};

// All Staude rotations (and equilibria) with H = h. The body must be valid.
StaudeSearch StaudeRotationsAtEnergy(const Body& body, double energy, const StaudeOptions& options);

struct FamilyOptions {
  int samples_per_branch = 400;  // Chebyshev-spaced, dense near the branch ends
  // Bisection of a change of stability until the bracket in the branch
  // parameter is ≤ bisection_tolerance·(1 + |parameter|).
  double bisection_tolerance = 1e-12;
  double stability_tolerance = kDefaultStabilityTolerance;

  bool IsValid(std::string* error) const;
};

struct FamilyPoint {
  int branch = 0;
  double parameter = 0.0;
  StaudePoint point;
  double area = 0.0;
  SpectralVerdict verdict = SpectralVerdict::kUndecided;  // of LinearStabilityOnLeaf
  SpectrumStructure structure = SpectrumStructure::kSimple;
  double max_abs_real = 0.0;
};

// Between two family points of opposite decided verdicts. An undecided point
// between them (the collision at a Hamiltonian–Hopf threshold or a fold) ends
// the bisection: the change is there, within the resolution of the spectrum.
struct StabilityChange {
  int branch = 0;
  double parameter = 0.0;  // λ or s where the stability flips
  StaudePoint point;
  bool stable_above = false;  // stable for parameters above the change
};

struct StaudeFamily {
  std::vector<StaudeBranch> branches;
  std::vector<FamilyPoint> points;  // per branch, increasing parameter
  std::vector<StabilityChange> changes;
};

// The whole family, continued along each branch of the cone, with energy and
// stability along it and every change of stability between grid points
// located by bisection (undecided points are skipped: a change is between
// the decided points on either side).
StaudeFamily ContinueStaudeFamily(const Body& body, const FamilyOptions& options);

// The family as CSV: a header row, then one row per point; `stable` is 1, 0,
// or empty where undecided, `verdict` and `structure` name them. The caller
// writes it (atlas balance --family, atomically).
std::string StaudeFamilyCsv(const StaudeFamily& family);

}  // namespace atlas

#endif  // ATLAS_CORE_STAUDE_H_
