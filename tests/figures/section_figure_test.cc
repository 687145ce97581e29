#include "figures/section_figure.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <set>
#include <tuple>
#include <variant>

#include "draw/offscreen_context.h"
#include "draw/raster.h"
#include "draw/render_error.h"

namespace atlas {
namespace {

constexpr double kDpi = 144;  // 2 px per pt

SectionResult Section(const Body& body, int samples, double time, double energy) {
  SectionOptions options;
  options.body = body;
  options.energy = energy;
  options.samples = samples;
  options.area = 0.0;
  options.orbit.indicators.time = time;
  return ComputeSection(options);
}

const SectionResult& Kovalevskaya() {
  static const SectionResult section = Section({{2, 2, 1}, {1, 0, 0}}, 3, 120, 1.5);
  return section;
}

int FilledCircles(const Drawing& d) {
  int n = 0;
  for (const DrawCommand& c : d.commands()) n += std::holds_alternative<FillCircleCommand>(c);
  return n;
}

TEST(SectionFigure, DrawsOneDotPerCrossingInsideThePlot) {
  const SectionResult& section = Kovalevskaya();
  ASSERT_GT(section.CrossingCount(), 30);  // 3 orbits × T = 120, Γ₃ turning every few
  for (SectionColouring colouring :
       {SectionColouring::kOrbit, SectionColouring::kMle, SectionColouring::kFli}) {
    const SectionFigure f =
        DrawSectionFigure(std::make_shared<const Font>(), section, {.colour_by = colouring});
    EXPECT_EQ(f.marks, section.CrossingCount());
    // Nothing else in the figure is a filled circle: every one is a crossing.
    EXPECT_EQ(FilledCircles(f.drawing), section.CrossingCount());
    for (const DrawCommand& c : f.drawing.commands()) {
      if (const auto* dot = std::get_if<FillCircleCommand>(&c)) {
        EXPECT_TRUE(f.plot.Contains(dot->centre)) << dot->centre.x << ", " << dot->centre.y;
      }
    }
    EXPECT_EQ(f.scale.has_value(), colouring != SectionColouring::kOrbit);
  }
}

TEST(SectionFigure, DotsSitAtTheCrossingsProjection) {
  // Default projection (φ, M₃): the k-th dot drawn in orbit order (kOrbit
  // keeps the sample order) is at (atan2(Γ₂, Γ₁), I₃Ω₃) of crossing k.
  const SectionResult& section = Kovalevskaya();
  const SectionFigure f = DrawSectionFigure(std::make_shared<const Font>(), section,
                                            {.colour_by = SectionColouring::kOrbit});
  EXPECT_EQ(f.x_min, -M_PI);  // φ spans the circle
  EXPECT_EQ(f.x_max, M_PI);
  std::vector<Point> dots;
  for (const DrawCommand& c : f.drawing.commands()) {
    if (const auto* dot = std::get_if<FillCircleCommand>(&c)) dots.push_back(dot->centre);
  }
  std::size_t k = 0;
  for (const SectionOrbit& orbit : section.orbits) {
    for (const SectionCrossing& c : orbit.crossings) {
      const Point expected = f.DataToPoint(std::atan2(c.x[4], c.x[3]), 1.0 * c.x[2]);  // I₃ = 1
      EXPECT_FLOAT_EQ(dots[k].x, expected.x);
      EXPECT_FLOAT_EQ(dots[k].y, expected.y);
      ++k;
    }
  }
}

TEST(SectionFigure, KnownCrossingHasItsOrbitsColourAndEmptyPlotIsWhite) {
  // One Lagrange orbit: M₃ = I₃Ω₃ is its integral, so all its dots lie on
  // one horizontal line and the plot away from it stays white.
  const SectionResult section = Section({{1, 1, 1.5}, {0, 0, 1}}, 1, 200, 1.0);
  ASSERT_GT(section.CrossingCount(), 10);
  auto gl = CreateOffscreenContext();
  const auto font = std::make_shared<const Font>();
  // Dots 4 pt = 8 px across: the pixel at a dot's centre is inside it with
  // every multisample, and dots of the one orbit share its colour.
  const SectionFigure f =
      DrawSectionFigure(font, section, {.colour_by = SectionColouring::kOrbit, .dot = 4});
  const Image image = RasterizeDrawing(*gl, f.drawing, kDpi);
  const SectionCrossing& c = section.orbits[0].crossings[3];
  const Point p = f.DataToPoint(std::atan2(c.x[4], c.x[3]), 1.5 * c.x[2]);
  const Rgba8 expected = ToRgba8(OrbitColour(0, 1));  // the section's one orbit
  const Rgba8 got = image.At(static_cast<int>(p.x * kDpi / 72), static_cast<int>(p.y * kDpi / 72));
  // The 8-bit rounding of a colour mapped once: within 1 per channel.
  EXPECT_LE(std::abs(got.r - expected.r), 1);
  EXPECT_LE(std::abs(got.g - expected.g), 1);
  EXPECT_LE(std::abs(got.b - expected.b), 1);
  // A quarter of the plot's height above the line (M₃ spans a 10 % wide
  // range there, the line being its only value): no dot, white.
  const Rgba8 empty = image.At(static_cast<int>(p.x * kDpi / 72),
                               static_cast<int>((p.y - f.plot.height / 4) * kDpi / 72));
  EXPECT_EQ(empty.r, 255);
  EXPECT_EQ(empty.g, 255);
  EXPECT_EQ(empty.b, 255);
}

TEST(OrbitColour, EveryOrbitOfASectionHasAColourOfItsOwn) {
  // The README's sections draw 24 orbits; a palette of ten that cycled gave
  // orbits k and k + 10 one colour. Distinct in 8 bits for 24 and for 80
  // (the generic section's count), and up to ten orbits Tableau 10's blue
  // first (0.122, 0.467, 0.706 → 31, 119, 180).
  for (int n : {24, 80}) {
    std::set<std::tuple<int, int, int>> seen;
    for (int k = 0; k < n; ++k) {
      const Rgba8 c = ToRgba8(OrbitColour(k, n));
      EXPECT_TRUE(seen.insert({c.r, c.g, c.b}).second) << "orbit " << k << " of " << n;
    }
  }
  const Rgba8 first = ToRgba8(OrbitColour(0, 10));
  EXPECT_EQ(first.r, 31);
  EXPECT_EQ(first.g, 119);
  EXPECT_EQ(first.b, 180);
  // Orbits told apart by lightness too: neighbours in hue differ by 0.18 of
  // OKLab lightness (0.58 and 0.76), which is at least 25 steps of 8-bit luma.
  for (int k = 0; k + 1 < 24; ++k) {
    const Rgba8 a = ToRgba8(OrbitColour(k, 24)), b = ToRgba8(OrbitColour(k + 1, 24));
    const double luma_a = 0.2126 * a.r + 0.7152 * a.g + 0.0722 * a.b;
    const double luma_b = 0.2126 * b.r + 0.7152 * b.g + 0.0722 * b.b;
    EXPECT_GT(std::abs(luma_a - luma_b), 25) << k;
  }
}

TEST(SectionFigure, ColouredByMleTheDotHasTheColourBarsColourOfItsOrbit) {
  const SectionResult& section = Kovalevskaya();
  const SectionFigure f = DrawSectionFigure(std::make_shared<const Font>(), section,
                                            {.colour_by = SectionColouring::kMle});
  ASSERT_TRUE(f.scale);
  for (const DrawCommand& c : f.drawing.commands()) {
    const auto* dot = std::get_if<FillCircleCommand>(&c);
    if (dot == nullptr) continue;
    // Which orbit: the one whose projection of some crossing is this dot.
    bool found = false;
    for (const SectionOrbit& orbit : section.orbits) {
      const Colour colour(f.scale->ColourOf(orbit.orbit.indicators.mle));
      for (const SectionCrossing& x : orbit.crossings) {
        const Point p = f.DataToPoint(std::atan2(x.x[4], x.x[3]), x.x[2]);
        if (p.x == dot->centre.x && p.y == dot->centre.y) {
          found = true;
          EXPECT_EQ(dot->colour.r, colour.r);
          EXPECT_EQ(dot->colour.g, colour.g);
          EXPECT_EQ(dot->colour.b, colour.b);
        }
      }
    }
    EXPECT_TRUE(found);
  }
}

TEST(SectionFigure, RefusesUnknownCoordinatesAndAnEmptySection) {
  const auto font = std::make_shared<const Font>();
  SectionFigureOptions options;
  options.x = "theta";
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("theta"), std::string::npos) << error;
  EXPECT_THROW(DrawSectionFigure(font, Kovalevskaya(), options), RenderError);
  options = SectionFigureOptions();
  options.y = "phi";
  options.x = "phi";
  EXPECT_FALSE(options.IsValid(&error));
  // A plane no state reaches (Γ₃ = 2, beyond the unit sphere): no crossing.
  SectionOptions none;
  none.samples = 2;
  none.orbit.indicators.time = 20;
  none.plane.offset = 2;
  EXPECT_THROW(DrawSectionFigure(font, ComputeSection(none)), RenderError);
}

TEST(SectionFigure, OtherProjectionsUseTheirOwnRange) {
  const SectionResult& section = Kovalevskaya();
  const SectionFigure f =
      DrawSectionFigure(std::make_shared<const Font>(), section, {.x = "gamma_1", .y = "omega_3"});
  // |Γ| = 1: the range of Γ₁ lies within [−1, 1], widened by 4 % of itself.
  EXPECT_GE(f.x_min, -1.1);
  EXPECT_LE(f.x_max, 1.1);
  double lo = INFINITY, hi = -INFINITY;
  for (const SectionOrbit& orbit : section.orbits) {
    for (const SectionCrossing& c : orbit.crossings) {
      lo = std::min(lo, c.x[2]);
      hi = std::max(hi, c.x[2]);
    }
  }
  EXPECT_DOUBLE_EQ(f.y_min, lo - 0.04 * (hi - lo));
  EXPECT_DOUBLE_EQ(f.y_max, hi + 0.04 * (hi - lo));
}

}  // namespace
}  // namespace atlas
