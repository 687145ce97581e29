#include "figures/control_chart.h"

#include <gtest/gtest.h>

#include "draw/render_error.h"
#include "figures/panel.h"
#include "tests/figures/drawing_texts.h"

namespace atlas {
namespace {

// A run of the family's start state with a made-up torque: the chart draws
// what it is given.
ControlChartCase Case(double delta) {
  ControlChartCase c;
  c.manoeuvre.delta_deg = delta;
  for (const char* name : {"gcct", "optimal", "baseline"}) {
    ControlChartMethod m{name, {}};
    for (int n = 0; n <= 40; ++n) {
      m.run.t.push_back(0.5 * n);
      m.run.x.push_back(FamilyState(c.manoeuvre.body, c.manoeuvre.theta0()));
      m.run.u.push_back(Vec3(0.01 * n, 0, 0));
    }
    c.methods.push_back(m);
  }
  return c;
}

TEST(ControlChart, EveryPlotHasItsAxisLabelsAndTheMethodsALegend) {
  const auto font = std::make_shared<const Font>();
  const Drawing d = DrawControlChart(font, {Case(10), Case(30)});
  int time_labels = 0, torque = 0, energy = 0, residual = 0;
  for (const testing::DrawnText& t : testing::TextsOf(d)) {
    time_labels += t.text == "time t";
    torque += t.text == "|u(t)| (units of |\u03bc|)";
    energy += t.text == "(t) \u2212 T";  // T_kin(t) − T_kin(0): a true minus sign
    residual += t.text.rfind("residual (t\u2080\u207b\u00b2)", 0) == 0;
    // 7 pt at least, but for subscripts at 0.7 of a 7 pt line.
    const bool subscript = t.text == "kin" || t.text == "geo" || t.text == "ext";
    EXPECT_GE(t.size, subscript ? 0.7 * 7.0 : 7.0) << t.text;
    EXPECT_EQ(t.text.find('-'), std::string::npos) << "a hyphen for a minus: " << t.text;
  }
  EXPECT_EQ(time_labels, 6);  // 3 rows × 2 columns
  EXPECT_EQ(torque, 2);
  EXPECT_EQ(energy, 2);
  EXPECT_EQ(residual, 2);
  for (const char* method : {"gcct", "optimal", "baseline"})
    EXPECT_TRUE(testing::HasText(d, method));
  EXPECT_DOUBLE_EQ(d.width(), 504);  // 7 in
}

TEST(ControlChart, KineticEnergyAndHorizonHaveTheirOwnSymbolsAndSubscriptsAreSet) {
  // The horizon is T (the title's "T = 20"), the kinetic energy T_kin and
  // the spray K_geo, each subscript a smaller run on a lower baseline: no
  // run holds a literal "_" or the markup's braces.
  const auto font = std::make_shared<const Font>();
  const Drawing d = DrawControlChart(font, {Case(10)});
  const TextCommand* previous = nullptr;
  int kin = 0, geo = 0;
  for (const DrawCommand& command : d.commands()) {
    const auto* t = std::get_if<TextCommand>(&command);
    if (t == nullptr) continue;
    EXPECT_EQ(t->run.text.find_first_of("_{}"), std::string::npos) << t->run.text;
    if (t->run.text == "kin" || t->run.text == "geo") {
      ASSERT_NE(previous, nullptr);
      kin += t->run.text == "kin";
      geo += t->run.text == "geo";
      // 0.7 of the size, 0.18 of it lower (Drawing::kSubscriptScale, kSubscriptDrop): along
      // y for a title, along x for the vertical axis label (down the glyphs is right).
      EXPECT_DOUBLE_EQ(t->run.size, 0.7 * previous->run.size);
      const float drop = static_cast<float>(0.18 * previous->run.size);
      if (t->vertical) {
        EXPECT_FLOAT_EQ(t->origin.x, previous->origin.x + drop);
        EXPECT_LT(t->origin.y, previous->origin.y);  // after it, upwards
      } else {
        EXPECT_FLOAT_EQ(t->origin.y, previous->origin.y + drop);
        EXPECT_GT(t->origin.x, previous->origin.x);
      }
    }
    previous = t;
  }
  EXPECT_EQ(kin, 3);  // the title's T_kin and the axis label's two
  EXPECT_EQ(geo, 1);  // the residual's title
}

TEST(Drawing, AnUnclosedSubscriptIsAClearError) {
  const auto font = std::make_shared<const Font>();
  Drawing d(100, 20);
  EXPECT_THROW(d.DrawSubscriptedText(font, "K_{geo", {0, 10}, {}), RenderError);
  // Without markup it is DrawText: one run, the same box.
  const Rect plain = Drawing::TextBox(*font, "K (t)", {0, 10}, {});
  const Rect box = d.DrawSubscriptedText(font, "K (t)", {0, 10}, {});
  EXPECT_EQ(box.width, plain.width);
  EXPECT_EQ(box.height, plain.height);
  EXPECT_EQ(d.commands().size(), 1u);
}

TEST(AxisTicks, TinyValuesAreScaledByAPowerOfTen) {
  // Residuals of 1e-15: labels 0, 2, 4, … over "×10⁻¹⁵", not 0.000000000000002.
  const AxisTicks ticks = MakeAxisTicks(0, 1e-14, 5);
  EXPECT_EQ(ticks.factor, "\u00d710\u207b\u00b9\u2074");  // the largest tick, 1e-14, is 1 × 10⁻¹⁴
  EXPECT_EQ(ticks.labels.front(), "0.0");
  EXPECT_EQ(ticks.labels.back(), "1.0");
  EXPECT_EQ(MakeAxisTicks(0, 1.5, 3).factor, "");  // ordinary values stay as they are
}

TEST(ControlChart, NoCaseOrMismatchedMethodsAreClearErrors) {
  const auto font = std::make_shared<const Font>();
  EXPECT_THROW(DrawControlChart(font, {}), RenderError);
  ControlChartCase short_case = Case(10);
  short_case.methods.pop_back();
  EXPECT_THROW(DrawControlChart(font, {Case(10), short_case}), RenderError);
}

}  // namespace
}  // namespace atlas
