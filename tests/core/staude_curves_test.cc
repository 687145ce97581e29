// The curves over the atlas plane where Staude rotations fold or change
// stability (core/staude_curves.h), checked against the closed forms of the
// rotation about μ's axis (docs/model.md, "The rotation about μ's axis").
#include "core/staude_curves.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "core/balance.h"
#include "core/model.h"
#include "core/staude.h"

namespace atlas {
namespace {

// The rotation Ω = ω e1, Γ = s e1 of a body with μ = m e1 at energy h:
// H = ½ I1 ω² − s m gives ω² = 2(h + s m)/I1, and its leaf polynomial
// λ⁴ + aλ² + b has the coefficients of docs/model.md.
struct AxisRotation {
  double omega_squared, a, b;
};

AxisRotation AxisRotationClosedForm(const Vec3& inertia, double m, double s, double h) {
  const double i1 = inertia[0], i2 = inertia[1], i3 = inertia[2];
  const double w2 = 2.0 * (h + s * m) / i1;
  const double b = ((i1 - i2) * w2 + s * m) * ((i1 - i3) * w2 + s * m) / (i2 * i3);
  const double a =
      (i1 * i1 * w2 - i1 * (i2 + i3) * w2 + 2.0 * i2 * i3 * w2 + s * m * (i2 + i3)) / (i2 * i3);
  return {w2, a, b};
}

State AxisRotationState(double omega_squared, double s) {
  return MakeState(std::sqrt(omega_squared) * Vec3::UnitX(), s * Vec3::UnitX());
}

TEST(AxisRotationClosedForm, LeafPolynomialOfTheCodeIsTheClosedForm) {
  struct Case {
    Vec3 inertia;
    double m, s, h;
  };
  // Hanging (s = +1) and upright (s = −1, which needs h > m) rotations of
  // bodies on both sides of I1 in each of I2, I3, including the atlas's
  // (I1 = m = 1 at h = 1.5 and 3) and ones with I1, m ≠ 1.
  const std::vector<Case> cases = {
      {{1, 1.2, 0.7}, 1.0, 1.0, 1.5},     {{1, 0.6, 1.9}, 1.0, 1.0, 1.5},
      {{1, 0.8, 1.4}, 1.0, -1.0, 3.0},    {{1, 1.7, 0.3}, 1.0, -1.0, 3.0},
      {{2, 3.1, 1.3}, 0.7, 1.0, 0.4},     {{2, 1.1, 2.5}, 0.7, -1.0, 4.0},
      {{0.5, 0.45, 0.9}, 2.5, 1.0, -1.0},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(testing::Message()
                 << c.inertia.transpose() << " m " << c.m << " s " << c.s << " h " << c.h);
    const Body body{c.inertia, c.m * Vec3::UnitX()};
    const AxisRotation closed = AxisRotationClosedForm(c.inertia, c.m, c.s, c.h);
    ASSERT_GT(closed.omega_squared, 0.0);
    const State x = AxisRotationState(closed.omega_squared, c.s);
    ASSERT_NEAR(Energy(body, x.data()), c.h, 1e-14 * (1.0 + std::abs(c.h)));  // the energy level
    const LeafPolynomial code = LeafCharacteristicPolynomial(body, x);
    // Round-off: a is a sum of products of entries of J|_T (size ≤ ‖J|_T‖),
    // b a 4×4 determinant of them; a few dozen ulps of ‖J|_T‖², ‖J|_T‖⁴.
    const double s2 = code.scale * code.scale;
    EXPECT_NEAR(code.a, closed.a, 1e-14 * s2);
    EXPECT_NEAR(code.b, closed.b, 1e-14 * s2 * s2);
  }
}

// The slope the fold test function uses is dH/dt of the branch's own energy.
TEST(StaudeBranchEnergySlope, IsTheDerivativeOfTheBranchEnergy) {
  const Body body{{1.0, 0.6, 1.7}, {1.0, 0.0, 0.4}};  // pencil branches and one eigenspace (e2)
  for (const StaudeBranch& branch : StaudeBranches(body)) {
    SCOPED_TRACE(branch.Describe());
    // A point inside the branch away from its ends.
    double t = 0.0;
    if (branch.type == StaudeBranchType::kEigenspace) {
      t = 2.0 * branch.lower + 1.0;
    } else if (std::isinf(branch.lower)) {
      t = branch.upper - 0.3;
    } else if (std::isinf(branch.upper)) {
      t = branch.lower + 0.3;
    } else {
      t = 0.5 * (branch.lower + branch.upper);
    }
    const double step = 1e-5;
    const double difference = (EvaluateStaudeBranch(body, branch, t + step).energy -
                               EvaluateStaudeBranch(body, branch, t - step).energy) /
                              (2.0 * step);
    // Central difference: truncation ~step²·|H‴| ~ 1e-10, round-off ~1e-16/step.
    EXPECT_NEAR(StaudeBranchEnergySlope(body, branch, t), difference, 1e-8);
  }
}

CurveProblem AxisPanel(double energy, CurveKind kind) {
  CurveProblem problem;
  problem.panel = {.inertia1 = 1.0, .mu = Vec3::UnitX(), .energy = energy};
  problem.panel.x_min = problem.panel.y_min = 0.2;
  problem.panel.x_max = problem.panel.y_max = 2.2;
  problem.kind = kind;
  return problem;  // the pencil branch: the rotation about e1
}

double CoordinateOf(const CurveVertex& v, int axis) { return axis == 0 ? v.point.x : v.point.y; }

// The hanging rotation (Γ = e1, the pencil at λ = I1 + m/ω² = 1.2 with
// ω² = 5 at h = 1.5) has b = 0 exactly on x = 1.2 and on y = 1.2, from edge
// to edge of the panel, through their crossing.
TEST(StaudeCurves, HangingRotationChangesStabilityOnTheLinesXAndYEqual1_2) {
  const CurveProblem problem = AxisPanel(1.5, CurveKind::kStabilityCandidate);
  const CurveOptions options;
  for (int axis : {0, 1}) {
    SCOPED_TRACE(axis == 0 ? "x = 1.2" : "y = 1.2");
    // Seeded off the line (0.01 in the coordinate and in λ): Newton brings it on.
    const CurvePoint seed = axis == 0 ? CurvePoint{1.21, 0.5, 1.21} : CurvePoint{0.5, 1.21, 1.21};
    const TracedCurve curve = TraceCurve(problem, seed, options);
    ASSERT_GE(curve.vertices.size(), 10u);
    EXPECT_EQ(curve.start_end, CurveEnd::kPanelEdge);
    EXPECT_EQ(curve.finish_end, CurveEnd::kPanelEdge);
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (const CurveVertex& v : curve.vertices) {
      EXPECT_NEAR(CoordinateOf(v, axis), 1.2, 1e-10);  // the closed form I1 + m/ω²
      EXPECT_NEAR(v.point.parameter, 1.2, 1e-10);      // λ = I1 + m/ω², whatever (x, y)
      lo = std::min(lo, CoordinateOf(v, 1 - axis));
      hi = std::max(hi, CoordinateOf(v, 1 - axis));
    }
    // From edge to edge: the other coordinate spans the panel, 0.2 to 2.2.
    EXPECT_NEAR(lo, 0.2, 1e-12);
    EXPECT_NEAR(hi, 2.2, 1e-12);
  }
  // And it is a change of stability, not only b = 0: at y = 0.5 the
  // rotation is stable at x = 1.15 and unstable at x = 1.25 (b < 0 there:
  // a real pair), by the project's own verdicts.
  const AxisRotation closed = AxisRotationClosedForm({1, 1.15, 0.5}, 1.0, 1.0, 1.5);
  const State x = AxisRotationState(closed.omega_squared, 1.0);
  EXPECT_EQ(LinearStabilityOnLeaf(PanelBody(problem.panel, 1.15, 0.5), x).verdict,
            SpectralVerdict::kStable);
  EXPECT_EQ(LinearStabilityOnLeaf(PanelBody(problem.panel, 1.25, 0.5), x).verdict,
            SpectralVerdict::kUnstable);
}

// The upright rotation (Γ = −e1, λ = I1 − m/ω² = 0.75 with ω² = 4 at h = 3)
// has its Hamiltonian–Hopf curve a² = 4b, a > 0, crossing y = 1.4 at
// x = 0.857410328303 (the root of the closed forms, docs/model.md).
TEST(StaudeCurves, UprightRotationHamiltonianHopfCurveIsTheClosedForm) {
  const CurveProblem problem = AxisPanel(3.0, CurveKind::kHamiltonianHopf);
  const CurveOptions options;
  const TracedCurve curve = TraceCurve(problem, {0.86, 1.4, 0.75}, options);
  ASSERT_GE(curve.vertices.size(), 10u);
  // Edge to edge, from y = 2.2 to x = 2.2 (the curve is symmetric under
  // x ↔ y, as a and b are under I2 ↔ I3).
  EXPECT_EQ(curve.start_end, CurveEnd::kPanelEdge);
  EXPECT_EQ(curve.finish_end, CurveEnd::kPanelEdge);
  const CurvePoint first = curve.vertices.front().point, last = curve.vertices.back().point;
  EXPECT_NEAR(std::max(first.y, last.y), 2.2, 1e-12);
  EXPECT_NEAR(std::max(first.x, last.x), 2.2, 1e-12);
  EXPECT_NEAR(std::min(first.x, last.x), std::min(first.y, last.y), 1e-10);
  for (const CurveVertex& v : curve.vertices) {
    const AxisRotation closed = AxisRotationClosedForm({1, v.point.x, v.point.y}, 1.0, -1.0, 3.0);
    SCOPED_TRACE(testing::Message() << "(" << v.point.x << ", " << v.point.y << ")");
    EXPECT_GT(closed.a, 0.0);
    EXPECT_LE(std::abs(closed.a * closed.a - 4.0 * closed.b), 1e-10 * closed.a * closed.a);
    EXPECT_NEAR(v.point.parameter, 0.75, 1e-10);
  }
  const std::vector<CurveVertex> crossings = CurveCrossings(curve, 1, 1.4, options);
  ASSERT_EQ(crossings.size(), 1u);
  EXPECT_NEAR(crossings[0].point.x, 0.857410, 5e-7);            // the six digits
  EXPECT_NEAR(crossings[0].point.x, 0.857410328303233, 1e-10);  // mpmath, 30 digits
  // On x = y the body is a Lagrange top about e1, where a² − 4b =
  // ω²(2x − 1)²(ω² + 4smx)/x⁴ with s = −1 (docs/model.md):
  // the curve crosses the diagonal at Maievskii's threshold x = ω²/(4m) = 1.
  const std::vector<CurveVertex> on_diagonal = CurveCrossings(curve, 1, 1.0, options);
  ASSERT_EQ(on_diagonal.size(), 1u);
  EXPECT_NEAR(on_diagonal[0].point.x, 1.0, 1e-10);
  const AxisRotation closed = AxisRotationClosedForm({1, 0.85, 1.4}, 1.0, -1.0, 3.0);
  const State x = AxisRotationState(closed.omega_squared, -1.0);
  // A change of stability: at y = 1.4 the rotation is stable below the
  // collision (two imaginary pairs) and unstable above it (a complex quartet).
  EXPECT_EQ(LinearStabilityOnLeaf(PanelBody(problem.panel, 0.85, 1.4), x).verdict,
            SpectralVerdict::kStable);
  EXPECT_EQ(LinearStabilityOnLeaf(PanelBody(problem.panel, 0.865, 1.4), x).verdict,
            SpectralVerdict::kUnstable);
}

// Panel (k) of the default atlas, μ = e3 at h = 1.5: the hanging rotation
// about e3 (the closed forms with indices 1 and 3 exchanged: ω² = 2(h + m)/I3
// = 5/y, λ = I3 + m/ω² = 1.2y) has b = ((y − 1)ω² + m)((y − x)ω² + m)/(xy),
// zero on y = 5/6 and on the slanted line x = 1.2y, along which λ moves.
TEST(StaudeCurves, HangingRotationAboutE3ChangesStabilityOnX1_2Y) {
  CurveProblem problem;
  problem.panel = {
      .inertia1 = 1.0, .mu = Vec3::UnitZ(), .energy = 1.5};  // x ∈ [0.1, 3], y ∈ [0.05, 2]
  problem.kind = CurveKind::kStabilityCandidate;
  const CurveOptions options;
  const TracedCurve slanted = TraceCurve(problem, {1.5, 1.2, 1.45}, options);
  ASSERT_GE(slanted.vertices.size(), 10u);
  EXPECT_EQ(slanted.start_end, CurveEnd::kPanelEdge);
  EXPECT_EQ(slanted.finish_end, CurveEnd::kPanelEdge);
  for (const CurveVertex& v : slanted.vertices) {
    EXPECT_NEAR(v.point.x, 1.2 * v.point.y, 1e-10);
    EXPECT_NEAR(v.point.parameter, 1.2 * v.point.y, 1e-10);
  }
  // Its ends: x = 0.1 at y = 1/12, and y = 2 at x = 2.4.
  const CurvePoint first = slanted.vertices.front().point, last = slanted.vertices.back().point;
  EXPECT_NEAR(std::min(first.x, last.x), 0.1, 1e-12);
  EXPECT_NEAR(std::max(first.y, last.y), 2.0, 1e-12);
  // The other line, y = 5/6 (λ = 1), crosses the slanted one on the Lagrange line x = 1.
  const TracedCurve level = TraceCurve(problem, {0.5, 0.84, 1.0}, options);
  ASSERT_GE(level.vertices.size(), 10u);
  EXPECT_EQ(level.start_end, CurveEnd::kPanelEdge);
  EXPECT_EQ(level.finish_end, CurveEnd::kPanelEdge);
  for (const CurveVertex& v : level.vertices) {
    EXPECT_NEAR(v.point.y, 5.0 / 6.0, 1e-10);
    EXPECT_NEAR(v.point.parameter, 1.0, 1e-10);
  }
  const std::vector<CurveVertex> at_lagrange = CurveCrossings(level, 0, 1.0, options);
  ASSERT_EQ(at_lagrange.size(), 1u);
  EXPECT_NEAR(at_lagrange[0].point.y, 5.0 / 6.0, 1e-10);
}

// A generic μ (no zero component) at h = 3: the fold of the pencil branch
// λ ∈ (I2, I1), seeded a cell away from it, at (0.5, 0.5) midway between the
// two rotations there (λ = 0.551563 and 0.873680), where the full Newton step
// overshoots (the residual grows from 1.06 to 35) and the damped one does not.
// Every vertex is an extremum of H(λ) at the level h: a double root of the
// cone root function.
TEST(StaudeCurves, FoldOfAGenericBodyIsADoubleRootOfTheConeRootFunction) {
  CurveProblem problem;
  problem.panel = {.inertia1 = 1.0, .mu = Vec3(0.666, 0.685, 0.296).normalized(), .energy = 3.0};
  problem.kind = CurveKind::kFold;
  const TracedCurve curve = TraceCurve(problem, {0.5, 0.5, 0.5 * (0.551563 + 0.873680)}, {});
  ASSERT_GE(curve.vertices.size(), 10u);
  EXPECT_EQ(curve.start_end, CurveEnd::kPanelEdge);
  EXPECT_EQ(curve.finish_end, CurveEnd::kPanelEdge);
  const StaudeBranch pencil;  // only its type matters for evaluation
  for (const CurveVertex& v : curve.vertices) {
    SCOPED_TRACE(testing::Message() << "(" << v.point.x << ", " << v.point.y << ")");
    const Body body = PanelBody(problem.panel, v.point.x, v.point.y);
    const double t = v.point.parameter;
    EXPECT_NEAR(EvaluateStaudeBranch(body, pencil, t).energy, 3.0, 1e-12);
    // H(t ± δ) − h ≈ ½H''δ² on both sides, of one sign: δ = 1e-4 makes that
    // ~1e-8·|H''| against an error of the vertex's ~1e-15 times H'' δ.
    const double below = EvaluateStaudeBranch(body, pencil, t - 1e-4).energy - 3.0;
    const double above = EvaluateStaudeBranch(body, pencil, t + 1e-4).energy - 3.0;
    EXPECT_GT(below * above, 0.0);
  }
}

// A seed with no rotation (x ≤ 0, or s below the eigenspace branch's |p|) gives no curve.
TEST(StaudeCurves, SeedWithoutARotationGivesNoCurve) {
  CurveProblem problem = AxisPanel(1.5, CurveKind::kFold);
  EXPECT_TRUE(TraceCurve(problem, {-0.5, 1.0, 1.2}, {}).vertices.empty());
  problem.branch = {.type = StaudeBranchType::kEigenspace, .axis = 1, .sign = 1};
  // |p| = m/(I1 − I2) = 2 at x = 0.5, and s = 1 < 2; the fold is at x = 3/7, far away.
  EXPECT_FALSE(EvaluateCurve(problem, {0.5, 1.0, 1.0}).valid);
  // An axis with μ_k ≠ 0 is no eigenspace branch.
  problem.branch.axis = 0;
  EXPECT_FALSE(EvaluateCurve(problem, {0.5, 1.0, 3.0}).valid);
  EXPECT_TRUE(TraceCurve(problem, {0.5, 1.0, 3.0}, {}).vertices.empty());
  // The upright rotation at h = 1.05 (ω² = 0.1, λ = I1 − m/ω² = −9) on
  // y = 0.05 has a² = 4b at x = 0.215028, where a = −17.6 < 0 (the closed
  // forms, mpmath): a collision of real pairs, no Hamiltonian–Hopf curve.
  problem = AxisPanel(1.05, CurveKind::kHamiltonianHopf);
  problem.panel.y_min = 0.01;
  const CurvePoint real_pairs{0.215027877285182, 0.05, -9.0};
  EXPECT_LT(EvaluateCurve(problem, real_pairs).leaf.a, 0.0);
  EXPECT_NEAR(EvaluateCurve(problem, real_pairs).test_residual, 0.0, 1e-12);
  EXPECT_TRUE(TraceCurve(problem, real_pairs, {}).vertices.empty());
}

// Nearer the upright rotation's existence threshold, at h = 1.7 (ω² = 1.4),
// the Hamiltonian–Hopf curve crosses the diagonal at Maievskii's x = ω²/4 =
// 0.35 and ends, both ways, where a = 0 and so b = 0: on the line
// x = 1 − m/ω² = 2/7, at y = (ω² − xω² − x)/(ω² − 2xω² + 1) = 25/56 from
// a·xy = 0, and at its mirror image (25/56, 2/7).
TEST(StaudeCurves, UprightHamiltonianHopfCurveEndsWhereAAndBVanish) {
  const CurveProblem problem = AxisPanel(1.7, CurveKind::kHamiltonianHopf);
  const TracedCurve curve = TraceCurve(problem, {0.36, 0.35, 2.0 / 7.0}, {});
  ASSERT_GE(curve.vertices.size(), 3u);
  EXPECT_EQ(curve.start_end, CurveEnd::kConditionLost);
  EXPECT_EQ(curve.finish_end, CurveEnd::kConditionLost);
  const CurvePoint first = curve.vertices.front().point, last = curve.vertices.back().point;
  // The ends to 1e-12: the bisection brackets a = 0 to 1e-14 in arclength
  // (4e-15 measured).
  EXPECT_NEAR(std::min(first.x, last.x), 2.0 / 7.0, 1e-12);
  EXPECT_NEAR(std::max(first.x, last.x), 25.0 / 56.0, 1e-12);
  EXPECT_NEAR(std::min(first.y, last.y), 2.0 / 7.0, 1e-12);
  EXPECT_NEAR(std::max(first.y, last.y), 25.0 / 56.0, 1e-12);
  for (const CurveVertex& v : curve.vertices) EXPECT_GT(v.at.leaf.a, 0.0);
  const std::vector<CurveVertex> on_diagonal = CurveCrossings(curve, 1, 0.35, {});
  ASSERT_EQ(on_diagonal.size(), 1u);
  EXPECT_NEAR(on_diagonal[0].point.x, 0.35, 1e-10);
}

// The tilted rotations of e2's eigenspace (λ = I2, Γ = −p/s ± √(1 − |p|²/s²) e2)
// fold where dH/ds = ½I2 − (3/2)m²/((I1 − I2)s²) = 0 at H = h, i.e. at
// h² = 3m²I2/(I1 − I2): x = h²/(3 + h²) = 3/7 at h = 1.5, whatever y.
TEST(StaudeCurves, TiltedRotationsFoldOnTheLineXEqual3Over7) {
  CurveProblem problem = AxisPanel(1.5, CurveKind::kFold);
  problem.branch = {.type = StaudeBranchType::kEigenspace, .axis = 1, .sign = 1};
  const CurveOptions options;
  // s = √(3/(x(1 − x))) = 3.5 at the fold.
  const TracedCurve curve = TraceCurve(problem, {0.44, 0.9, 3.4}, options);
  ASSERT_GE(curve.vertices.size(), 10u);
  EXPECT_EQ(curve.start_end, CurveEnd::kPanelEdge);
  EXPECT_EQ(curve.finish_end, CurveEnd::kPanelEdge);
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const CurveVertex& v : curve.vertices) {
    EXPECT_NEAR(v.point.x, 3.0 / 7.0, 1e-10);
    EXPECT_NEAR(v.point.parameter, 3.5, 1e-10);
    lo = std::min(lo, v.point.y);
    hi = std::max(hi, v.point.y);
  }
  // Through x = y (where e2, e3 span one eigenspace) to both edges.
  EXPECT_NEAR(lo, 0.2, 1e-12);
  EXPECT_NEAR(hi, 2.2, 1e-12);
}

// The centres of an n-cell axis spanning [lo, hi], placed as the sweep places
// them (sweep/config/grid.cc): c_k = ((n − 1 − k)·lo + k·hi)/(n − 1).
std::vector<double> GridCentres(double lo, double hi, int n) {
  std::vector<double> centres;
  for (int k = 0; k < n; ++k) centres.push_back(((n - 1 - k) * lo + k * hi) / (n - 1));
  return centres;
}

// The pole of a pencil interval as the axis whose moment it is (−1 for ±∞):
// what identifies the interval as the body moves along a line.
int PoleAxis(const Body& body, double pole) {
  for (int i = 0; i < 3; ++i) {
    if (std::isfinite(pole) && body.mu[i] != 0.0 && body.inertia[i] == pole) return i;
  }
  return -1;
}

// The branch a curve's rotation is on at a body: for a pencil rotation the
// interval between poles, named by its pole axes at the curve's own body.
struct LineBranch {
  RotationBranch rotation;
  int lower_axis = -1, upper_axis = -1;
};

LineBranch LineBranchAt(const Body& body, const RotationBranch& rotation, double t) {
  LineBranch out{rotation};
  if (rotation.type != StaudeBranchType::kPencil) return out;
  for (const StaudeBranch& b : StaudeBranches(body)) {
    if (b.type == StaudeBranchType::kPencil && b.lower < t && t < b.upper) {
      out.lower_axis = PoleAxis(body, b.lower);
      out.upper_axis = PoleAxis(body, b.upper);
    }
  }
  return out;
}

bool IsOn(const Body& body, const StaudeBranch& branch, const LineBranch& on) {
  if (branch.type != on.rotation.type) return false;
  if (branch.type == StaudeBranchType::kEigenspace) {
    const RotationBranch r = RotationBranchOf(branch);
    return r.axis == on.rotation.axis && r.sign == on.rotation.sign;
  }
  return PoleAxis(body, branch.lower) == on.lower_axis &&
         PoleAxis(body, branch.upper) == on.upper_axis;
}

// What changes sign across a curve of `kind`, at a body on the grid line,
// for the rotation on the curve's branch nearest the curve's t_near, found
// without the curve code: for a fold, H − h at the extremum of H(t) nearest
// t_near (the zero of dH/dt bracketed by widening, then bisected; where it
// is 0 the cone root function has a double root); for the others b or
// a² − 4b of the solver's cone root nearest t_near. NaN if there is none.
double CrossingIndicator(const CurveProblem& problem, const LineBranch& on, const Body& body,
                         double t_near) {
  const std::vector<StaudeBranch> branches = StaudeBranches(body);
  const auto branch = std::find_if(branches.begin(), branches.end(),
                                   [&](const StaudeBranch& b) { return IsOn(body, b, on); });
  if (branch == branches.end()) return NAN;
  if (problem.kind == CurveKind::kFold) {
    // Inside the branch, a tenth of the way from its finite ends at least.
    const double t_min = std::isfinite(branch->lower) ? branch->lower : -HUGE_VAL;
    const double t_max = std::isfinite(branch->upper) ? branch->upper : HUGE_VAL;
    auto inside = [&](double t) {
      if (std::isfinite(t_min) && std::isfinite(t_max)) {
        const double margin = 0.1 * (t_max - t_min);
        return std::clamp(t, t_min + margin, t_max - margin);
      }
      return std::clamp(t, std::nextafter(t_min, 0.0) + 1e-9, std::nextafter(t_max, 0.0) - 1e-9);
    };
    const double start = inside(t_near);
    auto slope = [&](double t) { return StaudeBranchEnergySlope(body, *branch, t); };
    double lo = start, hi = start;
    for (double width = 1e-6; width < 1e3; width *= 2.0) {
      // Up to 1e-9 of the way from a pole, where H grows without bound.
      lo = std::isfinite(t_min) ? std::max(start - width, t_min + 1e-9 * (start - t_min))
                                : start - width;
      hi = std::isfinite(t_max) ? std::min(start + width, t_max - 1e-9 * (t_max - start))
                                : start + width;
      if ((slope(lo) < 0) != (slope(hi) < 0)) break;
    }
    if ((slope(lo) < 0) == (slope(hi) < 0)) return NAN;
    const bool rising = slope(hi) > 0;
    for (int k = 0; k < 200 && hi - lo > 1e-15 * (1.0 + std::abs(lo)); ++k) {
      const double mid = 0.5 * (lo + hi);
      if ((slope(mid) > 0) == rising) {
        hi = mid;
      } else {
        lo = mid;
      }
    }
    return EvaluateStaudeBranch(body, *branch, 0.5 * (lo + hi)).energy - problem.panel.energy;
  }
  StaudeOptions options;
  options.num_starts = 0;
  const StaudeSearch search = StaudeRotationsAtEnergy(body, problem.panel.energy, options);
  const int index = static_cast<int>(branch - branches.begin());
  const StaudeRotation* nearest = nullptr;
  for (const StaudeRotation& r : search.rotations) {
    if (r.equilibrium || r.branch != index) continue;
    if (!nearest || std::abs(r.parameter - t_near) < std::abs(nearest->parameter - t_near)) {
      nearest = &r;
    }
  }
  if (!nearest) return NAN;
  const LeafPolynomial leaf =
      LeafCharacteristicPolynomial(body, MakeState(nearest->omega, nearest->gamma));
  return problem.kind == CurveKind::kStabilityCandidate ? leaf.b : leaf.a * leaf.a - 4.0 * leaf.b;
}

// Every crossing of the panel's traced curves with a grid line through cell
// centres against a bisection along that line, over a quarter of a cell
// either side (or up to the midpoints to the next crossings of curves of its
// kind and branch, if nearer): within 1e-8.
struct GridCrossingCheck {
  int checked = 0, at_pole_collisions = 0;
  double worst = 0.0;
};
GridCrossingCheck CheckGridCrossings(const CurvePanel& panel, const std::vector<double>& xs,
                                     const std::vector<double>& ys, const PanelCurves& found,
                                     const CurveOptions& options) {
  GridCrossingCheck out;
  int& checked = out.checked;
  int& at_pole_collisions = out.at_pole_collisions;
  double& worst = out.worst;
  for (int axis = 0; axis < 2; ++axis) {
    const std::vector<double>& lines = axis == 0 ? xs : ys;  // the line's fixed coordinate
    const std::vector<double>& along = axis == 0 ? ys : xs;  // the coordinate bisected
    for (double line : lines) {
      std::vector<std::vector<CurveVertex>> crossings;
      for (const TracedCurve& curve : found.curves) {
        crossings.push_back(CurveCrossings(curve, axis, line, options));
      }
      auto free_coordinate = [axis](const CurveVertex& v) {
        return axis == 0 ? v.point.y : v.point.x;
      };
      for (std::size_t c = 0; c < found.curves.size(); ++c) {
        const CurveProblem& problem = found.curves[c].problem;
        for (const CurveVertex& crossing : crossings[c]) {
          const double at = free_coordinate(crossing);
          // A quarter of a cell either side, within the panel: the bisection
          // starts from points the curve code never visited.
          const double quarter = 0.25 * (along[1] - along[0]);
          double lo = std::max(along.front(), at - quarter);
          double hi = std::min(along.back(), at + quarter);
          // Nor across a point where two poles of the pencil meet (the free
          // coordinate equal to 1 = I1/I1 or to the line's): there the
          // interval holding the rotation shrinks to nothing and changes name.
          for (double collision : {1.0, line}) {
            if (collision < at) lo = std::max(lo, at - 0.9 * (at - collision));
            if (collision > at) hi = std::min(hi, at + 0.9 * (collision - at));
          }
          for (std::size_t d = 0; d < found.curves.size(); ++d) {
            const CurveProblem& other = found.curves[d].problem;
            if (other.kind != problem.kind || other.branch.type != problem.branch.type ||
                other.branch.axis != problem.branch.axis ||
                other.branch.sign != problem.branch.sign) {
              continue;
            }
            for (const CurveVertex& o : crossings[d]) {
              const double there = free_coordinate(o);
              if (there == at) continue;
              if (there < at) lo = std::max(lo, 0.5 * (there + at));
              if (there > at) hi = std::min(hi, 0.5 * (there + at));
            }
          }
          SCOPED_TRACE(testing::Message()
                       << CurveKindName(problem.kind) << " axis " << axis << " line " << line
                       << " at " << at << " bracket [" << lo << ", " << hi << "]");
          // A crossing within 1e-6/0.9 of a meeting of moments (x = y = 1, the
          // spherical body where the curves of a branch meet; x = 1, the
          // Lagrange line of μ = e3, a continuum) has no bracket on one branch.
          if (std::min(at - lo, hi - at) < 1e-6) {
            ++at_pole_collisions;
            continue;
          }
          const LineBranch on = LineBranchAt(PanelBody(panel, crossing.point.x, crossing.point.y),
                                             problem.branch, crossing.point.parameter);
          auto indicator = [&](double u) {
            const double x = axis == 0 ? line : u, y = axis == 0 ? u : line;
            return CrossingIndicator(problem, on, PanelBody(panel, x, y), crossing.point.parameter);
          };
          const double f_lo = indicator(lo), f_hi = indicator(hi);
          const bool bracketed =
              std::isfinite(f_lo) && std::isfinite(f_hi) && (f_lo < 0) != (f_hi < 0);
          EXPECT_TRUE(bracketed) << "ends " << f_lo << ", " << f_hi;
          if (!bracketed) continue;
          double a = lo, b = hi;
          for (int k = 0; k < 100 && b - a > 1e-14; ++k) {
            const double mid = 0.5 * (a + b);
            if ((indicator(mid) < 0) == (f_lo < 0)) {
              a = mid;
            } else {
              b = mid;
            }
          }
          const double deviation = std::abs(0.5 * (a + b) - at);
          EXPECT_LE(deviation, 1e-8);
          worst = std::max(worst, deviation);
          ++checked;
        }
      }
    }
  }
  return out;
}

// Issue 35's "generic curves": for μ with no zero component at h = 3 on the
// default 30 × 40 grid (folds and Hamiltonian–Hopf curves; the stability
// candidates b = 0 are the folds themselves, checked below), every crossing
// of a traced curve with a grid line through cell centres matches a
// bisection along that line, over a quarter of a cell either side (or up to
// the midpoints to the next crossings of curves of its kind and branch, if
// nearer), to 1e-8.
TEST(TracePanelCurves, CrossingsOfTheGridLinesMatchABisectionAlongThem) {
  const CurvePanel panel{
      .inertia1 = 1.0, .mu = Vec3(0.666, 0.685, 0.296).normalized(), .energy = 3.0};
  const std::vector<double> xs = GridCentres(panel.x_min, panel.x_max, 30);
  const std::vector<double> ys = GridCentres(panel.y_min, panel.y_max, 40);
  const CurveOptions options;
  const PanelCurves found = TracePanelCurves(panel, xs, ys, options);
  int folds = 0, candidates = 0, hopf = 0;
  for (const TracedCurve& curve : found.curves) {
    folds += curve.problem.kind == CurveKind::kFold;
    candidates += curve.problem.kind == CurveKind::kStabilityCandidate;
    hopf += curve.problem.kind == CurveKind::kHamiltonianHopf;
  }
  std::printf("curves %zu (fold %d, stability %d, hopf %d), seeds %d, on traced %d, unrefined %d\n",
              found.curves.size(), folds, candidates, hopf, found.seeds, found.seeds_on_traced,
              found.seeds_not_refined);
  EXPECT_GE(folds, 1);
  EXPECT_GE(hopf, 1);
  // No b = 0 curve of its own: along a branch dH = ω dℓ (a rotation is a
  // critical point of H − ωℓ), so b, zero where two critical points of H on
  // the leaf meet (an extremum of ℓ(t)), vanishes exactly on the folds.
  EXPECT_EQ(candidates, 0);
  double worst_fold_b = 0.0;
  for (const TracedCurve& curve : found.curves) {
    if (curve.problem.kind != CurveKind::kFold) continue;
    for (const CurveVertex& v : curve.vertices) {
      worst_fold_b = std::max(worst_fold_b, std::abs(v.at.leaf.b) / std::pow(v.at.leaf.scale, 4));
    }
  }
  std::printf("largest |b|/|J|^4 on a fold %.3g\n", worst_fold_b);
  // b is linear in t across a fold and the vertices are at round-off: the
  // Newton tolerance (1e-12, dimensionless) bounds it.
  EXPECT_LE(worst_fold_b, 1e-12);

  const GridCrossingCheck check = CheckGridCrossings(panel, xs, ys, found, options);
  std::printf("crossings checked %d, worst deviation %.3g, at meetings of poles %d\n",
              check.checked, check.worst, check.at_pole_collisions);
  EXPECT_GT(check.checked, 0);  // else the check is empty
}

// The same check on panel (k) of the default atlas (μ = e3 at h = 1.5), where
// the hanging rotation's b = 0 curves (y = 5/6 and x = 1.2y) are stability
// candidates of their own, bisected with the solver's b. (Panel μ = e1 is not
// checked so: its b = 0 lines x = 1.2 and y = 1.2 lie on grid lines, along
// which no crossing is defined.)
TEST(TracePanelCurves, DefaultStaudePanelCrossingsMatchABisectionAlongThem) {
  const CurvePanel panel{.mu = Vec3::UnitZ(), .energy = 1.5};
  const std::vector<double> xs = GridCentres(panel.x_min, panel.x_max, 30);
  const std::vector<double> ys = GridCentres(panel.y_min, panel.y_max, 40);
  const CurveOptions options;
  const PanelCurves found = TracePanelCurves(panel, xs, ys, options);
  int candidates = 0;
  for (const TracedCurve& curve : found.curves) {
    candidates += curve.problem.kind == CurveKind::kStabilityCandidate;
  }
  EXPECT_GE(candidates, 2);  // y = 5/6 and x = 1.2y
  const GridCrossingCheck check = CheckGridCrossings(panel, xs, ys, found, options);
  std::printf(
      "curves %zu (stability %d), crossings checked %d, worst deviation %.3g, at "
      "meetings of poles %d\n",
      found.curves.size(), candidates, check.checked, check.worst, check.at_pole_collisions);
  EXPECT_GT(check.checked, 0);  // else the check is empty
}

}  // namespace
}  // namespace atlas
