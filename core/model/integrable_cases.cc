#include "core/integrable_cases.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace atlas {
namespace {

// The moments in kEquatorialCases are I_a = I_b = ratio·I_c.
struct EquatorialCase {
  IntegrableCase which;
  double ratio;
  const char* label_name;
};
constexpr std::array<EquatorialCase, 2> kEquatorialCases = {{
    {IntegrableCase::kKovalevskaya, 2.0, "Kovalevskaya"},
    {IntegrableCase::kGoryachevChaplygin, 4.0, "Goryachev\u2013Chaplygin"},
}};

// (a, b) with (a, b, c) a cyclic permutation of (0, 1, 2): e_a, e_b, e_c is
// right-handed.
int AxisA(int c) { return (c + 1) % 3; }
int AxisB(int c) { return (c + 2) % 3; }

bool Near(double a, double b, double tolerance) {
  return std::abs(a - b) <= tolerance * std::max(std::abs(a), std::abs(b));
}

bool IsSpherical(const Vec3& I, double tolerance) {
  return Near(I[0], I[1], tolerance) && Near(I[1], I[2], tolerance);
}

// μ ≠ 0 and μ ∥ e_c.
bool MuOnAxis(const Vec3& mu, int c, double tolerance) {
  const double norm = mu.norm();
  return norm > 0 && std::abs(mu[AxisA(c)]) <= tolerance * norm &&
         std::abs(mu[AxisB(c)]) <= tolerance * norm;
}

// μ ≠ 0 and μ ⊥ e_c: μ in the e_a–e_b plane.
bool MuNormalToAxis(const Vec3& mu, int c, double tolerance) {
  const double norm = mu.norm();
  return norm > 0 && std::abs(mu[c]) <= tolerance * norm;
}

// I_a = I_b = ratio·I_c (ratio 1 with the pair only: I_a = I_b).
bool EqualPair(const Vec3& I, int c, double tolerance) {
  return Near(I[AxisA(c)], I[AxisB(c)], tolerance);
}
bool EquatorialRatio(const Vec3& I, int c, double ratio, double tolerance) {
  return EqualPair(I, c, tolerance) && Near(I[AxisA(c)], ratio * I[c], tolerance);
}

const EquatorialCase* FindEquatorial(IntegrableCase which) {
  for (const EquatorialCase& e : kEquatorialCases) {
    if (e.which == which) return &e;
  }
  return nullptr;
}

// The cyclic permutation of the body axes that puts e_c on e3.
Eigen::Matrix3d AxisOnE3(int c) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
  r(0, AxisA(c)) = 1;
  r(1, AxisB(c)) = 1;
  r(2, c) = 1;
  return r;
}

// "₁", "₂", "₃" for body axis 0, 1, 2.
const char* Subscript(int axis) {
  static constexpr const char* kSubscripts[] = {"\u2081", "\u2082", "\u2083"};
  return kSubscripts[axis];
}

// The equal pair of moments normal to e_c, lower index first: "I₁ = I₃".
std::string EqualPairText(int c) {
  const int lo = std::min(AxisA(c), AxisB(c)), hi = std::max(AxisA(c), AxisB(c));
  return std::string("I") + Subscript(lo) + " = I" + Subscript(hi);
}

}  // namespace

std::string_view IntegrableCaseName(IntegrableCase which) {
  switch (which) {
    case IntegrableCase::kSpherical:
      return "spherical";
    case IntegrableCase::kEuler:
      return "euler";
    case IntegrableCase::kKovalevskaya:
      return "kovalevskaya";
    case IntegrableCase::kGoryachevChaplygin:
      return "goryachev_chaplygin";
    case IntegrableCase::kLagrange:
      return "lagrange";
    case IntegrableCase::kGeneric:
      return "generic";
  }
  return "generic";
}

std::optional<CaseFrame> FindCaseFrame(IntegrableCase which, const Body& body, double tolerance) {
  const Vec3& I = body.inertia;
  const Vec3& mu = body.mu;
  if (which == IntegrableCase::kLagrange) {
    for (int c = 0; c < 3; ++c) {
      if (EqualPair(I, c, tolerance) && MuOnAxis(mu, c, tolerance)) {
        return CaseFrame{AxisOnE3(c), c, I[c], mu[c]};
      }
    }
    // A spherical body is symmetric about every axis, μ's included: ⟨Ω, μ̂⟩
    // is its Lagrange integral (I Ω' = μ × Γ is normal to μ).
    if (IsSpherical(I, tolerance) && mu.norm() > 0) {
      const Vec3 w = mu.normalized(), u = w.unitOrthogonal(), v = w.cross(u);
      CaseFrame frame{Eigen::Matrix3d::Zero(), -1, I[2], mu.norm()};
      frame.rotation << u.transpose(), v.transpose(), w.transpose();
      return frame;
    }
    return std::nullopt;
  }
  const EquatorialCase* equatorial = FindEquatorial(which);
  if (equatorial == nullptr) return std::nullopt;
  for (int c = 0; c < 3; ++c) {
    if (!EquatorialRatio(I, c, equatorial->ratio, tolerance) || !MuNormalToAxis(mu, c, tolerance)) {
      continue;
    }
    // Rotate about e_c so that μ's component in the e_a–e_b plane is on +e1
    // (cos φ, sin φ from μ itself: the standard μ = (m, 0, 0), m > 0 gives
    // the identity exactly).
    const double ma = mu[AxisA(c)], mb = mu[AxisB(c)], m = std::hypot(ma, mb);
    const double cos_phi = ma / m, sin_phi = mb / m;
    Eigen::Matrix3d about_c;
    about_c << cos_phi, sin_phi, 0, -sin_phi, cos_phi, 0, 0, 0, 1;
    return CaseFrame{about_c * AxisOnE3(c), c, I[c], m};
  }
  return std::nullopt;
}

IntegrableCase RecogniseCase(const Body& body, double tolerance) {
  if (IsSpherical(body.inertia, tolerance)) return IntegrableCase::kSpherical;
  if (body.mu.isZero(0.0)) return IntegrableCase::kEuler;
  for (IntegrableCase which : {IntegrableCase::kKovalevskaya, IntegrableCase::kGoryachevChaplygin,
                               IntegrableCase::kLagrange}) {
    if (FindCaseFrame(which, body, tolerance)) return which;
  }
  return IntegrableCase::kGeneric;
}

std::string_view Regime(const Body& body, double tolerance) {
  return IntegrableCaseName(RecogniseCase(body, tolerance));
}

bool IntegrableLocus::Contains(double px, double py, double tolerance) const {
  switch (kind) {
    case Kind::kPlane:
      return true;
    case Kind::kPoint:
      return Near(px, x, tolerance) && Near(py, y, tolerance);
    case Kind::kLine: {
      const double scale = std::max({std::abs(a * px), std::abs(b * py), std::abs(c)});
      return std::abs(a * px + b * py - c) <= tolerance * scale;
    }
  }
  return false;
}

std::vector<IntegrableLocus> IntegrableLoci(double /*I1*/, const Vec3& mu, double tolerance) {
  using Kind = IntegrableLocus::Kind;
  auto locus = [](IntegrableCase which, std::string label, Kind kind) {
    IntegrableLocus l;
    l.which = which;
    l.name = std::string(IntegrableCaseName(which));
    l.label = std::move(label);
    l.kind = kind;
    return l;
  };
  std::vector<IntegrableLocus> loci;
  IntegrableLocus spherical =
      locus(IntegrableCase::kSpherical, "spherical (I\u2081 = I\u2082 = I\u2083)", Kind::kPoint);
  spherical.x = spherical.y = 1;
  loci.push_back(spherical);
  if (mu.isZero(0.0)) {
    loci.push_back(locus(IntegrableCase::kEuler, "Euler (\u03bc = 0)", Kind::kPlane));
    return loci;
  }
  // I = (1, x, y): moment k is the constant 1 (k = 0), x or y. A point where
  // I_a = I_b = ratio·I_c: c = 0 gives x = y = ratio; c = 1 gives
  // 1 = y = ratio·x; c = 2 gives 1 = x = ratio·y.
  for (const EquatorialCase& e : kEquatorialCases) {
    for (int c = 0; c < 3; ++c) {
      if (!MuNormalToAxis(mu, c, tolerance)) continue;
      IntegrableLocus point = locus(e.which,
                                    std::string(e.label_name) + " (" + EqualPairText(c) + " = " +
                                        (e.ratio == 2.0 ? "2" : "4") + "I" + Subscript(c) + ")",
                                    Kind::kPoint);
      point.x = c == 0 ? e.ratio : (c == 1 ? 1 / e.ratio : 1.0);
      point.y = c == 0 ? e.ratio : (c == 1 ? 1.0 : 1 / e.ratio);
      point.needs_zero_area = e.which == IntegrableCase::kGoryachevChaplygin;
      loci.push_back(point);
    }
  }
  // I_a = I_b with μ ∥ e_c: c = 0 gives y = x, c = 1 gives y = 1, c = 2 gives x = 1.
  for (int c = 0; c < 3; ++c) {
    if (!MuOnAxis(mu, c, tolerance)) continue;
    IntegrableLocus line =
        locus(IntegrableCase::kLagrange, "Lagrange (" + EqualPairText(c) + ")", Kind::kLine);
    if (c == 0) {
      line.a = -1, line.b = 1, line.c = 0;
    } else if (c == 1) {
      line.a = 0, line.b = 1, line.c = 1;
    } else {
      line.a = 1, line.b = 0, line.c = 1;
    }
    loci.push_back(line);
  }
  return loci;
}

}  // namespace atlas
