#include "figures/profile_figure.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <variant>
#include <vector>

#include "draw/colormap.h"
#include "draw/offscreen_context.h"
#include "draw/raster.h"
#include "draw/render_error.h"

namespace atlas {
namespace {

constexpr double kDpi = 144;  // 2 px per pt

// A generic body from below the onset to past the peak (relative 0.1 … 10
// in five log steps: h = −0.9 … 9 for |μ| = 1), 16 samples of T = 100.
const ProfileResult& Generic() {
  static const ProfileResult profile = [] {
    ProfileOptions options;
    options.body = {{1, 1.75, 0.75}, {1, 0, 0}};
    options.relative = true;
    options.energies = {0.1, 0.316, 1.0, 3.16, 10.0};
    options.config.samples = 16;
    options.config.time = 100;
    return ComputeProfile(options);
  }();
  return profile;
}

std::vector<FillCircleCommand> Discs(const Drawing& d) {
  std::vector<FillCircleCommand> discs;
  for (const DrawCommand& c : d.commands()) {
    if (const auto* disc = std::get_if<FillCircleCommand>(&c)) discs.push_back(*disc);
  }
  return discs;
}

bool HasDiscAt(const Drawing& d, Point p) {
  for (const FillCircleCommand& disc : Discs(d)) {
    if (disc.centre.x == p.x && disc.centre.y == p.y) return true;
  }
  return false;
}

TEST(ProfileFigure, AMarkerPerEnergyAtItsValueInEachPlot) {
  const ProfileResult& profile = Generic();
  ASSERT_EQ(profile.energy.size(), 5u);
  const ProfileFigure f = DrawProfileFigure(std::make_shared<const Font>(), profile);
  // Every value is there (16 ok samples at each energy, both layers on):
  // five f markers, five ⟨MLE⟩ markers, five of each Staude count.
  EXPECT_EQ(f.markers[ProfileFigure::kFraction], 5);
  EXPECT_EQ(f.markers[ProfileFigure::kMle], 5);
  EXPECT_EQ(f.markers[ProfileFigure::kStaude], 10);
  for (std::size_t k = 0; k < 5; ++k) {
    const double h = profile.energy[k];
    EXPECT_TRUE(HasDiscAt(f.drawing, f.DataToPoint(ProfileFigure::kFraction, h,
                                                   profile.Value(Col("chaotic_fraction"), k))))
        << h;
    EXPECT_TRUE(HasDiscAt(f.drawing,
                          f.DataToPoint(ProfileFigure::kMle, h, profile.Value(Col("mle_mean"), k))))
        << h;
    EXPECT_TRUE(HasDiscAt(
        f.drawing, f.DataToPoint(ProfileFigure::kStaude, h, profile.Value(Col("n_staude"), k))))
        << h;
  }
  // Every disc lies inside one of the three plots.
  for (const FillCircleCommand& disc : Discs(f.drawing)) {
    bool inside = false;
    for (const Rect& plot : f.plots) inside = inside || plot.Contains(disc.centre);
    EXPECT_TRUE(inside) << disc.centre.x << ", " << disc.centre.y;
  }
  // The plots share the energy axis, widened by 4 % of the range each side.
  const double span = profile.energy.back() - profile.energy.front();
  EXPECT_DOUBLE_EQ(f.x_min, profile.energy.front() - 0.04 * span);
  EXPECT_DOUBLE_EQ(f.x_max, profile.energy.back() + 0.04 * span);
  EXPECT_EQ(f.plots[0].x, f.plots[2].x);
  EXPECT_EQ(f.plots[0].width, f.plots[2].width);
  EXPECT_LT(f.plots[0].bottom(), f.plots[1].y);  // stacked, top to bottom
  EXPECT_LT(f.plots[1].bottom(), f.plots[2].y);
}

TEST(ProfileFigure, TheBandIsTheWilsonIntervalAndTheLinesMarkF0AndTheOnset) {
  const ProfileResult& profile = Generic();
  const ProfileFigure f = DrawProfileFigure(std::make_shared<const Font>(), profile);
  // A band segment between each two neighbours, its corners the bounds.
  EXPECT_EQ(f.intervals[ProfileFigure::kFraction], 4);
  EXPECT_EQ(f.intervals[ProfileFigure::kMle], 5);  // an error bar per energy
  auto at = [&](std::size_t k, ColumnId column) {
    return f.DataToPoint(ProfileFigure::kFraction, profile.energy[k], profile.Value(column, k));
  };
  int bands = 0;
  for (const DrawCommand& c : f.drawing.commands()) {
    const auto* band = std::get_if<FillPolygonCommand>(&c);
    // The band's translucent blue (alpha 0.22); the frames and the
    // background are opaque quadrilaterals too.
    if (band == nullptr || band->corners.size() != 4 || band->colour.a != 0.22f) continue;
    const std::size_t k = static_cast<std::size_t>(bands++);
    ASSERT_LT(k + 1, 5u);
    const Point expected[4] = {
        at(k, Col("chaotic_fraction_lower")), at(k + 1, Col("chaotic_fraction_lower")),
        at(k + 1, Col("chaotic_fraction_upper")), at(k, Col("chaotic_fraction_upper"))};
    for (int n = 0; n < 4; ++n) {
      EXPECT_EQ(band->corners[n].x, expected[n].x) << k << " " << n;
      EXPECT_EQ(band->corners[n].y, expected[n].y) << k << " " << n;
    }
  }
  EXPECT_EQ(bands, 4);
  // f₀ = analysis.onset_fraction = 0.1: a tenth of the way up the plot of [0, 1].
  const Rect& plot = f.plots[ProfileFigure::kFraction];
  EXPECT_FLOAT_EQ(f.threshold_y, plot.bottom() - 0.1f * plot.height);
  // This body's chaos sets in between two slices (found): the h_c line is
  // at h_c, a vertical stroke from the plot's top to its bottom.
  ASSERT_TRUE(profile.onset);
  ASSERT_EQ(profile.onset->status, "found");
  ASSERT_TRUE(f.onset_x);
  EXPECT_EQ(*f.onset_x, f.DataToPoint(ProfileFigure::kFraction, profile.onset->energy, 0).x);
  bool vertical = false, threshold = false;
  for (const DrawCommand& c : f.drawing.commands()) {
    const auto* line = std::get_if<StrokeCommand>(&c);
    if (line == nullptr || line->points.size() != 2) continue;
    const Point a = line->points[0], b = line->points[1];
    vertical = vertical ||
               (a.x == *f.onset_x && b.x == *f.onset_x && a.y == plot.y && b.y == plot.bottom());
    threshold = threshold || (a.y == f.threshold_y && b.y == f.threshold_y && a.x == plot.x &&
                              b.x == plot.right() && !line->dash.empty());
  }
  EXPECT_TRUE(vertical);
  EXPECT_TRUE(threshold);
}

TEST(ProfileFigure, AMarkerHasItsColourInTheImage) {
  // Markers 4 pt = 8 px across: the pixel at a marker's centre is inside it
  // with every multisample. The f marker of the last energy is the
  // Okabe–Ito blue (0, 0.45, 0.70), to the 8-bit rounding.
  auto gl = CreateOffscreenContext();
  const ProfileFigure f =
      DrawProfileFigure(std::make_shared<const Font>(), Generic(), {.marker = 4});
  const Image image = RasterizeDrawing(*gl, f.drawing, kDpi);
  const Point p = f.DataToPoint(ProfileFigure::kFraction, Generic().energy[4],
                                Generic().Value(Col("chaotic_fraction"), 4));
  const Rgba8 got = image.At(static_cast<int>(p.x * kDpi / 72), static_cast<int>(p.y * kDpi / 72));
  const Rgba8 expected = ToRgba8({0.0f, 0.45f, 0.70f});
  EXPECT_LE(std::abs(got.r - expected.r), 1);
  EXPECT_LE(std::abs(got.g - expected.g), 1);
  EXPECT_LE(std::abs(got.b - expected.b), 1);
}

TEST(ProfileFigure, NoOnsetLineWithoutOnsetAndNoFigureWithoutFractions) {
  const auto font = std::make_shared<const Font>();
  // The Lagrange top (1, 1, 0.5), μ = e₃: f = 0 everywhere, so its markers
  // sit on the bottom of the plot and there is no h_c to mark.
  ProfileOptions lagrange;
  lagrange.body = {{1, 1, 0.5}, {0, 0, 1}};
  lagrange.energies = {-0.5, 1.0, 4.0};
  lagrange.config.samples = 4;
  lagrange.config.time = 100;
  const ProfileResult regular = ComputeProfile(lagrange);
  ASSERT_EQ(regular.onset->status, "never");
  const ProfileFigure f = DrawProfileFigure(font, regular);
  EXPECT_FALSE(f.onset_x);
  EXPECT_EQ(f.markers[ProfileFigure::kFraction], 3);
  const Point lowest = f.DataToPoint(ProfileFigure::kFraction, -0.5, 0.0);
  EXPECT_TRUE(HasDiscAt(f.drawing, lowest));
  EXPECT_EQ(lowest.y, f.plots[0].bottom());
  // The indicators off: no f, no figure.
  ProfileOptions off = lagrange;
  off.config.indicator_layer = false;
  EXPECT_THROW(DrawProfileFigure(font, ComputeProfile(off)), RenderError);
  ProfileFigureOptions narrow;
  narrow.width = 100;
  std::string error;
  EXPECT_FALSE(narrow.IsValid(&error));
  EXPECT_THROW(DrawProfileFigure(font, regular, narrow), RenderError);
}

}  // namespace
}  // namespace atlas
