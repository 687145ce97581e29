#include "core/milnor.h"

#include <gtest/gtest.h>

#include "core/invariants.h"

namespace atlas {
namespace {

TEST(Milnor, SphericalMetricHasSectionalCurvatureOneQuarter) {
  // I = 1: λ_i = 1, m_i = ½, r_i = ½, S = 3/2, K = ¼ (the round S³ of radius 2).
  const MilnorCurvature k = ComputeMilnorCurvature({1, 1, 1});
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(k.sectional[i], 0.25);
    EXPECT_DOUBLE_EQ(k.ricci[i], 0.5);
  }
  EXPECT_DOUBLE_EQ(k.scalar, 1.5);
  EXPECT_EQ(k.signature, "(+,+,+)");
}

TEST(Milnor, KovalevskayaBodyByHand) {
  // I = (2, 2, 1): √(I1I2I3) = 2, m = (1/2, 1/2, 3/2)/2 = (¼, ¼, ¾),
  // r = (2·¼·¾, 2·¼·¾, 2·¼·¼) = (3/8, 3/8, 1/8), S = 7/8.
  const MilnorCurvature k = ComputeMilnorCurvature({2, 2, 1});
  EXPECT_DOUBLE_EQ(k.m[0], 0.25);
  EXPECT_DOUBLE_EQ(k.m[2], 0.75);
  EXPECT_DOUBLE_EQ(k.ricci[0], 0.375);
  EXPECT_DOUBLE_EQ(k.ricci[2], 0.125);
  EXPECT_DOUBLE_EQ(k.scalar, 0.875);
  // K(e1, e2) = (r1 + r2 − r3)/2 = 5/16.
  EXPECT_DOUBLE_EQ(k.sectional[2], 0.3125);
}

TEST(Milnor, SignatureBoundaryIsTheTriangleInequality) {
  // Walk x = I2/I1 across the boundary x + y = 1 at y = 0.5: inside (+,+,+),
  // on it (+,0,0), outside (+,-,-), always agreeing with IsPhysical.
  for (double x : {0.3, 0.49, 0.5, 0.51, 1.0, 1.49, 1.5, 1.51, 2.0}) {
    const Vec3 inertia(1, x, 0.5);
    const MilnorCurvature k = ComputeMilnorCurvature(inertia);
    const bool boundary = x == 0.5 || x == 1.5;  // 0.5 + 0.5 = 1 and 1.5 − 0.5 = 1, exact in binary
    if (boundary) {
      EXPECT_EQ(k.signature, "(+,0,0)") << x;
    } else if (IsPhysical(inertia)) {
      EXPECT_EQ(k.signature, "(+,+,+)") << x;
    } else {
      EXPECT_EQ(k.signature, "(+,-,-)") << x;
    }
  }
  EXPECT_TRUE(IsPhysical({1, 0.51, 0.5}));
  EXPECT_FALSE(IsPhysical({1, 0.49, 0.5}));
  EXPECT_FALSE(IsPhysical({1, 1.51, 0.5}));
}

}  // namespace
}  // namespace atlas
