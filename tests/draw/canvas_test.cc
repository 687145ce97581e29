#include "draw/canvas.h"

#include <cstdlib>

#include <gtest/gtest.h>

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

TEST_F(CanvasTest, TextInkLiesInsideItsBox) {
  Canvas canvas(*gl_, 240, 80);
  canvas.Clear(kWhite);
  const Rect box = canvas.DrawText(font_, "Kovalevskaya (2,2,1)", {20, 50}, {.pixel_size = 16});
  EXPECT_EQ(box.x, 20);  // left-aligned on the anchor
  const Image image = canvas.ReadImage();
  int ink_inside = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const bool inside = box.Contains({x + 0.5f, y + 0.5f});
      if (!IsWhite(image.At(x, y))) {
        EXPECT_TRUE(inside) << "ink outside the text box at " << x << "," << y;
        ++ink_inside;
      }
    }
  }
  EXPECT_GT(ink_inside, 150);  // twenty glyphs at 16 px leave plenty of ink
}

TEST_F(CanvasTest, VerticalTextRunsUpwardsInATransposedBox) {
  Canvas canvas(*gl_, 80, 200);
  canvas.Clear(kWhite);
  const TextStyle across{.pixel_size = 16, .h_align = HAlign::kCenter, .v_align = VAlign::kMiddle};
  TextStyle up = across;
  up.vertical = true;
  const Rect flat = canvas.TextBox(font_, "I\u2083/I\u2081", {40, 100}, across);
  const Rect box = canvas.DrawText(font_, "I\u2083/I\u2081", {40, 100}, up);
  EXPECT_EQ(box.width, flat.height);
  EXPECT_EQ(box.height, flat.width);
  // Centred on the anchor within half a pixel of rounding.
  EXPECT_NEAR(box.x + box.width / 2, 40, 0.5 + 1e-6);
  EXPECT_NEAR(box.y + box.height / 2, 100, 0.5 + 1e-6);
  // "I" comes first and so sits at the bottom: the lowest ink row belongs to
  // a tall stroke, and ink exists in the bottom quarter of the box.
  const Image image = canvas.ReadImage();
  int bottom_ink = 0;
  for (int y = static_cast<int>(box.bottom() - box.height / 4); y < box.bottom(); ++y) {
    for (int x = static_cast<int>(box.x); x < box.right(); ++x) bottom_ink += !IsWhite(image.At(x, y));
  }
  EXPECT_GT(bottom_ink, 5);
}

TEST_F(CanvasTest, BadSizeIsAClearError) {
  EXPECT_THROW(Canvas(*gl_, 0, 10), RenderError);
  EXPECT_THROW(Canvas(*gl_, 100000, 10), RenderError);  // beyond any renderbuffer limit
}

}  // namespace
}  // namespace atlas
