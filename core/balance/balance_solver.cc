// The Ceres part of the balance solver, alone in its translation unit: the
// automatic-differentiation templates are the heaviest code to compile.
#include <ceres/ceres.h>

#include <Eigen/QR>
#include <limits>

#include "core/balance.h"

namespace atlas::internal {
namespace {

using BalanceCost =
    ceres::AutoDiffCostFunction<BalanceCostFunctor, BalanceCostFunctor::kNumResiduals, 3, 3>;

}  // namespace

PolishedPoint SolveBalanceFrom(const BalanceCostFunctor& residual, const Vec3& omega,
                               const Vec3& gamma, int max_iterations) {
  PolishedPoint point{omega, gamma.normalized(), 0.0};
  ceres::Problem problem;
  auto* cost = new BalanceCost(new BalanceCostFunctor(residual));
  problem.AddResidualBlock(cost, nullptr, point.omega.data(), point.gamma.data());
  problem.SetManifold(point.gamma.data(), new ceres::SphereManifold<3>());

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = max_iterations;
  // The zeros are exact (residual 0), so run to round-off rather than to
  // Ceres's default relative decrease of 1e-6.
  options.function_tolerance = 1e-20;
  options.gradient_tolerance = 1e-20;
  options.parameter_tolerance = 1e-16;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  double r[BalanceCostFunctor::kNumResiduals];
  residual(point.omega.data(), point.gamma.data(), r);
  for (double value : r) point.max_residual = std::max(point.max_residual, std::abs(value));
  if (!std::isfinite(point.max_residual)) point.max_residual = HUGE_VAL;
  return point;
}

PolishedPoint NewtonPolish(const BalanceCostFunctor& residual, const Vec3& omega, const Vec3& gamma,
                           int max_iterations) {
  const BalanceCost cost(new BalanceCostFunctor(residual));
  constexpr int kRows = BalanceCostFunctor::kNumResiduals + 1;  // the residual rows and |Γ|² − 1
  Eigen::Matrix<double, kRows, 1> f;
  Eigen::Matrix<double, BalanceCostFunctor::kNumResiduals, 3, Eigen::RowMajor> d_omega, d_gamma;
  Eigen::Matrix<double, kRows, 6> jacobian;
  // F(x) and J(x); returns the residual rows' max |r_i| (|Γ| = 1 is kept by
  // normalising, so the last row is round-off and not part of it).
  auto evaluate = [&](const PolishedPoint& at) {
    const double* parameters[] = {at.omega.data(), at.gamma.data()};
    double* jacobians[] = {d_omega.data(), d_gamma.data()};
    if (!cost.Evaluate(parameters, f.data(), jacobians)) return HUGE_VAL;
    f[kRows - 1] = at.gamma.squaredNorm() - 1.0;
    jacobian << d_omega, d_gamma, Eigen::RowVector3d::Zero(), 2.0 * at.gamma.transpose();
    const double largest = f.head<BalanceCostFunctor::kNumResiduals>().cwiseAbs().maxCoeff();
    return std::isfinite(largest) && jacobian.allFinite() ? largest : HUGE_VAL;
  };
  PolishedPoint x{omega, gamma.normalized(), 0.0};
  x.max_residual = evaluate(x);
  PolishedPoint best = x;
  for (int iteration = 0; iteration < max_iterations && x.max_residual > 0; ++iteration) {
    // Gauss–Newton: the least-squares step of the consistent overdetermined
    // system J δ = −F, rank-revealing so that near a singular root it takes
    // the minimum-norm step. Not a descent method: near a crossing of two
    // branches the first steps raise the residual (1e-10 → 1e-8) while they
    // halve the distance, so every step is taken and the best point kept.
    const Eigen::Matrix<double, 6, 1> step = jacobian.completeOrthogonalDecomposition().solve(-f);
    if (!step.allFinite()) break;
    x.omega += step.head<3>();
    x.gamma = (x.gamma + step.tail<3>()).normalized();
    x.max_residual = evaluate(x);
    if (x.max_residual < best.max_residual) best = x;
    if (!(x.max_residual < HUGE_VAL)) break;
    // Converged: the step is at the round-off of the state (|Γ| = 1).
    if (step.norm() <= 4.0 * std::numeric_limits<double>::epsilon() * (x.omega.norm() + 1.0)) break;
  }
  return best;
}

}  // namespace atlas::internal
