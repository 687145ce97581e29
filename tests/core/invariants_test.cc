#include "core/invariants.h"

#include <map>
#include <string>

#include <gtest/gtest.h>

#include "core/integrator.h"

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
      {"goryachev_chaplygin", {{4, 4, 1}, {1.5, 0, 0}},
       MakeState({0.5, 0.1, -1.5}, {0.6, 0, 0.8})},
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
  const Case generic{"generic", {{1.0, 1.7, 0.6}, {0.3, -0.2, 0.9}},
                     MakeState({0.3, 0.2, 0.5}, {0.6, 0, 0.8})};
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
}

}  // namespace
}  // namespace atlas
