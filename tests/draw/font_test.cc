#include "draw/font.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "draw/render_error.h"

namespace atlas {
namespace {

int Ink(const TextBitmap& b) {
  return static_cast<int>(std::count_if(b.coverage.begin(), b.coverage.end(),
                                        [](std::uint8_t c) { return c > 0; }));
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

TEST(Font, DrawsGreekLettersAndSubscripts) {
  const Font font;
  // Each of these must have its own glyph with ink: Ω Γ μ λ ⟨ ⟩ and the
  // subscripts ₁ ₂ ₃ used in the axis labels.
  for (const char* text : {"\u03a9", "\u0393", "\u03bc", "\u03bb", "\u27e8", "\u27e9", "\u2081",
                           "\u2082", "\u2083", "\u2212"}) {
    const TextBitmap b = font.Rasterize(text, 20);
    EXPECT_GT(Ink(b), 5) << text;
  }
}

TEST(Font, AntiAliasedCoverageHasIntermediateLevels) {
  // Anti-aliasing means edge pixels are partly covered: some coverage values
  // lie strictly between 0 and 255.
  const TextBitmap b = Font().Rasterize("I\u2083/I\u2081 Kovalevskaya", 16);
  const int partial = static_cast<int>(std::count_if(
      b.coverage.begin(), b.coverage.end(), [](std::uint8_t c) { return c > 20 && c < 235; }));
  EXPECT_GT(partial, 20);
}

TEST(Font, LineHeightDoesNotDependOnTheLetters) {
  const Font font;
  // One size, one box height and baseline, so labels line up.
  const TextBitmap a = font.Rasterize("a", 15), g = font.Rasterize("\u03a9g\u2083", 15);
  EXPECT_EQ(a.height, g.height);
  EXPECT_EQ(a.baseline, g.baseline);
  // Wider text is wider: "aaaa" spans four times the width of "a", within
  // ±1 px per glyph (each advance is rounded to whole pixels): ±4.
  EXPECT_NEAR(font.MeasureWidth("aaaa", 15), 4 * font.MeasureWidth("a", 15), 4);
}

TEST(Font, MissingGlyphAndBadUtf8AreClearErrors) {
  const Font font;
  try {
    font.Rasterize("x\ue000y", 12);  // a private-use code point: no glyph
    FAIL() << "expected a RenderError";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("U+E000"), std::string::npos) << e.what();
  }
  EXPECT_THROW(font.Rasterize("bad \xff byte", 12), RenderError);
  EXPECT_THROW(font.Rasterize("cut \xce", 12), RenderError);  // a lead byte without its tail
}

}  // namespace
}  // namespace atlas
