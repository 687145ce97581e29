// The Ceres part of the balance solver, alone in its translation unit: the
// automatic-differentiation templates are the heaviest code to compile.
#include <ceres/ceres.h>

#include "core/balance.h"

namespace atlas::internal {

PolishedPoint SolveBalanceFrom(const BalanceCostFunctor& residual, const Vec3& omega,
                               const Vec3& gamma, int max_iterations) {
  PolishedPoint point{omega, gamma.normalized(), 0.0};
  ceres::Problem problem;
  using Cost =
      ceres::AutoDiffCostFunction<BalanceCostFunctor, BalanceCostFunctor::kNumResiduals, 3, 3>;
  auto* cost = new Cost(new BalanceCostFunctor(residual));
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

}  // namespace atlas::internal
