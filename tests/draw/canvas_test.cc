#include "draw/canvas.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "draw/drawing.h"
#include "draw/raster.h"
#include "draw/render_error.h"

namespace atlas {
namespace {

// Resolved multisample colours and 8-bit conversion may differ from the
// exact rounding by one step; nothing else may.
constexpr int kByteTolerance = 1;

void ExpectPixel(const Image& image, int x, int y, Rgba8 expected) {
  const Rgba8 p = image.At(x, y);
  EXPECT_LE(std::abs(p.r - expected.r), kByteTolerance) << "at " << x << "," << y;
  EXPECT_LE(std::abs(p.g - expected.g), kByteTolerance) << "at " << x << "," << y;
  EXPECT_LE(std::abs(p.b - expected.b), kByteTolerance) << "at " << x << "," << y;
}

bool IsWhite(Rgba8 p) { return p.r == 255 && p.g == 255 && p.b == 255; }

class CanvasTest : public ::testing::Test {
 protected:
  std::unique_ptr<OffscreenContext> gl_ = CreateOffscreenContext();
  Font font_;
};

TEST_F(CanvasTest, FilledRectangleCoversExactlyItsPixels) {
  Canvas canvas(*gl_, 64, 48);
  canvas.Clear(kWhite);
  const Rgb colour = Viridis().Map(0.3);
  canvas.FillRect({10, 12, 20, 8}, Colour(colour));  // pixels x 10…29, y 12…19
  const Image image = canvas.ReadImage();
  // Pixel-aligned edges: every sample of an inside pixel is covered, so the
  // inside is the colour exactly and the outside untouched — no blur.
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 64; ++x) {
      const bool inside = x >= 10 && x < 30 && y >= 12 && y < 20;
      if (inside) {
        ExpectPixel(image, x, y, ToRgba8(colour));
      } else {
        EXPECT_TRUE(IsWhite(image.At(x, y))) << "at " << x << "," << y;
      }
    }
  }
}

TEST_F(CanvasTest, HalfCoveredEdgePixelBlendsHalfway) {
  Canvas canvas(*gl_, 16, 16);
  ASSERT_GE(canvas.samples(), 4) << "llvmpipe offers 4× multisampling";
  canvas.Clear(kWhite);
  // A black rectangle whose left edge runs down the middle of column 4. The
  // standard 4× pattern that llvmpipe uses puts samples at x offsets 0.375,
  // 0.875, 0.125 and 0.625: two lie right of 0.5 and are covered, so the
  // pixel is half black, 255·(1 − 2/4) = 127.5 → 127 or 128.
  canvas.FillRect({4.5f, 2, 8, 10}, kBlack);
  const Image image = canvas.ReadImage();
  EXPECT_NEAR(image.At(4, 6).r, 127.5, 0.5 + kByteTolerance);
  EXPECT_EQ(image.At(5, 6).r, 0);
  EXPECT_EQ(image.At(3, 6).r, 255);
}

TEST_F(CanvasTest, CoverageBitmapBlendsItsColourByCoverage) {
  Canvas canvas(*gl_, 16, 16);
  canvas.Clear(kWhite);
  // A 3 × 2 bitmap: full, half and no coverage on the top row.
  TextBitmap bitmap;
  bitmap.width = 3;
  bitmap.height = 2;
  bitmap.coverage = {255, 128, 0, 255, 255, 255};
  canvas.DrawCoverage(bitmap, {5, 7}, kBlack, false);
  const Image image = canvas.ReadImage();
  EXPECT_EQ(image.At(5, 7).r, 0);                      // full: black
  EXPECT_NEAR(image.At(6, 7).r, 127, kByteTolerance);  // 255·(1 − 128/255) = 127
  EXPECT_EQ(image.At(7, 7).r, 255);                    // none: the white underneath
  EXPECT_EQ(image.At(7, 8).r, 0);
  EXPECT_EQ(image.At(8, 7).r, 255);  // outside the bitmap
}

TEST_F(CanvasTest, VerticalCoverageIsTurnedAnticlockwise) {
  Canvas canvas(*gl_, 16, 16);
  canvas.Clear(kWhite);
  // One covered pixel at the bitmap's top-left (its first column, the start
  // of a line of text): turned anticlockwise it lands at the box's
  // bottom-left, so reading upwards starts at the bottom.
  TextBitmap bitmap;
  bitmap.width = 4;
  bitmap.height = 2;
  bitmap.coverage = {255, 0, 0, 0, 0, 0, 0, 0};
  canvas.DrawCoverage(bitmap, {3, 5}, kBlack, true);  // box 2 wide, 4 tall
  const Image image = canvas.ReadImage();
  EXPECT_EQ(image.At(3, 8).r, 0);
  for (auto [x, y] : {std::pair{3, 5}, {4, 5}, {4, 8}, {3, 6}}) {
    EXPECT_EQ(image.At(x, y).r, 255) << x << "," << y;
  }
}

TEST(RasterizeDrawing, VerticalTextKeepsTheFractionOfAPixelAlongItsLine) {
  // "I" reading upwards at 144 dpi (2 px per pt), its origin at y = 30 pt
  // and at 30.2 pt: the second lies 0.4 px lower, and so must its ink (the
  // outline is shifted, not the line snapped to a whole pixel, which would
  // move it by 0 or 1 px: a subscript drawn as a piece of its own would then
  // stand up to a pixel off its line).
  auto gl = CreateOffscreenContext();
  const auto font = std::make_shared<const Font>();
  auto ink_centre_y = [&](float y) {
    Drawing d(40, 60);
    d.FillRect({0, 0, 40, 60}, kWhite);
    d.DrawText(font, "I", {20, y}, {.size = 20, .vertical = true});
    const Image image = RasterizeDrawing(*gl, d, 144);
    double ink = 0, moment = 0;
    for (int py = 0; py < image.height(); ++py) {
      for (int px = 0; px < image.width(); ++px) {
        const double k = 255 - image.At(px, py).r;
        ink += k;
        moment += k * (py + 0.5);
      }
    }
    return moment / ink;
  };
  // The anti-aliased outline's centroid follows its shift to a few
  // hundredths of a pixel; 0.1 px is far below the 0.4 px a snap would lose.
  EXPECT_NEAR(ink_centre_y(30.2f) - ink_centre_y(30.0f), 0.4, 0.1);
}

TEST_F(CanvasTest, ImageIsStretchedWithSharpCells) {
  Canvas canvas(*gl_, 40, 20);
  canvas.Clear(kWhite);
  Image cells(2, 1);
  cells.Set(0, 0, {255, 0, 0, 255});
  cells.Set(1, 0, {0, 0, 255, 255});
  canvas.DrawImage(cells, {0, 0, 40, 20});  // each cell 20 × 20 pixels
  const Image image = canvas.ReadImage();
  // Nearest-neighbour: pure colours right up to the cell edge at x = 20.
  EXPECT_EQ(image.At(19, 10), (Rgba8{255, 0, 0, 255}));
  EXPECT_EQ(image.At(20, 10), (Rgba8{0, 0, 255, 255}));
  EXPECT_EQ(image.At(0, 0), (Rgba8{255, 0, 0, 255}));
  EXPECT_EQ(image.At(39, 19), (Rgba8{0, 0, 255, 255}));
}

TEST_F(CanvasTest, BadSizeIsAClearError) {
  EXPECT_THROW(Canvas(*gl_, 0, 10), RenderError);
  EXPECT_THROW(Canvas(*gl_, 100000, 10), RenderError);  // beyond any renderbuffer limit
}

}  // namespace
}  // namespace atlas
