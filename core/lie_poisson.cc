#include "core/lie_poisson.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace atlas {
namespace {

using Quat = Eigen::Quaterniond;

// Yoshida's triple jump: w1 = 1/(2 − 2^{1/3}), w0 = 1 − 2w1.
const double kTripleJumpOuter = 1.0 / (2.0 - std::cbrt(2.0));
const std::array<double, 1> kOrder2 = {1.0};
const std::array<double, 3> kOrder4 = {kTripleJumpOuter, 1.0 - 2.0 * kTripleJumpOuter,
                                       kTripleJumpOuter};
// Yoshida (1990), Table 1, solution A: w1, w2, w3; w0 = 1 − 2(w1 + w2 + w3).
constexpr double kW1 = -1.17767998417887, kW2 = 0.235573213359357, kW3 = 0.784513610477560;
constexpr double kW0 = 1.0 - 2.0 * (kW1 + kW2 + kW3);
constexpr std::array<double, 7> kOrder6 = {kW3, kW2, kW1, kW0, kW1, kW2, kW3};

// sin θ and cos θ: for the small angles of a step (|θ| < 1/4) by their Taylor
// polynomials, whose first omitted terms are below 1e-19, several times
// cheaper than a library call; otherwise by the library.
struct SinCos {
  double sin, cos;
};

// Taylor coefficients (−1)ⁿ/(2n+1)! of sin θ/θ and (−1)ⁿ/(2n)! of cos θ in θ²,
// evaluated by Horner's rule with multiplications only.
constexpr double kSinSeries[] = {1.0, -1.0 / 6, 1.0 / 120, -1.0 / 5040, 1.0 / 362880,
                                 -1.0 / 39916800, 1.0 / 6227020800.0};
constexpr double kCosSeries[] = {1.0, -1.0 / 2, 1.0 / 24, -1.0 / 720, 1.0 / 40320,
                                 -1.0 / 3628800, 1.0 / 479001600.0};

template <std::size_t N>
double Horner(const double (&coefficients)[N], double x) {
  double sum = coefficients[N - 1];
  for (std::size_t k = N - 1; k-- > 0;) sum = sum * x + coefficients[k];
  return sum;
}

SinCos SinCosOf(double theta) {
  if (std::abs(theta) >= 0.25) return {std::sin(theta), std::cos(theta)};
  const double t2 = theta * theta;
  return {theta * Horner(kSinSeries, t2), Horner(kCosSeries, t2)};
}

// The splitting works on M = IΩ; tangents are (δM, δΓ).
struct SplitState {
  Vec3 m, gamma;
  Quat q;
  bool attitude;
  Tangents tangents;
};

// Coefficients of the rotation v ↦ v + s (v × a) + c (a(a·v) − φ²v), φ = |a|,
// the flow of v' = v × w for time 1 with a = w, and of its derivative in a:
// s = sin φ/φ, c = (1 − cos φ)/φ², s'(φ)/φ and c'(φ)/φ.
struct RotationCoefficients {
  double s, c, ds, dc;
};

RotationCoefficients CoefficientsOf(double phi) {
  const double p2 = phi * phi;
  RotationCoefficients k;
  if (phi < 0.25) {
    // Taylor series in φ²; the first omitted term is below 1e-16 relative at 0.25.
    // s'/φ = Σ_{n≥1} (−1)ⁿ 2n φ^{2n−2}/(2n+1)!,  c'/φ = Σ_{n≥1} (−1)ⁿ 2n φ^{2n−2}/(2n+2)!.
    constexpr double kS[] = {1.0, -1.0 / 6, 1.0 / 120, -1.0 / 5040, 1.0 / 362880,
                             -1.0 / 39916800};
    constexpr double kC[] = {0.5, -1.0 / 24, 1.0 / 720, -1.0 / 40320, 1.0 / 3628800,
                             -1.0 / 479001600.0};
    constexpr double kDs[] = {-1.0 / 3, 1.0 / 30, -1.0 / 840, 1.0 / 45360, -1.0 / 3991680};
    constexpr double kDc[] = {-1.0 / 12, 1.0 / 180, -1.0 / 6720, 1.0 / 453600,
                              -1.0 / 47900160};
    k.s = Horner(kS, p2);
    k.c = Horner(kC, p2);
    k.ds = Horner(kDs, p2);
    k.dc = Horner(kDc, p2);
  } else {
    const double sin_phi = std::sin(phi), cos_phi = std::cos(phi);
    const double half = std::sin(0.5 * phi) / (0.5 * phi);
    k.s = sin_phi / phi;
    k.c = 0.5 * half * half;  // (1 − cos φ)/φ² = 2 sin²(φ/2)/φ², without cancellation
    k.ds = (phi * cos_phi - sin_phi) / (p2 * phi);
    k.dc = (phi * sin_phi - 2 * (1 - cos_phi)) / (p2 * p2);
  }
  return k;
}

Vec3 Rotate(const RotationCoefficients& k, const Vec3& a, double phi2, const Vec3& v) {
  return v + k.s * v.cross(a) + k.c * (a * a.dot(v) - phi2 * v);
}

// Γ' = Γ × Ω with Ω = h c_i M_i e_i constant; also M' = M × Ω.
class AxisRotation {
 public:
  AxisRotation(int axis, double coefficient) : i_(axis), j_((axis + 1) % 3), k_((axis + 2) % 3),
                                               coefficient_(coefficient) {}

  void Apply(SplitState& s, double h) const {
    if (coefficient_ == 0) return;
    const double rate = h * coefficient_;
    const double theta = rate * s.m[i_];
    const SinCos trig = SinCosOf(theta);
    const double c = trig.cos, sn = trig.sin;
    // (v × e_i)_j = v_k and (v × e_i)_k = −v_j: v_j ← c v_j + s v_k, v_k ← c v_k − s v_j.
    auto rotate = [&](Vec3& v) {
      const double vj = v[j_], vk = v[k_];
      v[j_] = c * vj + sn * vk;
      v[k_] = c * vk - sn * vj;
    };
    rotate(s.m);
    rotate(s.gamma);
    for (int t = 0; t < s.tangents.cols(); ++t) {
      auto column = s.tangents.col(t);
      Vec3 dm = column.head<3>(), dg = column.tail<3>();
      const double dtheta = rate * dm[i_];
      rotate(dm);
      rotate(dg);
      // ∂v'/∂θ = (v'_k, −v'_j) in the (j, k) plane.
      dm[j_] += dtheta * s.m[k_];
      dm[k_] -= dtheta * s.m[j_];
      dg[j_] += dtheta * s.gamma[k_];
      dg[k_] -= dtheta * s.gamma[j_];
      column << dm, dg;
    }
    if (s.attitude) {
      const SinCos half = SinCosOf(0.5 * theta);
      Quat turn(half.cos, 0, 0, 0);
      turn.vec()[i_] = half.sin;
      s.q = s.q * turn;
    }
  }

 private:
  int i_, j_, k_;
  double coefficient_;
};

// Γ' = Γ × M/I_a with M fixed: a rotation of Γ about M by the angle h|M|/I_a.
class FreeRotation {
 public:
  explicit FreeRotation(double inertia) : inverse_inertia_(1.0 / inertia) {}

  void Apply(SplitState& s, double h) const {
    const double rate = h * inverse_inertia_;
    const Vec3 a = rate * s.m;
    const double phi2 = a.squaredNorm(), phi = std::sqrt(phi2);
    const RotationCoefficients k = CoefficientsOf(phi);
    const Vec3 gamma = s.gamma;
    s.gamma = Rotate(k, a, phi2, gamma);
    for (int t = 0; t < s.tangents.cols(); ++t) {
      auto column = s.tangents.col(t);
      const Vec3 da = rate * column.head<3>();
      const Vec3 dg = column.tail<3>();
      const double a_da = a.dot(da);
      // d/da of the rotation formula, applied to δa.
      const Vec3 from_axis = k.s * gamma.cross(da) + k.ds * a_da * gamma.cross(a) +
                             k.c * (da * a.dot(gamma) + a * gamma.dot(da) - 2 * a_da * gamma) +
                             k.dc * a_da * (a * a.dot(gamma) - phi2 * gamma);
      column.tail<3>() = Rotate(k, a, phi2, dg) + from_axis;
    }
    if (s.attitude) {
      // q ← q ⊗ exp(a/2) = q ⊗ (cos(φ/2), sin(φ/2)/φ · a).
      const double half_sinc = phi < 1e-8 ? 0.5 * (1 - phi2 / 24) : std::sin(0.5 * phi) / phi;
      Quat turn;
      turn.w() = std::cos(0.5 * phi);
      turn.vec() = half_sinc * a;
      s.q = s.q * turn;
    }
  }

 private:
  double inverse_inertia_;
};

class LiePoissonIntegrator final : public Integrator {
 public:
  LiePoissonIntegrator(int order, double dt)
      : order_(order), dt_(dt), weights_(LiePoissonWeights(order)),
        name_("lie_poisson" + std::to_string(order)) {}

  std::string_view name() const override { return name_; }
  int order() const override { return order_; }

  void do_step(const Body& body, Orbit& orbit, double dt) override {
    Prepare(body);
    SplitState s = Load(body, orbit);
    Step(body, s, dt);
    Store(body, s, orbit);
    orbit.t += dt;
  }

  void Advance(const Body& body, Orbit& orbit, double span,
               const StepObserver* observer) override {
    if (span <= 0) return;
    const long steps = FixedStepCount(span, dt_);
    const double h = span / steps;
    const double t0 = orbit.t;
    Prepare(body);
    SplitState s = Load(body, orbit);
    for (long n = 1; n <= steps; ++n) {
      Step(body, s, h);
      if (observer != nullptr) {
        Store(body, s, orbit);
        orbit.t = t0 + n * h;
        (*observer)(orbit, h);
      }
    }
    Store(body, s, orbit);
    orbit.t = t0 + span;
  }

 private:
  SplitState Load(const Body& body, const Orbit& orbit) const {
    SplitState s{body.inertia.cwiseProduct(orbit.x.head<3>()), orbit.x.tail<3>(), orbit.q,
                 orbit.track_attitude, orbit.tangents};
    s.tangents.topRows<3>() = body.inertia.asDiagonal() * s.tangents.topRows<3>();
    return s;
  }

  void Store(const Body& body, const SplitState& s, Orbit& orbit) const {
    orbit.x << s.m.cwiseQuotient(body.inertia), s.gamma;
    orbit.q = s.q;
    orbit.tangents.topRows<3>() = body.inertia.cwiseInverse().asDiagonal() * s.tangents.topRows<3>();
    orbit.tangents.bottomRows<3>() = s.tangents.bottomRows<3>();
  }

  // The composition Π S2(w_s h) with adjacent half kicks merged.
  // Needs Prepare(body) first.
  void Step(const Body& body, SplitState& s, double h) {
    double pending_kick = 0.5 * weights_[0] * h;
    for (std::size_t stage = 0; stage < weights_.size(); ++stage) {
      const double w = weights_[stage] * h;
      Kick(body, s, pending_kick);
      axis_j_->Apply(s, 0.5 * w);
      axis_k_->Apply(s, w);
      axis_j_->Apply(s, 0.5 * w);
      free_->Apply(s, w);
      const double next = stage + 1 < weights_.size() ? weights_[stage + 1] * h : 0.0;
      pending_kick = 0.5 * (w + next);
    }
    Kick(body, s, pending_kick);
  }

  static void Kick(const Body& body, SplitState& s, double h) {
    s.m += h * body.mu.cross(s.gamma);
    for (int t = 0; t < s.tangents.cols(); ++t) {
      s.tangents.col(t).head<3>() += h * body.mu.cross(Vec3(s.tangents.col(t).tail<3>()));
    }
  }

  // The split of T depends on the body only; rebuilt when the body changes.
  void Prepare(const Body& body) {
    if (free_ && body.inertia == prepared_for_) return;
    prepared_for_ = body.inertia;
    std::array<int, 3> axes = {0, 1, 2};
    std::sort(axes.begin(), axes.end(),
              [&](int p, int q) { return body.inertia[p] < body.inertia[q]; });
    const int a = axes[1], j = axes[0], k = axes[2];
    auto coefficient = [&](int i) { return 1.0 / body.inertia[i] - 1.0 / body.inertia[a]; };
    free_ = std::make_unique<FreeRotation>(body.inertia[a]);
    axis_j_ = std::make_unique<AxisRotation>(j, coefficient(j));
    axis_k_ = std::make_unique<AxisRotation>(k, coefficient(k));
  }

  int order_;
  double dt_;
  std::span<const double> weights_;
  std::string name_;
  Vec3 prepared_for_ = Vec3::Zero();
  std::unique_ptr<FreeRotation> free_;
  std::unique_ptr<AxisRotation> axis_j_, axis_k_;
};

}  // namespace

std::span<const double> LiePoissonWeights(int order) {
  switch (order) {
    case 2: return kOrder2;
    case 4: return kOrder4;
    case 6: return kOrder6;
  }
  return {};
}

std::unique_ptr<Integrator> MakeLiePoissonIntegrator(int order, double dt) {
  return std::make_unique<LiePoissonIntegrator>(order, dt);
}

}  // namespace atlas
