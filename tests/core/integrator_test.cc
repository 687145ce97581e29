#include "core/integrator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "core/invariants.h"
#include "core/lie_poisson.h"

namespace atlas {
namespace {

const Body kGeneric{{1.0, 1.7, 0.6}, {0.3, -0.2, 0.9}};
const State kX0 = MakeState({0.3, 0.2, 0.5}, {0.6, 0, 0.8});

std::unique_ptr<Integrator> Make(const std::string& name, double dt = 0.01, double rtol = 1e-10,
                                 double atol = 1e-12) {
  std::string error;
  auto integrator = MakeIntegrator({name, dt, rtol, atol}, &error);
  EXPECT_TRUE(integrator) << error;
  return integrator;
}

// n plain steps of do_step, the discrete map of the method itself (for the
// adaptive methods: without error control).
Orbit Steps(Integrator& integrator, const Body& body, Orbit orbit, double dt, int n) {
  for (int k = 0; k < n; ++k) integrator.do_step(body, orbit, dt);
  return orbit;
}

TEST(IntegratorTable, ListsEveryMethodWithItsDescription) {
  const std::vector<std::string> expected = {"dopri5",       "rkf78",        "rk4",
                                             "lie_poisson2", "lie_poisson4", "lie_poisson6"};
  std::vector<std::string> names;
  for (const IntegratorInfo& info : IntegratorTable()) {
    names.emplace_back(info.name);
    EXPECT_FALSE(info.description.empty());
    EXPECT_EQ(Make(std::string(info.name))->order(), info.order);
  }
  EXPECT_EQ(names, expected);
}

TEST(IntegratorTable, ReadmeTableIsTheRegistry) {
  // README.md's "## Integrators" table repeats the registry row by row
  // (name, order, stepping, batched, description); it must not drift.
  std::ifstream readme(std::string(ATLAS_SOURCE_DIR) + "/README.md");
  ASSERT_TRUE(readme) << "README.md not found";
  std::vector<std::string> rows;
  std::string line;
  bool in_section = false;
  while (std::getline(readme, line)) {
    if (line.rfind("## ", 0) == 0) in_section = line == "## Integrators";
    if (in_section && line.rfind("| `", 0) == 0) rows.push_back(line);
  }
  std::vector<std::string> expected;
  for (const IntegratorInfo& info : IntegratorTable()) {
    std::string description;
    for (char c : info.description) {
      if (c == '|') description += '\\';  // a literal | in a Markdown cell
      description += c;
    }
    expected.push_back("| `" + std::string(info.name) + "` | " + std::to_string(info.order) +
                       " | " + (info.adaptive ? "adaptive" : "fixed") + " | " +
                       (info.batch_plan != nullptr ? "yes" : "no") + " | " + description + " |");
  }
  EXPECT_EQ(rows, expected);
}

TEST(IntegratorOptions, RejectsBadValues) {
  std::string error;
  EXPECT_FALSE((IntegratorOptions{"euler_forward", 0.01, 1e-10, 1e-12}).IsValid(&error));
  EXPECT_NE(error.find("euler_forward"), std::string::npos);
  EXPECT_FALSE((IntegratorOptions{"rk4", 0.0, 1e-10, 1e-12}).IsValid(&error));
  EXPECT_FALSE((IntegratorOptions{"rk4", NAN, 1e-10, 1e-12}).IsValid(&error));
  EXPECT_FALSE((IntegratorOptions{"dopri5", 0.01, -1, 1e-12}).IsValid(&error));
  EXPECT_EQ(MakeIntegrator({"nope", 0.01, 1e-10, 1e-12}, &error), nullptr);
}

struct OrderCase {
  std::string name;
  int order;
  double dt;  // largest step: the error must stay far above round-off at dt/4
};

class ConvergenceOrder : public ::testing::TestWithParam<OrderCase> {};

TEST_P(ConvergenceOrder, ErrorFallsAsDtToTheOrder) {
  const OrderCase c = GetParam();
  // Reference: Fehlberg 7(8) at a tolerance far below every error measured.
  auto reference = Make("rkf78", 0.01, 1e-14, 1e-16);
  Orbit exact(kX0);
  const double horizon = 2.0;
  reference->Advance(kGeneric, exact, horizon);
  auto integrator = Make(c.name);
  double errors[3];
  for (int level = 0; level < 3; ++level) {
    const int n = static_cast<int>(std::lround(horizon / c.dt)) << level;
    const Orbit end = Steps(*integrator, kGeneric, Orbit(kX0), horizon / n, n);
    errors[level] = (end.x - exact.x).norm();
  }
  // The observed order log2(e(h)/e(h/2)) tends to p; at these step sizes every
  // method is within 0.02 of it, and ±0.1 still tells p from p ± 1.
  const double observed = std::log2(errors[1] / errors[2]);
  EXPECT_NEAR(observed, c.order, 0.1)
      << c.name << " errors " << errors[0] << " " << errors[1] << " " << errors[2];
  EXPECT_GT(errors[2], 1e-14) << "dt too small: the error is at round-off";
}

INSTANTIATE_TEST_SUITE_P(Integrators, ConvergenceOrder,
                         ::testing::Values(OrderCase{"rk4", 4, 0.1}, OrderCase{"dopri5", 5, 0.2},
                                           OrderCase{"rkf78", 8, 0.5},
                                           OrderCase{"lie_poisson2", 2, 0.1},
                                           OrderCase{"lie_poisson4", 4, 0.1},
                                           OrderCase{"lie_poisson6", 6, 0.2}),
                         [](const auto& info) { return info.param.name; });

class TangentMap : public ::testing::TestWithParam<std::string> {};

TEST_P(TangentMap, EqualsFiniteDifferenceOfTheSameDiscreteMap) {
  auto integrator = Make(GetParam());
  const double dt = 0.05;
  const int n = 40;
  Orbit orbit(kX0, 6);
  orbit.tangents.setIdentity();
  const Orbit end = Steps(*integrator, kGeneric, orbit, dt, n);
  // Central differences of the map x0 ↦ x_n: truncation ε²·|x'''| ~ 1e-12 and
  // rounding 1e-16/ε ~ 1e-10 at ε = 1e-6; 1e-8 is a hundred times both.
  const double eps = 1e-6;
  for (int c = 0; c < 6; ++c) {
    State plus = kX0, minus = kX0;
    plus[c] += eps;
    minus[c] -= eps;
    const State fd = (Steps(*integrator, kGeneric, Orbit(plus), dt, n).x -
                      Steps(*integrator, kGeneric, Orbit(minus), dt, n).x) /
                     (2 * eps);
    EXPECT_LT((end.tangents.col(c) - fd).norm(), 1e-8 * std::max(1.0, fd.norm()))
        << GetParam() << " column " << c;
  }
}

INSTANTIATE_TEST_SUITE_P(Integrators, TangentMap,
                         ::testing::Values("rk4", "dopri5", "rkf78", "lie_poisson2", "lie_poisson4",
                                           "lie_poisson6"));

TEST(TangentMap, AdvanceEqualsRepeatedSteps) {
  // rk4: Advance is do_step repeated, bitwise. The splitting's Advance keeps
  // M = IΩ between steps where do_step converts Ω ↔ M each time: the two
  // differ by that conversion's rounding, ≤ 100 steps × a few ulp.
  for (const std::string name : {"rk4", "lie_poisson4"}) {
    auto integrator = Make(name, 0.01);
    Orbit stepped(kX0, 2), advanced(kX0, 2);
    stepped.tangents.setRandom();
    advanced.tangents = stepped.tangents;
    stepped = Steps(*integrator, kGeneric, stepped, 0.01, 100);
    integrator->Advance(kGeneric, advanced, 1.0);
    const double tolerance = name == "rk4" ? 0.0 : 1e-13;
    EXPECT_LE((stepped.x - advanced.x).norm(), tolerance) << name;
    EXPECT_LE((stepped.tangents - advanced.tangents).norm(), tolerance) << name;
  }
}

TEST(Adaptive, LandsExactlyOnTheRequestedTimeWithinTolerance) {
  auto integrator = Make("dopri5", 0.1, 1e-12, 1e-14);
  auto reference = Make("rkf78", 0.1, 1e-14, 1e-16);
  Orbit a(kX0), b(kX0);
  integrator->Advance(kGeneric, a, 3.7);
  reference->Advance(kGeneric, b, 3.7);
  EXPECT_EQ(a.t, 3.7);
  // A local tolerance of 1e-12 over ~10² steps: global error ≲ 1e-10.
  EXPECT_LT((a.x - b.x).norm(), 1e-9);
}

// Relative drift of the invariants over 10⁶ steps of the splitting, sampled at
// 10⁵ and at 10⁶ steps.
struct LongRun {
  double casimir[2], area[2], energy[2];
};

LongRun RunLong(const std::string& name) {
  auto integrator = Make(name, 0.01);
  Orbit orbit(kX0);
  const double casimir0 = 1.0;
  const double area0 = EvaluateInvariant(Invariant::kArea, kGeneric, kX0);
  const double energy0 = EvaluateInvariant(Invariant::kEnergy, kGeneric, kX0);
  LongRun run{};
  long step = 0;
  int decade = 0;
  const StepObserver observe = [&](const Orbit& o, double) {
    ++step;
    run.casimir[decade] =
        std::max(run.casimir[decade], std::abs(o.x.tail<3>().squaredNorm() - casimir0));
    run.area[decade] = std::max(
        run.area[decade],
        std::abs(EvaluateInvariant(Invariant::kArea, kGeneric, o.x) - area0) / std::abs(area0));
    run.energy[decade] =
        std::max(run.energy[decade],
                 std::abs(EvaluateInvariant(Invariant::kEnergy, kGeneric, o.x) - energy0) /
                     std::abs(energy0));
  };
  integrator->Advance(kGeneric, orbit, 1000.0, &observe);  // 10⁵ steps
  decade = 1;
  run.casimir[1] = run.casimir[0];
  run.area[1] = run.area[0];
  run.energy[1] = run.energy[0];
  integrator->Advance(kGeneric, orbit, 9000.0, &observe);  // 9·10⁵ more
  EXPECT_EQ(step, 1000000);
  return run;
}

TEST(LiePoisson, KeepsCasimirAndAreaAtRoundOffWithoutSecularEnergyDrift) {
  const LongRun run = RunLong("lie_poisson2");
  // Round-off: each step adds O(1e-16) of unbiased error, a random walk of
  // √10⁶·1e-16 ~ 1e-13 after 10⁶ steps; the issue asks for ≤ 1e-10.
  EXPECT_LT(run.casimir[1], 1e-10);
  EXPECT_LT(run.area[1], 1e-10);
  // No systematic growth: a random walk grows by √10 ≈ 3.2 from 10⁵ to 10⁶
  // steps, a linear drift by 10; the bound 6 separates them.
  EXPECT_LT(run.casimir[1], 6 * std::max(run.casimir[0], 1e-15));
  EXPECT_LT(run.area[1], 6 * std::max(run.area[0], 1e-15));
  // Energy: a symplectic map keeps H − H_h bounded (O(dt²) oscillation); a
  // secular drift would make the maximum over 10⁶ steps ≫ that over 10⁵.
  EXPECT_LT(run.energy[1], 2 * run.energy[0]);
  EXPECT_LT(run.energy[1], 1e-3);  // the O(dt²) = O(1e-4) oscillation itself
}

TEST(LiePoisson, SphericalFreeTopFollowsTheOneParameterSubgroup) {
  // I = 1, μ = 0: Ω constant and q(t) = q(0) exp(tΩ0/2), great circles of S³.
  const Body sphere{{2.5, 2.5, 2.5}, {0, 0, 0}};
  const Vec3 omega0(0.7, -1.1, 0.4);
  for (const std::string name : {"lie_poisson2", "lie_poisson4", "lie_poisson6"}) {
    auto integrator = Make(name, 0.01);
    Orbit orbit(MakeState(omega0, {0, 0.6, 0.8}), 0, /*track_attitude=*/true);
    orbit.q = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);
    const Eigen::Quaterniond q0 = orbit.q;
    const double horizon = 10.0;
    integrator->Advance(sphere, orbit, horizon);
    const double angle = 0.5 * horizon * omega0.norm();
    Eigen::Quaterniond turn;
    turn.w() = std::cos(angle);
    turn.vec() = std::sin(angle) * omega0.normalized();
    const Eigen::Quaterniond expected = q0 * turn;
    EXPECT_LT((orbit.q.coeffs() - expected.coeffs()).norm(), 1e-12) << name;
    EXPECT_LT((orbit.x.head<3>() - omega0).norm(), 1e-14) << name;
  }
}

TEST(Attitude, QuaternionStaysUnitAndCarriesTheFieldDirection) {
  // Γ is the fixed vertical seen from the body: Γ(t) = q(t)⁻¹ Γ_space q(t).
  for (const std::string name : {"rk4", "dopri5", "lie_poisson4"}) {
    auto integrator = Make(name, 0.01, 1e-12, 1e-14);
    Orbit orbit(kX0, 0, true);
    const Vec3 vertical = orbit.q * Vec3(kX0.tail<3>());
    integrator->Advance(kGeneric, orbit, 20.0);
    EXPECT_NEAR(orbit.q.norm(), 1.0, 1e-14) << name;  // projected or exact unit products
    const Vec3 seen = orbit.q.conjugate() * vertical;
    // The splitting rotates Γ and q by the same substeps (round-off); the RK
    // methods integrate them separately (their global error, ~1e-8 here).
    const double tolerance = name == "lie_poisson4" ? 1e-12 : 1e-7;
    EXPECT_LT((seen - orbit.x.tail<3>()).norm(), tolerance) << name;
  }
}

}  // namespace
}  // namespace atlas
