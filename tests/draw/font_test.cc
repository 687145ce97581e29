#include "draw/font.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "draw/render_error.h"

namespace atlas {
namespace {

int Ink(const TextBitmap& b) {
  return static_cast<int>(
      std::count_if(b.coverage.begin(), b.coverage.end(), [](std::uint8_t c) { return c > 0; }));
}

TEST(Font, MissingFontIsAClearError) {
  try {
    Font font("/no/such/dir/Missing.ttf");
    FAIL() << "expected a RenderError";
  } catch (const RenderError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("/no/such/dir/Missing.ttf"), std::string::npos) << message;
    EXPECT_NE(message.find("cannot open"), std::string::npos) << message;
  }
}

TEST(Font, NonFontFileIsAClearError) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("atlas_not_a_font_" + std::to_string(::getpid()));
  std::ofstream(path) << "plain text, not a TrueType file";
  try {
    Font font(path.string());
    FAIL() << "expected a RenderError";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("not a font"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(Font, DrawsGreekLettersSubscriptsAndTheMinusSign) {
  const Font font;
  // Each of these must have its own glyph with ink: Ω Γ μ λ ⟨ ⟩ δ θ, the
  // subscripts ₀ ₁ ₂ ₃, the minus sign, the en dash and the superscript ².
  for (const char* text :
       {"\u03a9", "\u0393", "\u03bc", "\u03bb", "\u27e8", "\u27e9", "\u03b4", "\u03b8", "\u2080",
        "\u2081", "\u2082", "\u2083", "\u2212", "\u2013", "\u00b2"}) {
    const TextBitmap b = font.Rasterize(font.Layout(text, 20), 1.0);
    EXPECT_GT(Ink(b), 5) << text;
  }
}

TEST(Font, AntiAliasedCoverageHasIntermediateLevels) {
  // Anti-aliasing means edge pixels are partly covered: some coverage values
  // lie strictly between 0 and 255.
  const Font font;
  const TextBitmap b = font.Rasterize(font.Layout("I\u2083/I\u2081 Kovalevskaya", 16), 1.0);
  const int partial = static_cast<int>(std::count_if(
      b.coverage.begin(), b.coverage.end(), [](std::uint8_t c) { return c > 20 && c < 235; }));
  EXPECT_GT(partial, 20);
}

TEST(Font, LayoutIsResolutionFreeAndLinearInSize) {
  const Font font;
  // One size, one ascent and descent whatever the letters, so labels line up.
  const TextRun a = font.Layout("a", 7), g = font.Layout("\u03a9g\u2083", 7);
  EXPECT_EQ(a.ascent, g.ascent);
  EXPECT_EQ(a.descent, g.descent);
  // Design-unit advances: "aaaa" is exactly four "a" (no kerning between
  // equal letters in DejaVu Sans), and twice the size is twice as wide.
  EXPECT_DOUBLE_EQ(font.MeasureWidth("aaaa", 7), 4 * font.MeasureWidth("a", 7));
  EXPECT_DOUBLE_EQ(font.MeasureWidth("I\u2082/I\u2081", 14),
                   2 * font.MeasureWidth("I\u2082/I\u2081", 7));
  // DejaVu Sans: ascender 1901, descender −483 of 2048 units per em.
  EXPECT_NEAR(a.ascent, 7.0 * 1901 / 2048, 1e-12);
  EXPECT_NEAR(a.descent, 7.0 * 483 / 2048, 1e-12);
}

TEST(Font, RasterInkFollowsTheLayoutAtEveryScale) {
  const Font font;
  const TextRun run = font.Layout("Kovalevskaya", 7);
  // The ink's extent in points, at 72, 300 and 600 dpi.
  std::vector<std::pair<double, double>> extents;
  for (double scale : {1.0, 300.0 / 72, 600.0 / 72}) {
    const TextBitmap b = font.Rasterize(run, scale);
    int left = b.width, right = 0;
    for (int y = 0; y < b.height; ++y) {
      for (int x = 0; x < b.width; ++x) {
        if (b.coverage[static_cast<std::size_t>(y) * b.width + x] > 0) {
          left = std::min(left, x);
          right = std::max(right, x + 1);
        }
      }
    }
    // Within the line's box (less its outer side bearings): never wider.
    EXPECT_LE((right - left) / scale, run.advance + 1 / scale) << scale;
    extents.push_back({(left - b.origin_x) / scale, (right - b.origin_x) / scale});
  }
  // Glyphs land where the layout put them whatever the resolution: the ink
  // starts and ends at the same place in points, within a pixel of 72 dpi
  // (anti-aliased edges) of the finest raster.
  for (const auto& [left, right] : extents) {
    EXPECT_NEAR(left, extents.back().first, 1.0);
    EXPECT_NEAR(right, extents.back().second, 1.0);
  }
}

TEST(Font, MissingGlyphAndBadUtf8AreClearErrors) {
  const Font font;
  try {
    font.Layout("x\ue000y", 12);  // a private-use code point: no glyph
    FAIL() << "expected a RenderError";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("U+E000"), std::string::npos) << e.what();
  }
  EXPECT_THROW(font.Layout("bad \xff byte", 12), RenderError);
  EXPECT_THROW(font.Layout("cut \xce", 12), RenderError);  // a lead byte without its tail
}

TEST(Font, WrapsAtSpacesButNotInsideParenthesesOrBesideSigns) {
  const Font font;
  const std::string title = "Largest Lyapunov exponent, \u03bc = (1, 0, 0)";
  // Room for exactly the first three words: the μ goes to a line of its own.
  const double three_words = font.MeasureWidth("Largest Lyapunov exponent,", 8);
  EXPECT_EQ(WrapText(font, title, 8, three_words),
            (std::vector<std::string>{"Largest Lyapunov exponent,", "\u03bc = (1, 0, 0)"}));
  // A hair less: "exponent," no longer fits beside the first two.
  EXPECT_EQ(WrapText(font, title, 8, three_words - 0.01),
            (std::vector<std::string>{"Largest Lyapunov", "exponent, \u03bc = (1, 0, 0)"}));
  // No room at all: every piece on its own, and "μ = (1, 0, 0)" and "95 %"
  // are one piece each (wider than the room: the caller sees it).
  EXPECT_EQ(WrapText(font, title, 8, 1),
            (std::vector<std::string>{"Largest", "Lyapunov", "exponent,", "\u03bc = (1, 0, 0)"}));
  EXPECT_EQ(WrapText(font, "95 % interval (of 16 samples)", 7, 1),
            (std::vector<std::string>{"95 %", "interval", "(of 16 samples)"}));
  // Room enough: the text as it is.
  EXPECT_EQ(WrapText(font, title, 8, 1000), (std::vector<std::string>{title}));
}

}  // namespace
}  // namespace atlas
