#include "core/lie_poisson.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace atlas {
namespace {

namespace sp = splitting;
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

// The attitude q ← q ⊗ turn of every rotation substep (the scalar path only).
struct QuaternionAttitude {
  static constexpr bool kTracked = true;
  bool enabled = false;
  Quat q = Quat::Identity();

  // A rotation by θ about body axis i: q ⊗ (cos θ/2, sin θ/2 e_i).
  void TurnAboutAxis(int i, double theta) {
    if (!enabled) return;
    double s, c;
    sp::AngleSinCos(0.5 * theta, &s, &c);
    Quat turn(c, 0, 0, 0);
    turn.vec()[i] = s;
    q = q * turn;
  }
  // q ⊗ exp(a/2) = q ⊗ (cos(φ/2), sin(φ/2)/φ · a), φ = |a|.
  void TurnAbout(const double* a, double phi, double phi2) {
    if (!enabled) return;
    const double half_sinc = phi < 1e-8 ? 0.5 * (1 - phi2 / 24) : std::sin(0.5 * phi) / phi;
    Quat turn;
    turn.w() = std::cos(0.5 * phi);
    turn.vec() = half_sinc * Vec3(a[0], a[1], a[2]);
    q = q * turn;
  }
};

// The orbit on M = IΩ while it is integrated; tangents are (δM, δΓ).
struct ScalarState {
  double m[3], g[3];
  std::vector<sp::Tangent<double>> tangents;
  QuaternionAttitude attitude;
};

class LiePoissonIntegrator final : public FixedStepIntegrator {
 public:
  LiePoissonIntegrator(int order, double dt)
      : FixedStepIntegrator(dt), order_(order), name_("lie_poisson" + std::to_string(order)) {}

  std::string_view name() const override { return name_; }
  int order() const override { return order_; }

  void do_step(const Body& body, Orbit& orbit, double dt) override {
    Prepare(body);
    Load(orbit);
    sp::WithAxes(plan_, [&](auto axes) {
      sp::Step<decltype(axes)>(plan_, dt, s_.m, s_.g, s_.tangents, s_.attitude);
    });
    Store(orbit);
    orbit.t += dt;
  }

  void AdvanceSteps(const Body& body, Orbit& orbit, const FixedSchedule& schedule,
                    const StepObserver* observer) override {
    const double t0 = orbit.t;
    Prepare(body);
    Load(orbit);
    sp::WithAxes(plan_, [&](auto axes) {
      IntegrateNSteps(
          schedule,
          [&](double h) {
            sp::Step<decltype(axes)>(plan_, h, s_.m, s_.g, s_.tangents, s_.attitude);
          },
          [&](long n) {
            if (observer != nullptr) {
              Store(orbit);
              orbit.t = schedule.TimeAt(t0, n);
              (*observer)(orbit, schedule.h);
            }
            return true;
          });
    });
    Store(orbit);
    orbit.t = schedule.TimeAt(t0, schedule.steps);
  }

 private:
  // M = IΩ and δM = I δΩ, component by component.
  void Load(const Orbit& orbit) {
    for (int i = 0; i < 3; ++i) {
      s_.m[i] = body_inertia_[i] * orbit.x[i];
      s_.g[i] = orbit.x[3 + i];
    }
    s_.tangents.resize(orbit.tangents.cols());
    for (int t = 0; t < orbit.tangents.cols(); ++t) {
      for (int i = 0; i < 3; ++i) {
        s_.tangents[t].dm[i] = body_inertia_[i] * orbit.tangents(i, t);
        s_.tangents[t].dg[i] = orbit.tangents(3 + i, t);
      }
    }
    s_.attitude.enabled = orbit.track_attitude;
    s_.attitude.q = orbit.q;
  }

  // Ω = M/I and δΩ = I⁻¹ δM (the latter with the reciprocal, as the batch).
  void Store(Orbit& orbit) const {
    for (int i = 0; i < 3; ++i) {
      orbit.x[i] = s_.m[i] / body_inertia_[i];
      orbit.x[3 + i] = s_.g[i];
    }
    for (int t = 0; t < orbit.tangents.cols(); ++t) {
      for (int i = 0; i < 3; ++i) {
        orbit.tangents(i, t) = plan_.inverse_inertia[i] * s_.tangents[t].dm[i];
        orbit.tangents(3 + i, t) = s_.tangents[t].dg[i];
      }
    }
    if (orbit.track_attitude) orbit.q = s_.attitude.q;
  }

  // The split of T depends on the body only; rebuilt when the body changes.
  void Prepare(const Body& body) {
    if (prepared_ && body.inertia == body_inertia_ && body.mu == body_mu_) return;
    prepared_ = true;
    body_inertia_ = body.inertia;
    body_mu_ = body.mu;
    plan_ = SplitPlanFor(body, order_);
  }

  int order_;
  std::string name_;
  bool prepared_ = false;
  Vec3 body_inertia_ = Vec3::Ones(), body_mu_ = Vec3::Zero();
  sp::SplitPlan plan_;
  ScalarState s_;
};

}  // namespace

std::span<const double> LiePoissonWeights(int order) {
  switch (order) {
    case 2:
      return kOrder2;
    case 4:
      return kOrder4;
    case 6:
      return kOrder6;
  }
  return {};
}

splitting::SplitPlan SplitPlanFor(const Body& body, int order) {
  sp::SplitPlan plan;
  std::array<int, 3> axes = {0, 1, 2};
  std::sort(axes.begin(), axes.end(),
            [&](int p, int q) { return body.inertia[p] < body.inertia[q]; });
  plan.free_axis = axes[1];
  plan.axis_j = axes[0];
  plan.axis_k = axes[2];
  const double inverse_a = 1.0 / body.inertia[plan.free_axis];
  plan.inverse_inertia_a = inverse_a;
  plan.coefficient_j = 1.0 / body.inertia[plan.axis_j] - inverse_a;
  plan.coefficient_k = 1.0 / body.inertia[plan.axis_k] - inverse_a;
  for (int i = 0; i < 3; ++i) {
    plan.mu[i] = body.mu[i];
    plan.inertia[i] = body.inertia[i];
    plan.inverse_inertia[i] = 1.0 / body.inertia[i];
  }
  const std::span<const double> weights = LiePoissonWeights(order);
  plan.num_weights = static_cast<int>(weights.size());
  std::copy(weights.begin(), weights.end(), plan.weights);
  double largest_weight = 0, weight_total = 0;
  for (double w : weights) {
    largest_weight = std::max(largest_weight, std::fabs(w));
    weight_total += std::fabs(w);
  }
  plan.angle_rate = largest_weight * std::max({0.5 * std::fabs(plan.coefficient_j),
                                               std::fabs(plan.coefficient_k), inverse_a});
  plan.kick_reach = weight_total * body.mu.norm();
  return plan;
}

std::unique_ptr<Integrator> MakeLiePoissonIntegrator(int order, double dt) {
  return std::make_unique<LiePoissonIntegrator>(order, dt);
}

}  // namespace atlas
