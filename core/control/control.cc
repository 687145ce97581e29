#include "core/control.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace atlas {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// ρ² cos θ = μ1 / (I1 − I3): the balance condition on the family (see header).
double FamilyScale(const Body& body) { return body.mu[0] / (body.inertia[0] - body.inertia[2]); }

Vec3 ToVec3(const double* p) { return Vec3(p[0], p[1], p[2]); }

}  // namespace

bool ControlManoeuvre::IsValid(std::string* error) const {
  auto fail = [error](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!body.IsValid(error)) return false;
  if (!(body.mu[0] > 0) || body.mu[1] != 0 || body.mu[2] != 0) {
    return fail("control: the Staude family of the benchmark needs mu = (mu1 > 0, 0, 0)");
  }
  if (!(body.inertia[0] > body.inertia[2])) {
    return fail("control: the Staude family of the benchmark needs I1 > I3");
  }
  if (!std::isfinite(theta0_deg) || !std::isfinite(delta_deg) || std::abs(theta0_deg) >= 90 ||
      std::abs(theta0_deg + delta_deg) >= 90) {
    return fail("control: theta0 and theta0 + delta must lie strictly between -90 and 90 degrees");
  }
  if (!(duration > 0) || !std::isfinite(duration)) {
    return fail("control: the duration T must be positive and finite");
  }
  if (steps < 1) return fail("control: steps must be at least 1");
  return true;
}

double ControlManoeuvre::theta0() const { return theta0_deg * kDegree; }
double ControlManoeuvre::theta1() const { return (theta0_deg + delta_deg) * kDegree; }

Vec3 FamilyOmega(const Body& body, double theta) {
  const double rho = std::sqrt(FamilyScale(body) / std::cos(theta));
  return rho * Vec3(std::cos(theta), 0, std::sin(theta));
}

Vec3 FamilyGamma(double theta) { return -Vec3(std::cos(theta), 0, std::sin(theta)); }

State FamilyState(const Body& body, double theta) {
  return MakeState(FamilyOmega(body, theta), FamilyGamma(theta));
}

Vec3 FamilyOmegaDerivative(const Body& body, double theta) {
  // d/dθ [ρ(cos θ, 0, sin θ)] with ρ' = ρ sin θ / (2 cos θ).
  const double c = std::cos(theta), s = std::sin(theta);
  const double rho = std::sqrt(FamilyScale(body) / c);
  return rho * Vec3(-0.5 * s, 0, (s * s + 2 * c * c) / (2 * c));
}

Vec3 BalanceResidual(const Body& body, const State& x) {
  double geo[3], ext[3];
  KGeo(body, x.data(), geo);
  KExt(body, x.data() + 3, ext);
  return ToVec3(geo) + ToVec3(ext);
}

CurvatureSplit SplitControl(const Body& body, const Vec3& omega, const Vec3& u, double tolerance) {
  double geo[3];
  KGeo(body, omega.data(), geo);
  const Vec3 k = ToVec3(geo);
  const Vec3 ik = body.inertia.cwiseProduct(k);
  const double k_norm2 = k.dot(ik);  // ⟨k, k⟩_I
  const double scale = 1.0 + omega.dot(body.inertia.cwiseProduct(omega));
  CurvatureSplit split;
  if (k_norm2 <= tolerance * tolerance * scale * scale) {
    split.mix = u;
    split.degenerate = true;
    return split;
  }
  // ⟨K_c(u), k⟩_I = (I⁻¹u)ᵀ I k = uᵀk.
  split.pre = (u.dot(k) / k_norm2) * ik;
  split.mix = u - split.pre;
  return split;
}

double FamilyProfile::Theta(double t) const {
  const double tau = ramp * arrival;
  const double cruise_rate = delta / (arrival - tau);
  if (t <= 0) return theta0;
  if (t >= arrival) return theta0 + delta;
  // G(t) = ∫₀ᵗ g: τ(σ³ − σ⁴/2) on a ramp (σ the ramp's progress), τ/2 + (t − τ) cruising.
  if (t < tau) {
    const double sigma = t / tau;
    return theta0 +
           cruise_rate * tau * (sigma * sigma * sigma - 0.5 * sigma * sigma * sigma * sigma);
  }
  if (t <= arrival - tau) return theta0 + cruise_rate * (0.5 * tau + (t - tau));
  const double sigma = (arrival - t) / tau;
  return theta0 + delta -
         cruise_rate * tau * (sigma * sigma * sigma - 0.5 * sigma * sigma * sigma * sigma);
}

double FamilyProfile::Rate(double t) const {
  const double tau = ramp * arrival;
  const double cruise_rate = delta / (arrival - tau);
  if (t <= 0 || t >= arrival) return 0;
  double sigma = 1;
  if (t < tau) sigma = t / tau;
  if (t > arrival - tau) sigma = (arrival - t) / tau;
  return cruise_rate * sigma * sigma * (3 - 2 * sigma);  // g = 3σ² − 2σ³
}

double FamilyProfile::Acceleration(double t) const {
  const double tau = ramp * arrival;
  const double cruise_rate = delta / (arrival - tau);
  if (t <= 0 || t >= arrival) return 0;
  if (t < tau) {
    const double sigma = t / tau;
    return cruise_rate * 6 * sigma * (1 - sigma) / tau;
  }
  if (t > arrival - tau) {
    const double sigma = (arrival - t) / tau;
    return -cruise_rate * 6 * sigma * (1 - sigma) / tau;
  }
  return 0;
}

FamilyReference ReferenceAt(const Body& body, const FamilyProfile& profile, double t) {
  const double theta = profile.Theta(t), rate = profile.Rate(t);
  FamilyReference ref;
  ref.x = MakeState(FamilyOmega(body, theta) + Vec3(0, rate, 0), FamilyGamma(theta));
  ref.omega_rate = FamilyOmegaDerivative(body, theta) * rate + Vec3(0, profile.Acceleration(t), 0);
  ref.torque = body.inertia.cwiseProduct(ref.omega_rate - BalanceResidual(body, ref.x));
  return ref;
}

bool GcctOptions::IsValid(std::string* error) const {
  if (!(ramp > 0 && ramp <= 0.5)) {
    if (error != nullptr) *error = "gcct: ramp must lie in (0, 0.5]";
    return false;
  }
  if (!(natural_frequency >= 0 && std::isfinite(natural_frequency)) ||
      !(damping >= 0 && std::isfinite(damping))) {
    if (error != nullptr) *error = "gcct: natural_frequency and damping must be finite and >= 0";
    return false;
  }
  return true;
}

GcctController::GcctController(const ControlManoeuvre& manoeuvre, const GcctOptions& options)
    : body_(manoeuvre.body), options_(options) {
  profile_.theta0 = manoeuvre.theta0();
  profile_.delta = manoeuvre.theta1() - manoeuvre.theta0();
  profile_.arrival = manoeuvre.duration;
  profile_.ramp = options.ramp;
}

Vec3 GcctController::Torque(double t, const State& x) const {
  const FamilyReference ref = ReferenceAt(body_, profile_, t);
  const Vec3 omega = x.head<3>(), gamma = x.tail<3>();
  const Vec3 omega_ref = ref.x.head<3>(), gamma_ref = ref.x.tail<3>();
  const double wn = options_.natural_frequency, zeta = options_.damping;
  const Vec3 acceleration =
      ref.omega_rate - 2 * zeta * wn * (omega - omega_ref) + wn * wn * gamma_ref.cross(gamma);
  return body_.inertia.cwiseProduct(acceleration - BalanceResidual(body_, x));
}

bool BaselineOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!(arrival_fraction > 0 && arrival_fraction <= 1)) {
    return fail("baseline: arrival_fraction must lie in (0, 1]");
  }
  if (!(ramp > 0 && ramp <= 0.5)) return fail("baseline: ramp must lie in (0, 0.5]");
  if (!(state_weight > 0) || !(torque_weight > 0) || !std::isfinite(state_weight) ||
      !std::isfinite(torque_weight)) {
    return fail("baseline: state_weight and torque_weight must be positive and finite");
  }
  if (gain_table_size < 2) return fail("baseline: gain_table_size must be at least 2");
  return true;
}

namespace {

// The five error coordinates at the family point θ: rows of P (5×6), z = P δx.
Eigen::Matrix<double, 5, 6> ErrorCoordinates(double theta) {
  Eigen::Matrix<double, 5, 6> p = Eigen::Matrix<double, 5, 6>::Zero();
  p.block<3, 3>(0, 0).setIdentity();
  p(3, 4) = 1;  // e2: tangent to S² at Γ = −(cos θ, 0, sin θ)
  // dΓ_fam/dθ = (sin θ, 0, −cos θ), the other unit tangent.
  p(4, 3) = std::sin(theta);
  p(4, 5) = -std::cos(theta);
  return p;
}

}  // namespace

BaselineController::BaselineController(const ControlManoeuvre& manoeuvre,
                                       const BaselineOptions& options)
    : body_(manoeuvre.body) {
  profile_.theta0 = manoeuvre.theta0();
  profile_.delta = manoeuvre.theta1() - manoeuvre.theta0();
  profile_.arrival = options.arrival_fraction * manoeuvre.duration;
  profile_.ramp = options.ramp;
  theta_min_ = std::min(manoeuvre.theta0(), manoeuvre.theta1());
  theta_max_ = std::max(manoeuvre.theta0(), manoeuvre.theta1());
  const int n = options.gain_table_size;
  Eigen::MatrixXd b_full = Eigen::MatrixXd::Zero(6, 3);
  for (int i = 0; i < 3; ++i) b_full(i, i) = 1.0 / body_.inertia[i];
  const Eigen::MatrixXd q = options.state_weight * Eigen::MatrixXd::Identity(5, 5);
  const Eigen::MatrixXd r = options.torque_weight * Eigen::MatrixXd::Identity(3, 3);
  for (int i = 0; i < n; ++i) {
    const double theta = theta_min_ + (theta_max_ - theta_min_) * i / (n - 1);
    const Eigen::Matrix<double, 5, 6> p = ErrorCoordinates(theta);
    const Eigen::MatrixXd a =
        p * EulerPoissonJacobian(body_, FamilyState(body_, theta)) * p.transpose();
    const Eigen::MatrixXd k = LqrGain(a, p * b_full, q, r);
    if (k.size() != 15) {
      throw std::runtime_error(
          "baseline: no stabilising LQR gain at theta = " + std::to_string(theta) + " rad");
    }
    gains_.push_back(Gain(k));
  }
}

BaselineController::Gain BaselineController::GainAt(double theta) const {
  if (theta_max_ == theta_min_) return gains_.front();
  const double s = std::clamp((theta - theta_min_) / (theta_max_ - theta_min_), 0.0, 1.0) *
                   static_cast<double>(gains_.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(s), gains_.size() - 2);
  const double w = s - static_cast<double>(i);
  return (1 - w) * gains_[i] + w * gains_[i + 1];
}

Vec3 BaselineController::Torque(double t, const State& x) const {
  const double theta = profile_.Theta(t);
  const Eigen::Matrix<double, 5, 1> z = ErrorCoordinates(theta) * (x - FamilyState(body_, theta));
  return -GainAt(theta) * z;
}

PiecewiseLinearController::PiecewiseLinearController(double duration, std::vector<Vec3> nodes)
    : duration_(duration), nodes_(std::move(nodes)) {}

Vec3 PiecewiseLinearController::Torque(double t, const State&) const {
  if (nodes_.empty()) return Vec3::Zero();
  if (nodes_.size() == 1) return nodes_.front();
  const double intervals = static_cast<double>(nodes_.size() - 1);
  const double s = std::clamp(t / duration_, 0.0, 1.0) * intervals;
  const std::size_t k = std::min(static_cast<std::size_t>(s), nodes_.size() - 2);
  const double w = s - static_cast<double>(k);
  return (1 - w) * nodes_[k] + w * nodes_[k + 1];
}

Eigen::MatrixXd LqrGain(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                        const Eigen::MatrixXd& q, const Eigen::MatrixXd& r) {
  const Eigen::Index n = a.rows();
  const Eigen::MatrixXd r_inv = r.inverse();
  Eigen::MatrixXd h(2 * n, 2 * n);
  h << a, -b * r_inv * b.transpose(), -q, -a.transpose();
  Eigen::EigenSolver<Eigen::MatrixXd> solver(h);
  if (solver.info() != Eigen::Success) return {};  // the QR algorithm did not converge
  Eigen::MatrixXcd stable(2 * n, n);
  Eigen::Index count = 0;
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    if (solver.eigenvalues()[i].real() < 0) {
      if (count == n) return {};
      stable.col(count++) = solver.eigenvectors().col(i);
    }
  }
  if (count != n) return {};
  // P = X2 X1⁻¹ for the stable subspace [X1; X2]; real and symmetric in exact arithmetic.
  const Eigen::MatrixXcd x1 = stable.topRows(n), x2 = stable.bottomRows(n);
  Eigen::MatrixXd p = (x2 * x1.inverse()).real();
  p = 0.5 * (p + p.transpose()).eval();
  const Eigen::MatrixXd riccati = a.transpose() * p + p * a - p * b * r_inv * b.transpose() * p + q;
  if (!(riccati.norm() <= 1e-8 * (1 + q.norm() + p.norm()))) return {};
  // The certificate that the gain stabilises, whatever the eigen-solve did
  // near the imaginary axis: with the Riccati equation, A_clᵀP + PA_cl = −W for
  // A_cl = A − BK and W = Q + PBR⁻¹BᵀP, so P ≻ 0 and W ≻ 0 make A_cl Hurwitz
  // (Lyapunov). Symmetric eigenproblems, whose solver always converges.
  const Eigen::MatrixXd w = q + p * b * r_inv * b.transpose() * p;
  for (const Eigen::MatrixXd* m : {static_cast<const Eigen::MatrixXd*>(&p), &w}) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> definite(0.5 * (*m + m->transpose()),
                                                            Eigen::EigenvaluesOnly);
    if (definite.info() != Eigen::Success || !(definite.eigenvalues().minCoeff() > 0)) return {};
  }
  return r_inv * b.transpose() * p;
}

ControlRun SimulateControlled(const ControlManoeuvre& manoeuvre, const Controller* controller,
                              const State* start) {
  const Body& body = manoeuvre.body;
  const double dt = manoeuvre.dt();
  ControlRun run;
  State x = start != nullptr ? *start : FamilyState(body, manoeuvre.theta0());
  auto torque = [controller](double t, const double* state, double* u) {
    const Vec3 value = controller != nullptr ? controller->Torque(t, Eigen::Map<const State>(state))
                                             : Vec3::Zero();
    for (int i = 0; i < 3; ++i) u[i] = value[i];
  };
  for (int n = 0;; ++n) {
    const double t = n * dt;
    run.t.push_back(t);
    run.x.push_back(x);
    run.u.push_back(controller != nullptr ? controller->Torque(t, x) : Vec3::Zero());
    if (n == manoeuvre.steps) break;
    ControlledRk4Step(body, t, dt, torque, x.data());
  }
  return run;
}

ControlMetrics MeasureControl(const ControlManoeuvre& manoeuvre, const ControlRun& run) {
  const Body& body = manoeuvre.body;
  ControlMetrics m;
  if (run.x.empty()) return m;
  m.terminal_error = (run.x.back() - FamilyState(body, manoeuvre.theta1())).norm();
  const double kinetic0 = KineticEnergy(body, run.x.front().head<3>());
  double previous_u2 = 0, previous_pre2 = 0, previous_mix2 = 0;
  for (std::size_t n = 0; n < run.x.size(); ++n) {
    const Vec3& u = run.u[n];
    const CurvatureSplit split = SplitControl(body, run.x[n].head<3>(), u);
    const double u2 = u.squaredNorm(), pre2 = split.pre.squaredNorm(),
                 mix2 = split.mix.squaredNorm();
    if (n > 0) {
      const double h = run.t[n] - run.t[n - 1];
      m.effort += 0.5 * h * (previous_u2 + u2);
      m.effort_pre += 0.5 * h * (previous_pre2 + pre2);
      m.effort_mix += 0.5 * h * (previous_mix2 + mix2);
      m.smoothness += (u - run.u[n - 1]).squaredNorm() / h;  // ∫|Δu/h|² over the step
    }
    previous_u2 = u2;
    previous_pre2 = pre2;
    previous_mix2 = mix2;
    m.peak_u = std::max(m.peak_u, std::sqrt(u2));
    m.kinetic_energy_deviation = std::max(
        m.kinetic_energy_deviation, std::abs(KineticEnergy(body, run.x[n].head<3>()) - kinetic0));
    m.max_balance_residual =
        std::max(m.max_balance_residual, BalanceResidual(body, run.x[n]).norm());
  }
  return m;
}

}  // namespace atlas
