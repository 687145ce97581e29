#include "core/poincare.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "core/integrator.h"

namespace atlas {
namespace {

std::unique_ptr<Integrator> Make(const std::string& name, double dt = 0.01) {
  IntegratorOptions options;
  options.name = name;
  options.dt = dt;
  options.rtol = 1e-13;
  options.atol = 1e-15;
  std::string error;
  auto integrator = MakeIntegrator(options, &error);
  EXPECT_TRUE(integrator) << error;
  return integrator;
}

std::vector<SectionCrossing> Section(const Body& body, const SectionPlane& plane, const State& x0,
                                     double time, const std::string& integrator = "lie_poisson4") {
  SectionRecorder recorder(body, plane);
  recorder.Start(x0);
  const StepObserver observer = recorder.Observer();
  Orbit orbit(x0);
  Make(integrator)->Advance(body, orbit, time, &observer);
  EXPECT_EQ(recorder.failed(), 0);
  return recorder.crossings();
}

TEST(PoincareSection, SphericalFreeTopCrossesWhereTheRotationSays) {
  // I = 1, μ = 0: Ω is constant and Γ' = Γ × Ω turns Γ about k = Ω/|Ω| at the
  // rate −|Ω|: Γ(t) = Γ0 cos θ + (k × Γ0) sin θ + k(k·Γ0)(1 − cos θ), θ = −|Ω|t.
  // So γ3(t) = A + B cos θ + C sin θ, zero where cos(θ − φ) = −A/R
  // (R = √(B² + C²), φ = atan2(C, B)), crossed upwards where γ3' > 0. The
  // splitting is exact for this top, so the section is exact to round-off:
  // 1e-12 allows the rounding of ~5000 steps and of the closed form.
  const Body body{{1, 1, 1}, {0, 0, 0}};
  const Vec3 omega(1.1, -0.3, 0.4), gamma0 = Vec3(0.6, 0.0, -0.8);
  const double rate = omega.norm();
  const Vec3 k = omega / rate;
  const double a = k[2] * k.dot(gamma0), b = gamma0[2] - a, c = k.cross(gamma0)[2];
  const double r = std::hypot(b, c), phi = std::atan2(c, b);
  const double time = 50;
  std::vector<double> expected;
  for (int turn = -20; turn <= 20; ++turn) {
    for (double sign : {-1.0, 1.0}) {
      const double theta = phi + sign * std::acos(-a / r) + 2 * std::numbers::pi * turn;
      const double t = -theta / rate;
      const double dgamma3_dt = (-b * std::sin(theta) + c * std::cos(theta)) * -rate;
      if (t > 0 && t <= time && dgamma3_dt > 0) expected.push_back(t);
    }
  }
  std::sort(expected.begin(), expected.end());
  // |Ω| = 1.21: a turn every 5.2 time units, and |A| < R (γ3 changes sign).
  ASSERT_GE(expected.size(), 8u);

  const std::vector<SectionCrossing> crossings =
      Section(body, SectionPlane(), MakeState(omega, gamma0), time);
  ASSERT_EQ(crossings.size(), expected.size());
  for (std::size_t n = 0; n < expected.size(); ++n) {
    const double theta = -rate * expected[n];
    const Vec3 gamma = gamma0 * std::cos(theta) + k.cross(gamma0) * std::sin(theta) +
                       k * k.dot(gamma0) * (1 - std::cos(theta));
    EXPECT_NEAR(crossings[n].t, expected[n], 1e-12) << "crossing " << n;
    EXPECT_LT((crossings[n].x.tail<3>() - gamma).norm(), 1e-12) << "crossing " << n;
    EXPECT_LT((crossings[n].x.head<3>() - omega).norm(), 1e-12) << "crossing " << n;
  }
}

TEST(PoincareSection, HenonStepLandsOnThePlaneAlongTheExactFlow) {
  // From a point of a heavy top below Γ3 = 0, Hénon's step gives (t*, x*).
  // Integrating the ordinary equations for t* by Fehlberg 7(8) at rtol 1e-13
  // lands on x* to ~1e-13 (its own error), and x* is on the plane to a few
  // ulp of |x|.
  const Body body{{1, 1.7, 0.6}, {0.3, -0.2, 0.9}};
  const State from = MakeState({-0.7, 0.4, 1.2}, Vec3(0.5, 0.3, -0.02).normalized());
  const std::optional<SectionCrossing> crossing = HenonStep(body, SectionPlane(), from, 3.0);
  ASSERT_TRUE(crossing);
  EXPECT_LT(std::abs(crossing->x[5]), 4 * std::numeric_limits<double>::epsilon());
  const double span = crossing->t - 3.0;
  ASSERT_GT(span, 0);  // Γ3 is increasing here: γ3' ∝ γ1ω2 − γ2ω1 = 0.41 > 0
  Orbit orbit(from);
  Make("rkf78")->Advance(body, orbit, span);
  EXPECT_LT((orbit.x - crossing->x).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(PoincareSection, EveryCrossingIsOnThePlaneGoingTheRightWay) {
  // A generic heavy top (mixed phase space) over T = 200: each crossing has
  // |γ3| at round-off, γ3' = ⟨n, f⟩ > 0, increasing times, and the energy of
  // the orbit (the crossing is a point of the same flow).
  const Body body{{1, 1.7, 0.6}, {0.3, -0.2, 0.9}};
  const State x0 = MakeState({0.7, -0.4, 1.2}, Vec3(0.5, 0.3, -0.4).normalized());
  const double energy = Energy(body, x0.data());
  const std::vector<SectionCrossing> crossings = Section(body, SectionPlane(), x0, 200);
  ASSERT_GE(crossings.size(), 10u);
  double last_t = 0;
  for (const SectionCrossing& c : crossings) {
    EXPECT_LT(std::abs(c.x[5]), 4 * std::numeric_limits<double>::epsilon());
    State f;
    EulerPoissonRhs(body, c.x.data(), f.data());
    EXPECT_GT(f[5], 0);
    EXPECT_GT(c.t, last_t);
    last_t = c.t;
    // lie_poisson4 at dt = 0.01 keeps H to ~1e-8 here; 1e-6 is the bound.
    EXPECT_NEAR(Energy(body, c.x.data()), energy, 1e-6);
  }
}

TEST(PoincareSection, BothDirectionsAlternate) {
  // Γ3 goes up, then down, then up: with kBoth the crossings alternate in
  // the sign of γ3', and their number is that of each direction together.
  const Body body{{1, 1.7, 0.6}, {0.3, -0.2, 0.9}};
  const State x0 = MakeState({0.7, -0.4, 1.2}, Vec3(0.5, 0.3, -0.4).normalized());
  SectionPlane plane;
  plane.direction = SectionPlane::Direction::kBoth;
  const auto both = Section(body, plane, x0, 100);
  plane.direction = SectionPlane::Direction::kIncreasing;
  const auto up = Section(body, plane, x0, 100);
  plane.direction = SectionPlane::Direction::kDecreasing;
  const auto down = Section(body, plane, x0, 100);
  ASSERT_EQ(both.size(), up.size() + down.size());
  for (std::size_t n = 0; n < both.size(); ++n) {
    State f;
    EulerPoissonRhs(body, both[n].x.data(), f.data());
    EXPECT_EQ(f[5] > 0, n % 2 == 0) << "crossing " << n;  // x0 has γ3 < 0: up first
  }
}

TEST(PoincareSection, AnyPlaneByNormalAndOffset) {
  // The plane ω1 = 0.2 (n = e1, c = 0.2), crossed both ways, on the generic
  // heavy top with the adaptive integrator (the recorder sees its accepted
  // steps): every crossing has ω1 = 0.2 to round-off.
  const Body body{{1, 1.7, 0.6}, {0.3, -0.2, 0.9}};
  const State x0 = MakeState({0.7, -0.4, 1.2}, Vec3(0.5, 0.3, -0.4).normalized());
  SectionPlane plane;
  plane.normal = State::Unit(0);
  plane.offset = 0.2;
  plane.direction = SectionPlane::Direction::kBoth;
  const auto crossings = Section(body, plane, x0, 100, "dopri5");
  ASSERT_GE(crossings.size(), 4u);
  for (const SectionCrossing& c : crossings) {
    EXPECT_LT(std::abs(c.x[0] - 0.2), 4 * std::numeric_limits<double>::epsilon());
  }
}

TEST(SectionPlane, RejectsADegeneratePlane) {
  SectionPlane plane;
  std::string error;
  EXPECT_TRUE(plane.IsValid(&error));
  plane.normal = State::Zero();
  EXPECT_FALSE(plane.IsValid(&error));
  EXPECT_NE(error.find("normal"), std::string::npos);
  plane = SectionPlane();
  plane.offset = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(plane.IsValid(&error));
  SectionPlane::Direction direction;
  EXPECT_TRUE(ParseDirection("decreasing", &direction));
  EXPECT_EQ(direction, SectionPlane::Direction::kDecreasing);
  EXPECT_FALSE(ParseDirection("sideways", &direction));
}

}  // namespace
}  // namespace atlas
