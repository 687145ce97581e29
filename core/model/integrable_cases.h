// The integrable cases of the heavy top, recognised in every assignment of the
// body axes, and where they lie in the atlas plane.
//
// A case is a property of the body (I, μ) up to the rotations that keep its
// inertia diagonal: permutations of the principal axes, and rotations about a
// symmetry axis where two moments are equal. With (a, b, c) any cyclic
// permutation of the body axes (so e_a, e_b, e_c is right-handed):
//
//   spherical            I1 = I2 = I3
//   euler                μ = 0
//   lagrange             I_a = I_b and μ ∥ e_c (μ on the symmetry axis; any μ
//                        for a spherical body)
//   kovalevskaya         I_a = I_b = 2 I_c, μ ≠ 0 in the e_a–e_b plane (μ_c = 0)
//   goryachev_chaplygin  I_a = I_b = 4 I_c, μ ≠ 0 in the e_a–e_b plane; its
//                        integral holds only on orbits of area ⟨IΩ,Γ⟩ = 0
//
// Where two cases hold the regime names the first of that list. Equal moments
// and μ's direction are judged with a relative tolerance (default 1e-9):
// |I_a − I_b| ≤ tol·max(I_a, I_b), |μ_c| ≤ tol·|μ|.
//
// A recognised case comes with its own frame (CaseFrame): the proper rotation
// of the body frame that puts the distinguished axis e_c on e3 and, for
// Kovalevskaya and Goryachev–Chaplygin, μ on +e1. Their integrals (core/
// invariants.h) are the textbook formulas evaluated in that frame.
//
//   atlas::Body body{{6, 6, 3}, {0, 2, 0}};      // μ in the plane of the equal moments
//   atlas::Regime(body);                         // "kovalevskaya"
//   for (const atlas::IntegrableLocus& locus : atlas::IntegrableLoci(1.0, {1, 0, 0})) {
//     // lagrange: line y = x; kovalevskaya: points (1, ½), (½, 1); ...
//   }
#ifndef ATLAS_CORE_INTEGRABLE_CASES_H_
#define ATLAS_CORE_INTEGRABLE_CASES_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/model.h"

namespace atlas {

inline constexpr double kDefaultCaseTolerance = 1e-9;

// In the order of precedence of the list above: where two cases hold, the
// regime is the one declared first.
enum class IntegrableCase {
  kSpherical,
  kEuler,
  kKovalevskaya,
  kGoryachevChaplygin,
  kLagrange,
  kGeneric,
};

// "generic", "spherical", "euler", "lagrange", "kovalevskaya", "goryachev_chaplygin".
std::string_view IntegrableCaseName(IntegrableCase which);

// The frame in which a case has its textbook form.
struct CaseFrame {
  // x_case = rotation · x_body for Ω, Γ and μ; a proper rotation (det = +1),
  // so the Euler–Poisson equations keep their form.
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  int axis = 2;             // the body axis that becomes e3 (−1: none, spherical Lagrange)
  double inertia_3 = 1.0;   // the moment about e3 of the case frame
  double mu_on_axis = 0.0;  // μ's component on e1 (Kovalevskaya, G–C) or e3 (Lagrange)
};

// The frame of `which` if the body is that case (for the integrable cases
// with an integral of their own: lagrange, kovalevskaya, goryachev_chaplygin),
// else nullopt. Goryachev–Chaplygin is judged on the body only; its orbit
// condition (area 0) is the caller's.
std::optional<CaseFrame> FindCaseFrame(IntegrableCase which, const Body& body,
                                       double tolerance = kDefaultCaseTolerance);

// The body's case, the first that holds in the order of the list above.
IntegrableCase RecogniseCase(const Body& body, double tolerance = kDefaultCaseTolerance);

// IntegrableCaseName(RecogniseCase(body)). An integrable case names the body
// with its μ; "physical" is a separate question (IsPhysical, core/invariants.h).
std::string_view Regime(const Body& body, double tolerance = kDefaultCaseTolerance);

// A set of the atlas plane (x, y) = (I2/I1, I3/I1) on which a case holds.
struct IntegrableLocus {
  enum class Kind { kPoint, kLine, kPlane };

  IntegrableCase which = IntegrableCase::kGeneric;
  std::string name;   // IntegrableCaseName(which)
  std::string label;  // for people: "Kovalevskaya (I₁ = I₃ = 2I₂)"
  Kind kind = Kind::kPlane;
  double x = 0, y = 0;         // kPoint: the point
  double a = 0, b = 0, c = 0;  // kLine: a·x + b·y = c
  // Goryachev–Chaplygin: integrable only on the orbits of area ⟨IΩ,Γ⟩ = 0.
  bool needs_zero_area = false;

  // Whether (x, y) lies on the locus, with the tolerance of the recognition
  // (relative to the terms of the equation).
  bool Contains(double x, double y, double tolerance = kDefaultCaseTolerance) const;
};

// Every integrable locus of the body family I = I1·(1, x, y) with this μ, in
// every assignment of the body axes: the spherical point (1, 1); for μ = 0
// the whole plane (euler); a Lagrange line for each body axis μ lies on
// (x = 1, y = 1 or y = x); a Kovalevskaya point and a Goryachev–Chaplygin
// point for each body axis normal to μ. A point (x, y) is on a locus of case
// C iff Regime(I1·(1, x, y), μ) is C, or an earlier case in the list above
// (only the spherical point lies on other loci; for μ = 0 on the plane).
// I1 > 0 does not move the loci (the cases depend on ratios of moments).
std::vector<IntegrableLocus> IntegrableLoci(double I1, const Vec3& mu,
                                            double tolerance = kDefaultCaseTolerance);

}  // namespace atlas

#endif  // ATLAS_CORE_INTEGRABLE_CASES_H_
