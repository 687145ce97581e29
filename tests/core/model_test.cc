#include "core/model.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

namespace atlas {
namespace {

using Jet6 = ceres::Jet<double, 6>;

const Body kGeneric{{1.3, 2.1, 0.7}, {0.4, -1.1, 0.8}};
const State kState = MakeState({0.3, -0.7, 1.2}, {0.48, 0.6, 0.64});

TEST(EulerPoissonJacobian, EqualsAutomaticDifferentiationOfTheSameRhs) {
  Jet6 x[6], f[6];
  for (int i = 0; i < 6; ++i) x[i] = Jet6(kState[i], i);
  EulerPoissonRhs(kGeneric, x, f);
  const Jacobian analytic = EulerPoissonJacobian(kGeneric, kState);
  // Every entry is a product of the same two doubles in both, so the
  // derivatives agree to the last bit.
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) EXPECT_EQ(analytic(r, c), f[r].v[c]) << r << "," << c;
  }
}

TEST(EulerPoissonRhs, IsTheCurvatureSum) {
  State dxdt;
  EulerPoissonRhs(kGeneric, kState.data(), dxdt.data());
  // I Ω' = IΩ × Ω + μ × Γ, written independently with Eigen.
  const Vec3 omega = kState.head<3>(), gamma = kState.tail<3>();
  const Vec3 torque = kGeneric.inertia.cwiseProduct(omega).cross(omega) + kGeneric.mu.cross(gamma);
  const Vec3 expected = torque.cwiseQuotient(kGeneric.inertia);
  // Rounding differs between the two orders of operations: a few ulp of |Ω'|.
  EXPECT_LT((dxdt.head<3>() - expected).norm(), 1e-15 * 8);
  EXPECT_EQ(dxdt.tail<3>(), gamma.cross(omega));
}

TEST(EulerPoissonRhs, ZeroControlIsTheUncontrolledSystemExactly) {
  State free_rhs, controlled_rhs;
  const double u[3] = {0, 0, 0};
  EulerPoissonRhs(kGeneric, kState.data(), free_rhs.data());
  EulerPoissonRhs(kGeneric, kState.data(), controlled_rhs.data(), u);
  EXPECT_EQ(free_rhs, controlled_rhs);  // x + 0 = x in IEEE arithmetic
}

TEST(Body, RejectsNonPositiveOrNonFiniteMoments) {
  std::string error;
  EXPECT_TRUE(kGeneric.IsValid(&error));
  EXPECT_FALSE((Body{{1, 0, 1}, {}}).IsValid(&error));
  EXPECT_NE(error.find("I2"), std::string::npos);
  EXPECT_FALSE((Body{{1, 1, -2}, {}}).IsValid(&error));
  EXPECT_FALSE((Body{{1, std::nan(""), 1}, {}}).IsValid(&error));
  EXPECT_FALSE((Body{{1, 1, INFINITY}, {}}).IsValid(&error));
  EXPECT_FALSE((Body{{1, 1, 1}, {0, NAN, 0}}).IsValid(&error));
}

}  // namespace
}  // namespace atlas
