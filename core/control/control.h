// Curvature-driven control of the heavy top (paper §C1–C3; docs/model.md).
//
// The controlled Euler–Poisson system is Ω' = K_geo(Ω) + K_ext(Γ) + K_c(u),
// Γ' = Γ × Ω, with K_c(u) = I⁻¹u (core/model.h). GCCT splits a torque by the
// curvature it induces, in the kinetic-energy inner product ⟨a, b⟩_I = aᵀIb:
//
//   K_c(u_pre) = (⟨K_c(u), k⟩_I / ⟨k, k⟩_I) k,   k = K_geo(Ω),
//   u_pre = (uᵀk / kᵀIk) I k,                   u_mix = u − u_pre,
//
// so that K_c(u_pre) ∈ span{K_geo(Ω)} and ⟨K_c(u_mix), K_geo(Ω)⟩_I = u_mixᵀk = 0.
// Where K_geo(Ω) vanishes (Ω on a principal axis, or ω3 = 0 or ω1 = ω2 = 0
// for I1 = I2) the subspace span{K_geo(Ω)} is {0}: the split puts the whole
// torque into u_mix and says so (`degenerate`). The laws below compute one
// torque and split it afterwards, so the torque itself stays continuous there.
//
// The benchmark manoeuvre moves along the Staude family of I = (2, 2, 1),
// μ = (1, 0, 0): Ω = ρ(cos θ, 0, sin θ), Γ = −(cos θ, 0, sin θ), ρ = 1/√cos θ
// (for μ = (μ1, 0, 0), I1 > I3 in general, ρ² = μ1 / ((I1 − I3) cos θ)).
// On that family K_geo(Ω) = −½ sin θ e2, so the pre channel is the e2 torque
// and the mix channel the (e1, e3) torques. Example:
//
//   atlas::ControlManoeuvre manoeuvre;            // θ0 = 20°, δ = 30°, T = 20
//   atlas::GcctController gcct(manoeuvre);
//   atlas::ControlRun run = atlas::SimulateControlled(manoeuvre, &gcct);
//   atlas::ControlMetrics m = atlas::MeasureControl(manoeuvre, run);
//   // m.terminal_error ≈ 1e-9, m.effort, m.peak_u, ...
//
// The minimum-effort control lives in core/optimal_control.h (Ceres).
#ifndef ATLAS_CORE_CONTROL_H_
#define ATLAS_CORE_CONTROL_H_

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "core/model.h"

namespace atlas {

// The benchmark manoeuvre (docs/model.md): from the Staude rotation at θ0 to the one at
// θ0 + δ in time T.
struct ControlManoeuvre {
  Body body{Vec3(2, 2, 1), Vec3(1, 0, 0)};
  double theta0_deg = 20.0;  // start on the family, degrees
  double delta_deg = 30.0;   // rotation of the precession axis, degrees
  double duration = 20.0;    // T
  int steps = 800;           // RK4 steps of the evaluation, dt = T / steps

  // False, with a one-line reason, unless the body has μ = (μ1 > 0, 0, 0) and
  // I1 > I3 (so that the family exists), |θ0|, |θ0 + δ| < 90°, T > 0, steps ≥ 1.
  bool IsValid(std::string* error) const;

  double theta0() const;  // radians
  double theta1() const;  // θ0 + δ, radians
  double dt() const { return duration / steps; }
};

// The family point at angle θ (radians): Ω = ρ(cos θ, 0, sin θ), Γ = −(cos θ, 0, sin θ).
Vec3 FamilyOmega(const Body& body, double theta);
Vec3 FamilyGamma(double theta);
State FamilyState(const Body& body, double theta);
// dΩ/dθ along the family.
Vec3 FamilyOmegaDerivative(const Body& body, double theta);

// K_geo(Ω) + K_ext(Γ): zero exactly on the balanced set.
Vec3 BalanceResidual(const Body& body, const State& x);

struct CurvatureSplit {
  Vec3 pre = Vec3::Zero();  // K_c(pre) ∈ span{K_geo(Ω)}
  Vec3 mix = Vec3::Zero();  // K_c(mix) ⊥_I K_geo(Ω)
  bool degenerate = false;  // K_geo(Ω) ≈ 0: pre = 0, mix = u
};

// u = pre + mix as in the header comment; degenerate when ⟨k, k⟩_I ≤
// tolerance² · (1 + ⟨IΩ, Ω⟩)², i.e. K_geo is negligible at the scale of Ω².
CurvatureSplit SplitControl(const Body& body, const Vec3& omega, const Vec3& u,
                            double tolerance = 1e-12);

// A control law u(t, x) (body-frame torque).
class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string_view name() const = 0;
  virtual Vec3 Torque(double t, const State& x) const = 0;
};

// u ≡ 0: the uncontrolled system.
class ZeroController final : public Controller {
 public:
  std::string_view name() const override { return "zero"; }
  Vec3 Torque(double, const State&) const override { return Vec3::Zero(); }
};

// The timing of the move along the family: θ'(t) = θ'_c g(t), g rising from 0
// to 1 by a cubic smoothstep over the first ramp·arrival seconds, 1 while
// cruising, and falling back to 0 at t = arrival; θ'_c = δ / (arrival·(1 − ramp))
// so that θ(arrival) = θ0 + δ. θ' and θ'' are continuous and vanish at both
// ends, so the torque that follows it starts and ends at zero. A constant
// cruise rate is what the paper's "approximately constant u_mix" asks (on the
// family u_mix ∝ θ', the pre channel ∝ θ'').
struct FamilyProfile {
  double theta0 = 0;   // radians
  double delta = 0;    // radians
  double arrival = 1;  // time at which θ reaches θ0 + δ
  double ramp = 0.25;  // fraction of `arrival` spent in each ramp, (0, 0.5]

  double Theta(double t) const;
  double Rate(double t) const;
  double Acceleration(double t) const;
};

// The reference path along the family with its exact feedforward torque:
// Ω_ref = Ω_fam(θ) + θ' e2, Γ_ref = Γ_fam(θ) solve Γ' = Γ × Ω exactly, and
// u_ref = I(Ω_ref' − K_geo(Ω_ref) − K_ext(Γ_ref)) makes them a solution.
struct FamilyReference {
  State x;
  Vec3 omega_rate;  // Ω_ref'
  Vec3 torque;      // u_ref
};
FamilyReference ReferenceAt(const Body& body, const FamilyProfile& profile, double t);

struct GcctOptions {
  double ramp = 0.25;              // FamilyProfile::ramp, arrival = T
  double natural_frequency = 1.0;  // ωn of the tracking feedback, 1/time
  double damping = 1.0;            // ζ

  bool IsValid(std::string* error) const;
};

// GCCT made to arrive. The law asks for the angular acceleration
//   a = Ω_ref' − 2ζωn (Ω − Ω_ref) + ωn² (Γ_ref × Γ)
// (the Γ term rotates Γ back onto Γ_ref: for Γ = Γ_ref + φ × Γ_ref,
// Γ_ref × Γ = φ_⊥ and φ'' ≈ −a_⊥ gives φ'' + 2ζωn φ' + ωn² φ = 0), and the torque
//   u = I(a − (K_geo(Ω) + K_ext(Γ)))
// that produces it. Its curvature split is the paper's: u_pre = the part along
// K_geo(Ω), which cancels the balance residual's component there and, on the
// family (K_geo ∥ e2), supplies θ'' (ω2 = θ' is what turns Γ); u_mix = the
// rest, which carries Ω along the family (∝ θ', near-constant while cruising)
// and cancels the residual's orthogonal part. The feedback term brings the
// state back onto the reference, which arrives at t = T.
class GcctController final : public Controller {
 public:
  explicit GcctController(const ControlManoeuvre& manoeuvre, const GcctOptions& options = {});
  std::string_view name() const override { return "gcct"; }
  Vec3 Torque(double t, const State& x) const override;
  const FamilyProfile& profile() const { return profile_; }

 private:
  Body body_;
  FamilyProfile profile_;
  GcctOptions options_;
};

struct BaselineOptions {
  double arrival_fraction = 0.75;  // the reference point stops at this·T
  double ramp = 0.25;              // FamilyProfile::ramp
  double state_weight = 1.0;       // Q = q·I5
  double torque_weight = 0.01;     // R = r·I3
  int gain_table_size = 65;        // gains tabulated on θ ∈ [θ0, θ1]

  bool IsValid(std::string* error) const;
};

// A plain linear feedback tracking the family: u = −K(θ_b) z, with the
// reference point x_fam(θ_b(t)) moving along the family (no feedforward) and
// stopping at arrival_fraction·T so that the lag decays before T. z are the
// five error coordinates (Ω − Ω_fam, ⟨Γ − Γ_fam, e2⟩, ⟨Γ − Γ_fam, dΓ_fam/dθ⟩)
// (|Γ| = 1 removes the sixth, an uncontrollable zero mode) and K(θ) is the
// continuous-time LQR gain of the linearisation at x_fam(θ), tabulated and
// interpolated linearly in θ. The constructor throws std::runtime_error if
// an LQR solve fails (it does not for the benchmark's bodies and weights).
class BaselineController final : public Controller {
 public:
  explicit BaselineController(const ControlManoeuvre& manoeuvre,
                              const BaselineOptions& options = {});
  std::string_view name() const override { return "baseline"; }
  Vec3 Torque(double t, const State& x) const override;

 private:
  using Gain = Eigen::Matrix<double, 3, 5>;
  Gain GainAt(double theta) const;

  Body body_;
  FamilyProfile profile_;
  double theta_min_ = 0, theta_max_ = 0;
  std::vector<Gain> gains_;
};

// A given open-loop torque, piecewise linear between values at equally spaced
// nodes t_k = k·T/N, k = 0..N (the optimal control's representation).
class PiecewiseLinearController final : public Controller {
 public:
  PiecewiseLinearController(double duration, std::vector<Vec3> nodes);
  std::string_view name() const override { return "open_loop"; }
  Vec3 Torque(double t, const State& x) const override;

 private:
  double duration_;
  std::vector<Vec3> nodes_;
};

// The continuous-time LQR gain K = R⁻¹BᵀP, P the stabilising solution of
// AᵀP + PA − PBR⁻¹BᵀP + Q = 0, from the stable invariant subspace of the
// Hamiltonian matrix [A −BR⁻¹Bᵀ; −Q −Aᵀ]. Returned only when certified: the
// eigen-solve converged, the Riccati residual is at round-off, and P ≻ 0 and
// Q + PBR⁻¹BᵀP ≻ 0 (a Lyapunov proof that A − BK is Hurwitz). Empty (0×0)
// otherwise, e.g. for an unstabilisable pair.
Eigen::MatrixXd LqrGain(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                        const Eigen::MatrixXd& q, const Eigen::MatrixXd& r);

// One classical RK4 step of the controlled system, templated on the scalar
// (double, ceres::Jet) so that the optimal control differentiates the same
// arithmetic it is evaluated with. `torque(t, x, u)` writes u(t, x); the
// stages are at t, t + dt/2, t + dt/2, t + dt:
//   k1 = f(x),  k2 = f(x + dt/2 k1),  k3 = f(x + dt/2 k2),  k4 = f(x + dt k3),
//   x ← x + dt/6 k1 + dt/3 k2 + dt/3 k3 + dt/6 k4.
// The operations are those of Boost.Odeint's runge_kutta4 (coefficients
// a·dt, summed left to right; its zero tableau entries add ±0, which changes
// no value), so with u ≡ 0 a step is bitwise the core's "rk4" step.
template <typename T, typename Torque>
void ControlledRk4Step(const Body& body, double t, double dt, const Torque& torque, T* x) {
  T k[4][6], stage[6], u[3];
  const double half = (1.0 / 2.0) * dt, sixth = (1.0 / 6.0) * dt, third = (1.0 / 3.0) * dt;
  const double offsets[4] = {0.0, half, half, dt};
  for (int s = 0; s < 4; ++s) {
    for (int i = 0; i < 6; ++i) stage[i] = s == 0 ? x[i] : x[i] + offsets[s] * k[s - 1][i];
    torque(t + offsets[s], static_cast<const T*>(stage), u);
    EulerPoissonRhs(body, static_cast<const T*>(stage), k[s], static_cast<const T*>(u));
  }
  for (int i = 0; i < 6; ++i) {
    x[i] = x[i] + sixth * k[0][i] + third * k[1][i] + third * k[2][i] + sixth * k[3][i];
  }
}

// The closed (or open) loop on the evaluation grid t_n = n·dt, n = 0..steps:
// states x_n and torques u_n = u(t_n, x_n).
struct ControlRun {
  std::vector<double> t;
  std::vector<State> x;
  std::vector<Vec3> u;
};

// Integrates from the family point at θ0 (or from `start`, if given) with
// ControlledRk4Step and the manoeuvre's dt; a null controller means u ≡ 0.
ControlRun SimulateControlled(const ControlManoeuvre& manoeuvre, const Controller* controller,
                              const State* start = nullptr);

// The benchmark metrics (docs/model.md), from a run on the evaluation grid (trapezoidal
// quadrature; u' by differences of successive u_n).
struct ControlMetrics {
  double terminal_error = 0;            // ‖x(T) − x_fam(θ1)‖ (Euclidean, R⁶)
  double effort = 0;                    // ∫|u|² dt
  double effort_pre = 0;                // ∫|u_pre|² dt
  double effort_mix = 0;                // ∫|u_mix|² dt
  double peak_u = 0;                    // max |u|
  double smoothness = 0;                // ∫|u'|² dt
  double kinetic_energy_deviation = 0;  // max |T_kin(t) − T_kin(0)|
  double max_balance_residual = 0;      // max |K_geo(Ω) + K_ext(Γ)|
};
ControlMetrics MeasureControl(const ControlManoeuvre& manoeuvre, const ControlRun& run);

}  // namespace atlas

#endif  // ATLAS_CORE_CONTROL_H_
