// Exact curves over the atlas plane (x, y) = (I2/I1, I3/I1) at a fixed
// energy h, along which one Staude rotation folds or may change stability.
//
// A rotation on a branch of Staude's cone (core/staude.h) is fixed by the
// branch parameter t (λ on a pencil branch, s = ω² on an eigenspace one) and
// by the body, here the body of the panel at (x, y). At the energy h it
// satisfies the balance in the Staude solver's one-variable form, the cone
// root function E(x, y, t) = H(t; x, y) − h = 0. A curve is where a test
// function T(x, y, t) vanishes too:
//
//   fold                  T = dH/dt            a double root of E: two rotations
//                                              at h are born or die together;
//   stability candidate   T = b                a pair of λ⁴ + aλ² + b at 0;
//   Hamiltonian–Hopf      T = a² − 4b (a > 0)  two imaginary pairs collide.
//
// b = 0 is necessary for a change of stability, not sufficient (the verdict
// needs a, b and a² − 4b together, core/balance.h). E and T are made
// dimensionless (by |h| + |μ|, the moment I1 and ‖J|_T‖⁴), which leaves their
// zeros where they are. The zero set of (E, T) is a curve in (x, y, t);
// it is refined by Newton (RefineCurvePoint) and followed by pseudo-arclength
// continuation (TraceCurve) with its own step control, to the panel's edge or
// round to its start. The partial derivatives are central differences, so a
// Newton step is only nearly exact; the residuals are exact and are what a
// vertex is accepted on.
//
//   atlas::CurveProblem problem;
//   problem.panel = {.mu = {1, 0, 0}, .energy = 1.5};  // x ∈ [0.1, 3], y ∈ [0.05, 2]
//   problem.kind = atlas::CurveKind::kStabilityCandidate;  // the pencil branch by default
//   atlas::TracedCurve curve = atlas::TraceCurve(problem, {1.21, 0.5, 1.2}, {});
//   for (const atlas::CurveVertex& v : curve.vertices) {
//     std::printf("%g %g\n", v.point.x, v.point.y);
//   }
#ifndef ATLAS_CORE_STAUDE_CURVES_H_
#define ATLAS_CORE_STAUDE_CURVES_H_

#include <cmath>
#include <optional>
#include <string_view>
#include <vector>

#include "core/model.h"
#include "core/staude.h"

namespace atlas {

// A panel of the atlas: bodies I = I1·(1, x, y) with one μ, at one energy,
// over a rectangle of (x, y) (positive).
struct CurvePanel {
  double inertia1 = 1.0;
  Vec3 mu = Vec3::UnitX();
  double energy = 0.0;
  double x_min = 0.1, x_max = 3.0;  // the default atlas's ranges (data/default.toml)
  double y_min = 0.05, y_max = 2.0;

  bool Contains(double x, double y) const {
    return x >= x_min && x <= x_max && y >= y_min && y <= y_max;
  }
};

Body PanelBody(const CurvePanel& panel, double x, double y);

// Which branch of the cone the rotation is on, in a form that does not
// depend on (x, y): a pencil rotation is fixed by λ alone (Γ = −n/|n|,
// n_i = μ_i/(I_i − λ)); an eigenspace one by the axis k with μ_k = 0
// (λ = I_k), the sign σ and s = ω².
struct RotationBranch {
  StaudeBranchType type = StaudeBranchType::kPencil;
  int axis = 0;  // kEigenspace
  int sign = 1;  // kEigenspace: σ
};

// The branch of the body's Staude branches `branch` as a RotationBranch.
RotationBranch RotationBranchOf(const StaudeBranch& branch);

// The StaudeBranch of `branch` for `body`; nullopt for an eigenspace branch
// whose axis is not a simple eigenvalue orthogonal to μ at this body.
std::optional<StaudeBranch> StaudeBranchAt(const Body& body, const RotationBranch& branch);

enum class CurveKind { kFold, kStabilityCandidate, kHamiltonianHopf };
std::string_view CurveKindName(
    CurveKind kind);  // "fold", "stability_candidate", "hamiltonian_hopf"

struct CurveProblem {
  CurvePanel panel;
  RotationBranch branch;
  CurveKind kind = CurveKind::kStabilityCandidate;
};

// A point (x, y, t) of the extended space.
struct CurvePoint {
  double x = 0.0, y = 0.0, parameter = 0.0;
};

// The rotation at a point and what the curve is made of there.
struct CurveEvaluation {
  bool valid = false;            // the rotation exists (ω > 0, finite, off the poles)
  double energy_residual = NAN;  // E, dimensionless
  double test_residual = NAN;    // T, dimensionless
  LeafPolynomial leaf;           // a, b of the rotation's leaf polynomial
  double energy_slope = NAN;     // dH/dt
  StaudePoint rotation;          // Γ, ω ≥ 0, H
};
CurveEvaluation EvaluateCurve(const CurveProblem& problem, const CurvePoint& point);

struct CurveVertex {
  CurvePoint point;
  CurveEvaluation at;
};

struct CurveOptions {
  // Newton reaches max(|E|, |T|) ≤ residual_tolerance (dimensionless) within
  // max_newton_steps or fails, and then takes one more step, which puts
  // the vertex at round-off.
  double residual_tolerance = 1e-12;
  int max_newton_steps = 12;
  // Arclength steps in (x, y, t): first, least and most.
  double initial_step = 0.01;
  double min_step = 1e-7;
  double max_step = 0.05;
  // A step is retaken shorter when the tangent turns by more than this
  // (radians) or Newton needs more than 4 steps; lengthened by 1.5 after an
  // easy one (≤ 2 Newton steps, turn ≤ a quarter of it).
  double max_turn = 0.1;
  int max_vertices = 20000;
};

enum class CurveEnd {
  kPanelEdge,  // left the panel: the last vertex is on its edge
  kClosed,     // came back to its start: the last vertex is the first
  // Hamiltonian–Hopf: a reaches 0 (and b with it), beyond which the collision
  // is of real pairs; the last vertex is that point, to round-off in arclength.
  kConditionLost,
  kStepTooSmall,  // Newton failed even at min_step (a pole, a singular point)
  kVertexLimit,   // max_vertices
};
std::string_view CurveEndName(CurveEnd end);

struct TracedCurve {
  CurveProblem problem;
  std::vector<CurveVertex> vertices;              // in order along the curve
  CurveEnd start_end = CurveEnd::kStepTooSmall;   // how the curve ends before its first vertex
  CurveEnd finish_end = CurveEnd::kStepTooSmall;  // and after its last
  bool closed() const { return finish_end == CurveEnd::kClosed; }
};

// Newton from `guess` on (E, T) = 0, with the least-norm step of the 2×3
// Jacobian (the nearest point of the curve, to first order); nullopt if it
// does not reach residual_tolerance.
std::optional<CurveVertex> RefineCurvePoint(const CurveProblem& problem, const CurvePoint& guess,
                                            const CurveOptions& options);

// The curve through the refined `seed`, followed both ways by
// pseudo-arclength continuation. Empty if the seed does not refine, or
// refines (for a Hamiltonian–Hopf curve) onto a point with a ≤ 0.
TracedCurve TraceCurve(const CurveProblem& problem, const CurvePoint& seed,
                       const CurveOptions& options);

// Where the traced curve crosses the line x = value (axis 0) or y = value
// (axis 1): Newton on (E, T, coordinate − value) from the vertices of each
// segment that straddles it, one per crossing, in curve order.
std::vector<CurveVertex> CurveCrossings(const TracedCurve& curve, int axis, double value,
                                        const CurveOptions& options);

// Every curve of the panel on its grid of cell centres (the sweep's centres,
// passed in: core/ does not read the sweep's config). At each centre the
// rotations at the panel's energy are the solver's cone roots
// (StaudeRotationsAtEnergy without Ceres starts), grouped by branch: an
// eigenspace branch by its axis and sign, a pencil branch by the two poles
// (axes) that bound it, so that roots on different branches are never
// compared. Between neighbouring centres, on one branch with the same number
// of roots, the k-th roots (in t) are compared: a sign change of b or of
// a² − 4b seeds that curve at the midpoint. A branch whose number of roots
// changes seeds a fold at the closest pair of roots of the centre with more.
// Each seed is refined and, unless it lies on a curve already traced (of its
// kind and branch), traced. Continuum branches are skipped.
struct PanelCurves {
  std::vector<TracedCurve> curves;
  int seeds = 0;              // sign changes and count changes found
  int seeds_on_traced = 0;    // skipped: already on a traced curve
  int seeds_not_refined = 0;  // Newton did not reach the curve, off the panel, or a ≤ 0 for a²=4b
};
PanelCurves TracePanelCurves(const CurvePanel& panel, const std::vector<double>& x_centres,
                             const std::vector<double>& y_centres, const CurveOptions& options);

}  // namespace atlas

#endif  // ATLAS_CORE_STAUDE_CURVES_H_
