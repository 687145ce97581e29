// The heavy rigid body on SU(2): the Euler–Poisson equations in the body
// frame, in the curvature form of docs/model.md (paper §B1, physical units).
//
//   I Ω' = IΩ × Ω + μ × Γ + u,    Γ' = Γ × Ω,    q' = ½ q ⊗ (0, Ω)
//   Ω'   = K_geo(Ω) + K_ext(Γ) + K_c(u)
//
// The state is x = (Ω, Γ) ∈ R⁶. Everything here is written once and templated
// on the scalar type, so that the integrators (double), automatic
// differentiation (ceres::Jet) and the tests evaluate the very same
// expressions. Example:
//
//   atlas::Body body{{2, 2, 1}, {1, 0, 0}};
//   atlas::State x = atlas::MakeState({0.1, 0.2, 0.3}, {0, 0, -1});
//   atlas::State dxdt;
//   atlas::EulerPoissonRhs(body, x.data(), dxdt.data());
#ifndef ATLAS_CORE_MODEL_H_
#define ATLAS_CORE_MODEL_H_

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products and quaternions
#include <string>

namespace atlas {

// True for a finite number; else false with the one-line reason every entry
// point gives (the command line, the config, the Python module): "NAME: must
// be a number, got nan" or "NAME: must be finite, got inf".
bool CheckFinite(double value, const std::string& name, std::string* error);

using Vec3 = Eigen::Vector3d;
using State = Eigen::Matrix<double, 6, 1>;     // (ω1, ω2, ω3, γ1, γ2, γ3)
using Jacobian = Eigen::Matrix<double, 6, 6>;  // ∂x'/∂x

// The range of a body's principal moments (and the bound of |μ|'s
// components): with I up to 10¹⁰⁰ and |Ω| up to 10¹⁰⁰ the energy ½⟨IΩ, Ω⟩
// and the momenta IΩ stay finite; beyond it an orbit overflows at its first
// steps (I = 10³⁰⁸ with |Ω| = 2 did), which is a typo, not a body.
inline constexpr double kBodyScaleMin = 1e-100;
inline constexpr double kBodyScaleMax = 1e100;

// The body: principal moments of inertia and the gravity moment arm.
struct Body {
  Vec3 inertia = Vec3(1, 1, 1);  // I1, I2, I3 in the body frame, all > 0
  Vec3 mu = Vec3::Zero();        // centre-of-mass radius vector times weight

  // False, with a one-line reason, unless every moment is positive and
  // finite and μ is finite.
  bool IsValid(std::string* error) const;
};

inline State MakeState(const Vec3& omega, const Vec3& gamma) {
  State x;
  x << omega, gamma;
  return x;
}

// K_geo(Ω) = ((I2−I3)/I1 ω2ω3, (I3−I1)/I2 ω3ω1, (I1−I2)/I3 ω1ω2): the inertial
// curvature field, I⁻¹(IΩ × Ω).
template <typename T>
void KGeo(const Body& body, const T* omega, T* out) {
  const double I1 = body.inertia[0], I2 = body.inertia[1], I3 = body.inertia[2];
  out[0] = ((I2 - I3) / I1) * (omega[1] * omega[2]);
  out[1] = ((I3 - I1) / I2) * (omega[2] * omega[0]);
  out[2] = ((I1 - I2) / I3) * (omega[0] * omega[1]);
}

// K_ext(Γ) = I⁻¹(μ × Γ): the external curvature field.
template <typename T>
void KExt(const Body& body, const T* gamma, T* out) {
  const Vec3& m = body.mu;
  out[0] = (m[1] * gamma[2] - m[2] * gamma[1]) / body.inertia[0];
  out[1] = (m[2] * gamma[0] - m[0] * gamma[2]) / body.inertia[1];
  out[2] = (m[0] * gamma[1] - m[1] * gamma[0]) / body.inertia[2];
}

// K_c(u) = I⁻¹u: the control field of a body-frame torque u.
template <typename T>
void KControl(const Body& body, const T* u, T* out) {
  for (int i = 0; i < 3; ++i) out[i] = u[i] / body.inertia[i];
}

// x' = (K_geo(Ω) + K_ext(Γ) + K_c(u), Γ × Ω); `u` may be null (u = 0, and
// then the sum is exactly that of the uncontrolled system).
template <typename T>
void EulerPoissonRhs(const Body& body, const T* x, T* dxdt, const T* u = nullptr) {
  const T* omega = x;
  const T* gamma = x + 3;
  T geo[3], ext[3];
  KGeo(body, omega, geo);
  KExt(body, gamma, ext);
  for (int i = 0; i < 3; ++i) dxdt[i] = geo[i] + ext[i];
  if (u != nullptr) {
    T ctl[3];
    KControl(body, u, ctl);
    for (int i = 0; i < 3; ++i) dxdt[i] += ctl[i];
  }
  dxdt[3] = gamma[1] * omega[2] - gamma[2] * omega[1];
  dxdt[4] = gamma[2] * omega[0] - gamma[0] * omega[2];
  dxdt[5] = gamma[0] * omega[1] - gamma[1] * omega[0];
}

// The analytic Jacobian ∂x'/∂x of EulerPoissonRhs (row-major 6×6 in `jac`):
//   ∂Ω'/∂Ω = ∂K_geo/∂Ω,  ∂Ω'/∂Γ = I⁻¹[μ]×,  ∂Γ'/∂Ω = [Γ]×,  ∂Γ'/∂Γ = −[Ω]×.
template <typename T>
void EulerPoissonJacobian(const Body& body, const T* x, T* jac) {
  const double I1 = body.inertia[0], I2 = body.inertia[1], I3 = body.inertia[2];
  const Vec3& m = body.mu;
  const T *w = x, *g = x + 3;
  auto J = [jac](int r, int c) -> T& { return jac[6 * r + c]; };
  for (int k = 0; k < 36; ++k) jac[k] = T(0);
  const double a1 = (I2 - I3) / I1, a2 = (I3 - I1) / I2, a3 = (I1 - I2) / I3;
  J(0, 1) = a1 * w[2];
  J(0, 2) = a1 * w[1];
  J(1, 0) = a2 * w[2];
  J(1, 2) = a2 * w[0];
  J(2, 0) = a3 * w[1];
  J(2, 1) = a3 * w[0];
  // I⁻¹[μ]×, with [v]× y = v × y.
  J(0, 4) = T(-m[2] / I1);
  J(0, 5) = T(m[1] / I1);
  J(1, 3) = T(m[2] / I2);
  J(1, 5) = T(-m[0] / I2);
  J(2, 3) = T(-m[1] / I3);
  J(2, 4) = T(m[0] / I3);
  // Γ' = Γ × Ω = [Γ]× Ω = −[Ω]× Γ.
  J(3, 1) = -g[2];
  J(3, 2) = g[1];
  J(4, 0) = g[2];
  J(4, 2) = -g[0];
  J(5, 0) = -g[1];
  J(5, 1) = g[0];
  J(3, 4) = w[2];
  J(3, 5) = -w[1];
  J(4, 3) = -w[2];
  J(4, 5) = w[0];
  J(5, 3) = w[1];
  J(5, 4) = -w[0];
}

inline Jacobian EulerPoissonJacobian(const Body& body, const State& x) {
  Eigen::Matrix<double, 6, 6, Eigen::RowMajor> jac;
  EulerPoissonJacobian(body, x.data(), jac.data());
  return jac;
}

// d/dt ln|δ| = ⟨δ, Jδ⟩/⟨δ, δ⟩ for a tangent vector δ = (δΩ, δΓ) at x, J the
// Jacobian above: the growth rate that MEGNO integrates (core/lyapunov.h).
// ⟨δΓ, δΓ × Ω⟩ = 0, so three blocks of J enter:
//   ⟨δΩ, ∂K_geo/∂Ω δΩ⟩ + ⟨δΩ, I⁻¹(μ × δΓ)⟩ + ⟨δΓ, Γ × δΩ⟩.
inline double TangentLogRate(const Body& body, const double* x, const double* delta) {
  const double I1 = body.inertia[0], I2 = body.inertia[1], I3 = body.inertia[2];
  const double a1 = (I2 - I3) / I1, a2 = (I3 - I1) / I2, a3 = (I1 - I2) / I3;
  const double *w = x, *g = x + 3, *d = delta, *e = delta + 3;
  const Vec3& m = body.mu;
  const double geo = a1 * d[0] * (w[2] * d[1] + w[1] * d[2]) +
                     a2 * d[1] * (w[2] * d[0] + w[0] * d[2]) +
                     a3 * d[2] * (w[1] * d[0] + w[0] * d[1]);
  const double ext = d[0] * (m[1] * e[2] - m[2] * e[1]) / I1 +
                     d[1] * (m[2] * e[0] - m[0] * e[2]) / I2 +
                     d[2] * (m[0] * e[1] - m[1] * e[0]) / I3;
  const double pull = e[0] * (g[1] * d[2] - g[2] * d[1]) + e[1] * (g[2] * d[0] - g[0] * d[2]) +
                      e[2] * (g[0] * d[1] - g[1] * d[0]);
  double norm2 = 0;
  for (int i = 0; i < 6; ++i) norm2 += delta[i] * delta[i];
  return (geo + ext + pull) / norm2;
}

// H = ½⟨IΩ, Ω⟩ − ⟨μ, Γ⟩.
template <typename T>
T Energy(const Body& body, const T* x) {
  T kinetic = T(0), potential = T(0);
  for (int i = 0; i < 3; ++i) {
    kinetic += body.inertia[i] * x[i] * x[i];
    potential += body.mu[i] * x[3 + i];
  }
  return 0.5 * kinetic - potential;
}

// T_kin = ½⟨IΩ, Ω⟩.
inline double KineticEnergy(const Body& body, const Vec3& omega) {
  return 0.5 * omega.dot(body.inertia.cwiseProduct(omega));
}

}  // namespace atlas

#endif  // ATLAS_CORE_MODEL_H_
