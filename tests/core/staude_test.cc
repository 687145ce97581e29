// Staude's permanent rotations: completeness at an energy, the analytic
// family of the control benchmark, the cone, Maievskii's threshold, degenerate bodies.
#include "core/staude.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace atlas {
namespace {

const Body kKovalevskaya{{2, 2, 1}, {1, 0, 0}};  // the Kovalevskaya top of the control benchmark

// Rotations of the (2,2,1) top at energy h, counted by hand from the benchmark's family
// and the axis e1 (Γ = ±e1, Ω = ω e1, H = ω² ∓ 1): the tilted family has
// H = s/2 + 3/(2s), s = ω² = 1/cos θ ≥ 1 (two θ = ±θ0 and two senses each).
struct HandCount {
  double energy;
  int rotations;
};

TEST(StaudeAtEnergy, KovalevskayaRotationsAreSpecFamilyOrAxisE1) {
  // h = 1.5: s² − 3s + 3 has no real root (min H = √3): only the axis, ω² = 0.5
  //   (Γ = −e1) and 2.5 (Γ = e1), two senses each: 4.
  // h = 2: s = 3 (θ0 = acos(1/3)) and s = 1, which is θ = 0, the axis rotation
  //   Γ = −e1 with ω² = 1 counted once: 4 tilted + 4 on the axis = 8.
  // h = 3: s = 3 + √6 (3 − √6 < 1 is off the family): 4 tilted + 4 axis = 8.
  for (const HandCount& expected : {HandCount{1.5, 4}, HandCount{2.0, 8}, HandCount{3.0, 8}}) {
    SCOPED_TRACE(expected.energy);
    const StaudeSearch found = StaudeRotationsAtEnergy(kKovalevskaya, expected.energy, {});
    EXPECT_EQ(static_cast<int>(found.rotations.size()), expected.rotations);
    EXPECT_TRUE(found.consistent);
    for (const StaudeRotation& r : found.rotations) {
      const Vec3& g = r.gamma;
      const bool about_e1 = std::abs(g[1]) < 1e-12 && std::abs(g[2]) < 1e-12 &&
                            r.omega.cross(Vec3::UnitX()).norm() < 1e-12;
      // The benchmark family: Γ = −(cos θ, 0, sin θ), Ω = ±ρ(cos θ, 0, sin θ), ρ = 1/√cos θ;
      // the − sense is the time reversal of that one, also a permanent rotation.
      const double cos_theta = -g[0];
      const bool on_family = std::abs(g[1]) < 1e-12 && cos_theta > 0 &&
                             std::abs(r.omega.norm() - 1 / std::sqrt(cos_theta)) < 1e-10 &&
                             r.omega.cross(g).norm() < 1e-10;
      EXPECT_TRUE(about_e1 || on_family)
          << "Ω = " << r.omega.transpose() << ", Γ = " << g.transpose();
      EXPECT_NEAR(r.energy, expected.energy, 1e-12 * expected.energy);
    }
  }
}

TEST(StaudeAtEnergy, EveryAxisOnItsConeAndBalancedTo1e10) {
  const std::vector<Body> bodies = {
      {{1, 2, 3}, {0.3, -0.5, 0.8}},  // generic: an elliptic cone
      {{1, 1.5, 0.7}, {1, 0.2, 0}},   // μ3 = 0: an extra eigenspace branch at λ = I3
      {{2, 2, 1}, {1, 0, 0}},         // Kovalevskaya
      {{1, 1, 0.5}, {0, 0, 1}},       // Lagrange: the cone is the whole sphere
      {{1, 2, 3}, {0, 0, 0}},         // the free top
  };
  for (const Body& body : bodies) {
    for (double h : {-0.5, 0.5, 1.5, 4.0, 30.0}) {
      SCOPED_TRACE(::testing::Message()
                   << body.inertia.transpose() << " / " << body.mu.transpose() << " h = " << h);
      const StaudeSearch found = StaudeRotationsAtEnergy(body, h, {});
      EXPECT_TRUE(found.consistent);
      for (const StaudeRotation& r : found.rotations) {
        const double mu = body.mu.norm();
        if (mu > 0) {
          EXPECT_LE(std::abs(StaudeConeDeterminant(body, r.gamma)), 1e-10);
        }
        EXPECT_LE(r.balance_residual, 1e-10);
        EXPECT_LE(r.gamma.cross(r.omega).norm(), 1e-10 * (1 + r.omega.norm()));
        EXPECT_NEAR(r.gamma.norm(), 1.0, 1e-14);
        EXPECT_NEAR(r.energy, h, 1e-10 * std::max(1.0, std::abs(h)));
      }
    }
  }
}

TEST(StaudeAtEnergy, CeresMultiStartFindsExactlyTheConeRootsOfAGenericBody) {
  // Two independent methods: the seeded Ceres multi-start of the full system
  // and the 1-D root count along the cone must give the same set.
  const Body body{{1, 2, 3}, {0.3, -0.5, 0.8}};
  StaudeOptions options;
  options.num_starts = 96;
  const StaudeSearch found = StaudeRotationsAtEnergy(body, 1.5, options);
  EXPECT_GE(found.cone_roots, 2);  // at least one axis, two senses
  EXPECT_EQ(found.multistart_unmatched, 0);
  EXPECT_EQ(found.multistart_found, found.cone_roots);
}

TEST(StaudeAtEnergy, BranchCrossingGivesTheConeRootsAndNoStalledStarts) {
  // μ2 = 0: besides the pencil, the eigenspace branches λ = I2 (Γ2 = ±√…,
  // σ = ±) leave the pencil at λ = I2 = 1.5, where ω² = |p|,
  // p = (μ1/(I1 − I2), 0, μ3/(I3 − I2)) = (−1.2, 0, −8/7), at the energy
  // h_c = ½ I2 |p| + (3/2)⟨μ, p⟩/|p| = −0.2364532019704433… On the
  // eigenspace branch H(s) = ¾ s + (3/2)⟨μ, p⟩/s rises with s = ω² ≥ |p|, so
  // its two roots (σ = ±) exist only above h_c; below, the pencil's root
  // near the crossing is the only one. Two senses each: 2 rotations below
  // h_c, 2 + 4 = 6 above. The double h_c below is 3.6e-13 under the exact
  // crossing, so h − h_c = 0 is still below: 2. (The same counts come from an
  // elimination of the full system by resultants in exact arithmetic.)
  // Levenberg–Marquardt stalls within the 1e-10 tolerance 2–5e-4 off the
  // crossing (the residual grows like the cube of the distance); added as
  // rotations these gave 2, 4, 5, 5, 8, 6 where there are 2, 2, 2, 2, 6, 6.
  const Body body{{1, 1.5, 0.8}, {0.6, 0, 0.8}};
  // The energies of the report that found the miscount, taken about its
  // h_c (−0.23645320197080277, 3.6e-13 below the double of the formula).
  const double h_c = -0.23645320197080277;
  struct Offset {
    double from_h_c;
    int rotations;
  };
  const Offset expected[] = {{-1e-6, 2}, {-1e-7, 2}, {-1e-8, 2}, {0, 2}, {1e-8, 6}, {1e-7, 6}};
  for (const Offset& at : expected) {
    SCOPED_TRACE(::testing::Message() << "h - h_c = " << at.from_h_c);
    const StaudeSearch found = StaudeRotationsAtEnergy(body, h_c + at.from_h_c, {});
    EXPECT_EQ(static_cast<int>(found.rotations.size()), at.rotations);
    EXPECT_EQ(found.cone_roots, at.rotations);
    EXPECT_EQ(found.multistart_unmatched, 0);
    EXPECT_TRUE(found.consistent);
    EXPECT_GE(found.multistart_found, 1);  // the starts did converge, to cone roots
    // Every stall near the crossing polishes onto a cone root: none is left
    // to drop (as measured here; a dropped one would mean a stall that Newton
    // could not bring to a root).
    EXPECT_EQ(found.multistart_dropped, 0);
    // Rotations at round-off (≤ 7e-17 measured; the stalls had ~1e-10).
    for (const StaudeRotation& r : found.rotations) EXPECT_LE(r.balance_residual, 1e-15);
  }
}

TEST(StaudeAtEnergy, KeepsARootTheConeSamplingMissesNearAFold) {
  // Along the pencil branch λ < I3 = 0.9, H(λ) folds twice, a local maximum
  // and minimum between λ ≈ 0.814 and 0.830 (where the rotations turn from
  // unstable to stable), and h lies between their energies: three roots
  // there (λ = 0.649, 0.814, 0.830) and one on λ > I1 (λ = 2.119), 4 axes and
  // 8 rotations, as the default count (96 samples) and an elimination of the
  // full system by resultants in exact arithmetic both find. With 8 samples
  // both extrema fall between two samples, dH/dλ has one sign at both, and
  // the count sees the root λ = 0.649 alone: the pair near the fold is missed.
  const Body body{{1.8, 1.6, 0.9}, {1, 0.3, 0.1}};
  const double h = 1.8218;
  const StaudeSearch reference = StaudeRotationsAtEnergy(body, h, {});
  ASSERT_EQ(reference.cone_roots, 8);
  ASSERT_TRUE(reference.consistent);
  StaudeOptions coarse;
  coarse.samples_per_branch = 8;  // the fewest allowed
  coarse.num_starts = 64;
  const StaudeSearch found = StaudeRotationsAtEnergy(body, h, coarse);
  EXPECT_EQ(found.cone_roots, 4);            // the coarse count misses a pair of axes
  EXPECT_EQ(found.multistart_unmatched, 4);  // which the starts reach: kept,
  EXPECT_FALSE(found.consistent);            // and reported
  ASSERT_EQ(found.rotations.size(), 8u);
  for (const StaudeRotation& r : found.rotations) {
    EXPECT_LE(r.balance_residual, 1e-15);  // round-off (≤ 1.8e-16 measured), not a stall's 1e-10
    // Each one of the reference's, to the polish's accuracy (≤ 1.3e-14 measured).
    double nearest = HUGE_VAL;
    for (const StaudeRotation& q : reference.rotations) {
      nearest = std::min(nearest, std::max((r.omega - q.omega).cwiseAbs().maxCoeff(),
                                           (r.gamma - q.gamma).cwiseAbs().maxCoeff()));
    }
    EXPECT_LE(nearest, 1e-12) << "Ω = " << r.omega.transpose() << ", Γ = " << r.gamma.transpose();
  }
}

TEST(StaudeAtEnergy, FreeTopRotatesAboutEveryPrincipalAxis) {
  // μ = 0, I = (1, 2, 3), h = 1: Ω = ω e_i with ½ I_i ω² = 1, Γ = ±e_i, two
  // senses: 3 axes × 2 × 2 = 12; Euler: the middle axis alone is unstable.
  const Body body{{1, 2, 3}, {0, 0, 0}};
  const StaudeSearch found = StaudeRotationsAtEnergy(body, 1.0, {});
  ASSERT_EQ(found.rotations.size(), 12u);
  for (const StaudeRotation& r : found.rotations) {
    int axis;
    r.omega.cwiseAbs().maxCoeff(&axis);
    EXPECT_NEAR(r.omega.norm(), std::sqrt(2.0 / body.inertia[axis]), 1e-14);
    EXPECT_EQ(r.spectrum.stable(), axis != 1) << "axis " << axis;
  }
}

TEST(StaudeAtEnergy, SphericalBodiesAnswerWithRepresentatives) {
  // Spherical free body, h = 1: every direction, one representative, two senses.
  const StaudeSearch free_ball = StaudeRotationsAtEnergy({{1, 1, 1}, {0, 0, 0}}, 1.0, {});
  ASSERT_EQ(free_ball.rotations.size(), 2u);
  for (const StaudeRotation& r : free_ball.rotations) {
    EXPECT_TRUE(r.representative);
    EXPECT_NEAR(r.omega.norm(), std::sqrt(2.0), 1e-14);  // ½ · 1 · ω² = 1
  }
  // Spherical heavy body: Γ = ±μ/|μ| only, ½ω² ∓ |μ| = h. At h = 1, |μ| = 0.5:
  // ω² = 3 (Γ = μ̂) and 1 (Γ = −μ̂), two senses each.
  const Body heavy{{1, 1, 1}, {0, 0.5, 0}};
  const StaudeSearch ball = StaudeRotationsAtEnergy(heavy, 1.0, {});
  ASSERT_EQ(ball.rotations.size(), 4u);
  for (const StaudeRotation& r : ball.rotations) {
    EXPECT_LT(r.gamma.cross(Vec3::UnitY()).norm(), 1e-14);
    EXPECT_NEAR(r.omega.squaredNorm(), r.gamma[1] > 0 ? 3.0 : 1.0, 1e-12);
  }
}

TEST(StaudeCone, LagrangeConeIsTheWholeSphere) {
  // det(e, Ie, μ) = c e1 e2 (I2 − I1) = 0 for I1 = I2, μ = c e3.
  const Body body{{1, 1, 0.5}, {0, 0, 1}};
  for (const Vec3& e : {Vec3(0.3, -0.7, 0.2), Vec3(1, 1, 1), Vec3(-0.1, 0.9, -0.4)}) {
    EXPECT_EQ(StaudeConeDeterminant(body, e.normalized()), 0.0);
  }
  // The tilted rotations are a continuum around e3: one representative each.
  const StaudeSearch found = StaudeRotationsAtEnergy(body, 3.0, {});
  bool tilted = false;
  for (const StaudeRotation& r : found.rotations) {
    if (std::abs(r.gamma[2]) < 1 - 1e-9) {
      tilted = true;
      EXPECT_TRUE(r.representative);
    }
  }
  EXPECT_TRUE(tilted);
}

TEST(StaudeContinuation, SleepingLagrangeTopStabilisesAtMaievskiiThreshold) {
  // H = ½⟨IΩ,Ω⟩ − ⟨μ,Γ⟩ and the torque μ × Γ: Γ is the direction of gravity
  // in the body. With μ = (0,0,c), c > 0, the centre of mass is at +e3 and
  // Γ = −e3 puts it above the support: the sleeping (upright) top, unstable
  // when slow and stable iff I3²ω² > 4 I1 c (Maievskii).
  struct Top {
    Vec3 inertia;
    double c;
  };
  for (const Top& top : {Top{{1, 1, 0.5}, 1.0}, Top{{3, 3, 2}, 0.7}}) {
    const Body body{top.inertia, {0, 0, top.c}};
    const double threshold = 2.0 * std::sqrt(top.inertia[0] * top.c) / top.inertia[2];
    const StaudeFamily family = ContinueStaudeFamily(body, {});
    int found = 0;
    for (const StabilityChange& change : family.changes) {
      if ((change.point.gamma + Vec3::UnitZ()).norm() > 1e-12) continue;  // not sleeping
      ++found;
      EXPECT_NEAR(change.point.omega, threshold, 1e-6);
      EXPECT_TRUE(change.stable_above);  // λ ↑ I3 means ω² = c/(I3 − λ) ↑
    }
    EXPECT_EQ(found, 1);
    // Just below and above, straight from the spectrum.
    for (double factor : {0.999, 1.001}) {
      const double omega = factor * threshold;
      const LeafSpectrum s = LinearStabilityOnLeaf(body, MakeState({0, 0, omega}, {0, 0, -1}));
      EXPECT_EQ(s.stable(), factor > 1) << factor;
      EXPECT_TRUE(s.decided()) << factor;
    }
  }
}

TEST(StaudeContinuation, EveryFamilyPointIsAStaudeRotation) {
  const Body body{{1, 2, 3}, {0.3, -0.5, 0.8}};
  FamilyOptions options;
  options.samples_per_branch = 64;
  const StaudeFamily family = ContinueStaudeFamily(body, options);
  EXPECT_EQ(family.branches.size(), 4u);  // poles at I = 1, 2, 3: four λ-intervals
  for (const FamilyPoint& p : family.points) {
    const Vec3 omega = p.point.omega * p.point.gamma;
    EXPECT_LE(BalanceResidualNorm(body, omega, p.point.gamma),
              1e-12 * (1 + p.point.omega * p.point.omega));
  }
}

TEST(StaudeContinuation, CsvOfAnEmptyFamilyIsItsHeaderLine) {
  // 16 columns (branch … structure), one line, nothing else.
  const std::string csv = StaudeFamilyCsv(StaudeFamily{});
  EXPECT_EQ(csv,
            "branch,type,parameter,omega,omega_1,omega_2,omega_3,gamma_1,gamma_2,gamma_3,"
            "energy,area,stable,max_abs_real_eigenvalue,verdict,structure\n");
}

}  // namespace
}  // namespace atlas

namespace atlas {
namespace {

TEST(StaudeContinuation, KovalevskayaTiltedFamilyChangesStabilityAtItsEnergyMinimum) {
  // Along a family of relative equilibria dH = ω d⟨IΩ,Γ⟩, so where H is
  // extremal the leaf spectrum has a zero eigenvalue and may change type.
  // On that family H(s) = s/2 + 3/(2s), s = ω² = 1/cos θ, extremal at s = √3.
  const StaudeFamily family = ContinueStaudeFamily(kKovalevskaya, {});
  int tilted = 0;
  for (const StabilityChange& change : family.changes) {
    if (family.branches[change.branch].type != StaudeBranchType::kEigenspace) continue;
    ++tilted;                                             // one per sign of θ
    EXPECT_NEAR(change.parameter, std::sqrt(3.0), 1e-9);  // bisection to 1e-12 relative
    EXPECT_TRUE(change.stable_above);
  }
  EXPECT_EQ(tilted, 2);
}

}  // namespace
}  // namespace atlas
