#include "core/splitting_kernel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <span>
#include <utility>

#include "core/lie_poisson.h"
#include "core/model.h"
#include "tests/core/uniform.h"

namespace atlas {
namespace {

namespace sp = splitting;

// The attitude hooks see every substep's angle: θ of each axis rotation, φ
// of the free rotation. This one keeps the largest.
struct LargestAngle {
  static constexpr bool kTracked = true;
  double largest = 0;
  void TurnAboutAxis(int, double theta) { largest = std::max(largest, std::fabs(theta)); }
  void TurnAbout(const double*, double phi, double) { largest = std::max(largest, phi); }
};

using testing::Uniform;

struct StepResult {
  double x[12];  // M, Γ, δM, δΓ
};

// One step from (M, Γ) with a fixed tangent: by Step (the bound's choice)
// if `bounded`, else by the stages choosing substep by substep.
template <typename Attitude>
StepResult Take(const sp::SplitPlan& plan, double h, const double* m0, const double* g0,
                Attitude& attitude, bool bounded) {
  double m[3] = {m0[0], m0[1], m0[2]}, g[3] = {g0[0], g0[1], g0[2]};
  std::array<sp::Tangent<double>, 1> tangents;
  for (int i = 0; i < 3; ++i) {
    tangents[0].dm[i] = 0.3 + i;
    tangents[0].dg[i] = 0.7 - i;
  }
  sp::WithAxes(plan, [&](auto axes) {
    if (bounded) {
      sp::Step<decltype(axes)>(plan, h, m, g, tangents, attitude);
    } else {
      sp::Stages<decltype(axes), sp::Angles::kAny>(plan, h, m, g, tangents, attitude);
    }
  });
  StepResult r;
  for (int i = 0; i < 3; ++i) {
    r.x[i] = m[i];
    r.x[3 + i] = g[i];
    r.x[6 + i] = tangents[0].dm[i];
    r.x[9 + i] = tangents[0].dg[i];
  }
  return r;
}

TEST(SmallAngles, AdmitsOnlyStepsWhoseEveryAngleIsBelowAQuarterAndChangesNoBit) {
  // Random bodies (moments in [0.05, 3]: coefficients up to 19), orders
  // 2, 4, 6, steps h in [0.001, 0.1] and |M| log-uniform over four decades,
  // so that the steps' largest angle spans 1e-4 to well past 1/4. Wherever
  // the bound admits a step, every angle of it must be below 1/4 (else the
  // series would stand where the sine and cosine belong), and the step taken
  // with the bound's choice must be bitwise the one taken with the choice
  // made substep by substep.
  std::mt19937_64 rng(2026);
  int admitted = 0, admitted_near = 0, refused_small = 0, large = 0;
  for (int k = 0; k < 20000; ++k) {
    Body body;
    for (int i = 0; i < 3; ++i) {
      body.inertia[i] = Uniform(rng, 0.05, 3.0);
      body.mu[i] = Uniform(rng, -1.0, 1.0);
    }
    const int order = 2 + 2 * static_cast<int>(rng() % 3);
    const sp::SplitPlan plan = SplitPlanFor(body, order);
    const double h = std::exp(Uniform(rng, std::log(1e-3), std::log(0.1)));
    const double size = std::exp(Uniform(rng, std::log(1e-2), std::log(1e2)));
    double m[3], g[3];
    for (int i = 0; i < 3; ++i) {
      m[i] = size * Uniform(rng, -1.0, 1.0);
      g[i] = Uniform(rng, -1.0, 1.0);
    }
    const double norm = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    for (double& gi : g) gi /= norm;

    LargestAngle per_substep;
    sp::NoAttitude none;
    const StepResult want = Take(plan, h, m, g, per_substep, false);
    const StepResult got = Take(plan, h, m, g, none, true);
    for (int i = 0; i < 12; ++i) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(got.x[i]), std::bit_cast<std::uint64_t>(want.x[i]))
          << "sample " << k << ", component " << i;
    }
    const bool small = sp::SmallAngles(plan, h, m, g);
    const double largest = per_substep.largest;
    if (small) {
      ASSERT_LT(largest, 0.25) << "sample " << k;
      ++admitted;
      if (largest > 0.05) ++admitted_near;
    } else if (largest < 0.25) {
      ++refused_small;
    }
    if (largest >= 0.25) ++large;
  }
  // The test has power: many steps admitted, some within a factor 5 of the
  // threshold, and many whose angles pass 1/4 (where a wrong bound shows).
  EXPECT_GT(admitted, 5000);
  EXPECT_GT(admitted_near, 100);
  EXPECT_GT(large, 2000);
  // The bound is loose by design (√2 from the sum of squares, the largest
  // rate of any substep for each, the kicks' whole reach), but not so loose
  // that it refuses most steps whose angles are small: else it would buy
  // nothing.
  EXPECT_LT(refused_small, admitted);
}

TEST(SmallAngles, ThresholdOfTheGenericBodyByHand) {
  // I = (1, 1.7, 0.6), μ = (0.3, −0.2, 0.9), order 4, h = 0.01. Axes: j = 3
  // (0.6), k = 2 (1.7), a = 1; c_j = 1/0.6 − 1 = 2/3, c_k = 1/1.7 − 1.
  // Yoshida's weights w = (1.3512, −1.7024, 1.3512): angle_rate =
  // 1.70241 · max(1/3, 0.41176, 1) = 1.70241, kick_reach = 4.40483 · |μ|
  // = 4.40483 · 0.96954 = 4.27066. With |Γ| = 1 the bound squared is
  // 2 (0.0170241)² (|M|² + 0.0427066²) < 0.24² ⇔ |M| < 9.9684.
  const Body body{{1.0, 1.7, 0.6}, {0.3, -0.2, 0.9}};
  const sp::SplitPlan plan = SplitPlanFor(body, 4);
  const std::span<const double> w = LiePoissonWeights(4);  // (w₁, w₂, w₁), w₂ < 0
  // |w₂| · 1/I_a with I_a = 1: the weight itself, exactly.
  EXPECT_EQ(plan.angle_rate, -w[1]);
  // Within 4 ulps: the sum of |w_s| in another order, and |μ| as
  // √(0.09 + 0.04 + 0.81) rather than √0.94, round differently.
  EXPECT_DOUBLE_EQ(plan.kick_reach, (2 * w[0] - w[1]) * std::sqrt(0.94));
  const double g[3] = {0.0, 0.6, 0.8};
  for (auto [size, admitted] : {std::pair{9.96, true}, std::pair{9.98, false}}) {
    const double m[3] = {0.0, 0.0, size};
    EXPECT_EQ(sp::SmallAngles(plan, 0.01, m, g), admitted) << size;
  }
  // A plan made by hand, without the bound's figures, admits nothing.
  const sp::SplitPlan bare;
  const double m[3] = {0, 0, 0};
  EXPECT_FALSE(sp::SmallAngles(bare, 0.01, m, g));
}

}  // namespace
}  // namespace atlas
