// The minimum-effort control of the GCCT benchmark (docs/model.md) by multiple
// shooting in Ceres: optimality, arrival, mesh independence, and the
// comparison with GCCT and the baseline.
#include "core/optimal_control.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "core/control.h"

namespace atlas {
namespace {

ControlManoeuvre Manoeuvre(double delta_deg) {
  ControlManoeuvre m;  // T = 20 in 800 RK4 steps: dt = 0.025
  m.delta_deg = delta_deg;
  return m;
}

// Each solve takes 0.2–2 s: within one process every (δ, N) is solved once.
const OptimalControlResult& Solved(double delta_deg, int intervals) {
  static std::map<std::pair<double, int>, OptimalControlResult> cache;
  auto [it, inserted] = cache.try_emplace({delta_deg, intervals});
  if (inserted) {
    OptimalControlOptions options;
    options.intervals = intervals;
    options.substeps = 800 / intervals;  // the evaluation's dt = 0.025 exactly
    std::string error;
    EXPECT_TRUE(SolveMinimumEffort(Manoeuvre(delta_deg), options, &it->second, &error)) << error;
  }
  return it->second;
}

ControlMetrics Simulated(double delta_deg, int intervals) {
  const ControlManoeuvre m = Manoeuvre(delta_deg);
  const PiecewiseLinearController u(m.duration, Solved(delta_deg, intervals).torque_nodes);
  return MeasureControl(m, SimulateControlled(m, &u));
}

TEST(OptimalControl, ColdStartFromRestFindsTheSameExtremal) {
  // u = 0 and every node at the start is far from feasible (defects of size
  // |Ω| h); it still converges to the warm start's extremal. Both satisfy the
  // KKT conditions to ~1e-10, so the same extremal gives the same effort to
  // far better than 1e-6 relative (observed 2e-9); another local minimum
  // would differ at O(1).
  OptimalControlOptions options;
  options.intervals = 40;
  options.substeps = 20;
  options.warm_start_on_family = false;
  OptimalControlResult cold;
  std::string error;
  ASSERT_TRUE(SolveMinimumEffort(Manoeuvre(30), options, &cold, &error)) << error;
  EXPECT_TRUE(cold.converged) << cold.solver_report;
  const double warm = Solved(30, 40).effort;
  EXPECT_NEAR(cold.effort, warm, 1e-6 * warm);
}

TEST(OptimalControlOptions, RejectsEmptyMeshes) {
  OptimalControlOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error));
  options.intervals = 0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("intervals"), std::string::npos);
}

class OptimalControl : public ::testing::TestWithParam<double> {};

// ctest runs each case in its own process, so each test below solves afresh:
// the checks of one solution share one test.
TEST_P(OptimalControl, IsAFeasibleStationaryPointThatArrives) {
  const OptimalControlResult& r = Solved(GetParam(), 40);
  EXPECT_TRUE(r.converged) << r.solver_report;
  EXPECT_LE(r.constraint_violation, 1e-11);  // OptimalControlOptions::constraint_tolerance
  // ∇_z L = ∇(½∫|u|²) + Jᵀλ: the multiplier term cancels the effort gradient.
  // At a non-stationary point a fraction O(1) of it would remain; 1e-6 asks
  // for six digits of cancellation (observed ≤ 1e-7).
  EXPECT_LE(r.kkt_stationarity, 1e-6 * r.effort_gradient) << r.solver_report;
  EXPECT_GT(r.effort_gradient, 0);

  // The open loop on the evaluation grid: the same RK4 arithmetic as the
  // transcription, so only ‖c‖ ≤ 1e-11 and round-off, grown by the flow over
  // T, separate it from the target.
  const ControlMetrics sim = Simulated(GetParam(), 40);
  EXPECT_LT(sim.terminal_error, 1e-3);

  // On each evaluation step u is linear, |u|² quadratic, and the trapezoid
  // rule over-estimates ∫|u|² by exactly h²/6 ∫|u'|² (its error −h³f''/12
  // with f'' = 2|u'|²); the transcription's closed form has no such term.
  const double h = Manoeuvre(GetParam()).dt();
  EXPECT_NEAR(sim.effort - h * h / 6 * sim.smoothness, r.effort, 1e-12 * r.effort);
}

TEST_P(OptimalControl, EffortIsBelowGcctAndBaselineAndMeshIndependent) {
  const ControlManoeuvre m = Manoeuvre(GetParam());
  const GcctController gcct(m);
  const BaselineController baseline(m);
  const double optimal = Simulated(GetParam(), 40).effort;
  EXPECT_LE(optimal, MeasureControl(m, SimulateControlled(m, &gcct)).effort);
  EXPECT_LE(optimal, MeasureControl(m, SimulateControlled(m, &baseline)).effort);
  // Halving the mesh: the report gives three significant figures, and a
  // relative change below 1e-3 cannot alter them (observed: 2e-6 at δ = 10°
  // and 30°, 4e-5 at 60°).
  const double coarse = Solved(GetParam(), 40).effort, fine = Solved(GetParam(), 80).effort;
  EXPECT_LT(std::abs(coarse - fine), 1e-3 * fine);
}

INSTANTIATE_TEST_SUITE_P(Deltas, OptimalControl, ::testing::Values(10.0, 30.0, 60.0));

}  // namespace
}  // namespace atlas
