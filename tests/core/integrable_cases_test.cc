#include "core/integrable_cases.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tests/core/axis_permutations.h"

namespace atlas {
namespace {

// The first case (in the order of precedence) among the loci through (x, y),
// or generic: what Regime must say there.
IntegrableCase CaseFromLoci(const std::vector<IntegrableLocus>& loci, double x, double y) {
  IntegrableCase first = IntegrableCase::kGeneric;
  for (const IntegrableLocus& locus : loci) {
    if (locus.Contains(x, y) && locus.which < first) first = locus.which;
  }
  return first;
}

// The grid k/16, k = 1..80: x, y ∈ [1/16, 5] in exact binary steps, so every
// locus of the plane (x, y ∈ {¼, ½, 1, 2, 4}, x = 1, y = 1, y = x) passes
// exactly through cells, and every other cell is ≥ 1/16 away from it.
std::vector<double> FineAxis() {
  std::vector<double> axis;
  for (int k = 1; k <= 80; ++k) axis.push_back(k / 16.0);
  return axis;
}

struct Family {
  std::string what;
  double I1;
  Vec3 mu;
  int integrable_cells;  // counted by hand on the 80×80 grid of FineAxis
};

std::vector<Family> Families() {
  // μ on an axis: its Lagrange line (80 cells, the spherical (1, 1) among
  // them) and two Kovalevskaya and two G–C points off the line: 84.
  return {{"mu = e1", 1.0, {1, 0, 0}, 84},  // y = x; (1, ½), (½, 1); (1, ¼), (¼, 1)
          {"mu = e2", 1.0, {0, 1, 0}, 84},  // y = 1; (1, ½), (2, 2); (1, ¼), (4, 4)
          {"mu = e3", 1.0, {0, 0, 1}, 84},  // x = 1; (½, 1), (2, 2); (¼, 1), (4, 4)
          // In the e1–e3 plane: Kovalevskaya and G–C on the axis e2 normal
          // to it, at (½, 1) and (¼, 1), and the spherical point; no Lagrange
          // line (μ is on no axis): 3.
          {"mu tilted in e1-e3", 1.0, {0.6, 0, 0.8}, 3},
          {"mu = 0", 1.0, {0, 0, 0}, 80 * 80},  // euler everywhere, spherical at (1, 1)
          // I1 ≠ 1 and |μ| ≠ 1: only ratios matter.
          {"I1 = 2.5, mu = -3 e2", 2.5, {0, -3, 0}, 84}};
}

TEST(IntegrableLoci, AgreeWithRegimeOnEveryCellOfAFineGrid) {
  const std::vector<double> axis = FineAxis();
  for (const Family& family : Families()) {
    const std::vector<IntegrableLocus> loci = IntegrableLoci(family.I1, family.mu);
    int integrable_cells = 0;
    for (double x : axis) {
      for (double y : axis) {
        const Body body{family.I1 * Vec3(1, x, y), family.mu};
        const IntegrableCase expected = CaseFromLoci(loci, x, y);
        ASSERT_EQ(Regime(body), IntegrableCaseName(expected))
            << family.what << " at (" << x << ", " << y << ")";
        if (expected != IntegrableCase::kGeneric) ++integrable_cells;
      }
    }
    EXPECT_EQ(integrable_cells, family.integrable_cells) << family.what;
  }
}

TEST(IntegrableLoci, ListTheCasesOfEachAxisAssignment) {
  // μ = e1: Lagrange y = x (I2 = I3); Kovalevskaya (1, ½), (½, 1);
  // G–C (1, ¼), (¼, 1); spherical (1, 1). Six loci in all.
  const std::vector<IntegrableLocus> e1 = IntegrableLoci(1.0, {1, 0, 0});
  ASSERT_EQ(e1.size(), 6u);
  int lagrange = 0, kovalevskaya = 0, gc = 0;
  for (const IntegrableLocus& l : e1) {
    if (l.name == "lagrange") {
      ++lagrange;
      EXPECT_EQ(l.kind, IntegrableLocus::Kind::kLine);
      EXPECT_EQ(l.label, "Lagrange (I\u2082 = I\u2083)");
      EXPECT_TRUE(l.Contains(0.3, 0.3));
      EXPECT_FALSE(l.Contains(0.3, 0.31));
    } else if (l.name == "kovalevskaya") {
      ++kovalevskaya;
      EXPECT_EQ(l.kind, IntegrableLocus::Kind::kPoint);
      EXPECT_TRUE((l.x == 1.0 && l.y == 0.5) || (l.x == 0.5 && l.y == 1.0));
      if (l.x == 0.5) {
        EXPECT_EQ(l.label, "Kovalevskaya (I\u2081 = I\u2083 = 2I\u2082)");
      }
    } else if (l.name == "goryachev_chaplygin") {
      ++gc;
      EXPECT_TRUE(l.needs_zero_area);
      EXPECT_TRUE((l.x == 1.0 && l.y == 0.25) || (l.x == 0.25 && l.y == 1.0));
    }
  }
  EXPECT_EQ(lagrange, 1);
  EXPECT_EQ(kovalevskaya, 2);
  EXPECT_EQ(gc, 2);
  // μ = e3: Lagrange x = 1; Kovalevskaya (½, 1) and (2, 2); G–C (¼, 1) and (4, 4).
  bool found_22 = false, found_44 = false;
  for (const IntegrableLocus& l : IntegrableLoci(1.0, {0, 0, 1})) {
    if (l.name == "lagrange") {
      EXPECT_TRUE(l.Contains(1.0, 0.123) && !l.Contains(1.01, 0.5));
    }
    if (l.name == "kovalevskaya" && l.x == 2.0 && l.y == 2.0) found_22 = true;
    if (l.name == "goryachev_chaplygin" && l.x == 4.0 && l.y == 4.0) found_44 = true;
  }
  EXPECT_TRUE(found_22);
  EXPECT_TRUE(found_44);
  // μ = 0: the spherical point and the whole plane (euler).
  const std::vector<IntegrableLocus> free = IntegrableLoci(1.0, {0, 0, 0});
  ASSERT_EQ(free.size(), 2u);
  EXPECT_EQ(free[1].name, "euler");
  EXPECT_EQ(free[1].kind, IntegrableLocus::Kind::kPlane);
}

TEST(IntegrableLoci, UseTheRecognitionTolerance) {
  // 1e-11 relative is inside the default 1e-9, 1e-6 outside, for points and lines.
  for (const IntegrableLocus& l : IntegrableLoci(1.0, {1, 0, 0})) {
    if (l.kind == IntegrableLocus::Kind::kPoint) {
      EXPECT_TRUE(l.Contains(l.x * (1 + 1e-11), l.y)) << l.label;
      EXPECT_FALSE(l.Contains(l.x * (1 + 1e-6), l.y)) << l.label;
      EXPECT_EQ(Regime({Vec3(1, l.x * (1 + 1e-6), l.y), Vec3(1, 0, 0)}), "generic");
    } else {
      EXPECT_TRUE(l.Contains(0.7, 0.7 * (1 + 1e-11)));
      EXPECT_FALSE(l.Contains(0.7, 0.7 * (1 + 1e-6)));
    }
  }
}

TEST(RecogniseCase, InvariantUnderPermutationsAndRotationsAboutTheSymmetryAxis) {
  struct Standard {
    std::string regime;
    Body body;  // symmetry axis e3, μ on e1 (or on e3 for Lagrange)
  };
  const std::vector<Standard> cases = {
      {"lagrange", {{2.5, 2.5, 1.1}, {0, 0, 0.7}}},
      {"kovalevskaya", {{3, 3, 1.5}, {0.9, 0, 0}}},
      {"goryachev_chaplygin", {{2, 2, 0.5}, {1.3, 0, 0}}},
  };
  for (const Standard& c : cases) {
    for (const Eigen::Matrix3d& p : testing::ProperAxisPermutations()) {
      for (double angle : {0.0, 0.3, 1.9, -2.7}) {
        // Q = P·R_z(θ): turn about the symmetry axis, then relabel the axes.
        const Eigen::Matrix3d q = p * Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix();
        Body turned;
        turned.inertia = (p * c.body.inertia).cwiseAbs();  // moments relabelled
        turned.mu = q * c.body.mu;
        EXPECT_EQ(Regime(turned), c.regime)
            << turned.inertia.transpose() << " mu " << turned.mu.transpose();
        const IntegrableCase which = RecogniseCase(turned);
        const std::optional<CaseFrame> frame = FindCaseFrame(which, turned);
        ASSERT_TRUE(frame.has_value());
        // The case frame is a rotation taking μ back to its standard place:
        // on +e1 for Kovalevskaya and G–C, on ±e3 for Lagrange (the odd
        // permutations, taken with −1 to stay proper, flip μ there). Round-off:
        // a few ulps of |μ| ≤ 1.3.
        EXPECT_NEAR(frame->rotation.determinant(), 1.0, 1e-15);
        const Vec3 back = frame->rotation * turned.mu;
        if (c.regime == "lagrange") {
          EXPECT_LT(back.head<2>().norm(), 1e-15);
          EXPECT_NEAR(std::abs(back[2]), c.body.mu[2], 1e-15);
        } else {
          EXPECT_LT((back - c.body.mu).norm(), 1e-15);
        }
      }
    }
  }
  // μ off the plane of the equal moments is no Kovalevskaya top, whatever the axes.
  EXPECT_EQ(Regime({{1.5, 3, 3}, {0.1, 0.9, 0}}), "generic");
  // μ off the symmetry axis is no Lagrange top.
  EXPECT_EQ(Regime({{2, 1, 2}, {0, 1, 0.01}}), "generic");
  EXPECT_EQ(Regime({{2, 1, 2}, {0, 1, 0}}), "lagrange");
}

}  // namespace
}  // namespace atlas
