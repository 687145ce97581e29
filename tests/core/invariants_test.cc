#include "core/invariants.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "core/integrator.h"
#include "tests/core/axis_permutations.h"

namespace atlas {
namespace {

struct Case {
  std::string name;
  Body body;
  State x0;
};

// Unnormalised scales on purpose: the integrals must carry I3 and c.
std::vector<Case> IntegrableCases() {
  return {
      {"euler", {{1.7, 3.4, 5.1}, {0, 0, 0}}, MakeState({0.4, -0.9, 0.3}, {0.6, 0, 0.8})},
      {"lagrange", {{3, 3, 1.3}, {0, 0, 1.5}}, MakeState({0.5, 0.2, 2.0}, {0.6, 0, 0.8})},
      {"kovalevskaya", {{4, 4, 2}, {1.5, 0, 0}}, MakeState({0.3, 0.2, 0.5}, {0.6, 0, 0.8})},
      // ⟨IΩ,Γ⟩ = 4·0.5·0.6 + 4·0.1·0 + 1·(−1.5)·0.8 = 0: the G–C case proper.
      {"goryachev_chaplygin", {{4, 4, 1}, {1.5, 0, 0}}, MakeState({0.5, 0.1, -1.5}, {0.6, 0, 0.8})},
  };
}

// Largest drift of every holding invariant, relative to max(1, |initial|).
std::map<std::string, double> Drifts(const Case& c, const std::string& integrator_name) {
  IntegratorOptions options;
  options.name = integrator_name;
  options.dt = 0.005;
  options.rtol = 1e-12;
  options.atol = 1e-14;
  auto integrator = MakeIntegrator(options, nullptr);
  Orbit orbit(c.x0);
  InvariantMonitor monitor(c.body, c.x0);
  const StepObserver observe = [&](const Orbit& o, double) { monitor.Observe(o.x); };
  integrator->Advance(c.body, orbit, 50.0, &observe);
  std::map<std::string, double> drifts;
  for (const auto& t : monitor.tracks()) {
    drifts[std::string(InvariantName(t.invariant))] =
        t.max_abs_drift / std::max(1.0, std::abs(t.initial));
  }
  return drifts;
}

TEST(Invariants, EachHoldsOnItsCaseAndOnlyThere) {
  for (const Case& c : IntegrableCases()) {
    std::vector<std::string> names;
    for (Invariant i : HoldingInvariants(c.body, c.x0)) names.emplace_back(InvariantName(i));
    const std::vector<std::string> expected = {"energy", "casimir", "area", c.name};
    EXPECT_EQ(names, expected) << c.name;
    EXPECT_EQ(Regime(c.body), c.name == "euler" ? "euler" : c.name);
  }
}

TEST(Invariants, ConservedAlongOrbitsByAdaptiveAndSplittingIntegrators) {
  // dopri5 at rtol 1e-12 and the 6th-order splitting at dt = 0.005 over T = 50
  // both keep every integral to ~1e-11; 1e-9 leaves room for the error growth
  // of a long run while any non-integral moves by ≥ 1e-3 (see below).
  for (const std::string integrator : {"dopri5", "lie_poisson6"}) {
    for (const Case& c : IntegrableCases()) {
      const auto drifts = Drifts(c, integrator);
      ASSERT_EQ(drifts.size(), 4u) << c.name;
      for (const auto& [name, drift] : drifts) {
        EXPECT_LT(drift, 1e-9) << integrator << " " << c.name << " " << name;
      }
    }
  }
}

TEST(Invariants, EnergyCasimirAndAreaHoldForEveryBody) {
  // A generic body has exactly the three universal integrals, conserved by
  // both kinds of integrator as tightly as in the integrable cases.
  const Case generic{
      "generic", {{1.0, 1.7, 0.6}, {0.3, -0.2, 0.9}}, MakeState({0.3, 0.2, 0.5}, {0.6, 0, 0.8})};
  EXPECT_EQ(Regime(generic.body), "generic");
  for (const std::string integrator : {"dopri5", "lie_poisson6"}) {
    const auto drifts = Drifts(generic, integrator);
    ASSERT_EQ(drifts.size(), 3u);
    for (const auto& [name, drift] : drifts) EXPECT_LT(drift, 1e-9) << integrator << " " << name;
  }
}

TEST(Invariants, GoryachevChaplyginNeedsZeroArea) {
  Case c = IntegrableCases()[3];
  c.x0 = MakeState({0.5, 0.1, 0.6}, {0.6, 0, 0.8});  // area = 1.2 + 0.48 ≠ 0
  EXPECT_FALSE(InvariantHolds(Invariant::kGoryachevChaplygin, c.body, c.x0));
  // Its time derivative is (c/I1) ω2 ⟨IΩ,Γ⟩, so along this orbit the quantity
  // visibly moves: follow it by hand.
  IntegratorOptions options{"dopri5", 0.01, 1e-12, 1e-14};
  auto integrator = MakeIntegrator(options, nullptr);
  Orbit orbit(c.x0);
  const double initial = EvaluateInvariant(Invariant::kGoryachevChaplygin, c.body, c.x0);
  double max_drift = 0;
  const StepObserver observe = [&](const Orbit& o, double) {
    const double value = EvaluateInvariant(Invariant::kGoryachevChaplygin, c.body, o.x);
    max_drift = std::max(max_drift, std::abs(value - initial));
  };
  integrator->Advance(c.body, orbit, 20.0, &observe);
  EXPECT_GT(max_drift, 1e-2);  // ~10⁷ times the conserved cases' drift
}

TEST(Invariants, CaseIntegralsHoldInEveryAssignmentOfTheAxes) {
  // Standard-frame cases (symmetry axis e3, μ on e1, or on e3 for Lagrange),
  // other than those above. The body is turned about its symmetry axis by an
  // angle from a fixed pseudo-random list and its axes relabelled: the same
  // top, so the same case, the same value of its integral, and the integral
  // conserved along the orbit of the turned body.
  const std::vector<Case> cases = {
      {"lagrange", {{2.5, 2.5, 1.1}, {0, 0, 0.7}}, MakeState({0.3, -0.5, 1.2}, {0, 0.6, 0.8})},
      {"kovalevskaya", {{3, 3, 1.5}, {0.9, 0, 0}}, MakeState({0.2, 0.4, -0.3}, {0.48, 0.6, 0.64})},
      // area = 2·0.4·0.6 + 0.5·(−1.2)·0.8 = 0.
      {"goryachev_chaplygin",
       {{2, 2, 0.5}, {1.3, 0, 0}},
       MakeState({0.4, 0.3, -1.2}, {0.6, 0, 0.8})},
  };
  const double angles[] = {0.0, 2.1, -0.7, 1.3, -2.9, 0.4};  // one per permutation
  IntegratorOptions options;
  options.name = "lie_poisson6";
  options.dt = 0.005;
  for (const Case& c : cases) {
    const Invariant integral = c.name == "lagrange"       ? Invariant::kLagrange
                               : c.name == "kovalevskaya" ? Invariant::kKovalevskaya
                                                          : Invariant::kGoryachevChaplygin;
    const double standard_value = EvaluateInvariant(integral, c.body, c.x0);
    const std::vector<Eigen::Matrix3d> permutations = testing::ProperAxisPermutations();
    for (std::size_t p = 0; p < permutations.size(); ++p) {
      const Eigen::Matrix3d q =
          permutations[p] * Eigen::AngleAxisd(angles[p], Vec3::UnitZ()).toRotationMatrix();
      const Body turned{(permutations[p] * c.body.inertia).cwiseAbs(), q * c.body.mu};
      const State x0 = MakeState(q * c.x0.head<3>(), q * c.x0.tail<3>());
      const std::string where = c.name + " permutation " + std::to_string(p);
      EXPECT_EQ(Regime(turned), c.name) << where;
      std::vector<std::string> names;
      for (Invariant i : HoldingInvariants(turned, x0)) names.emplace_back(InvariantName(i));
      EXPECT_EQ(names, (std::vector<std::string>{"energy", "casimir", "area", c.name})) << where;
      // The same number: the case frame undoes Q up to round-off (ulps of
      // values of order 1) and up to the body's own symmetry. The turn by π
      // about e1 keeps these bodies and flips e3, and with it the sign of
      // ω3 (Lagrange) and of the Goryachev–Chaplygin quantity (odd in ω3,
      // γ3): an odd permutation taken with −1 lands on the flipped frame.
      // The Kovalevskaya integral is even in both.
      const double value = EvaluateInvariant(integral, turned, x0);
      if (c.name != "kovalevskaya") {
        EXPECT_NEAR(std::abs(value), std::abs(standard_value), 1e-14) << where;
      } else {
        EXPECT_NEAR(value, standard_value, 1e-14) << where;
      }
      // Conserved along the orbit: the 6th-order splitting at dt = 0.005 over
      // T = 20 keeps it to ~1e-13 (its error is dt⁶ ≈ 1.6e-14 per unit time
      // plus round-off); an integral of the wrong frame drifts by ≥ 1e-3.
      auto integrator = MakeIntegrator(options, nullptr);
      Orbit orbit(x0);
      InvariantMonitor monitor(turned, x0);
      const StepObserver observe = [&](const Orbit& o, double) { monitor.Observe(o.x); };
      integrator->Advance(turned, orbit, 20.0, &observe);
      for (const auto& track : monitor.tracks()) {
        EXPECT_LT(track.max_abs_drift / std::max(1.0, std::abs(track.initial)), 1e-11)
            << where << " " << InvariantName(track.invariant);
      }
    }
  }
}

TEST(Invariants, AnIntegralInTheWrongFrameIsNotConserved) {
  // Control for the test above: the Kovalevskaya top (1.5, 3, 3) with μ in
  // the e2–e3 plane, its quantity evaluated in the unturned body frame
  // (c = μ1 = 0 there, I3 = 3) — what the recognition used to offer — moves.
  const Body body{{3, 1.5, 3}, {0.5, 0, -0.7}};  // I1 = I3 = 2I2, μ ⊥ e2
  ASSERT_EQ(Regime(body), "kovalevskaya");
  const State x0 = MakeState({0.2, 0.4, -0.3}, {0.48, 0.6, 0.64});
  const auto naive = [&](const State& x) {
    const double c_over_i3 = body.mu[0] / body.inertia[2];
    const double re = x[0] * x[0] - x[1] * x[1] + c_over_i3 * x[3];
    const double im = 2 * x[0] * x[1] + c_over_i3 * x[4];
    return re * re + im * im;
  };
  IntegratorOptions options{"dopri5", 0.01, 1e-12, 1e-14};
  auto integrator = MakeIntegrator(options, nullptr);
  Orbit orbit(x0);
  const double initial = naive(x0);
  const double integral0 = EvaluateInvariant(Invariant::kKovalevskaya, body, x0);
  double naive_drift = 0, integral_drift = 0;
  const StepObserver observe = [&](const Orbit& o, double) {
    naive_drift = std::max(naive_drift, std::abs(naive(o.x) - initial));
    integral_drift =
        std::max(integral_drift,
                 std::abs(EvaluateInvariant(Invariant::kKovalevskaya, body, o.x) - integral0));
  };
  integrator->Advance(body, orbit, 20.0, &observe);
  EXPECT_GT(naive_drift, 1e-3);      // not an integral
  EXPECT_LT(integral_drift, 1e-10);  // dopri5 at rtol 1e-12 over T = 20
}

TEST(Regime, RecognisesCasesWithRelativeTolerance) {
  EXPECT_EQ(Regime({{2, 2, 1}, {1, 0, 0}}), "kovalevskaya");
  EXPECT_EQ(Regime({{2 * (1 + 1e-11), 2, 1}, {1, 0, 0}}), "kovalevskaya");  // below 1e-9
  EXPECT_EQ(Regime({{2 * (1 + 1e-6), 2, 1}, {1, 0, 0}}), "generic");        // above 1e-9
  EXPECT_EQ(Regime({{4, 4, 1}, {2, 0, 0}}), "goryachev_chaplygin");
  EXPECT_EQ(Regime({{1, 1, 3}, {0, 0, -2}}), "lagrange");
  EXPECT_EQ(Regime({{1, 1, 3}, {1, 0, 0}}), "generic");  // μ off the symmetry axis
  EXPECT_EQ(Regime({{5, 5, 5}, {1, 2, 3}}), "spherical");
  EXPECT_EQ(Regime({{1, 2, 3}, {0, 0, 0}}), "euler");
  EXPECT_EQ(Regime({{1, 2, 3}, {0, 0, 1}}), "generic");
  // Permuted axes: I2 = I3 = 2I1 with μ in the e2–e3 plane; I1 = I3 with μ ∥ e2.
  EXPECT_EQ(Regime({{1, 2, 2}, {0, 0.3, -0.4}}), "kovalevskaya");
  EXPECT_EQ(Regime({{1, 2, 2}, {1e-6, 0.3, -0.4}}), "generic");  // μ1/|μ| = 2e-6 > 1e-9
  EXPECT_EQ(Regime({{0.5, 2, 2}, {0, 0, 3}}), "goryachev_chaplygin");
  EXPECT_EQ(Regime({{1.7, 0.4, 1.7}, {0, -2, 0}}), "lagrange");
}

}  // namespace
}  // namespace atlas
