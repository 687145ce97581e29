#include "figures/panel.h"

#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>

#include "draw/render_error.h"

namespace atlas {
namespace {

// Cell interiors are flat colour: after multisample resolve and 8-bit
// conversion a pixel may differ from the exact rounding by one step.
constexpr int kByteTolerance = 1;

bool Near(Rgba8 p, Rgba8 q, int tolerance = kByteTolerance) {
  return std::abs(p.r - q.r) <= tolerance && std::abs(p.g - q.g) <= tolerance &&
         std::abs(p.b - q.b) <= tolerance;
}

std::string Show(Rgba8 p) {
  return "(" + std::to_string(p.r) + "," + std::to_string(p.g) + "," + std::to_string(p.b) + ")";
}

// The non-physical wash over a stored byte: d(1 − α) + 255α.
Rgba8 Washed(Rgba8 d) {
  auto blend = [](int v) {
    return static_cast<std::uint8_t>(
        std::lround(v * (1 - kNonPhysicalWashAlpha) + 255 * kNonPhysicalWashAlpha));
  };
  return {blend(d.r), blend(d.g), blend(d.b), 255};
}

Rgba8 PixelAt(const Image& image, Point p) {
  return image.At(static_cast<int>(std::floor(p.x)), static_cast<int>(std::floor(p.y)));
}

class PanelTest : public ::testing::Test {
 protected:
  std::unique_ptr<OffscreenContext> gl_ = CreateOffscreenContext();
  Font font_;
};

TEST_F(PanelTest, CellColourIsTheColourMapAtItsValue) {
  // 4 × 3 cells, all physical (x + y ≥ 1.4, |x − y| ≤ 0.6), values 0…11.
  ScalarField field = ScalarField::Filled(4, 3, {0.8, 1.2}, {0.6, 1.0}, 0);
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 4; ++i) field.Set(i, j, i + 4 * j);
  }
  field.MarkFailed(2, 1);
  PanelOptions options;
  options.paper_overlays = false;  // keep the cells bare
  const RenderedPanel panel =
      RenderPanel(*gl_, font_, field, {.title = "test", .colourbar_label = "v"}, options);
  EXPECT_EQ(panel.layout.value_min, 0);   // the data's range
  EXPECT_EQ(panel.layout.value_max, 11);
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 4; ++i) {
      const Point centre = panel.layout.DataToPixel(0.8 + i * field.dx(), 0.6 + j * field.dy());
      const Rgba8 expected = (i == 2 && j == 1) ? ToRgba8(Viridis().failed_colour())
                                                : ToRgba8(Viridis().Map((i + 4 * j) / 11.0));
      const Rgba8 got = PixelAt(panel.image, centre);
      EXPECT_TRUE(Near(got, expected)) << "cell " << i << "," << j << ": " << Show(got) << " vs "
                                       << Show(expected);
    }
  }
}

TEST_F(PanelTest, DivergingScaleIsSymmetricAboutZero) {
  ScalarField field = ScalarField::Filled(2, 2, {0.9, 1.1}, {0.9, 1.1}, 0);
  field.Set(0, 0, -1);
  field.Set(1, 1, 3);
  PanelOptions options;
  options.paper_overlays = false;
  const RenderedPanel panel = RenderPanel(
      *gl_, font_, field, {.title = "S", .colourbar_label = "S", .scale = ColourScale::kDiverging},
      options);
  EXPECT_EQ(panel.layout.value_min, -3);  // ±max|v|
  EXPECT_EQ(panel.layout.value_max, 3);
  // Zero sits at the neutral centre of the cool-warm map.
  const Rgba8 zero = PixelAt(panel.image, panel.layout.DataToPixel(1.1, 0.9));
  EXPECT_TRUE(Near(zero, ToRgba8(CoolWarm().Map(0.5)))) << Show(zero);
}

TEST_F(PanelTest, ShadedRegionIsWhereTheTriangleInequalityFails) {
  // A constant field so that every plot pixel is the one colour c, washed
  // where the body is not physical. Hatching is switched off so that the
  // wash can be checked exactly.
  ScalarField field = ScalarField::Filled(30, 20, {0.05, 3.0}, {0.05, 2.0}, 1.0);
  PanelOptions options;
  options.paper_overlays = false;
  options.hatch_spacing_px = 0;
  const RenderedPanel panel = RenderPanel(*gl_, font_, field, {.title = "c", .colourbar_label = "c"}, options);
  const PanelLayout& l = panel.layout;
  const Rgba8 c = ToRgba8(Viridis().Map(0.5));  // a constant field sits mid-scale
  const double sx = l.plot.width / (l.axis_x_max - l.axis_x_min);   // px per unit of x
  const double sy = l.plot.height / (l.axis_y_max - l.axis_y_min);  // px per unit of y
  // Pixel distance from the line a·x + b·y = d.
  auto distance = [&](double x, double y, double a, double b, double d) {
    return std::abs(a * x + b * y - d) / std::hypot(a / sx, b / sy);
  };
  int physical = 0, nonphysical = 0;
  for (int py = static_cast<int>(l.plot.y) + 3; py < l.plot.bottom() - 3; py += 3) {
    for (int px = static_cast<int>(l.plot.x) + 3; px < l.plot.right() - 3; px += 3) {
      const double x = l.axis_x_min + (px + 0.5 - l.plot.x) / sx;
      const double y = l.axis_y_min + (l.plot.bottom() - (py + 0.5)) / sy;
      // The boundary lines are 1.3 px wide and anti-aliased: skip 2.5 px.
      if (distance(x, y, 1, 1, 1) < 2.5 || distance(x, y, 1, -1, 1) < 2.5 ||
          distance(x, y, 1, -1, -1) < 2.5) {
        continue;
      }
      const bool is_physical = x + y >= 1 && std::abs(x - y) <= 1;
      const Rgba8 expected = is_physical ? c : Washed(c);
      const Rgba8 got = panel.image.At(px, py);
      ASSERT_TRUE(Near(got, expected)) << "at (" << x << ", " << y << "): " << Show(got)
                                       << " expected " << Show(expected);
      (is_physical ? physical : nonphysical)++;
    }
  }
  // Both regions were sampled many times (the non-physical part is about a
  // third of this plot).
  EXPECT_GT(physical, 3000);
  EXPECT_GT(nonphysical, 1500);
}

TEST_F(PanelTest, OverlayLabelsSitWhereTheyWerePlacedAndNeverOverlap) {
  ScalarField field = ScalarField::Filled(40, 30, {0.05, 3.0}, {0.05, 2.0}, 1.0);
  // A light background (the top of viridis) so that ink is easy to tell.
  const RenderedPanel panel = RenderPanel(
      *gl_, font_, field, {.title = "t", .colourbar_label = "v", .value_min = 0, .value_max = 1});
  const PanelLayout& l = panel.layout;
  const std::vector<std::string> expected = {
      "spherical (1,1,1)",   "Kovalevskaya (2,2,1)", "Goryachev\u2013Chaplygin (4,4,1)",
      "I\u2083 = I\u2081/2", "I\u2083 = I\u2081/4",  "Lagrange (I\u2082 = I\u2081)"};
  ASSERT_EQ(l.overlay_labels.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const PlacedText& label = l.overlay_labels[k];
    EXPECT_EQ(label.text, expected[k]);
    EXPECT_TRUE(l.plot.Encloses(label.box)) << label.text;
    // Ink (all channels below 110) inside the box where the text was put…
    int ink = 0;
    for (int y = static_cast<int>(label.box.y); y < label.box.bottom(); ++y) {
      for (int x = static_cast<int>(label.box.x); x < label.box.right(); ++x) {
        const Rgba8 p = panel.image.At(x, y);
        ink += p.r < 110 && p.g < 110 && p.b < 110;
      }
    }
    EXPECT_GT(ink, 30) << label.text;
    // …and none in a strip just right of it (the label's white backing is
    // 2 px wide; the strip spans 3…7 px beyond the box).
    for (int y = static_cast<int>(label.box.y) + 2; y < label.box.bottom() - 2; ++y) {
      for (int x = static_cast<int>(label.box.right()) + 3;
           x < std::min(label.box.right() + 8, l.plot.right() - 1); ++x) {
        const Rgba8 p = panel.image.At(x, y);
        EXPECT_FALSE(p.r < 110 && p.g < 110 && p.b < 110)
            << "ink right of '" << label.text << "' at " << x << "," << y;
      }
    }
    for (std::size_t m = 0; m < k; ++m) {
      EXPECT_FALSE(label.box.Intersects(l.overlay_labels[m].box))
          << label.text << " overlaps " << l.overlay_labels[m].text;
    }
  }
  // The Kovalevskaya label sits above and to the right of its point (1, ½).
  const Point kovalevskaya = l.DataToPixel(1.0, 0.5);
  EXPECT_GT(l.overlay_labels[1].box.x, kovalevskaya.x);
  EXPECT_LT(l.overlay_labels[1].box.bottom(), kovalevskaya.y);
  // The point itself is marked: a dark disc at its centre.
  const Rgba8 marker = PixelAt(panel.image, kovalevskaya);
  EXPECT_LT(marker.r, 60);
}

TEST_F(PanelTest, NoTextOverlapsOrLeavesThePanel) {
  ScalarField field = ScalarField::Filled(16, 12, {0.05, 3.0}, {0.05, 2.0}, 0);
  for (std::size_t k = 0; k < field.values.size(); ++k) field.values[k] = std::sin(0.1 * k);
  field.MarkFailed(3, 3);
  for (ColourScale scale : {ColourScale::kSequential, ColourScale::kDiverging}) {
    const RenderedPanel panel = RenderPanel(
        *gl_, font_, field,
        {.title = "Maximal Lyapunov exponent, \u03bc = (1, 0, 0)",
         .colourbar_label = "mean MLE \u27e8\u03bb\u27e9 (1/t)", .scale = scale});
    const Rect whole{0, 0, static_cast<float>(panel.image.width()),
                     static_cast<float>(panel.image.height())};
    const auto& texts = panel.layout.texts;
    ASSERT_GT(texts.size(), 20u);  // title, ticks, axis labels, colour bar, legend, overlays
    for (std::size_t k = 0; k < texts.size(); ++k) {
      EXPECT_TRUE(whole.Encloses(texts[k].box)) << "clipped: " << texts[k].text;
      for (std::size_t m = 0; m < k; ++m) {
        EXPECT_FALSE(texts[k].box.Intersects(texts[m].box))
            << "'" << texts[k].text << "' overlaps '" << texts[m].text << "'";
      }
    }
  }
}

TEST_F(PanelTest, ColourbarRampIsTheColourMap) {
  ScalarField field = ScalarField::Filled(3, 3, {0.9, 1.1}, {0.9, 1.1}, 0);
  field.Set(2, 2, 5);
  const RenderedPanel panel =
      RenderPanel(*gl_, font_, field, {.title = "t", .colourbar_label = "v"});
  const Rect& bar = panel.layout.colourbar;
  const int rows = static_cast<int>(bar.height);
  for (int k : {2, rows / 4, rows / 2, rows - 3}) {
    // Row k from the bottom shows the map at (k + ½)/rows.
    const int y = static_cast<int>(bar.bottom()) - 1 - k;
    const Rgba8 got = panel.image.At(static_cast<int>(bar.x + bar.width / 2), y);
    EXPECT_TRUE(Near(got, ToRgba8(Viridis().Map((k + 0.5) / rows)))) << "row " << k;
  }
}

TEST_F(PanelTest, BadFieldOrOptionsAreClearErrors) {
  ScalarField field = ScalarField::Filled(3, 3, {0.5, 1.5}, {0.5, 1.5}, 0);
  field.values.pop_back();
  EXPECT_THROW(RenderPanel(*gl_, font_, field, {}), RenderError);
  PanelOptions tiny;
  tiny.width = 100;
  std::string error;
  EXPECT_FALSE(tiny.IsValid(&error));
  EXPECT_THROW(RenderPanel(*gl_, font_, ScalarField::Filled(2, 2, {0, 1}, {0, 1}, 0), {}, tiny),
               RenderError);
}

TEST(NiceTicks, StepsAreOneTwoOrFiveTimesAPowerOfTen) {
  // [0.0384, 3.0116] (the default grid's extent) in about 6 steps: 0.5 apart.
  EXPECT_EQ(NiceTicks(0.0384, 3.0116, 6), (std::vector<double>{0.5, 1.0, 1.5, 2.0, 2.5, 3.0}));
  // [−3, 3] in about 6 steps: 1 apart, through 0.
  EXPECT_EQ(NiceTicks(-3, 3, 6), (std::vector<double>{-3, -2, -1, 0, 1, 2, 3}));
  EXPECT_EQ(FormatTick(-0.5, 0.5), "\u22120.5");  // a true minus sign
  EXPECT_EQ(FormatTick(2, 1), "2");
  EXPECT_EQ(FormatTick(0.25, 0.05), "0.25");
}

}  // namespace
}  // namespace atlas
