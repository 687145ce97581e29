#include "figures/sphere_plot.h"

#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>

#include "draw/render_error.h"

namespace atlas {
namespace {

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
    arc.push_back(Vec3(sign * std::cos(s) * std::cos(0.3), std::sin(s) * std::cos(0.3), std::sin(0.3)));
  }
  return arc;
}

TEST(SpherePlot, ProjectionFacesTheViewer) {
  const SpherePlotOptions o = FrontView();
  const SphereProjection front = ProjectOnSphere(Vec3(1, 0, 0), o);
  const SphereProjection back = ProjectOnSphere(Vec3(-1, 0, 0), o);
  EXPECT_DOUBLE_EQ(front.depth, 1);
  EXPECT_DOUBLE_EQ(back.depth, -1);
  // Both poles of the view axis land on the same pixel, the centre.
  EXPECT_FLOAT_EQ(front.pixel.x, back.pixel.x);
  EXPECT_FLOAT_EQ(front.pixel.y, back.pixel.y);
  // e₂ lies right of the centre and e₃ above it, one radius away.
  const SphereProjection e2 = ProjectOnSphere(Vec3(0, 1, 0), o);
  const SphereProjection e3 = ProjectOnSphere(Vec3(0, 0, 1), o);
  EXPECT_GT(e2.pixel.x, front.pixel.x);
  EXPECT_FLOAT_EQ(e2.pixel.y, front.pixel.y);
  EXPECT_LT(e3.pixel.y, front.pixel.y);
  EXPECT_FLOAT_EQ(e2.pixel.x - front.pixel.x, front.pixel.y - e3.pixel.y);
}

TEST(SpherePlot, NearOrbitIsDrawnInItsTimeColourAndTheFarOneIsVeiled) {
  auto gl = CreateOffscreenContext();
  const Font font;
  const SpherePlotOptions o = FrontView();
  // The middle of the arc, s = 0.05 (index 117 of 200), clear of the
  // meridian through s = 0.
  const int k = 117;
  const Vec3 probe = Arc(1)[k];
  const SphereProjection p = ProjectOnSphere(probe, o);
  const int px = static_cast<int>(std::floor(p.pixel.x)), py = static_cast<int>(std::floor(p.pixel.y));

  const Image near = RenderPoissonSphere(*gl, font, {.gamma = Arc(1), .staude_axes = {}, .title = "near"}, o);
  // The line is 2.2 px wide, so the pixel under its centre line is wholly
  // covered by the segment at k; neighbouring segments differ from it by at
  // most one table step of viridis (0.8/200 of the map): 2 bytes at most.
  const Rgba8 expected = ToRgba8(Viridis().Map(0.1 + 0.8 * k / 200.0));
  const Rgba8 got = near.At(px, py);
  EXPECT_LE(std::abs(got.r - expected.r), 2);
  EXPECT_LE(std::abs(got.g - expected.g), 2);
  EXPECT_LE(std::abs(got.b - expected.b), 2);

  // The mirror arc on the far side projects to the same pixels but is drawn
  // faded and behind the veil: at least a third of the way to white.
  const Image far = RenderPoissonSphere(*gl, font, {.gamma = Arc(-1), .staude_axes = {}, .title = "far"}, o);
  const Rgba8 veiled = far.At(px, py);
  EXPECT_GT(veiled.r, expected.r + (255 - expected.r) / 3);
  EXPECT_GT(veiled.b, expected.b + (255 - expected.b) / 3);
}

TEST(SpherePlot, BadInputIsAClearError) {
  auto gl = CreateOffscreenContext();
  const Font font;
  SpherePlotData data{.gamma = {Vec3(1, 0, 0), Vec3(NAN, 0, 0)}, .staude_axes = {}, .title = "x"};
  EXPECT_THROW(RenderPoissonSphere(*gl, font, data), RenderError);
  SpherePlotOptions tiny;
  tiny.size = 50;
  EXPECT_THROW(RenderPoissonSphere(*gl, font, {}, tiny), RenderError);
}

}  // namespace
}  // namespace atlas
