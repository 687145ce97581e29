// The minimum-effort control of the GCCT benchmark (docs/model.md), by direct
// multiple shooting solved with Ceres.
//
//   minimise  ∫₀ᵀ |u|² dt   subject to  x' = f(x, u),  x(0) = x_fam(θ0),  x(T) = x_fam(θ1).
//
// Transcription: N mesh intervals of length h = T/N; u piecewise linear
// between node values u_0..u_N (so ∫|u|² = Σ h/3 (|u_k|² + u_k·u_{k+1} +
// |u_{k+1}|²) exactly, and ∫|u'|² is finite); node states x_1..x_{N−1} free;
// on each interval the flow Φ_k(x_k, u_k, u_{k+1}) is `substeps` steps of
// ControlledRk4Step (core/control.h) — the same arithmetic the evaluation
// uses, differentiated by ceres::Jet. Constraints: the defects
// x_{k+1} − Φ_k = 0 (k < N−1) and, at T, the five coordinates of Φ_{N−1} −
// x_target that |Γ| = 1 leaves (Ω, and Γ on the target's tangent plane; the
// sixth, |Γ|, is conserved by the flow and only drifts by RK4's error).
//
// Ceres solves unconstrained least squares, so the constraints are imposed
// by the method of multipliers (augmented Lagrangian): each outer iteration
// minimises ½∫|u|² + Σ ρ/2 |c + λ/ρ|² with Levenberg–Marquardt, then
// λ ← λ + ρc, until ‖c‖∞ ≤ constraint_tolerance. At the inner minimum the
// Ceres gradient equals ∇_z L(z, λ_new) = ∇(½∫|u|²) + Jᵀλ_new, the
// stationarity part of the KKT conditions: that is `kkt_stationarity`.
// The initial guess is the GCCT reference path (core/control.h), so the
// result is a local extremal (a cold start from rest finds the same one on
// the benchmark, see the tests). Example:
//
//   atlas::ControlManoeuvre manoeuvre;
//   atlas::OptimalControlOptions options;     // N = 50, 16 RK4 steps each
//   atlas::OptimalControlResult opt;
//   std::string error;
//   if (!atlas::SolveMinimumEffort(manoeuvre, options, &opt, &error)) { /* bad input */ }
//   atlas::PiecewiseLinearController u(manoeuvre.duration, opt.torque_nodes);
#ifndef ATLAS_CORE_OPTIMAL_CONTROL_H_
#define ATLAS_CORE_OPTIMAL_CONTROL_H_

#include <string>
#include <vector>

#include "core/control.h"
#include "core/model.h"

namespace atlas {

struct OptimalControlOptions {
  int intervals = 50;                   // N
  int substeps = 16;                    // RK4 steps per interval
  double penalty = 1e4;                 // ρ of the augmented Lagrangian
  int max_outer_iterations = 12;        // multiplier updates
  int max_inner_iterations = 200;       // Levenberg–Marquardt iterations per outer step
  double constraint_tolerance = 1e-11;  // ‖c‖∞ to stop at
  // Start from the GCCT reference path and its torque (true), or from u = 0
  // with every node state at the start, x_k = x_fam(θ0) (false): a check
  // that the extremal does not depend on the warm start.
  bool warm_start_on_family = true;

  bool IsValid(std::string* error) const;
};

struct OptimalControlResult {
  bool converged = false;           // ‖c‖∞ ≤ constraint_tolerance
  std::vector<Vec3> torque_nodes;   // u_0..u_N at t_k = k·T/N
  std::vector<State> state_nodes;   // x_0..x_{N−1}, and x_N = Φ_{N−1}
  double effort = 0;                // the transcribed ∫|u|² dt
  double kkt_stationarity = 0;      // ‖∇_z L‖∞ at the last inner minimum
  double effort_gradient = 0;       // ‖∇_z ½∫|u|²‖∞ there, the scale of the former
  double constraint_violation = 0;  // ‖c‖∞
  int outer_iterations = 0;
  int inner_iterations = 0;   // Levenberg–Marquardt iterations, all outer steps
  std::string solver_report;  // Ceres BriefReport of the last inner solve
};

// False (with a one-line reason) only for invalid input; a solve that stops
// short of the tolerance returns true with converged = false.
bool SolveMinimumEffort(const ControlManoeuvre& manoeuvre, const OptimalControlOptions& options,
                        OptimalControlResult* result, std::string* error);

}  // namespace atlas

#endif  // ATLAS_CORE_OPTIMAL_CONTROL_H_
