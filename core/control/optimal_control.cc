// Ceres lives only in this translation unit: its templates are heavy.
#include "core/optimal_control.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

namespace atlas {
namespace {

// Φ_k: `substeps` RK4 steps over one mesh interval [t0, t0 + h] with u linear
// from ua (at t0) to ub (at t0 + h).
struct IntervalFlow {
  Body body;
  double t0 = 0;
  double h = 0;
  int substeps = 1;

  template <typename T>
  void Propagate(const T* x0, const T* ua, const T* ub, T* x) const {
    for (int i = 0; i < 6; ++i) x[i] = x0[i];
    const double t0_copy = t0, h_copy = h;
    auto torque = [ua, ub, t0_copy, h_copy](double t, const T*, T* u) {
      const double w = (t - t0_copy) / h_copy;
      for (int i = 0; i < 3; ++i) u[i] = (1.0 - w) * ua[i] + w * ub[i];
    };
    const double dt = h / substeps;
    for (int j = 0; j < substeps; ++j) ControlledRk4Step(body, t0 + j * dt, dt, torque, x);
  }
};

// √ρ (c + λ/ρ) with c = x_{k+1} − Φ_k(x_k, u_k, u_{k+1}).
struct DefectResidual {
  IntervalFlow flow;
  double sqrt_penalty = 1;
  std::array<double, 6> shift{};  // λ/ρ

  template <typename T>
  bool operator()(const T* x0, const T* ua, const T* ub, const T* x1, T* residual) const {
    T x[6];
    flow.Propagate(x0, ua, ub, x);
    for (int i = 0; i < 6; ++i) residual[i] = sqrt_penalty * (x1[i] - x[i] + shift[i]);
    return true;
  }
};

// √ρ (c + λ/ρ) with c = the five free coordinates of Φ_{N−1} − x_target:
// Ω − Ω*, and Γ − Γ* projected on e2 and on dΓ_fam/dθ at the target.
struct TerminalResidual {
  IntervalFlow flow;
  State target;
  Vec3 tangent_a, tangent_b;
  double sqrt_penalty = 1;
  std::array<double, 5> shift{};

  template <typename T>
  void Constraint(const T* x0, const T* ua, const T* ub, T* c) const {
    T x[6];
    flow.Propagate(x0, ua, ub, x);
    for (int i = 0; i < 3; ++i) c[i] = x[i] - target[i];
    c[3] = T(0);
    c[4] = T(0);
    for (int i = 0; i < 3; ++i) {
      c[3] += tangent_a[i] * (x[3 + i] - target[3 + i]);
      c[4] += tangent_b[i] * (x[3 + i] - target[3 + i]);
    }
  }

  template <typename T>
  bool operator()(const T* x0, const T* ua, const T* ub, T* residual) const {
    T c[5];
    Constraint(x0, ua, ub, c);
    for (int i = 0; i < 5; ++i) residual[i] = sqrt_penalty * (c[i] + shift[i]);
    return true;
  }
};

// ½∫|u|² over one interval as ½|r|²: h/3 (a² + ab + b²) = (√(h/3)(a + b/2))² + (√h/2 · b)².
struct EffortResidual {
  double h = 0;

  template <typename T>
  bool operator()(const T* ua, const T* ub, T* residual) const {
    const double c1 = std::sqrt(h / 3.0), c2 = 0.5 * std::sqrt(h);
    for (int i = 0; i < 3; ++i) {
      residual[i] = c1 * (ua[i] + 0.5 * ub[i]);
      residual[3 + i] = c2 * ub[i];
    }
    return true;
  }
};

double MaxAbs(const std::vector<double>& v) {
  double m = 0;
  for (double value : v) m = std::max(m, std::abs(value));
  return m;
}

}  // namespace

bool OptimalControlOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (intervals < 1) return fail("optimal: intervals must be at least 1");
  if (substeps < 1) return fail("optimal: substeps must be at least 1");
  if (!(penalty > 0) || !std::isfinite(penalty)) return fail("optimal: penalty must be positive");
  if (max_outer_iterations < 1 || max_inner_iterations < 1) {
    return fail("optimal: iteration limits must be at least 1");
  }
  if (!(constraint_tolerance > 0)) return fail("optimal: constraint_tolerance must be positive");
  return true;
}

bool SolveMinimumEffort(const ControlManoeuvre& manoeuvre, const OptimalControlOptions& options,
                        OptimalControlResult* result, std::string* error) {
  if (!manoeuvre.IsValid(error) || !options.IsValid(error)) return false;
  const Body& body = manoeuvre.body;
  const int n = options.intervals;
  const double h = manoeuvre.duration / n;
  const double sqrt_penalty = std::sqrt(options.penalty);

  // Initial guess: the GCCT reference path and its feedforward torque.
  FamilyProfile profile;
  profile.theta0 = manoeuvre.theta0();
  profile.delta = manoeuvre.theta1() - manoeuvre.theta0();
  profile.arrival = manoeuvre.duration;
  std::vector<std::array<double, 6>> states(n);
  std::vector<std::array<double, 3>> torques(n + 1);
  for (int k = 0; k <= n; ++k) {
    const FamilyReference ref = ReferenceAt(body, profile, k * h);
    const bool warm = options.warm_start_on_family;
    if (k < n) {
      const State x = k == 0 || !warm ? FamilyState(body, manoeuvre.theta0()) : ref.x;
      std::copy(x.data(), x.data() + 6, states[k].begin());
    }
    const Vec3 u = warm ? ref.torque : Vec3::Zero();
    std::copy(u.data(), u.data() + 3, torques[k].begin());
  }

  ceres::Problem problem;
  std::vector<DefectResidual*> defects;
  TerminalResidual* terminal = nullptr;
  std::vector<ceres::ResidualBlockId> effort_blocks;
  for (int k = 0; k < n; ++k) {
    IntervalFlow flow{body, k * h, h, options.substeps};
    if (k + 1 < n) {
      auto* defect = new DefectResidual{flow, sqrt_penalty, {}};
      defects.push_back(defect);
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<DefectResidual, 6, 6, 3, 3, 6>(defect), nullptr,
          states[k].data(), torques[k].data(), torques[k + 1].data(), states[k + 1].data());
    } else {
      const double theta1 = manoeuvre.theta1();
      terminal = new TerminalResidual{flow,          FamilyState(body, theta1),
                                      Vec3(0, 1, 0), Vec3(std::sin(theta1), 0, -std::cos(theta1)),
                                      sqrt_penalty,  {}};
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<TerminalResidual, 5, 6, 3, 3>(terminal), nullptr,
          states[k].data(), torques[k].data(), torques[k + 1].data());
    }
    effort_blocks.push_back(problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<EffortResidual, 6, 3, 3>(new EffortResidual{h}), nullptr,
        torques[k].data(), torques[k + 1].data()));
  }
  problem.SetParameterBlockConstant(states[0].data());

  std::vector<double*> free_blocks;
  for (int k = 1; k < n; ++k) free_blocks.push_back(states[k].data());
  for (int k = 0; k <= n; ++k) free_blocks.push_back(torques[k].data());

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver_options.max_num_iterations = options.max_inner_iterations;
  solver_options.function_tolerance = 1e-16;
  solver_options.gradient_tolerance = 1e-16;
  solver_options.parameter_tolerance = 1e-16;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;

  // The constraint values c at the current iterate, defects first.
  auto constraints = [&]() {
    std::vector<double> c;
    for (int k = 0; k + 1 < n; ++k) {
      double x[6];
      defects[k]->flow.Propagate(states[k].data(), torques[k].data(), torques[k + 1].data(), x);
      for (int i = 0; i < 6; ++i) c.push_back(states[k + 1][i] - x[i]);
    }
    double ct[5];
    terminal->Constraint(states[n - 1].data(), torques[n - 1].data(), torques[n].data(), ct);
    c.insert(c.end(), ct, ct + 5);
    return c;
  };
  auto gradient_max_norm = [&](const std::vector<ceres::ResidualBlockId>* blocks) {
    ceres::Problem::EvaluateOptions evaluate;
    evaluate.parameter_blocks = free_blocks;
    if (blocks != nullptr) evaluate.residual_blocks = *blocks;
    double cost = 0;
    std::vector<double> gradient;
    problem.Evaluate(evaluate, &cost, nullptr, &gradient, nullptr);
    return MaxAbs(gradient);
  };

  *result = OptimalControlResult{};
  for (int outer = 0; outer < options.max_outer_iterations; ++outer) {
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &problem, &summary);
    result->outer_iterations = outer + 1;
    result->inner_iterations += static_cast<int>(summary.iterations.size()) - 1;
    result->solver_report = summary.BriefReport();
    // At the inner minimum with multipliers λ, ∇(½∫|u|²) + Jᵀ(λ + ρc) ≈ 0,
    // and λ + ρc is the updated multiplier: the Ceres gradient is ∇_z L.
    result->kkt_stationarity = gradient_max_norm(nullptr);
    result->effort_gradient = gradient_max_norm(&effort_blocks);
    const std::vector<double> c = constraints();
    result->constraint_violation = MaxAbs(c);
    for (int k = 0; k + 1 < n; ++k) {
      for (int i = 0; i < 6; ++i) defects[k]->shift[i] += c[6 * k + i];  // λ/ρ += c
    }
    for (int i = 0; i < 5; ++i) terminal->shift[i] += c[6 * (n - 1) + i];
    if (result->constraint_violation <= options.constraint_tolerance) {
      result->converged = true;
      break;
    }
  }

  result->effort = 0;
  for (int k = 0; k < n; ++k) {
    const Eigen::Map<const Vec3> a(torques[k].data()), b(torques[k + 1].data());
    result->effort += h / 3.0 * (a.squaredNorm() + a.dot(b) + b.squaredNorm());
  }
  for (int k = 0; k <= n; ++k) result->torque_nodes.emplace_back(torques[k].data());
  for (int k = 0; k < n; ++k)
    result->state_nodes.emplace_back(Eigen::Map<const State>(states[k].data()));
  State last;
  terminal->flow.Propagate(states[n - 1].data(), torques[n - 1].data(), torques[n].data(),
                           last.data());
  result->state_nodes.push_back(last);
  return true;
}

}  // namespace atlas
