// Text through FreeType: a line laid out once, resolution-independent, then
// drawn by any backend at any scale. Layout uses the font's design metrics
// (unhinted advances and kerning), so a line is exactly as wide in the PNG at
// 300 dpi as in the PDF: a label placed clear of another in points stays
// clear in every output. Strings are UTF-8; DejaVu Sans (fonts-dejavu-core)
// has every Greek letter, subscript and sign the figures use (Ω Γ μ ⟨λ⟩ I₂/I₁ −).
//
//   auto font = std::make_shared<const atlas::Font>();   // DejaVu Sans
//   atlas::TextRun run = font->Layout("I₃/I₁", 8.0);     // 8 pt
//   double width_pt = run.advance;
//   atlas::TextBitmap bitmap = font->Rasterize(run, 300.0 / 72, 0.0);   // at 300 dpi
#ifndef ATLAS_DRAW_FONT_H_
#define ATLAS_DRAW_FONT_H_

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

struct FT_FaceRec_;  // FreeType's face, for the vector backend

namespace atlas {

inline constexpr const char* kDefaultFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

// One glyph of a line: the font's glyph index and its pen position.
struct PlacedGlyph {
  unsigned index = 0;
  double x = 0;  // from the line's origin, in the units of the size
};

// A line of text at one size (any unit: points in a Drawing). The line's box
// runs from the origin on the baseline to `advance` along it, and from
// `ascent` above the baseline to `descent` below it — the font's ascender and
// descender, the same for every line of this size, so labels line up
// whatever their letters.
struct TextRun {
  std::string text;
  double size = 0;
  double advance = 0;
  double ascent = 0, descent = 0;
  std::vector<PlacedGlyph> glyphs;
  double height() const { return ascent + descent; }
};

// An 8-bit coverage raster of a line; the line's origin (baseline start) is
// at pixel position (origin_x, origin_y) of the bitmap.
struct TextBitmap {
  int width = 0, height = 0;
  int origin_x = 0, origin_y = 0;
  std::vector<std::uint8_t> coverage;  // width × height, rows top first
};

class Font {
 public:
  // Throws RenderError naming the path if the file is missing or is not a
  // font FreeType can read.
  explicit Font(const std::string& path = kDefaultFontPath);
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  const std::string& path() const { return path_; }

  // `text` at `size`. Throws RenderError for invalid UTF-8 or a character
  // the font has no glyph for (naming it, e.g. U+E000).
  TextRun Layout(std::string_view text, double size) const;
  double MeasureWidth(std::string_view text, double size) const {
    return Layout(text, size).advance;
  }

  // The run drawn at `scale` pixels per unit of its size, anti-aliased, with
  // the origin `subpixel_x` ∈ [0, 1) of a pixel right of pixel origin_x, so
  // that every glyph lands where the layout put it. Light hinting (vertical
  // only) keeps small text crisp without moving anything sideways.
  TextBitmap Rasterize(const TextRun& run, double scale, double subpixel_x = 0) const;

  // A FreeType face of this font for backends that draw the glyphs
  // themselves (cairo), separate from the one the raster uses; it lives as
  // long as the Font. Not thread-safe, like the rest of the class.
  FT_FaceRec_* face() const;

 private:
  struct Impl;
  std::string path_;
  std::unique_ptr<Impl> impl_;
};

// `text` broken at spaces into lines of at most `width` at `size`, each as
// full as it can be (the lines joined by single spaces give `text` back).
// A space inside parentheses, beside "=" or before "%" does not break, so
// that "μ = (1, 0, 0)" and "95 %" stay whole; a piece wider than `width`
// that has no break is a line of its own, wider than `width` — the caller
// measures the lines it gets.
std::vector<std::string> WrapText(const Font& font, std::string_view text, double size,
                                  double width);

namespace internal {
// Decodes UTF-8; throws RenderError on a malformed sequence.
std::u32string DecodeUtf8(std::string_view text);
}  // namespace internal

}  // namespace atlas

#endif  // ATLAS_DRAW_FONT_H_
