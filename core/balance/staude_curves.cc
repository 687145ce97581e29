#include "core/staude_curves.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "core/balance.h"

namespace atlas {
namespace {

using Point3 = Eigen::Vector3d;

// Halvings of a Newton step before it is taken as it is (2⁻¹⁰ of it).
constexpr int kMaxHalvings = 10;

Point3 ToVector(const CurvePoint& p) { return {p.x, p.y, p.parameter}; }
CurvePoint ToPoint(const Point3& v) { return {v[0], v[1], v[2]}; }

// (E, T) at v, and whether the rotation exists there.
bool Residuals(const CurveProblem& problem, const Point3& v, Eigen::Vector2d* residual,
               CurveEvaluation* evaluation = nullptr) {
  const CurveEvaluation at = EvaluateCurve(problem, ToPoint(v));
  if (evaluation) *evaluation = at;
  if (!at.valid) return false;
  *residual << at.energy_residual, at.test_residual;
  return true;
}

// ∂(E, T)/∂(x, y, t) by central differences, steps of 1e-6 relative: a
// truncation error ~1e-12 and a round-off one ~1e-10 of the derivatives,
// which slows Newton's convergence only to a contraction of ~1e-10.
bool ResidualJacobian(const CurveProblem& problem, const Point3& v,
                      Eigen::Matrix<double, 2, 3>* jacobian) {
  for (int j = 0; j < 3; ++j) {
    const double step = 1e-6 * (1.0 + std::abs(v[j]));
    Point3 plus = v, minus = v;
    plus[j] += step;
    minus[j] -= step;
    Eigen::Vector2d r_plus, r_minus;
    if (!Residuals(problem, plus, &r_plus) || !Residuals(problem, minus, &r_minus)) return false;
    jacobian->col(j) = (r_plus - r_minus) / (2.0 * step);
  }
  return jacobian->allFinite();
}

// The unit tangent of the curve: the null vector of the 2×3 Jacobian, the
// cross product of its rows.
std::optional<Point3> Tangent(const CurveProblem& problem, const Point3& v) {
  Eigen::Matrix<double, 2, 3> jacobian;
  if (!ResidualJacobian(problem, v, &jacobian)) return std::nullopt;
  const Point3 t = Point3(jacobian.row(0)).cross(Point3(jacobian.row(1)));
  const double norm = t.norm();
  if (!(norm > 0) || !std::isfinite(norm)) return std::nullopt;
  return t / norm;
}

struct NewtonResult {
  Point3 v;
  CurveEvaluation at;
  int steps = 0;
  bool converged = false;
};

// Newton on (E, T) = 0 plus an optional third row: the arclength condition
// ⟨v − predictor, tangent⟩ = 0, or a coordinate fixed to a value. Without
// it, the least-norm step of the 2×3 system.
struct ExtraRow {
  Point3 normal;  // the row
  double offset;  // the row is ⟨normal, v⟩ − offset
};

NewtonResult Newton(const CurveProblem& problem, Point3 v, const std::optional<ExtraRow>& extra,
                    const CurveOptions& options) {
  NewtonResult result;
  double best = HUGE_VAL;  // the largest residual at the accepted iterate
  for (int step = 0;; ++step) {
    Eigen::Vector2d residual;
    CurveEvaluation at;
    const bool valid = Residuals(problem, v, &residual, &at);
    const double extra_residual = extra ? extra->normal.dot(v) - extra->offset : 0.0;
    const double largest =
        valid ? std::max(residual.cwiseAbs().maxCoeff(), std::abs(extra_residual)) : HUGE_VAL;
    if (result.converged) {
      // One more step after reaching the tolerance: quadratic convergence
      // takes a residual of 1e-12 to round-off, and the vertex to ~1e-15
      // instead of 1e-12/|∇T|. Kept only if it did not make things worse.
      if (largest <= best) {
        result.v = v;
        result.at = at;
      }
      return result;
    }
    if (!valid) return result;
    if (largest <= options.residual_tolerance) {
      result.v = v;
      result.at = at;
      result.steps = step;
      result.converged = true;
      best = largest;
    } else if (step >= options.max_newton_steps) {
      return result;
    }
    Eigen::Matrix<double, 2, 3> jacobian;
    if (!ResidualJacobian(problem, v, &jacobian)) return result;
    Point3 delta;
    if (extra) {
      Eigen::Matrix3d full;
      full << jacobian, extra->normal.transpose();
      const Eigen::Vector3d rhs(residual[0], residual[1], extra_residual);
      delta = full.partialPivLu().solve(rhs);
    } else {
      // Least norm: δ = Jᵀ(JJᵀ)⁻¹r.
      delta = jacobian.transpose() * (jacobian * jacobian.transpose()).ldlt().solve(residual);
    }
    if (!delta.allFinite()) return result;
    // Backtracking: the full step unless it does not lower the largest
    // residual, then halves of it. Near the curve the full step is taken
    // (quadratic convergence); from a seed a cell away, Newton's full step
    // can overshoot onto a larger residual, or past a pole.
    double fraction = 1.0;
    for (int halving = 0; halving < kMaxHalvings; ++halving, fraction *= 0.5) {
      const Point3 trial = v - fraction * delta;
      Eigen::Vector2d trial_residual;
      if (!Residuals(problem, trial, &trial_residual)) continue;
      const double trial_extra = extra ? extra->normal.dot(trial) - extra->offset : 0.0;
      if (std::max(trial_residual.cwiseAbs().maxCoeff(), std::abs(trial_extra)) < largest) break;
    }
    v -= fraction * delta;
  }
}

CurveVertex MakeVertex(const NewtonResult& newton) { return {ToPoint(newton.v), newton.at}; }

// The point of the curve on the panel's edge between an inside vertex and
// an outside one: the edge crossed first along the chord, then Newton with
// that coordinate fixed.
std::optional<CurveVertex> EdgePoint(const CurveProblem& problem, const Point3& inside,
                                     const Point3& outside, const CurveOptions& options) {
  const CurvePanel& panel = problem.panel;
  const double bounds[2][2] = {{panel.x_min, panel.x_max}, {panel.y_min, panel.y_max}};
  double first = HUGE_VAL;
  int axis = -1;
  double value = 0.0;
  for (int k = 0; k < 2; ++k) {
    for (double bound : bounds[k]) {
      const double span = outside[k] - inside[k];
      if (span == 0.0) continue;
      const double fraction = (bound - inside[k]) / span;
      if (fraction >= 0.0 && fraction <= 1.0 && fraction < first) {
        first = fraction;
        axis = k;
        value = bound;
      }
    }
  }
  if (axis < 0) return std::nullopt;
  const Point3 guess = inside + first * (outside - inside);
  const NewtonResult newton = Newton(problem, guess, ExtraRow{Point3::Unit(axis), value}, options);
  if (!newton.converged) return std::nullopt;
  return MakeVertex(newton);
}

// Where a Hamiltonian–Hopf curve reaches a = 0 (and with a² = 4b also
// b = 0: a quadruple zero, where the curve meets the curves b = 0), between
// `from` (a > 0) and the corrected point `step` along `tangent` (a ≤ 0):
// bisection of the arclength step, each probe corrected onto the curve,
// until the bracket is at round-off. The vertex on the a > 0 side.
std::optional<CurveVertex> ConditionEnd(const CurveProblem& problem, const Point3& from,
                                        const Point3& tangent, double step,
                                        const CurveOptions& options) {
  double lo = 0.0, hi = step;
  std::optional<CurveVertex> end;
  while (hi - lo > 1e-14 * (1.0 + from.norm())) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    const Point3 predictor = from + mid * tangent;
    const NewtonResult newton =
        Newton(problem, predictor, ExtraRow{tangent, tangent.dot(predictor)}, options);
    if (!newton.converged) break;
    if (newton.at.leaf.a > 0) {
      lo = mid;
      end = MakeVertex(newton);
    } else {
      hi = mid;
    }
  }
  return end;
}

// Follows the curve from `start` in the direction of `direction` until an
// end; appends the vertices after `start` to `out`.
CurveEnd Follow(const CurveProblem& problem, const CurveVertex& start, Point3 direction,
                const CurveOptions& options, std::vector<CurveVertex>* out) {
  const Point3 origin = ToVector(start.point);
  Point3 v = origin;
  Point3 tangent = direction;
  double step = options.initial_step;
  double travelled = 0.0;
  while (static_cast<int>(out->size()) < options.max_vertices) {
    if (step < options.min_step) return CurveEnd::kStepTooSmall;
    const Point3 predictor = v + step * tangent;
    const NewtonResult newton =
        Newton(problem, predictor, ExtraRow{tangent, tangent.dot(predictor)}, options);
    std::optional<Point3> next_tangent;
    if (newton.converged) next_tangent = Tangent(problem, newton.v);
    if (!newton.converged || !next_tangent) {
      step *= 0.5;
      continue;
    }
    if (next_tangent->dot(tangent) < 0) *next_tangent = -*next_tangent;
    const double turn = std::acos(std::clamp(next_tangent->dot(tangent), -1.0, 1.0));
    if (turn > options.max_turn || newton.steps > 4) {
      step *= 0.5;
      continue;
    }
    const Point3 previous = v;
    v = newton.v;
    travelled += (v - previous).norm();
    if (!problem.panel.Contains(v[0], v[1])) {
      const std::optional<CurveVertex> edge = EdgePoint(problem, previous, v, options);
      if (edge) out->push_back(*edge);
      return edge ? CurveEnd::kPanelEdge : CurveEnd::kStepTooSmall;
    }
    if (problem.kind == CurveKind::kHamiltonianHopf && !(newton.at.leaf.a > 0)) {
      const std::optional<CurveVertex> end =
          ConditionEnd(problem, previous, tangent, step, options);
      if (end) out->push_back(*end);
      return CurveEnd::kConditionLost;
    }
    // Back at the start, having gone round: the chord to the start is
    // shorter than this step and points along the way we go.
    if (travelled > 4.0 * step && (origin - v).norm() <= step &&
        (origin - v).dot(*next_tangent) > 0) {
      out->push_back(start);
      return CurveEnd::kClosed;
    }
    out->push_back(MakeVertex(newton));
    tangent = *next_tangent;
    if (newton.steps <= 2 && turn <= 0.25 * options.max_turn) {
      step = std::min(1.5 * step, options.max_step);
    }
  }
  return CurveEnd::kVertexLimit;
}

// A branch of the cone in a form comparable between bodies: the type and,
// for a pencil branch, the axes of its bounding poles (−1 for ±∞), for an
// eigenspace branch its axis and sign.
using BranchKey = std::tuple<int, int, int>;

int PoleAxis(const Body& body, double pole) {
  if (!std::isfinite(pole)) return -1;
  for (int i = 0; i < 3; ++i) {
    if (body.mu[i] != 0.0 && body.inertia[i] == pole) return i;
  }
  return -1;
}

BranchKey KeyOf(const Body& body, const StaudeBranch& branch) {
  if (branch.type == StaudeBranchType::kPencil) {
    return {0, PoleAxis(body, branch.lower), PoleAxis(body, branch.upper)};
  }
  const RotationBranch rotation = RotationBranchOf(branch);
  return {1, rotation.axis, rotation.sign};
}

// One cone root at a centre: its parameter and leaf polynomial.
struct CentreRoot {
  double parameter;
  LeafPolynomial leaf;
};
struct CentreRoots {
  std::map<BranchKey, std::vector<CentreRoot>> by_branch;  // increasing parameter
  std::map<BranchKey, RotationBranch> branches;
};

CentreRoots RootsAtCentre(const CurvePanel& panel, double x, double y) {
  CentreRoots out;
  const Body body = PanelBody(panel, x, y);
  StaudeOptions options;
  options.num_starts = 0;  // the 1-D count alone: the roots are what the curves continue
  const StaudeSearch search = StaudeRotationsAtEnergy(body, panel.energy, options);
  const std::vector<StaudeBranch> branches = StaudeBranches(body);
  for (const StaudeRotation& r : search.rotations) {
    if (r.equilibrium || r.branch < 0) continue;
    const StaudeBranch& branch = branches[static_cast<std::size_t>(r.branch)];
    if (branch.continuum) continue;
    const BranchKey key = KeyOf(body, branch);
    std::vector<CentreRoot>& roots = out.by_branch[key];
    // ±Ω share the parameter: one root each.
    const bool seen = std::any_of(roots.begin(), roots.end(), [&](const CentreRoot& c) {
      return std::abs(c.parameter - r.parameter) <= 1e-12 * (1.0 + std::abs(r.parameter));
    });
    if (seen) continue;
    const StaudePoint point = EvaluateStaudeBranch(body, branch, r.parameter);
    roots.push_back({r.parameter, LeafCharacteristicPolynomial(
                                      body, MakeState(point.omega * point.gamma, point.gamma))});
    out.branches[key] = RotationBranchOf(branch);
  }
  for (auto& [key, roots] : out.by_branch) {
    std::sort(roots.begin(), roots.end(),
              [](const CentreRoot& p, const CentreRoot& q) { return p.parameter < q.parameter; });
  }
  return out;
}

double TestValue(CurveKind kind, const LeafPolynomial& leaf) {
  return kind == CurveKind::kStabilityCandidate ? leaf.b : leaf.a * leaf.a - 4.0 * leaf.b;
}

struct Seed {
  CurveProblem problem;
  CurvePoint guess;
};

// The seeds between two neighbouring centres.
void SeedsBetween(const CurvePanel& panel, const CentreRoots& p, double px, double py,
                  const CentreRoots& q, double qx, double qy, std::vector<Seed>* seeds) {
  const double mx = 0.5 * (px + qx), my = 0.5 * (py + qy);
  for (const auto& [key, p_roots] : p.by_branch) {
    const auto found = q.by_branch.find(key);
    const std::vector<CentreRoot> none;
    const std::vector<CentreRoot>& q_roots = found == q.by_branch.end() ? none : found->second;
    const RotationBranch branch = p.branches.at(key);
    if (p_roots.size() == q_roots.size()) {
      for (std::size_t k = 0; k < p_roots.size(); ++k) {
        for (CurveKind kind : {CurveKind::kStabilityCandidate, CurveKind::kHamiltonianHopf}) {
          const double tp = TestValue(kind, p_roots[k].leaf), tq = TestValue(kind, q_roots[k].leaf);
          if ((tp < 0) == (tq < 0)) continue;
          seeds->push_back({{panel, branch, kind},
                            {mx, my, 0.5 * (p_roots[k].parameter + q_roots[k].parameter)}});
        }
      }
      continue;
    }
    // The count changed: a pair was born or died, nearest where its two
    // roots are closest, at the centre with more of them.
    const bool p_more = p_roots.size() > q_roots.size();
    const std::vector<CentreRoot>& more = p_more ? p_roots : q_roots;
    if (more.size() < 2) continue;
    std::size_t closest = 1;
    for (std::size_t k = 2; k < more.size(); ++k) {
      if (more[k].parameter - more[k - 1].parameter <
          more[closest].parameter - more[closest - 1].parameter) {
        closest = k;
      }
    }
    seeds->push_back({{panel, branch, CurveKind::kFold},
                      {p_more ? px : qx, p_more ? py : qy,
                       0.5 * (more[closest].parameter + more[closest - 1].parameter)}});
  }
}

bool SameBranch(const RotationBranch& a, const RotationBranch& b) {
  return a.type == b.type &&
         (a.type == StaudeBranchType::kPencil || (a.axis == b.axis && a.sign == b.sign));
}

// Whether the refined point is on a traced curve of its kind and branch: a
// crossing of that curve with the line x = point.x or y = point.y is the
// point, to the Newton tolerance's reach. Both lines, since near a turn of
// the curve in x the crossing with x = point.x is ill-conditioned (Newton
// lands on another point of the curve near the turn).
bool OnTracedCurve(const std::vector<TracedCurve>& curves, const CurveProblem& problem,
                   const CurvePoint& point, const CurveOptions& options) {
  for (const TracedCurve& curve : curves) {
    if (curve.problem.kind != problem.kind || !SameBranch(curve.problem.branch, problem.branch)) {
      continue;
    }
    for (int axis = 0; axis < 2; ++axis) {
      for (const CurveVertex& c :
           CurveCrossings(curve, axis, axis == 0 ? point.x : point.y, options)) {
        if (std::abs(c.point.x - point.x) <= 1e-7 * (1.0 + std::abs(point.x)) &&
            std::abs(c.point.y - point.y) <= 1e-7 * (1.0 + std::abs(point.y)) &&
            std::abs(c.point.parameter - point.parameter) <=
                1e-7 * (1.0 + std::abs(point.parameter))) {
          return true;
        }
      }
    }
  }
  return false;
}

}  // namespace

Body PanelBody(const CurvePanel& panel, double x, double y) {
  return {panel.inertia1 * Vec3(1.0, x, y), panel.mu};
}

RotationBranch RotationBranchOf(const StaudeBranch& branch) {
  RotationBranch out;
  out.type = branch.type;
  if (branch.type == StaudeBranchType::kEigenspace) {
    branch.f.cwiseAbs().maxCoeff(&out.axis);
    out.sign = branch.sign;
  }
  return out;
}

std::optional<StaudeBranch> StaudeBranchAt(const Body& body, const RotationBranch& branch) {
  StaudeBranch out;
  out.type = branch.type;
  if (branch.type == StaudeBranchType::kPencil) return out;
  const int k = branch.axis;
  if (k < 0 || k > 2 || body.mu[k] != 0.0) return std::nullopt;
  out.eigenvalue = body.inertia[k];
  for (int i = 0; i < 3; ++i) {
    if (i == k || body.mu[i] == 0.0) continue;
    const double gap = body.inertia[i] - out.eigenvalue;
    if (gap == 0.0) return std::nullopt;  // a double eigenvalue not orthogonal to μ
    out.p[i] = body.mu[i] / gap;
  }
  out.lower = out.p.norm();
  out.upper = HUGE_VAL;
  out.f = Vec3::Unit(k);
  out.sign = branch.sign;
  return out;
}

std::string_view CurveKindName(CurveKind kind) {
  switch (kind) {
    case CurveKind::kFold:
      return "fold";
    case CurveKind::kStabilityCandidate:
      return "stability_candidate";
    case CurveKind::kHamiltonianHopf:
      return "hamiltonian_hopf";
  }
  return "fold";
}

std::string_view CurveEndName(CurveEnd end) {
  switch (end) {
    case CurveEnd::kPanelEdge:
      return "panel_edge";
    case CurveEnd::kClosed:
      return "closed";
    case CurveEnd::kConditionLost:
      return "condition_lost";
    case CurveEnd::kStepTooSmall:
      return "step_too_small";
    case CurveEnd::kVertexLimit:
      return "vertex_limit";
  }
  return "step_too_small";
}

CurveEvaluation EvaluateCurve(const CurveProblem& problem, const CurvePoint& point) {
  CurveEvaluation at;
  if (!(point.x > 0) || !(point.y > 0)) return at;
  const Body body = PanelBody(problem.panel, point.x, point.y);
  const std::optional<StaudeBranch> branch = StaudeBranchAt(body, problem.branch);
  if (!branch) return at;
  if (branch->type == StaudeBranchType::kEigenspace && !(point.parameter >= branch->lower)) {
    return at;  // s < |p|: no rotation on this branch
  }
  at.rotation = EvaluateStaudeBranch(body, *branch, point.parameter);
  if (!(at.rotation.omega > 0) || !std::isfinite(at.rotation.energy)) return at;
  at.energy_slope = StaudeBranchEnergySlope(body, *branch, point.parameter);
  at.leaf = LeafCharacteristicPolynomial(
      body, MakeState(at.rotation.omega * at.rotation.gamma, at.rotation.gamma));
  const double energy_scale = std::abs(problem.panel.energy) + problem.panel.mu.norm();
  const double leaf_scale = std::pow(at.leaf.scale, 4);
  at.energy_residual = (at.rotation.energy - problem.panel.energy) / energy_scale;
  switch (problem.kind) {
    case CurveKind::kFold:
      at.test_residual = at.energy_slope * problem.panel.inertia1 / energy_scale;
      break;
    case CurveKind::kStabilityCandidate:
      at.test_residual = at.leaf.b / leaf_scale;
      break;
    case CurveKind::kHamiltonianHopf:
      at.test_residual = (at.leaf.a * at.leaf.a - 4.0 * at.leaf.b) / leaf_scale;
      break;
  }
  at.valid = std::isfinite(at.energy_residual) && std::isfinite(at.test_residual) &&
             std::isfinite(at.leaf.a) && leaf_scale > 0;
  return at;
}

std::optional<CurveVertex> RefineCurvePoint(const CurveProblem& problem, const CurvePoint& guess,
                                            const CurveOptions& options) {
  const NewtonResult newton = Newton(problem, ToVector(guess), std::nullopt, options);
  if (!newton.converged) return std::nullopt;
  return MakeVertex(newton);
}

TracedCurve TraceCurve(const CurveProblem& problem, const CurvePoint& seed,
                       const CurveOptions& options) {
  TracedCurve curve;
  curve.problem = problem;
  const std::optional<CurveVertex> start = RefineCurvePoint(problem, seed, options);
  if (!start) return curve;
  // a² = 4b with a ≤ 0 is a collision of real pairs (or of zeros), not a
  // Hamiltonian–Hopf one: no curve of that kind passes there.
  if (problem.kind == CurveKind::kHamiltonianHopf && !(start->at.leaf.a > 0)) return curve;
  const std::optional<Point3> tangent = Tangent(problem, ToVector(start->point));
  if (!tangent) {
    curve.vertices.push_back(*start);
    return curve;
  }
  std::vector<CurveVertex> forward, backward;
  curve.finish_end = Follow(problem, *start, *tangent, options, &forward);
  if (curve.finish_end == CurveEnd::kClosed) {
    curve.start_end = CurveEnd::kClosed;
  } else {
    curve.start_end = Follow(problem, *start, -*tangent, options, &backward);
  }
  curve.vertices.assign(backward.rbegin(), backward.rend());
  curve.vertices.push_back(*start);
  curve.vertices.insert(curve.vertices.end(), forward.begin(), forward.end());
  return curve;
}

std::vector<CurveVertex> CurveCrossings(const TracedCurve& curve, int axis, double value,
                                        const CurveOptions& options) {
  std::vector<CurveVertex> crossings;
  if (axis < 0 || axis > 1) return crossings;
  auto coordinate = [axis](const CurveVertex& v) { return axis == 0 ? v.point.x : v.point.y; };
  for (std::size_t k = 1; k < curve.vertices.size(); ++k) {
    const double lo = coordinate(curve.vertices[k - 1]) - value;
    const double hi = coordinate(curve.vertices[k]) - value;
    if (lo == 0.0) {
      if (k == 1) crossings.push_back(curve.vertices[0]);
      continue;
    }
    if (hi != 0.0 && (lo < 0) == (hi < 0)) continue;
    const Point3 a = ToVector(curve.vertices[k - 1].point);
    const Point3 b = ToVector(curve.vertices[k].point);
    const Point3 guess = hi == 0.0 ? b : a + (lo / (lo - hi)) * (b - a);
    const NewtonResult newton =
        Newton(curve.problem, guess, ExtraRow{Point3::Unit(axis), value}, options);
    if (newton.converged) crossings.push_back(MakeVertex(newton));
  }
  return crossings;
}

PanelCurves TracePanelCurves(const CurvePanel& panel, const std::vector<double>& x_centres,
                             const std::vector<double>& y_centres, const CurveOptions& options) {
  const std::size_t nx = x_centres.size(), ny = y_centres.size();
  std::vector<CentreRoots> roots(nx * ny);
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      roots[j * nx + i] = RootsAtCentre(panel, x_centres[i], y_centres[j]);
    }
  }
  std::vector<Seed> seeds;
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      const CentreRoots& here = roots[j * nx + i];
      if (i + 1 < nx) {
        SeedsBetween(panel, here, x_centres[i], y_centres[j], roots[j * nx + i + 1],
                     x_centres[i + 1], y_centres[j], &seeds);
      }
      if (j + 1 < ny) {
        SeedsBetween(panel, here, x_centres[i], y_centres[j], roots[(j + 1) * nx + i], x_centres[i],
                     y_centres[j + 1], &seeds);
      }
    }
  }
  PanelCurves out;
  out.seeds = static_cast<int>(seeds.size());
  for (const Seed& seed : seeds) {
    const std::optional<CurveVertex> start = RefineCurvePoint(seed.problem, seed.guess, options);
    // A seed that refines off the panel belongs to no curve of it here (a
    // curve that enters the panel is seeded inside it too).
    if (!start || !panel.Contains(start->point.x, start->point.y) ||
        (seed.problem.kind == CurveKind::kHamiltonianHopf && !(start->at.leaf.a > 0))) {
      ++out.seeds_not_refined;
      continue;
    }
    if (OnTracedCurve(out.curves, seed.problem, start->point, options)) {
      ++out.seeds_on_traced;
      continue;
    }
    TracedCurve curve = TraceCurve(seed.problem, start->point, options);
    if (!curve.vertices.empty()) out.curves.push_back(std::move(curve));
  }
  return out;
}

}  // namespace atlas
