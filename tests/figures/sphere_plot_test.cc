#include "figures/sphere_plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "draw/raster.h"
#include "draw/render_error.h"
#include "tests/figures/drawing_texts.h"

namespace atlas {
namespace {

constexpr double kDpi = 144;  // 2 px per pt

// Looking along −e₁ (azimuth 0, elevation 0): e₂ points right, e₃ up.
SpherePlotOptions FrontView() {
  SpherePlotOptions options;
  options.azimuth_deg = 0;
  options.elevation_deg = 0;
  return options;
}

// A small circle at latitude 0.3 rad, s ∈ [−0.3, 0.3], on the near (sign +1)
// or far (sign −1) side of the sphere.
std::vector<Vec3> Arc(double sign) {
  std::vector<Vec3> arc;
  for (int k = 0; k <= 200; ++k) {
    const double s = -0.3 + 0.6 * k / 200;
    arc.push_back(
        Vec3(sign * std::cos(s) * std::cos(0.3), std::sin(s) * std::cos(0.3), std::sin(0.3)));
  }
  return arc;
}

TEST(SpherePlot, ProjectionFacesTheViewer) {
  const SpherePlotOptions o = FrontView();
  const SphereProjection front = ProjectOnSphere(Vec3(1, 0, 0), o);
  const SphereProjection back = ProjectOnSphere(Vec3(-1, 0, 0), o);
  EXPECT_DOUBLE_EQ(front.depth, 1);
  EXPECT_DOUBLE_EQ(back.depth, -1);
  EXPECT_FLOAT_EQ(front.pixel.x, back.pixel.x);
  EXPECT_FLOAT_EQ(front.pixel.y, back.pixel.y);
  const SphereProjection e2 = ProjectOnSphere(Vec3(0, 1, 0), o);
  const SphereProjection e3 = ProjectOnSphere(Vec3(0, 0, 1), o);
  EXPECT_GT(e2.pixel.x, front.pixel.x);
  EXPECT_FLOAT_EQ(e2.pixel.y, front.pixel.y);
  EXPECT_LT(e3.pixel.y, front.pixel.y);
  EXPECT_FLOAT_EQ(e2.pixel.x - front.pixel.x, front.pixel.y - e3.pixel.y);
}

TEST(SpherePlot, NearOrbitIsDrawnInItsTimeColourAndTheFarOneIsVeiled) {
  auto gl = CreateOffscreenContext();
  const auto font = std::make_shared<const Font>();
  const SpherePlotOptions o = FrontView();
  // The middle of the arc, s = 0.05 (index 117 of 200), clear of the
  // meridian through s = 0.
  const int k = 117;
  const SphereProjection p = ProjectOnSphere(Arc(1)[k], o);
  const int px = static_cast<int>(std::floor(p.pixel.x * kDpi / 72));
  const int py = static_cast<int>(std::floor(p.pixel.y * kDpi / 72));
  const Image near = RasterizeDrawing(
      *gl,
      DrawPoissonSphere(font, {.gamma = Arc(1), .duration = 10, .staude_axes = {}, .title = "near"},
                        o),
      kDpi);
  // The line is 0.9 pt = 1.8 px wide, so the pixel under its centre line is
  // mostly covered by the segment at k; neighbouring segments differ from it
  // by at most one table step of viridis (0.8/200 of the map), and a quarter
  // of the pixel's samples may see the veiled sphere behind: within 12 bytes.
  const Rgba8 expected = ToRgba8(OrbitTimeColour(k / 200.0));
  const Rgba8 got = near.At(px, py);
  EXPECT_LE(std::abs(got.r - expected.r), 12);
  EXPECT_LE(std::abs(got.g - expected.g), 12);
  EXPECT_LE(std::abs(got.b - expected.b), 12);
  // The mirror arc on the far side projects to the same pixels but is drawn
  // faded and behind the veil: at least a third of the way to white.
  const Image far = RasterizeDrawing(
      *gl,
      DrawPoissonSphere(font, {.gamma = Arc(-1), .duration = 10, .staude_axes = {}, .title = "far"},
                        o),
      kDpi);
  const Rgba8 veiled = far.At(px, py);
  EXPECT_GT(veiled.r, expected.r + (255 - expected.r) / 3);
  EXPECT_GT(veiled.b, expected.b + (255 - expected.b) / 3);
}

TEST(SpherePlot, HasATimeColourBarFromZeroToT) {
  const auto font = std::make_shared<const Font>();
  const Drawing d =
      DrawPoissonSphere(font, {.gamma = Arc(1), .duration = 200, .staude_axes = {}, .title = "t"});
  EXPECT_TRUE(testing::HasText(d, "time t of \u0393(t)"));
  for (const char* tick : {"0", "50", "100", "150", "200"})
    EXPECT_TRUE(testing::HasText(d, tick)) << tick;
  for (const testing::DrawnText& t : testing::TextsOf(d)) EXPECT_GE(t.size, 7.0) << t.text;
}

TEST(SpherePlot, BadInputIsAClearError) {
  const auto font = std::make_shared<const Font>();
  SpherePlotData data{
      .gamma = {Vec3(1, 0, 0), Vec3(NAN, 0, 0)}, .duration = 1, .staude_axes = {}, .title = "x"};
  EXPECT_THROW(DrawPoissonSphere(font, data), RenderError);
  SpherePlotOptions tiny;
  tiny.size = 50;
  EXPECT_THROW(DrawPoissonSphere(font, {}, tiny), RenderError);
}

}  // namespace
}  // namespace atlas
