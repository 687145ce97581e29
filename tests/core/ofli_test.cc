// OFLI (core/indicators.h, Indicator::kOfli) against an independent
// reference: no tangent map at all, but two nearby orbits of the same
// integrator (Benettin's two-particle method), their separation projected
// across the flow at every step.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>

#include "core/indicators.h"
#include "core/integrator.h"
#include "core/model.h"

namespace atlas {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;

const Body kChaotic{{1, 2, 3}, {1, 1, 1}};  // generic heavy top, λ ≈ 0.13 on this orbit
State ChaoticStart() { return MakeState({0.5, 0.3, 0.8}, Vec3(0.3, 0.5, -0.8).normalized()); }

Vec6 Flow(const Body& body, const State& x) {
  Vec6 f;
  EulerPoissonRhs(body, x.data(), f.data());
  return f;
}

// |δ⊥|, the part of δ across the flow at x.
double AcrossNorm(const Body& body, const State& x, const Vec6& delta) {
  const Vec6 f = Flow(body, x);
  return (delta - (delta.dot(f) / f.squaredNorm()) * f).norm();
}

// sup over the steps of ln |δ⊥| with δ the separation of two orbits ε apart,
// rescaled to ε every τ; δ(0) is the documented start of OFLI: e_k, k the
// component of least |f_k(x0)|, less its part along f, normalised.
double TwoOrbitOfli(const Body& body, const State& x0, double time, double dt, double tau,
                    double epsilon) {
  IntegratorOptions options;  // lie_poisson4, as the engine's default
  options.dt = dt;
  std::string error;
  const auto integrator = MakeIntegrator(options, &error);
  const long steps = std::lround(time / dt), every = std::lround(tau / dt);
  const Vec6 f = Flow(body, x0);
  Eigen::Index k = 0;
  f.cwiseAbs().minCoeff(&k);
  Vec6 d = Vec6::Unit(k) - (f(k) / f.squaredNorm()) * f;
  d.normalize();
  Orbit a(x0), b(x0 + epsilon * d);
  double growth = 0, sup = 0;  // ln |δ(0)⊥| = 0 is part of the supremum
  for (long n = 1; n <= steps; ++n) {
    integrator->Advance(body, a, dt);
    integrator->Advance(body, b, dt);
    d = (b.x - a.x) / epsilon;
    sup = std::max(sup, growth + std::log(AcrossNorm(body, a.x, d)));
    if (n % every == 0) {
      growth += std::log(d.norm());
      b.x = a.x + epsilon * d.normalized();
    }
  }
  return sup;
}

IndicatorOptions OfliOptions(double time, const char* list) {
  IndicatorOptions options;
  std::string error;
  EXPECT_TRUE(ParseIndicatorList(list, &options.indicators, &error)) << error;
  options.time = time;
  return options;
}

TEST(Ofli, AgreesWithTwoNearbyOrbitsOnAChaoticOrbit) {
  const double time = 50;  // ≈ 6.5 e-foldings at λ ≈ 0.13: far from OFLI(0) = 0
  IndicatorEngine engine(OfliOptions(time, "ofli"));
  const IndicatorReport r = engine.Run(kChaotic, ChaoticStart());
  ASSERT_TRUE(r.ok()) << r.failure;
  // ε = 1e-7: the two-orbit separation is the tangent to O(ε |D²φ_τ|) per
  // interval τ = 1 and to round-off 1e-16/ε = 1e-9; over T/τ = 50 intervals
  // that is ≲ 50 · 1e-7 · O(10) ≈ 1e-4 in the summed logarithms.
  const double reference = TwoOrbitOfli(kChaotic, ChaoticStart(), time, 0.01, 1.0, 1e-7);
  EXPECT_GT(reference, 3.0);  // the orbit is chaotic: the supremum grew
  EXPECT_NEAR(r.ofli, reference, 1e-4);
}

TEST(Ofli, IsOptInAndChangesNoOtherIndicatorsBits) {
  IndicatorSet all = IndicatorSet::All();
  EXPECT_FALSE(all.Has(Indicator::kOfli));
  std::string error;
  ASSERT_TRUE(ParseIndicatorList("all", &all, &error));
  EXPECT_FALSE(all.Has(Indicator::kOfli));
  EXPECT_EQ(IndicatorListString(IndicatorSet::None().Add(Indicator::kOfli)), "ofli");
  // Fixed step: its vector is a column of its own, so the orbit and every
  // other indicator are the same bits with it or without it.
  IndicatorEngine without(OfliOptions(20, "mle,fli,megno,gali"));
  IndicatorEngine with(OfliOptions(20, "mle,fli,megno,gali,ofli"));
  const IndicatorReport a = without.Run(kChaotic, ChaoticStart());
  const IndicatorReport b = with.Run(kChaotic, ChaoticStart());
  ASSERT_TRUE(a.ok() && b.ok());
  for (auto [x, y] : {std::pair{a.mle, b.mle}, std::pair{a.fli, b.fli}, std::pair{a.megno, b.megno},
                      std::pair{a.gali.gali, b.gali.gali}}) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(x), std::bit_cast<std::uint64_t>(y));
  }
  EXPECT_TRUE(std::isnan(a.ofli));
  EXPECT_TRUE(std::isfinite(b.ofli));
}

}  // namespace
}  // namespace atlas
