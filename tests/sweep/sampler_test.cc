#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/batch.h"
#include "core/counter_rng.h"
#include "core/energy_surface_sampler.h"
#include "core/invariants.h"
#include "sweep/evaluation/cell.h"
#include "tests/sweep/kolmogorov.h"

namespace atlas {
namespace {

using testing::KolmogorovSmirnovPValue;
using testing::KolmogorovSmirnovTest;
using testing::KolmogorovTail;

// A p-value for the XML report, to three digits however small.
std::string PValueText(double p) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", p);
  return text;
}

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

// --- The Kolmogorov–Smirnov helper. -----------------------------------------

TEST(KolmogorovSmirnov, TailHasKolmogorovsCriticalValues) {
  // Kolmogorov's limit law: Q(1.3581) = 0.05 and Q(1.6276) = 0.01, the
  // asymptotic critical values (scipy.stats.kstwobign.isf(0.05) =
  // 1.3580986393225507, isf(0.01) = 1.6276236115189504); Q(1) =
  // 0.26999967167735456 (kstwobign.sf(1)). The series is summed to round-off.
  EXPECT_NEAR(KolmogorovTail(1.3580986393225507), 0.05, 1e-14);
  EXPECT_NEAR(KolmogorovTail(1.6276236115189504), 0.01, 1e-14);
  EXPECT_NEAR(KolmogorovTail(1.0), 0.26999967167735456, 1e-14);
  EXPECT_EQ(KolmogorovTail(0.0), 1.0);
}

TEST(KolmogorovSmirnov, PValueMatchesTheExactLaw) {
  // The exact P(D_3000 ≥ d) of scipy.stats.kstwo(3000).sf(d), at d from
  // p ≈ 0.18 to p ≈ 1e-3: Stephens's correction is within 1 % of it (its
  // error there measured 0.02 %–0.8 %; at d = 0.04 it is 1.4 %).
  const struct {
    double d, exact;
  } cases[] = {{0.02, 0.17889813623188955},
               {0.025, 0.0462461282489246},
               {0.03, 0.008848227794930863},
               {0.035, 0.0012537055198790338}};
  for (const auto& c : cases) {
    EXPECT_NEAR(KolmogorovSmirnovPValue(c.d, 3000) / c.exact, 1.0, 0.01) << c.d;
  }
}

TEST(KolmogorovSmirnov, StatisticOfAHandCountedSample) {
  // {0.1, 0.4, 0.7} against U(0, 1): the empirical steps 1/3, 2/3, 1 meet
  // F(x) = x at gaps 1/3 − 0.1, 0.4 − 1/3, 2/3 − 0.4, 0.7 − 2/3, 1 − 0.7:
  // the largest is 1 − 0.7 = 0.3.
  const double d = testing::KolmogorovSmirnovStatistic({0.7, 0.1, 0.4}, [](double x) { return x; });
  EXPECT_NEAR(d, 0.3, 1e-15);
}

// --- The sampler's construction, draw by draw. ------------------------------

// A few ulp of the largest term: K|n|² and ⟨μ,Γ⟩ each carry a handful of
// roundings of numbers at most h + |μ| (16 ulp leaves a factor of 2 or more).
double RoundOff(double energy, const Body& body) {
  return 16 * kEpsilon * (std::fabs(energy) + body.mu.norm() + 1.0);
}

TEST(MicrocanonicalSampler, StatesLieOnTheEnergySurface) {
  // h on both sides of |μ|, near −|μ| (the surface a small cap), with |μ| ≪ h
  // (the law nearly uniform), and μ = 0 (Γ uniform).
  const struct {
    Vec3 mu;
    double energy;
  } cases[] = {{{1, 0, 0}, 1.5},    {{0.3, -0.2, 0.9}, 0.2}, {{0, 0, 2}, -1.999},
               {{1e-9, 0, 0}, 3.0}, {{0, 0, 0}, 0.7},        {{0, 1, 0}, 1.0}};
  for (const auto& c : cases) {
    const Body body{{1, 1.7, 0.6}, c.mu};
    const EnsembleSampler sampler{EnsembleMeasure::kMicrocanonical, c.energy};
    for (int sample = 0; sample < 500; ++sample) {
      const std::optional<State> x = sampler.Draw(body, 7, 2, 3, sample);
      ASSERT_TRUE(x) << c.energy;
      const Vec3 gamma = x->tail<3>();
      // |Γ| = 1 to 4ε: Γ = s μ̂ + ρ(cos φ a + sin φ b) takes some ten roundings
      // of ε/2 into |Γ|² (μ̂ and the frame (a, b) normalised, ρ² = (1 + s)(1 − s),
      // the root, cos and sin, the products and sums) and the norm six more
      // (three squares, two sums, the root): ~8ε in |Γ|², half of it in |Γ|.
      EXPECT_NEAR(gamma.norm(), 1.0, 4 * kEpsilon);
      EXPECT_NEAR(Energy(body, x->data()), c.energy, RoundOff(c.energy, body)) << c.energy;
      EXPECT_GE(c.energy + body.mu.dot(gamma), -RoundOff(c.energy, body));
    }
  }
}

TEST(MicrocanonicalSampler, InvertsTheDistributionOfTheHeight) {
  // u ↦ s = ⟨μ̂,Γ⟩ inverts F(s) = (K^{3/2} − B)/(A − B), K = h + |μ|s,
  // evaluated here in long double from the state's own Γ: F(s) = u to a few
  // ulp of 1 where F is steep, and to |F'| · (error of s) elsewhere, bounded
  // by 1e-12 for these bodies (F' ≤ 3/2 · √(h + |μ|)/(A − B) · |μ| ≲ 2).
  for (double energy : {1.5, 0.4, -0.6}) {
    const Body body{{1, 1.7, 0.6}, {0, 0.6, 0.8}};  // |μ| = 1
    const long double h = energy, c = 1;
    const long double s_min = std::max(-1.0L, -h / c);
    const long double a = std::pow(h + c, 1.5L), b = std::pow(h + c * s_min, 1.5L);
    for (double u : {0.0, 1e-12, 1e-6, 0.01, 0.3, 0.5, 0.77, 0.999999}) {
      const State x = MicrocanonicalState(body, energy, {u, 0.3, 0.6, 0.1});
      const long double s = body.mu.normalized().dot(x.tail<3>());
      const long double k = std::max(0.0L, h + c * s);
      EXPECT_NEAR(static_cast<double>((std::pow(k, 1.5L) - b) / (a - b)), u, 1e-12)
          << energy << " " << u;
    }
  }
}

TEST(MicrocanonicalSampler, KeepsThePrecisionOfTheHeightWhenTheFieldIsWeak) {
  // |μ| = 1e-9 ≪ h = 3: the density √(h + |μ|s) is uniform to 1 + O(|μ|/h),
  // so s = 2u − 1 to |μ|/(4h) < 1e-10 (F(s) − (s + 1)/2 = (|μ|/8h)(s² − 1) + …).
  // The inverse written as ((u(A − B) + B)^{2/3} − h)/|μ| would lose
  // log10(h/|μ|) ≈ 9.5 digits here: errors of ~1e-7 in s.
  const Body body{{1, 1.7, 0.6}, {1e-9, 0, 0}};
  for (double u : {1e-9, 0.01, 0.3, 0.5, 0.77, 0.999999}) {
    const State x = MicrocanonicalState(body, 3.0, {u, 0.3, 0.6, 0.1});
    EXPECT_NEAR(x[3], 2 * u - 1, 1e-10) << u;
  }
}

TEST(MicrocanonicalSampler, UsesTheSameFourUniformsAtEveryEnergy) {
  // Draw reads the stream's first four uniforms before anything depends on
  // h: the state at any h is MicrocanonicalState of those four, and so n =
  // I^{1/2}Ω/√(2K) (the two last) and Γ's azimuth about μ̂ (the second) are
  // the same at every energy, on both sides of h = |μ|.
  const Body body{{1, 1.7, 0.6}, {1, 0, 0}};
  for (int sample = 0; sample < 20; ++sample) {
    SampleStream stream(3, 4, 5, static_cast<std::uint32_t>(sample));
    std::array<double, 4> u;
    for (double& value : u) value = stream.NextUniform();
    std::optional<Vec3> first_n;
    for (double energy : {-0.5, 0.5, 1.0, 1.5, 4.0}) {
      const std::optional<State> x =
          EnsembleSampler{EnsembleMeasure::kMicrocanonical, energy}.Draw(body, 3, 4, 5, sample);
      ASSERT_TRUE(x);
      EXPECT_EQ(*x, MicrocanonicalState(body, energy, u));
      const Vec3 gamma = x->tail<3>();
      const double kinetic = energy + body.mu.dot(gamma);
      const Vec3 n = body.inertia.cwiseSqrt().cwiseProduct(x->head<3>()) / std::sqrt(2 * kinetic);
      if (!first_n) first_n = n;
      // n is computed back through K, to a relative ε(h + |μ|)/K ≲ 1e-14
      // where K > 0.05 (these draws leave K above that at every energy).
      ASSERT_GT(kinetic, 0.05) << energy;
      EXPECT_LT((n - *first_n).norm(), 1e-13) << energy;
      const double azimuth = std::atan2(gamma[2], gamma[1]);  // about μ̂ = e₁, frame (e₂, e₃)
      // The frame (e₂, e₃) is exact, so Γ₂ = ρ cos φ and Γ₃ = ρ sin φ to one
      // rounding each: φ = 2πu, cos, sin, the products, atan2 and the
      // difference here are each about an ulp of 2π (8.9e-16), ≲ 1e-14 in
      // all; 1e-12 leaves a hundredfold margin for the libm's cos, sin, atan2.
      EXPECT_NEAR(std::remainder(azimuth - 2 * std::numbers::pi * u[1], 2 * std::numbers::pi), 0,
                  1e-12);
    }
  }
}

TEST(MicrocanonicalSampler, RefusesAnEmptySurface) {
  // h ≤ −|μ|: no Γ has h + ⟨μ,Γ⟩ > 0.
  const Body body{{1, 1.7, 0.6}, {0, 0, 2}};
  for (double energy : {-2.0, -3.0}) {
    const EnsembleSampler sampler{EnsembleMeasure::kMicrocanonical, energy};
    EXPECT_FALSE(sampler.Draw(body, 1, 0, 0, 0)) << energy;
  }
}

TEST(LeafSampler, StatesLieOnTheLeafAndTheEnergySurface) {
  const Body body{{1, 1.7, 0.6}, {0.3, -0.2, 0.9}};
  for (double area : {0.0, 0.8, -1.3}) {
    const EnsembleSampler sampler{EnsembleMeasure::kLeaf, 0.5, area};
    for (int sample = 0; sample < 300; ++sample) {
      const std::optional<State> x = sampler.Draw(body, 1, 0, 0, sample);
      ASSERT_TRUE(x) << area;
      const Vec3 omega = x->head<3>(), gamma = x->tail<3>();
      // |Γ| = 1 to 4ε: Γ = (ρ cos φ, ρ sin φ, z) with z = 2u − 1 exact and
      // ρ² = 1 − z² to an absolute ε (two roundings), the root, cos or sin and
      // the product ~2ε in each of Γ₁, Γ₂ (4ε in their squares), the norm
      // six roundings more: ~8ε in |Γ|², half of it in |Γ|.
      EXPECT_NEAR(gamma.norm(), 1.0, 4 * kEpsilon);
      // ⟨M,Γ⟩ = ℓ and H = h to round-off of terms ≲ 2.
      EXPECT_NEAR(body.inertia.cwiseProduct(omega).dot(gamma), area, 32 * kEpsilon) << area;
      EXPECT_NEAR(Energy(body, x->data()), 0.5, RoundOff(0.5, body)) << area;
    }
  }
  // ℓ² = 2.3² = 5.29 > 2(h + |μ|)·I_max = 2 · (0.5 + 0.97) · 1.7 ≈ 5.0
  // (|μ| = √0.94 ≈ 0.97): no Γ is in the region.
  const EnsembleSampler beyond{EnsembleMeasure::kLeaf, 0.5, 2.3};
  EXPECT_FALSE(beyond.Draw(body, 1, 0, 0, 0));
}

TEST(LegacySampler, GivesTheBitsOfTheOldDrawSample) {
  // Initial states of atlas.nc (omega_0, gamma_0) written by `atlas run` at
  // a463ea5, the last commit whose DrawSample was the only sampler, on a
  // 3 × 3 grid (x ∈ {0.1, 1.55, 3}, y ∈ {0.05, 1.025, 2}): seed 12345 at
  // h = 1.5, and seed 987654321012 (beyond 2³², both key words) at h = −0.7,
  // where h + ⟨μ,Γ⟩ > 0 needs Γ₁ or Γ₃ > 0.7 and most draws are redrawn.
  const struct {
    std::uint64_t seed;
    double energy;
    int panel, i, j, sample;
    double x[6];  // Ω, Γ
  } cases[] = {
      {12345,
       1.5,
       0,
       2,
       1,
       3,
       {-0x1.55f3e0c3f410bp-2, -0x1.e932491e85822p-1, 0x1.5b0dc06a63093p-1, 0x1.48e5c7806a8c0p-3,
        -0x1.cf842775aa900p-3, -0x1.ebe3b07abc288p-1}},
      {12345,
       1.5,
       1,
       0,
       2,
       0,
       {-0x1.453e116e7b657p+0, 0x1.c26ef425567b2p+0, -0x1.04757637ea47ap+0, -0x1.84995256ce5fbp-1,
        -0x1.aebf73bca130ap-2, 0x1.fcea9401bc258p-2}},
      {987654321012,
       -0.7,
       0,
       1,
       1,
       2,
       {0x1.d7a7dc1e68df0p-7, 0x1.ed51a564fe075p-3, -0x1.6522f80c5b3a5p-2, 0x1.9d64e3d80a400p-1,
        0x1.2840af942221dp-1, 0x1.d82e46e7d83f0p-4}},
      {987654321012,
       -0.7,
       1,
       2,
       0,
       1,
       {0x1.c1caa724b7cb4p-6, 0x1.02f936c1393bfp-2, -0x1.f5b780ae9e45ep-3, -0x1.335e50eecb0bbp-1,
        0x1.c786fb1b18589p-5, 0x1.987b8fd074548p-1}},
  };
  for (const auto& c : cases) {
    SweepConfig config;
    config.nx = config.ny = 3;
    config.seed = c.seed;
    config.energy = {c.energy};
    config.measure = EnsembleMeasure::kLegacy;
    const std::optional<State> x =
        DrawSample(config, CellBody(config, {.panel = c.panel, .i = c.i, .j = c.j}),
                   {.panel = c.panel, .i = c.i, .j = c.j}, c.sample);
    ASSERT_TRUE(x);
    for (int k = 0; k < 6; ++k) EXPECT_EQ((*x)[k], c.x[k]) << c.seed << " component " << k;
  }
}

// --- Invariance under the flow: KS tests at t = 0 and t = T. -----------------
//
// The named chaotic body: I = (1, 1.7, 0.6), μ = e₁, h = 1.5 (|μ| = 1 < h, so
// every Γ is on the surface). N = 3000 samples (seed 1, cell (0, 0), samples
// 0…2999), each integrated to T = 30 with lie_poisson4 at dt = 0.02 (the
// sweep's integrator and step, batched as the sweep does: bitwise the scalar
// path). Each KS test is one-sample and two-sided at α = 0.01, against the
// law the sampler draws from, at t = 0 (the draw) and at t = T (the flow).
// An invariant sampler passes at both; one the flow does not keep fails at T.
// α = 0.01, not 0.05: the seed is fixed, so each outcome is too, but 14
// tests here must pass (p > α), and with another seed or stream a correct
// sampler would fail one of them with a chance 1 − (1 − α)¹⁴: 13 % at 0.01,
// 51 % at 0.05; the samplers the flow does not keep stay far below it at T
// (p = 2e-27 and 4e-5 at this seed). Every p-value is recorded in the test
// report (RecordProperty p_height_0, p_n1_T, …; --gtest_output=xml), so a
// pass near α shows.

constexpr int kSamples = 3000;
constexpr double kAlpha = 0.01;
constexpr double kTime = 30;
constexpr double kEnergy = 1.5;
const Body kChaoticBody{{1, 1.7, 0.6}, {1, 0, 0}};

std::vector<State> Evolve(const std::vector<State>& x0) {
  std::vector<Orbit> orbits;
  for (const State& x : x0) orbits.emplace_back(x);
  AdvanceBatch(kChaoticBody, 4, 0.02, orbits, kTime);
  std::vector<State> x;
  for (const Orbit& orbit : orbits) x.push_back(orbit.x);
  return x;
}

std::vector<State> Draws(const EnsembleSampler& sampler) {
  std::vector<State> x0;
  for (int sample = 0; sample < kSamples; ++sample) {
    const std::optional<State> x = sampler.Draw(kChaoticBody, 1, 0, 0, sample);
    EXPECT_TRUE(x) << sample;
    if (x) x0.push_back(*x);
  }
  return x0;
}

// s = ⟨μ̂,Γ⟩ (μ̂ = e₁) of every state.
std::vector<double> Heights(const std::vector<State>& x) {
  std::vector<double> s;
  for (const State& state : x) s.push_back(state[3]);
  return s;
}

// Component k of n = I^{1/2}Ω/√(2(h + ⟨μ,Γ⟩)).
std::vector<double> NComponent(const std::vector<State>& x, int k) {
  std::vector<double> n;
  for (const State& state : x) {
    const double kinetic = kEnergy + kChaoticBody.mu.dot(state.tail<3>());
    n.push_back(std::sqrt(kChaoticBody.inertia[k]) * state[k] / std::sqrt(2 * kinetic));
  }
  return n;
}

double UniformOnPlusMinusOne(double x) { return std::clamp(0.5 * (x + 1), 0.0, 1.0); }

// The microcanonical law of s: F(s) = (K^{3/2} − B)/(A − B), K = h + |μ|s,
// here with s_min = −1 (h > |μ| = 1).
double MicrocanonicalHeightCdf(double s) {
  const double a = std::pow(kEnergy + 1, 1.5), b = std::pow(kEnergy - 1, 1.5);
  return std::clamp((std::pow(kEnergy + std::clamp(s, -1.0, 1.0), 1.5) - b) / (a - b), 0.0, 1.0);
}

// A sampler the flow does not keep: s = ⟨μ̂,Γ⟩ follows the sampler's own
// law at t = 0 (p > α) and has left it by T (p < α).
template <typename Cdf>
void ExpectHeightLeavesItsLaw(const std::vector<State>& x0, const Cdf& law) {
  const double p0 = KolmogorovSmirnovTest(Heights(x0), law);
  const double pt = KolmogorovSmirnovTest(Heights(Evolve(x0)), law);
  ::testing::Test::RecordProperty("p_height_0", PValueText(p0));
  ::testing::Test::RecordProperty("p_height_T", PValueText(pt));
  EXPECT_GT(p0, kAlpha) << "<mu, Gamma> at t = 0";
  EXPECT_LT(pt, kAlpha) << "<mu, Gamma> at t = T";
}

TEST(SamplerInvariance, MicrocanonicalKeepsItsLawUnderTheFlow) {
  const std::vector<State> x0 = Draws({EnsembleMeasure::kMicrocanonical, kEnergy});
  const std::vector<State> xt = Evolve(x0);
  for (const std::vector<State>* x : {&x0, &xt}) {
    const char* when = x == &x0 ? "t = 0" : "t = T";
    const double p = KolmogorovSmirnovTest(Heights(*x), MicrocanonicalHeightCdf);
    EXPECT_GT(p, kAlpha) << "<mu, Gamma> at " << when;
    RecordProperty(std::string("p_height_") + (x == &x0 ? "0" : "T"), PValueText(p));
    for (int k = 0; k < 3; ++k) {
      const double pk = KolmogorovSmirnovTest(NComponent(*x, k), UniformOnPlusMinusOne);
      EXPECT_GT(pk, kAlpha) << "n_" << k + 1 << " at " << when;
      RecordProperty("p_n" + std::to_string(k + 1) + (x == &x0 ? "_0" : "_T"), PValueText(pk));
    }
  }
}

TEST(SamplerInvariance, LegacyDriftsFromItsLawUnderTheFlow) {
  // The legacy Γ is uniform on S² (h > |μ|: never redrawn), so s is U(−1, 1)
  // at t = 0; the flow moves it towards the invariant √(h + s) weight.
  ExpectHeightLeavesItsLaw(Draws({EnsembleMeasure::kLegacy, kEnergy}), UniformOnPlusMinusOne);
}

// The leaf ⟨M,Γ⟩ = ℓ = 1.5 of the same body and energy: its region
// h + Γ₁ ≥ ℓ²/(2⟨IΓ,Γ⟩) leaves out about a third of the sphere (around
// −e₁, towards the small moment I₃), so both the weight and the edge of the
// region shape the law, and the rejection accepts about half the proposals.
constexpr double kArea = 1.5;

// A Γ density on the sphere, zero outside the leaf's region.
using GammaWeight = double (*)(const Vec3& gamma);

bool InLeafRegion(const Vec3& gamma) {
  const double g = gamma.dot(kChaoticBody.inertia.cwiseProduct(gamma));
  return kEnergy + kChaoticBody.mu.dot(gamma) >= kArea * kArea / (2 * g);
}
double LeafWeight(const Vec3& gamma) {
  return InLeafRegion(gamma) ? 1 / std::sqrt(gamma.dot(kChaoticBody.inertia.cwiseProduct(gamma)))
                             : 0.0;
}
// The microcanonical weight √(h + ⟨μ,Γ⟩) reused on the leaf: not its law.
double ReusedMicrocanonicalWeight(const Vec3& gamma) {
  return InLeafRegion(gamma) ? std::sqrt(kEnergy + kChaoticBody.mu.dot(gamma)) : 0.0;
}

// The law of s = Γ₁ under a Γ weight, by the midpoint rule on a 2000 × 2000
// grid of (s, azimuth) (Γ uniform in both: Archimedes), cumulated and
// interpolated linearly. The region's edge crosses each row at a few
// points, so a row's integral is off by at most a few cells of 2π/2000 in
// the azimuth: the CDF is within ~1e-3 of the exact one, 1/30 of the KS
// test's critical D_3000 ≈ 0.0297 at α = 0.01.
struct TabulatedCdf {
  explicit TabulatedCdf(GammaWeight weight) {
    constexpr int kRows = 2000, kColumns = 2000;
    cumulative.assign(kRows + 1, 0.0);
    for (int r = 0; r < kRows; ++r) {
      const double s = -1 + (r + 0.5) * 2.0 / kRows;
      const double rho = std::sqrt(1 - s * s);
      double row = 0;
      for (int c = 0; c < kColumns; ++c) {
        const double phi = (c + 0.5) * 2 * std::numbers::pi / kColumns;
        row += weight(Vec3(s, rho * std::cos(phi), rho * std::sin(phi)));
      }
      cumulative[r + 1] = cumulative[r] + row;
    }
    for (double& value : cumulative) value /= cumulative.back();
  }
  double operator()(double s) const {
    const double position = std::clamp((s + 1) / 2, 0.0, 1.0) * (cumulative.size() - 1);
    const std::size_t below = std::min(static_cast<std::size_t>(position), cumulative.size() - 2);
    const double t = position - static_cast<double>(below);
    return cumulative[below] + t * (cumulative[below + 1] - cumulative[below]);
  }
  std::vector<double> cumulative;  // F at s = −1 + 2r/rows
};

// The angle of M on its ellipse, in whitening coordinates of the test's own
// choosing: the frame (e_a, e_b) = (Γ × e₃, Γ × e_a)/norms of Γ^⊥ and the
// symmetric square root of the plane's metric G = ⟨I⁻¹·,·⟩. Any whitening
// differs from the sampler's by a rotation of the plane that depends on Γ
// only, so the angle is uniform given Γ under either, and ψ/2π is U(0, 1).
std::vector<double> EllipseAngles(const std::vector<State>& x) {
  std::vector<double> angles;
  const Vec3 inverse = kChaoticBody.inertia.cwiseInverse();
  for (const State& state : x) {
    const Vec3 omega = state.head<3>(), gamma = state.tail<3>().normalized();
    const Vec3 m = kChaoticBody.inertia.cwiseProduct(omega);
    const Vec3 ig = kChaoticBody.inertia.cwiseProduct(gamma);
    const Vec3 offset = m - (kArea / gamma.dot(ig)) * ig;  // M − M*, normal to Γ
    const Vec3 ea = gamma.cross(Vec3::UnitZ()).normalized();
    const Vec3 eb = gamma.cross(ea);
    Eigen::Matrix2d g;
    g << ea.dot(inverse.cwiseProduct(ea)), ea.dot(inverse.cwiseProduct(eb)),
        eb.dot(inverse.cwiseProduct(ea)), eb.dot(inverse.cwiseProduct(eb));
    const Eigen::Vector2d w = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(g).operatorSqrt() *
                              Eigen::Vector2d(offset.dot(ea), offset.dot(eb));
    angles.push_back(std::atan2(w[1], w[0]) / (2 * std::numbers::pi) + 0.5);
  }
  return angles;
}

double UniformOnUnitInterval(double x) { return std::clamp(x, 0.0, 1.0); }

// A leaf sampler with another Γ weight (bounded by its value at `bound`),
// by rejection from uniform Γ, and the sampler's own M on the ellipse.
std::vector<State> LeafDrawsWithWeight(GammaWeight weight, double bound) {
  std::vector<State> x0;
  for (int sample = 0; sample < kSamples; ++sample) {
    SampleStream stream(1, 0, 0, static_cast<std::uint32_t>(sample));
    for (;;) {
      const Vec3 gamma = stream.NextOnSphere();
      const double u_accept = stream.NextUniform(), u_angle = stream.NextUniform();
      if (!(u_accept * bound < weight(gamma))) continue;
      x0.push_back(*LeafStateAt(kChaoticBody, kEnergy, kArea, gamma, u_angle));
      break;
    }
  }
  return x0;
}

TEST(SamplerInvariance, LeafKeepsItsLawUnderTheFlow) {
  const std::vector<State> x0 = Draws({EnsembleMeasure::kLeaf, kEnergy, kArea});
  const std::vector<State> xt = Evolve(x0);
  const TabulatedCdf law(LeafWeight);
  for (const std::vector<State>* x : {&x0, &xt}) {
    const char* when = x == &x0 ? "t = 0" : "t = T";
    const double p = KolmogorovSmirnovTest(Heights(*x), law);
    const double pa = KolmogorovSmirnovTest(EllipseAngles(*x), UniformOnUnitInterval);
    EXPECT_GT(p, kAlpha) << "<mu, Gamma> at " << when;
    EXPECT_GT(pa, kAlpha) << "ellipse angle at " << when;
    RecordProperty(std::string("p_height_") + (x == &x0 ? "0" : "T"), PValueText(p));
    RecordProperty(std::string("p_angle_") + (x == &x0 ? "0" : "T"), PValueText(pa));
  }
}

TEST(SamplerInvariance, LeafWithTheMicrocanonicalWeightDriftsFromItsLaw) {
  // Γ ∝ √(h + Γ₁) on the leaf's region (largest at Γ = e₁: √(h + 1)), M as
  // the leaf sampler puts it: at t = 0 it follows its own law, at T the flow
  // has moved it towards the leaf's ⟨IΓ,Γ⟩^{−1/2}.
  const std::vector<State> x0 =
      LeafDrawsWithWeight(ReusedMicrocanonicalWeight, std::sqrt(kEnergy + 1));
  ExpectHeightLeavesItsLaw(x0, TabulatedCdf(ReusedMicrocanonicalWeight));
}

}  // namespace
}  // namespace atlas
