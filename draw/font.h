// Text rasterised with FreeType into anti-aliased 8-bit coverage bitmaps.
// Strings are UTF-8, so Greek letters and Unicode subscripts (Ω, Γ, μ, I₂/I₁)
// come straight from the font; DejaVu Sans (fonts-dejavu-core) has them all.
// Pen positions are rounded to whole pixels and pairs are kerned where the
// font has a kerning table. Every bitmap of one size has the same height
// (the font's ascender to descender), so labels of one size line up whatever
// their letters.
//
//   atlas::Font font;                                  // DejaVu Sans
//   atlas::TextBitmap label = font.Rasterize("I₃/I₁", 16);
//   // label.coverage[y * label.width + x] ∈ 0…255
#ifndef ATLAS_DRAW_FONT_H_
#define ATLAS_DRAW_FONT_H_

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace atlas {

inline constexpr const char* kDefaultFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

struct TextBitmap {
  int width = 0, height = 0;
  int baseline = 0;                    // rows from the top to the baseline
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

  // `text` at `pixel_size` (the em height in pixels). Throws RenderError for
  // invalid UTF-8 or a character the font has no glyph for.
  TextBitmap Rasterize(std::string_view text, int pixel_size) const;
  // Width in pixels of Rasterize(text, pixel_size), without drawing.
  int MeasureWidth(std::string_view text, int pixel_size) const;

 private:
  struct Impl;
  std::string path_;
  std::unique_ptr<Impl> impl_;
};

namespace internal {
// Decodes UTF-8; throws RenderError on a malformed sequence.
std::u32string DecodeUtf8(std::string_view text);
}  // namespace internal

}  // namespace atlas

#endif  // ATLAS_DRAW_FONT_H_
