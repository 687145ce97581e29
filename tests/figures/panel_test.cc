#include "figures/panel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "draw/raster.h"
#include "draw/render_error.h"
#include "tests/figures/drawing_texts.h"

namespace atlas {
namespace {

// Cell interiors are flat colour: after multisample resolve and 8-bit
// conversion a pixel may differ from the exact rounding by one step.
constexpr int kByteTolerance = 1;
constexpr double kDpi = 144;  // 2 px per pt

bool Near(Rgba8 p, Rgba8 q, int tolerance = kByteTolerance) {
  return std::abs(p.r - q.r) <= tolerance && std::abs(p.g - q.g) <= tolerance &&
         std::abs(p.b - q.b) <= tolerance;
}

std::string Show(Rgba8 p) {
  return "(" + std::to_string(p.r) + "," + std::to_string(p.g) + "," + std::to_string(p.b) + ")";
}

Rgba8 PixelAt(const Image& image, Point p) {
  return image.At(static_cast<int>(std::floor(p.x * kDpi / 72)),
                  static_cast<int>(std::floor(p.y * kDpi / 72)));
}

// Specs are built by assignment: GCC 12 warns (maybe-uninitialized, a false
// positive) on nested designated initializers of PanelSpec.
PanelSpec Spec(const std::string& title, const std::string& label) {
  PanelSpec spec;
  spec.title = title;
  spec.colourbar_label = label;
  return spec;
}

class PanelTest : public ::testing::Test {
 protected:
  Image Raster(const PanelFigure& panel) { return RasterizeDrawing(*gl_, panel.drawing, kDpi); }
  std::unique_ptr<OffscreenContext> gl_ = CreateOffscreenContext();
  std::shared_ptr<const Font> font_ = std::make_shared<const Font>();
};

TEST_F(PanelTest, CellColourIsTheColourScaleAtItsValue) {
  // 4 × 3 cells, all physical (x + y ≥ 1.4, |x − y| ≤ 0.6), values 0…11.
  ScalarField field = ScalarField::Filled(4, 3, {0.8, 1.2}, {0.6, 1.0}, 0);
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 4; ++i) field.Set(i, j, i + 4 * j);
  }
  field.MarkFailed(2, 1);
  PanelSpec spec = Spec("test", "v");
  spec.scale.percentiles = {0, 100};
  const PanelFigure panel = DrawPanel(font_, field, spec);
  EXPECT_EQ(panel.layout.scale.lo, 0);  // the physical data's range (the failed cell left out)
  EXPECT_EQ(panel.layout.scale.hi, 11);
  const Image image = Raster(panel);
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 4; ++i) {
      const Point centre = panel.layout.DataToPoint(field.x(i), field.y(j));
      const Rgba8 expected = (i == 2 && j == 1) ? ToRgba8(Viridis().failed_colour())
                                                : ToRgba8(Viridis().Map((i + 4 * j) / 11.0));
      const Rgba8 got = PixelAt(image, centre);
      EXPECT_TRUE(Near(got, expected))
          << "cell " << i << "," << j << ": " << Show(got) << " vs " << Show(expected);
    }
  }
}

TEST_F(PanelTest, ColourLimitsComeFromThePhysicalCellsOnly) {
  // Physical cells 0.1…0.3, non-physical ones (x + y < 1) at 50: the scale
  // must span the physical values, not be squashed by the others.
  ScalarField field = ScalarField::Filled(30, 20, {0.05, 3.0}, {0.05, 2.0}, 0);
  for (int j = 0; j < 20; ++j) {
    for (int i = 0; i < 30; ++i) {
      const bool physical = field.x(i) + field.y(j) >= 1 && std::abs(field.x(i) - field.y(j)) <= 1;
      field.Set(i, j, physical ? 0.1 + 0.2 * (i + j) / 48.0 : 50.0);
    }
  }
  const PanelFigure panel = DrawPanel(font_, field, Spec("t", "v"));
  EXPECT_GE(panel.layout.scale.lo, 0.1);
  EXPECT_LE(panel.layout.scale.hi, 0.3);
  // Stated under the colour bar.
  EXPECT_TRUE(testing::HasText(panel.drawing, "(2\u201398 % of physical cells)") ||
              testing::HasText(panel.drawing, "v (2\u201398 % of physical cells)"));
}

TEST_F(PanelTest, LegendHoldsOnlyWhatOccurs) {
  // Wholly physical and nothing failed: no legend at all.
  ScalarField inside = ScalarField::Filled(3, 3, {0.9, 1.1}, {0.9, 1.1}, 1);
  EXPECT_TRUE(DrawPanel(font_, inside, Spec("t", "v")).layout.legend.empty());
  // One failed cell: its entry with the count, and still no non-physical one.
  inside.MarkFailed(1, 1);
  const PanelLayout one = DrawPanel(font_, inside, Spec("t", "v")).layout;
  ASSERT_EQ(one.legend.size(), 1u);
  EXPECT_EQ(one.legend[0].label, "failed cells (1)");
  // The whole default plane: the non-physical region shows, nothing failed.
  const ScalarField plane = ScalarField::Filled(30, 20, {0.05, 3.0}, {0.05, 2.0}, 1);
  const PanelLayout wide = DrawPanel(font_, plane, Spec("t", "v")).layout;
  ASSERT_EQ(wide.legend.size(), 1u);
  EXPECT_EQ(wide.legend[0].kind, LegendEntry::Kind::kHatchedSwatch);
  EXPECT_TRUE(wide.nonphysical_visible);
}

// Cells whose interval spans the threshold are hatched (dark lines cross
// them) and counted in the legend; the others keep their flat colour; the
// threshold is a mark across the colour bar at its position on the scale.
TEST_F(PanelTest, CellsWhoseIntervalSpansTheThresholdAreHatched) {
  // 4 × 3 physical cells with values 0…11, the threshold 5.5 between cells
  // (1, 1) = 5 and (2, 1) = 6; (1, 1) and the failed (3, 2) flagged.
  ScalarField field = ScalarField::Filled(4, 3, {0.8, 1.2}, {0.6, 1.0}, 0);
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 4; ++i) field.Set(i, j, i + 4 * j);
  }
  field.threshold = 5.5;
  field.threshold_text = "5.5";
  field.threshold_label = "the test threshold";
  field.straddles.assign(12, 0);
  field.straddles[1 * 4 + 1] = 1;
  field.straddles[2 * 4 + 3] = 1;
  field.MarkFailed(3, 2);  // drawn failed, not hatched, not counted
  PanelSpec spec = Spec("test", "v");
  spec.scale.percentiles = {0, 100};
  const PanelFigure panel = DrawPanel(font_, field, spec);
  const PanelLayout& l = panel.layout;
  EXPECT_EQ(l.straddling_cells, 1);
  ASSERT_EQ(l.legend.size(), 2u);  // the hatch, then the failed cell
  EXPECT_EQ(l.legend[0].kind, LegendEntry::Kind::kIntervalHatch);
  EXPECT_EQ(l.legend[0].label, "95 % interval spans the mark at 5.5 (1)");
  EXPECT_EQ(l.straddling_label, "95 % interval spans the test threshold, marked on the colour bar");
  // Continuous 0…10 (the failed 11 left out): 5.5 at 55 % of the bar.
  EXPECT_FLOAT_EQ(l.threshold_mark, l.colourbar.x + 0.55f * l.colourbar.width);

  const Image image = Raster(panel);
  auto marked_pixels = [&](int i, int j) {
    // The cell's pixels off its flat colour, its edges left out (neighbours
    // blend there); the hatch's ink and halo are far from any viridis colour.
    const Rgba8 flat = ToRgba8(l.scale.ColourOf(field.value(i, j)));
    const Point a = l.DataToPoint(field.x(i) - 0.045, field.y(j) + 0.045);
    const Point b = l.DataToPoint(field.x(i) + 0.045, field.y(j) - 0.045);
    int marked = 0;
    for (float y = a.y; y < b.y; y += 0.25f) {
      for (float x = a.x; x < b.x; x += 0.25f) marked += !Near(PixelAt(image, {x, y}), flat, 8);
    }
    return marked;
  };
  EXPECT_GT(marked_pixels(1, 1), 0);
  EXPECT_EQ(marked_pixels(2, 1), 0);
  EXPECT_EQ(marked_pixels(0, 0), 0);
}

// Cells resting on a slice where a sample blew up get a hatch of their own,
// failed cells too (an onset "never" may hide chaos a blow-up removed), and a
// legend entry that says what it means; unmarked cells keep their colour.
TEST_F(PanelTest, CellsRestingOnABlownUpSliceHaveTheirOwnHatch) {
  // 4 × 3 physical cells 0…11; (1, 1) and the failed (3, 2) marked: 2 cells.
  ScalarField field = ScalarField::Filled(4, 3, {0.8, 1.2}, {0.6, 1.0}, 0);
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 4; ++i) field.Set(i, j, i + 4 * j);
  }
  field.blowups.assign(12, 0);
  field.blowups[1 * 4 + 1] = 1;
  field.blowups[2 * 4 + 3] = 1;
  field.MarkFailed(3, 2);
  PanelSpec spec = Spec("test", "v");
  spec.scale.percentiles = {0, 100};
  const PanelFigure panel = DrawPanel(font_, field, spec);
  const PanelLayout& l = panel.layout;
  EXPECT_EQ(l.blowup_cells, 2);
  EXPECT_EQ(l.straddling_cells, 0);
  ASSERT_EQ(l.legend.size(), 2u);  // the hatch, then the failed cell
  EXPECT_EQ(l.legend[0].kind, LegendEntry::Kind::kBlowupHatch);
  EXPECT_EQ(l.legend[0].label, "rests on a slice where a sample blew up (2)");

  const Image image = Raster(panel);
  // The hatch's red ink: far from every colour of the map (viridis has no red).
  auto red_pixels = [&](int i, int j) {
    const Point a = l.DataToPoint(field.x(i) - 0.045, field.y(j) + 0.045);
    const Point b = l.DataToPoint(field.x(i) + 0.045, field.y(j) - 0.045);
    int red = 0;
    for (float y = a.y; y < b.y; y += 0.25f) {
      for (float x = a.x; x < b.x; x += 0.25f) {
        const Rgba8 p = PixelAt(image, {x, y});
        red += p.r > 150 && p.g < 110 && p.b < 110;
      }
    }
    return red;
  };
  EXPECT_GT(red_pixels(1, 1), 0);
  EXPECT_EQ(red_pixels(2, 1), 0);
  EXPECT_EQ(red_pixels(0, 0), 0);
  // The failed cell's colour may be a red itself: its hatch shows in the
  // light halo, off that colour.
  const Rgba8 failed = ToRgba8(l.scale.map->failed_colour());
  const Point a = l.DataToPoint(field.x(3) - 0.045, field.y(2) + 0.045);
  const Point b = l.DataToPoint(field.x(3) + 0.045, field.y(2) - 0.045);
  int off_failed = 0;
  for (float y = a.y; y < b.y; y += 0.25f) {
    for (float x = a.x; x < b.x; x += 0.25f) off_failed += !Near(PixelAt(image, {x, y}), failed, 8);
  }
  EXPECT_GT(off_failed, 0);
}

TEST_F(PanelTest, ShadedRegionIsWhereTheTriangleInequalityFails) {
  // A constant field: every plot pixel is one colour c where a body is
  // physical and the neutral grey where none is: no trace of c under it.
  // Hatching off so that the grey can be checked.
  const ScalarField field = ScalarField::Filled(30, 20, {0.05, 3.0}, {0.05, 2.0}, 1.0);
  PanelOptions options;
  options.hatch_spacing = 0;
  const PanelFigure panel = DrawPanel(font_, field, Spec("c", "c"), options);
  const Image image = Raster(panel);
  const PanelLayout& l = panel.layout;
  const Rgba8 c = ToRgba8(l.scale.ColourOf(1.0));
  const double scale = kDpi / 72;
  const double sx = l.plot.width * scale / (l.axis_x_max - l.axis_x_min);   // px per unit of x
  const double sy = l.plot.height * scale / (l.axis_y_max - l.axis_y_min);  // px per unit of y
  auto distance = [&](double x, double y, double a, double b, double d) {
    return std::abs(a * x + b * y - d) / std::hypot(a / sx, b / sy);
  };
  // The neutral fill, 0.9 of white: 229.5, rounded either way.
  const Rgba8 neutral{230, 230, 230, 255};
  int physical = 0, nonphysical = 0, neutral_pixels = 0;
  for (int py = static_cast<int>(l.plot.y * scale) + 3; py < l.plot.bottom() * scale - 3; py += 2) {
    for (int px = static_cast<int>(l.plot.x * scale) + 3; px < l.plot.right() * scale - 3;
         px += 2) {
      const double x = l.axis_x_min + (px + 0.5 - l.plot.x * scale) / sx;
      const double y = l.axis_y_min + (l.plot.bottom() * scale - (py + 0.5)) / sy;
      // The boundary lines are 0.6 pt = 1.2 px wide and anti-aliased: skip 2.5 px.
      if (distance(x, y, 1, 1, 1) < 2.5 || distance(x, y, 1, -1, 1) < 2.5 ||
          distance(x, y, 1, -1, -1) < 2.5) {
        continue;
      }
      const bool is_physical = x + y >= 1 && std::abs(x - y) <= 1;
      const Rgba8 got = image.At(px, py);
      if (is_physical) {
        ASSERT_TRUE(Near(got, c)) << "at (" << x << ", " << y << "): " << Show(got);
        ++physical;
      } else {
        neutral_pixels += Near(got, neutral);
        ++nonphysical;
      }
    }
  }
  EXPECT_GT(physical, 3000);
  EXPECT_GT(nonphysical, 1500);
  EXPECT_EQ(neutral_pixels, nonphysical);
}

TEST_F(PanelTest, NonPhysicalRegionShowsNoDataOnlyTheHatchOnNeutralGrey) {
  // Values 0…599: every cell a viridis colour of its own, none of them grey
  // (viridis's channels differ by 30 or more of 255 everywhere). With the
  // hatch on, a pixel of the non-physical region may only be the neutral grey,
  // the grey hatch or a blend of the two: grey, r = g = b within the
  // rounding. A wash over the data would keep its tint.
  ScalarField field = ScalarField::Filled(30, 20, {0.05, 3.0}, {0.05, 2.0}, 0);
  for (std::size_t k = 0; k < field.values.size(); ++k) field.values[k] = static_cast<double>(k);
  const PanelFigure panel = DrawPanel(font_, field, Spec("c", "c"));
  const Image image = Raster(panel);
  const PanelLayout& l = panel.layout;
  const double scale = kDpi / 72;
  int nonphysical = 0, grey = 0;
  for (int py = static_cast<int>(l.plot.y * scale) + 3; py < l.plot.bottom() * scale - 3; py += 2) {
    for (int px = static_cast<int>(l.plot.x * scale) + 3; px < l.plot.right() * scale - 3;
         px += 2) {
      const double x = l.axis_x_min + (px + 0.5 - l.plot.x * scale) *
                                          (l.axis_x_max - l.axis_x_min) / (l.plot.width * scale);
      const double y = l.axis_y_min + (l.plot.bottom() * scale - (py + 0.5)) *
                                          (l.axis_y_max - l.axis_y_min) / (l.plot.height * scale);
      // 0.1 of a unit (4 px at this size) clear of the boundary lines.
      if (!(x + y < 0.9 || y - x > 1.1 || x - y > 1.1)) continue;
      const Rgba8 got = image.At(px, py);
      ++nonphysical;
      grey += std::abs(got.r - got.g) <= 1 && std::abs(got.g - got.b) <= 1;
    }
  }
  EXPECT_GT(nonphysical, 1000);
  EXPECT_EQ(grey, nonphysical);
  // The region's polygons are filled opaque with the grey, over the heat map.
  int fills = 0;
  for (const DrawCommand& command : panel.drawing.commands()) {
    if (const auto* fill = std::get_if<FillPolygonCommand>(&command)) {
      const Colour& c = fill->colour;
      fills += c.r == 0.9f && c.g == 0.9f && c.b == 0.9f && c.a == 1;
    }
  }
  EXPECT_EQ(fills, 4);  // x + y < 1, y − x > 1, x − y > 1, and the legend's swatch
}

TEST_F(PanelTest, AnOverlayLineIsOneStrokeWideNotACasedPair) {
  // The Lagrange line x = 1 of μ = e₃: a light solid stroke and the dark
  // dashes over it, both of one width along the same segment, so that it
  // reads as one line; nothing wider beside it.
  const ScalarField field = ScalarField::Filled(30, 20, {0.05, 3.0}, {0.05, 2.0}, 1.0);
  PanelSpec spec = Spec("t", "v");
  spec.overlays = {{"lagrange", "Lagrange", PlaneOverlay::Kind::kLine, 0, 0, 1, 0, 1}};
  const PanelFigure panel = DrawPanel(font_, field, spec);
  const float x = panel.layout.DataToPoint(1, 0).x;
  std::vector<const StrokeCommand*> strokes;
  for (const DrawCommand& command : panel.drawing.commands()) {
    const auto* s = std::get_if<StrokeCommand>(&command);
    // Along x = 1 inside the plot (the tick at 1.0 below it is not the line).
    if (s != nullptr && s->points.size() == 2 && std::abs(s->points[0].x - x) < 1e-3f &&
        std::abs(s->points[1].x - x) < 1e-3f &&
        s->points[0].y <= panel.layout.plot.bottom() + 1e-3f &&
        s->points[1].y <= panel.layout.plot.bottom() + 1e-3f)
      strokes.push_back(s);
  }
  ASSERT_EQ(strokes.size(), 2u);
  EXPECT_EQ(strokes[0]->width, strokes[1]->width);
  EXPECT_TRUE(strokes[0]->dash.empty());  // the light line, solid
  EXPECT_GT(strokes[0]->colour.r, 0.9f);
  EXPECT_FALSE(strokes[1]->dash.empty());  // the dark dashes over it
  EXPECT_LT(strokes[1]->colour.r, 0.1f);
  EXPECT_EQ(strokes[1]->points[0].y, strokes[0]->points[0].y);
  EXPECT_EQ(strokes[1]->points[1].y, strokes[0]->points[1].y);
}

TEST_F(PanelTest, AMarkerOnTheEdgeIsDrawnWholeInsideThePlotAndTheAxesStayExact) {
  // The default grid's y centres end at 2.0, so the axes end at 2.025 (half
  // of a 0.05 cell): the Kovalevskaya point (2, 2) of μ = e₃ is about 1 pt
  // below the frame, closer than the diamond's half height.
  const ScalarField field = ScalarField::Filled(60, 40, {0.05, 3.0}, {0.05, 2.0}, 1.0);
  PanelSpec spec = Spec("t", "v");
  const PanelFigure bare = DrawPanel(font_, field, spec);
  spec.overlays = {{"kovalevskaya", "Kovalevskaya", PlaneOverlay::Kind::kPoint, 2, 2}};
  const PanelFigure panel = DrawPanel(font_, field, spec);
  const PanelLayout& l = panel.layout;
  // The data area is the bare panel's: same rectangle, same limits.
  EXPECT_EQ(l.plot.x, bare.layout.plot.x);
  EXPECT_EQ(l.plot.y, bare.layout.plot.y);
  EXPECT_EQ(l.plot.width, bare.layout.plot.width);
  EXPECT_EQ(l.plot.height, bare.layout.plot.height);
  EXPECT_EQ(l.axis_y_max, bare.layout.axis_y_max);
  const Point exact = l.DataToPoint(2, 2);
  const Rect exact_box = MarkerBox("kovalevskaya", exact, 4.2f);
  ASSERT_LT(exact_box.y, l.plot.y);  // where it would cross the frame
  // The marker's polygons (every corner within 7 pt of the point: the rim's
  // 3.6 pt half height and the 2.5 pt it moves): inside
  // the frame's inner edge (the frame is 0.5 pt wide, centred on the plot's).
  const Rect inside = l.plot.Inflated(-0.25f);
  int marker_polygons = 0;
  for (const DrawCommand& command : panel.drawing.commands()) {
    const auto* fill = std::get_if<FillPolygonCommand>(&command);
    if (fill == nullptr) continue;
    bool near = true;
    for (const Point& p : fill->corners)
      near = near && std::hypot(p.x - exact.x, p.y - exact.y) < 7;
    if (!near) continue;
    ++marker_polygons;
    for (const Point& p : fill->corners) {
      EXPECT_GE(p.y, inside.y - 1e-4f);
      EXPECT_LE(p.y, inside.bottom() + 1e-4f);
      EXPECT_GE(p.x, inside.x - 1e-4f);
      EXPECT_LE(p.x, inside.right() + 1e-4f);
    }
  }
  EXPECT_EQ(marker_polygons, 2);  // the white rim and the ink diamond
  EXPECT_EQ(l.overlays.size(), 1u);
  EXPECT_DOUBLE_EQ(l.overlays[0].ax, 2);  // the layout records the point itself
}

TEST_F(PanelTest, DrawsTheOverlaysItIsGivenInsideThePlotAndNothingElse) {
  const ScalarField field = ScalarField::Filled(30, 20, {0.05, 3.0}, {0.05, 2.0}, 1.0);
  PanelSpec spec = Spec("t", "v");
  spec.overlays = {{"lagrange", "Lagrange", PlaneOverlay::Kind::kLine, 0, 0, 1, -1, 0},  // y = x
                   {"kovalevskaya", "Kovalevskaya", PlaneOverlay::Kind::kPoint, 1, 0.5},
                   {"kovalevskaya", "Kovalevskaya", PlaneOverlay::Kind::kPoint, 9, 9}};  // outside
  const PanelFigure panel = DrawPanel(font_, field, spec);
  ASSERT_EQ(panel.layout.overlays.size(), 2u);
  // The line y = x clipped to the axes (the cells' outer edges): from the
  // larger of the lower limits to the smaller of the upper ones.
  const PanelLayout& l = panel.layout;
  const double lo = std::max(l.axis_x_min, l.axis_y_min), hi = std::min(l.axis_x_max, l.axis_y_max);
  const DrawnOverlay& line = panel.layout.overlays[0];
  EXPECT_NEAR(line.ax, lo, 1e-12);
  EXPECT_NEAR(line.ay, lo, 1e-12);
  EXPECT_NEAR(line.bx, hi, 1e-12);
  EXPECT_NEAR(line.by, hi, 1e-12);
  EXPECT_EQ(panel.layout.overlays[1].overlay.name, "kovalevskaya");
  // One legend entry per name, the line's first; then the shaded region.
  ASSERT_EQ(panel.layout.legend.size(), 3u);
  EXPECT_EQ(panel.layout.legend[0].label, "Lagrange");
  EXPECT_EQ(panel.layout.legend[0].kind, LegendEntry::Kind::kLine);
  EXPECT_EQ(panel.layout.legend[1].label, "Kovalevskaya");
  // The marker is ink at the point.
  const Rgba8 marker = PixelAt(Raster(panel), panel.layout.DataToPoint(1.0, 0.5));
  EXPECT_LT(marker.r, 60);
}

TEST_F(PanelTest, NoTextOverlapsOrLeavesThePanelAndTicksAreAtLeast7Points) {
  ScalarField field = ScalarField::Filled(16, 12, {0.05, 3.0}, {0.05, 2.0}, 0);
  for (std::size_t k = 0; k < field.values.size(); ++k) field.values[k] = std::sin(0.1 * k);
  field.MarkFailed(3, 3);
  PanelSpec spec = Spec("Maximal Lyapunov exponent, \u03bc = (1, 0, 0)",
                        "mean MLE \u27e8\u03bb\u27e9 (t\u2080\u207b\u00b9)");
  spec.guides = {{0.5, "I\u2083 = I\u2081/2"}, {0.25, "I\u2083 = I\u2081/4"}};
  spec.overlays = {{"spherical", "spherical", PlaneOverlay::Kind::kPoint, 1, 1}};
  spec.region_label = "generic anisotropic";
  spec.region_x = 2.1;
  spec.region_y = 1.55;
  const PanelFigure panel = DrawPanel(font_, field, spec);  // 168 pt: a third of 7 in
  const Rect whole{0, 0, static_cast<float>(panel.layout.width),
                   static_cast<float>(panel.layout.height)};
  const auto& texts = panel.layout.texts;
  ASSERT_GT(texts.size(), 15u);  // title, ticks, axis labels, colour bar, legend, labels
  for (std::size_t k = 0; k < texts.size(); ++k) {
    EXPECT_TRUE(whole.Encloses(texts[k].box)) << "clipped: " << texts[k].text;
    EXPECT_GE(texts[k].size, 6.0) << texts[k].text;
    for (std::size_t m = 0; m < k; ++m) {
      EXPECT_FALSE(texts[k].box.Intersects(texts[m].box))
          << "'" << texts[k].text << "' overlaps '" << texts[m].text << "'";
    }
  }
  for (const testing::DrawnText& t : testing::TextsOf(panel.drawing)) {
    // Ticks are numbers: 7 pt at least, so a 7-inch figure reads in print.
    if (t.text.find_first_not_of("0123456789.\u2212") == std::string::npos) {
      EXPECT_GE(t.size, 7.0);
    }
  }
  // The guide labels and the region label went into the plot.
  EXPECT_EQ(panel.layout.overlay_labels.size(), 3u);
  for (const PlacedText& label : panel.layout.overlay_labels) {
    EXPECT_TRUE(panel.layout.plot.Encloses(label.box)) << label.text;
  }
}

TEST_F(PanelTest, DiscreteColourBarHasABlockPerLevel) {
  ScalarField field = ScalarField::Filled(4, 1, {0.9, 1.2}, {1.0, 1.0}, 0);
  for (int i = 0; i < 4; ++i) field.Set(i, 0, i);
  PanelSpec spec = Spec("n", "count");
  spec.scale.values = LayerValues::kInteger;
  const PanelFigure panel = DrawPanel(font_, field, spec);
  ASSERT_TRUE(panel.layout.scale.discrete);
  const Image image = Raster(panel);
  const Rect& bar = panel.layout.colourbar;
  for (int k = 0; k < 4; ++k) {
    // The centre of block k has level k's colour, which is the map at k/3.
    const Point p{bar.x + (k + 0.5f) * bar.width / 4, bar.y + bar.height / 2};
    EXPECT_TRUE(Near(PixelAt(image, p), ToRgba8(Viridis().Map(k / 3.0)))) << k;
  }
  for (const char* label : {"0", "1", "2", "3"})
    EXPECT_TRUE(testing::HasText(panel.drawing, label));
}

TEST_F(PanelTest, CrowdedLevelsAreLabelledAtRoundFractions) {
  // 16 samples: 17 levels k/16 on a bar of a one-column panel (3.4 in), too
  // short to label them all. Every third level would read 0, 0.188, 0.375,
  // …; the spacing must divide 16, so the labels are 0, 0.25, 0.5, 0.75, 1
  // (every fourth) or coarser, always with both ends.
  ScalarField field = ScalarField::Filled(4, 1, {0.9, 1.2}, {1.0, 1.0}, 0);
  for (int i = 0; i < 4; ++i) field.Set(i, 0, i / 4.0);
  PanelSpec spec = Spec("f", "fraction");
  spec.scale.values = LayerValues::kFraction;
  spec.scale.samples = 16;
  PanelOptions options;
  options.width = 3.4 * 72;
  const PanelFigure panel = DrawPanel(font_, field, spec, options);
  ASSERT_TRUE(panel.layout.scale.discrete);
  EXPECT_TRUE(testing::HasText(panel.drawing, "0"));
  EXPECT_TRUE(testing::HasText(panel.drawing, "1"));
  EXPECT_TRUE(testing::HasText(panel.drawing, "0.5"));
  for (const char* uneven : {"0.188", "0.375", "0.562", "0.938", "0.0625"})
    EXPECT_FALSE(testing::HasText(panel.drawing, uneven)) << uneven;
}

TEST_F(PanelTest, TinyValuesAreLabelledOverAPowerOfTenOnTheColourBar) {
  // An energy drift of 1e-7 to 6e-7 on 4 cells (x + y ≥ 1.9: all physical):
  // the ticks read 1…6 and the label says ×10⁻⁷, not "0.0000001".
  ScalarField field = ScalarField::Filled(4, 1, {0.9, 1.2}, {1.0, 1.0}, 0);
  for (int i = 0; i < 4; ++i) field.Set(i, 0, 1e-7 * (1 + i * 5.0 / 3));
  PanelSpec spec = Spec("drift", "max |H(t) \u2212 H(0)| (units of |\u03bc|)");
  spec.scale.natural_limits = std::make_pair(1e-7, 6e-7);  // fixed, so the ticks are known
  const PanelFigure panel = DrawPanel(font_, field, spec);
  // (in two lines: too long for the bar of a third of 7 in).
  EXPECT_TRUE(testing::HasLines(panel.drawing,
                                "max |H(t) \u2212 H(0)| (units of |\u03bc|) \u00d710\u207b\u2077"));
  EXPECT_FALSE(testing::HasText(panel.drawing, "0.0000001"));
  EXPECT_TRUE(testing::HasText(panel.drawing, "1"));
  EXPECT_TRUE(testing::HasText(panel.drawing, "6"));
}

TEST_F(PanelTest, BadFieldOrOptionsAreClearErrors) {
  ScalarField field = ScalarField::Filled(3, 3, {0.5, 1.5}, {0.5, 1.5}, 0);
  field.values.pop_back();
  const PanelSpec spec = Spec("t", "v");
  EXPECT_THROW(DrawPanel(font_, field, spec), RenderError);
  PanelOptions none;
  none.width = 0;
  std::string error;
  EXPECT_FALSE(none.IsValid(&error));
  EXPECT_THROW(DrawPanel(font_, ScalarField::Filled(2, 2, {0, 1}, {0, 1}, 0), spec, none),
               RenderError);
  // 80 pt is a valid width, but the margins for the axis label and ticks
  // (about 33 pt at 7–7.5 pt) leave less than the plot's 60 pt: too narrow.
  PanelOptions narrow;
  narrow.width = 80;
  EXPECT_TRUE(narrow.IsValid(&error));
  EXPECT_THROW(DrawPanel(font_, ScalarField::Filled(2, 2, {0, 1}, {0, 1}, 0), spec, narrow),
               PanelTooNarrow);
}

TEST_F(PanelTest, ALongTitleTakesTwoLinesAtItsSizeAndALongerOneIsRefused) {
  ScalarField field = ScalarField::Filled(4, 3, {0.8, 1.2}, {0.6, 1.0}, 0.5);
  PanelOptions options;
  options.width = 120;  // 114 pt for the title between its 3 pt margins
  const std::string title = "Largest Lyapunov exponent, \u03bc = (1, 0, 0)";
  ASSERT_GT(font_->MeasureWidth(title, options.title_pt), 114);  // too long for one line
  const PanelFigure panel = DrawPanel(font_, field, Spec(title, "v"), options);
  std::vector<PlacedText> lines;
  for (const PlacedText& t : panel.layout.texts) {
    if (t.size == options.title_pt) lines.push_back(t);
  }
  ASSERT_EQ(lines.size(), 2u);  // at 8 pt, not shrunk
  EXPECT_EQ(lines[0].text + " " + lines[1].text, title);
  EXPECT_LE(lines[1].box.bottom(), panel.layout.plot.y);  // both over the plot
  // Four times as long does not go in two lines of 114 pt: refused, saying why.
  try {
    DrawPanel(font_, field, Spec(title + " " + title + " " + title + " " + title, "v"), options);
    FAIL() << "drawn";
  } catch (const PanelTooNarrow& e) {
    EXPECT_NE(std::string(e.what()).find("120 pt is too narrow for the title"), std::string::npos)
        << e.what();
  }
}

TEST_F(PanelTest, AColourBarLabelWithoutNoteWrapsWithoutEmptyParentheses) {
  // Counts on levels: a discrete bar, whose note is empty. Its label, wider
  // than the plot of a 120 pt panel, is wrapped at its size under it, and no
  // line is a stray "()".
  ScalarField field = ScalarField::Filled(4, 3, {0.8, 1.2}, {0.6, 1.0}, 0);
  for (int i = 0; i < 4; ++i) field.Set(i, 0, i);
  PanelSpec spec = Spec("n", "number of stable Staude rotations per cell");
  spec.scale.values = LayerValues::kInteger;
  PanelOptions options;
  options.width = 120;
  const PanelFigure panel = DrawPanel(font_, field, spec, options);
  ASSERT_TRUE(panel.layout.scale.discrete);
  ASSERT_TRUE(panel.layout.scale.note.empty());
  ASSERT_GT(font_->MeasureWidth(spec.colourbar_label, options.annotation_pt),
            panel.layout.plot.width);
  EXPECT_TRUE(testing::HasLines(panel.drawing, spec.colourbar_label));
  EXPECT_FALSE(testing::HasText(panel.drawing, spec.colourbar_label));  // not in one line
  for (const PlacedText& t : panel.layout.texts) {
    EXPECT_EQ(t.text.find("()"), std::string::npos) << t.text;
    EXPECT_GE(t.size, 7.0) << t.text;
    EXPECT_GE(t.box.x, 0) << t.text;
    EXPECT_LE(t.box.right(), options.width) << t.text;
  }
}

TEST_F(PanelTest, ALegendEntryTooLongForItsRowBreaksIntoLines) {
  // A failed cell's entry, "failed cells because … (1)", is longer than the
  // 114 pt a 120 pt panel's legend has: in lines, each inside the panel.
  ScalarField field = ScalarField::Filled(4, 3, {0.8, 1.2}, {0.6, 1.0}, 0.5);
  field.MarkFailed(1, 1);
  field.failed_label = "failed cells because a sample blew up or left the energy surface";
  PanelOptions options;
  options.width = 120;
  const PanelFigure panel = DrawPanel(font_, field, Spec("t", "v"), options);
  const std::string entry = field.failed_label + " (1)";
  EXPECT_TRUE(testing::HasLines(panel.drawing, entry));
  EXPECT_FALSE(testing::HasText(panel.drawing, entry));
  for (const PlacedText& t : panel.layout.texts) {
    EXPECT_GE(t.box.x, 0) << t.text;
    EXPECT_LE(t.box.right(), options.width) << t.text;
    EXPECT_LE(t.box.bottom(), panel.layout.height) << t.text;
  }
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
