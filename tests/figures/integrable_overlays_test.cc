// The figure's overlays against the core's recognition: on every point of a
// fine grid of the atlas plane, for μ along each body axis, tilted, and zero,
// the atlas figure marks an integrable case at a point only where Regime()
// reports it (or a case that precedes it in Regime's order, which holds
// there too: the spherical top is also a Lagrange top), and marks every case
// Regime() reports.
#include "figures/integrable_overlays.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/integrable_cases.h"
#include "figures/atlas_figure.h"

namespace atlas {
namespace {

// Regime's order: where two cases hold it names the first.
int Rank(const std::string& name) {
  const char* order[] = {"spherical", "euler", "lagrange", "kovalevskaya", "goryachev_chaplygin"};
  for (int k = 0; k < 5; ++k) {
    if (name == order[k]) return k;
  }
  return 99;  // generic
}

// The names the panel marks at (x, y): points within 1e-9, lines within
// 1e-9 of the drawn segment, the plane everywhere.
std::set<std::string> MarkedAt(const PanelLayout& layout, double x, double y) {
  std::set<std::string> names;
  for (const DrawnOverlay& d : layout.overlays) {
    const PlaneOverlay& o = d.overlay;
    switch (o.kind) {
      case PlaneOverlay::Kind::kPoint:
        if (std::abs(o.x - x) <= 1e-9 && std::abs(o.y - y) <= 1e-9) names.insert(o.name);
        break;
      case PlaneOverlay::Kind::kLine: {
        const double scale = std::abs(o.a * x) + std::abs(o.b * y) + std::abs(o.c) + 1;
        const bool on_line = std::abs(o.a * x + o.b * y - o.c) <= 1e-9 * scale;
        const bool in_segment =
            x >= std::min(d.ax, d.bx) - 1e-9 && x <= std::max(d.ax, d.bx) + 1e-9 &&
            y >= std::min(d.ay, d.by) - 1e-9 && y <= std::max(d.ay, d.by) + 1e-9;
        if (on_line && in_segment) names.insert(o.name);
        break;
      }
      case PlaneOverlay::Kind::kPlane:
        names.insert(o.name);
        break;
    }
  }
  return names;
}

struct Family {
  double I1;
  Vec3 mu;
};

class OverlaysAgainstRegime : public ::testing::TestWithParam<Family> {};

TEST_P(OverlaysAgainstRegime, MarkExactlyWhatRegimeReports) {
  const Family family = GetParam();
  // The atlas figure over a 60 × 40 grid of cell centres 0.05 apart on
  // [0.05, 3] × [0.05, 2]: every locus of the plane in that range has its
  // points (ratios ¼, ½, 1, 2) on the grid.
  AtlasPanelData data;
  data.mu = family.mu;
  data.layers.emplace("mle_mean", ScalarField::Filled(60, 40, {0.05, 3.0}, {0.05, 2.0}, 0.1));
  AtlasFigureOptions options;
  options.I1 = family.I1;
  options.layers = {"mle_mean"};
  const AtlasFigure figure = ComposeAtlasFigure({data}, options, std::make_shared<const Font>());
  ASSERT_EQ(figure.panels.size(), 1u);
  const PanelLayout& layout = figure.panels[0].figure.layout;
  int integrable = 0;
  for (int i = 1; i <= 60; ++i) {
    for (int j = 1; j <= 40; ++j) {
      const double x = 0.05 * i, y = 0.05 * j;
      const std::string regime(Regime(Body{family.I1 * Vec3(1, x, y), family.mu}));
      const std::set<std::string> marked = MarkedAt(layout, x, y);
      if (regime != "generic") {
        ++integrable;
        EXPECT_TRUE(marked.contains(regime)) << "(" << x << ", " << y << "): Regime() says "
                                             << regime << " but the panel does not mark it";
      }
      for (const std::string& name : marked) {
        // Marked C: the body is C, or a case before C in Regime's order
        // (which then holds too).
        EXPECT_LE(Rank(regime), Rank(name)) << "(" << x << ", " << y << "): the panel marks "
                                            << name << " but Regime() says " << regime;
      }
    }
  }
  EXPECT_GT(integrable, 0) << "every family here has integrable bodies in the plane";
}

INSTANTIATE_TEST_SUITE_P(BodyAxesTiltedAndZero, OverlaysAgainstRegime,
                         ::testing::Values(Family{1.0, Vec3(1, 0, 0)}, Family{1.0, Vec3(0, 1, 0)},
                                           Family{1.0, Vec3(0, 0, 1)},
                                           Family{1.0, Vec3(0.6, 0, 0.8)},
                                           Family{1.0, Vec3(1, 2, 3)}, Family{1.0, Vec3(0, 0, 0)},
                                           Family{2.5, Vec3(0, 0, -1)}),
                         [](const ::testing::TestParamInfo<Family>& info) {
                           // "I1_1_mu_1_0_0", with "m" for a minus and "p" for a point.
                           // Appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on
                           // a chain of string concatenations here.
                           std::string name = "I1_";
                           name += std::to_string(info.param.I1);
                           name += "_mu";
                           for (int k = 0; k < 3; ++k) {
                             name += '_';
                             name += std::to_string(info.param.mu[k]);
                           }
                           for (char& c : name) {
                             if (c == '-') c = 'm';
                             if (c == '.') c = 'p';
                           }
                           return name;
                         });

TEST(IntegrableOverlays, MuAlongE1AndE3AsTheTextbooksSay) {
  auto points = [](const std::vector<PlaneOverlay>& overlays, const std::string& name) {
    std::set<std::pair<double, double>> out;
    for (const PlaneOverlay& o : overlays) {
      if (o.name == name && o.kind == PlaneOverlay::Kind::kPoint) out.insert({o.x, o.y});
    }
    return out;
  };
  const std::vector<PlaneOverlay> e1 = IntegrableOverlays(1.0, Vec3(1, 0, 0));
  // μ = e1: Kovalevskaya I1 = I2 = 2I3 → (1, ½) and I1 = I3 = 2I2 → (½, 1);
  // Goryachev–Chaplygin likewise with 4: (1, ¼), (¼, 1).
  EXPECT_EQ(points(e1, "kovalevskaya"), (std::set<std::pair<double, double>>{{1, 0.5}, {0.5, 1}}));
  EXPECT_EQ(points(e1, "goryachev_chaplygin"),
            (std::set<std::pair<double, double>>{{1, 0.25}, {0.25, 1}}));
  const std::vector<PlaneOverlay> e3 = IntegrableOverlays(1.0, Vec3(0, 0, 1));
  // μ = e3: the plane of the equal moments must contain e3: I1 = I3 = 2I2
  // → (½, 1); I2 = I3 = 2I1 → (2, 2); G–C: (¼, 1) and (4, 4), which lies
  // beyond the default grid and so is listed but not drawn there.
  EXPECT_EQ(points(e3, "kovalevskaya"), (std::set<std::pair<double, double>>{{0.5, 1}, {2, 2}}));
  EXPECT_EQ(points(e3, "goryachev_chaplygin"),
            (std::set<std::pair<double, double>>{{0.25, 1}, {4, 4}}));
  EXPECT_EQ(IntegrableCaseLabel("goryachev_chaplygin"), "Goryachev\u2013Chaplygin (area 0)");
}

}  // namespace
}  // namespace atlas
