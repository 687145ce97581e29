#include "draw/font.h"

#include <ft2build.h>
#include FT_FREETYPE_H
#include FT_OUTLINE_H

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>

#include "draw/render_error.h"

namespace atlas {

namespace internal {

std::u32string DecodeUtf8(std::string_view text) {
  std::u32string out;
  for (std::size_t k = 0; k < text.size();) {
    const unsigned char lead = static_cast<unsigned char>(text[k]);
    int extra = 0;
    char32_t code = 0;
    if (lead < 0x80) {
      code = lead;
    } else if ((lead & 0xE0) == 0xC0) {
      extra = 1;
      code = lead & 0x1F;
    } else if ((lead & 0xF0) == 0xE0) {
      extra = 2;
      code = lead & 0x0F;
    } else if ((lead & 0xF8) == 0xF0) {
      extra = 3;
      code = lead & 0x07;
    } else {
      throw RenderError("text: invalid UTF-8 lead byte in '" + std::string(text) + "'");
    }
    if (k + extra >= text.size() && extra > 0) {
      throw RenderError("text: truncated UTF-8 sequence in '" + std::string(text) + "'");
    }
    for (int e = 1; e <= extra; ++e) {
      const unsigned char next = static_cast<unsigned char>(text[k + e]);
      if ((next & 0xC0) != 0x80) {
        throw RenderError("text: invalid UTF-8 continuation byte in '" + std::string(text) + "'");
      }
      code = (code << 6) | (next & 0x3F);
    }
    out.push_back(code);
    k += extra + 1;
  }
  return out;
}

}  // namespace internal

struct Font::Impl {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  // A face of its own for the vector backend: cairo sets the size and the
  // transform of the faces it draws with and leaves them so, which must not
  // reach the raster glyphs drawn from `face`.
  FT_Face vector_face = nullptr;
  ~Impl() {
    if (vector_face != nullptr) FT_Done_Face(vector_face);
    if (face != nullptr) FT_Done_Face(face);
    if (library != nullptr) FT_Done_FreeType(library);
  }
};

Font::Font(const std::string& path) : path_(path), impl_(std::make_unique<Impl>()) {
  if (FT_Init_FreeType(&impl_->library) != 0) throw RenderError("FreeType: cannot initialise");
  const FT_Error status = FT_New_Face(impl_->library, path.c_str(), 0, &impl_->face);
  if (status == FT_Err_Cannot_Open_Resource) {
    throw RenderError("font '" + path +
                      "': cannot open the file (is fonts-dejavu-core installed?)");
  }
  if (status != 0) {
    throw RenderError("font '" + path + "': not a font FreeType can read (error " +
                      std::to_string(status) + ")");
  }
  if (!FT_IS_SCALABLE(impl_->face)) {
    throw RenderError("font '" + path + "': not a scalable (outline) font");
  }
}

Font::~Font() = default;

FT_FaceRec_* Font::face() const {
  if (impl_->vector_face == nullptr &&
      FT_New_Face(impl_->library, path_.c_str(), 0, &impl_->vector_face) != 0) {
    throw RenderError("font '" + path_ + "': cannot open a second face for the vector backend");
  }
  return impl_->vector_face;
}

TextRun Font::Layout(std::string_view text, double size) const {
  if (!(size > 0) || size > 1000) {
    throw RenderError("text: size " + std::to_string(size) + " out of range (0, 1000]");
  }
  FT_Face face = impl_->face;
  const double unit = size / face->units_per_EM;  // size per font unit
  TextRun run;
  run.text = std::string(text);
  run.size = size;
  run.ascent = face->ascender * unit;
  run.descent = -face->descender * unit;
  const bool kerning = FT_HAS_KERNING(face);
  FT_UInt previous = 0;
  long pen = 0;  // font units
  for (char32_t code : internal::DecodeUtf8(text)) {
    const FT_UInt index = FT_Get_Char_Index(face, code);
    if (index == 0) {
      char hex[16];
      std::snprintf(hex, sizeof(hex), "U+%04X", static_cast<unsigned>(code));
      throw RenderError(path_ + ": the font has no glyph for " + hex + " in '" + std::string(text) +
                        "'");
    }
    if (kerning && previous != 0) {
      FT_Vector delta;
      if (FT_Get_Kerning(face, previous, index, FT_KERNING_UNSCALED, &delta) == 0) pen += delta.x;
    }
    if (FT_Load_Glyph(face, index, FT_LOAD_NO_SCALE) != 0) {
      throw RenderError(path_ + ": cannot load the glyph for code point " + std::to_string(code));
    }
    run.glyphs.push_back({index, pen * unit});
    pen += face->glyph->advance.x;
    previous = index;
  }
  run.advance = pen * unit;
  return run;
}

TextBitmap Font::Rasterize(const TextRun& run, double scale, double subpixel_x) const {
  FT_Face face = impl_->face;
  FT_Set_Transform(face, nullptr, nullptr);  // identity: glyphs upright, where the layout put them
  const double ppem = run.size * scale;
  if (!(ppem >= 1) || ppem > 2000) {
    throw RenderError("text: " + std::to_string(ppem) + " pixels per em is out of range 1…2000");
  }
  if (FT_Set_Char_Size(face, 0, static_cast<FT_F26Dot6>(std::lround(ppem * 64)), 72, 72) != 0) {
    throw RenderError(path_ + ": cannot set the size " + std::to_string(ppem) + " px");
  }
  struct Glyph {
    int left, top, width, rows;
    std::vector<std::uint8_t> pixels;
  };
  std::vector<Glyph> glyphs;
  int ink_left = 0, ink_right = static_cast<int>(std::ceil(run.advance * scale + subpixel_x));
  int ink_top = -static_cast<int>(std::ceil(run.ascent * scale));  // rows relative to the baseline
  int ink_bottom = static_cast<int>(std::ceil(run.descent * scale));
  for (const PlacedGlyph& placed : run.glyphs) {
    if (FT_Load_Glyph(face, placed.index, FT_LOAD_TARGET_LIGHT | FT_LOAD_NO_BITMAP) != 0 ||
        face->glyph->format != FT_GLYPH_FORMAT_OUTLINE) {
      throw RenderError(path_ + ": cannot load glyph " + std::to_string(placed.index));
    }
    const double pen = placed.x * scale + subpixel_x;
    const double whole = std::floor(pen);
    FT_Outline_Translate(&face->glyph->outline, std::lround((pen - whole) * 64), 0);
    if (FT_Render_Glyph(face->glyph, FT_RENDER_MODE_NORMAL) != 0) {
      throw RenderError(path_ + ": cannot render glyph " + std::to_string(placed.index));
    }
    const FT_Bitmap& b = face->glyph->bitmap;
    Glyph g{static_cast<int>(whole) + face->glyph->bitmap_left,
            -face->glyph->bitmap_top,
            static_cast<int>(b.width),
            static_cast<int>(b.rows),
            {}};
    g.pixels.resize(static_cast<std::size_t>(g.width) * g.rows);
    for (int y = 0; y < g.rows; ++y) {
      std::copy_n(b.buffer + static_cast<std::ptrdiff_t>(y) * b.pitch, g.width,
                  g.pixels.begin() + static_cast<std::ptrdiff_t>(y) * g.width);
    }
    if (g.width > 0 && g.rows > 0) {
      ink_left = std::min(ink_left, g.left);
      ink_right = std::max(ink_right, g.left + g.width);
      ink_top = std::min(ink_top, g.top);
      ink_bottom = std::max(ink_bottom, g.top + g.rows);
    }
    glyphs.push_back(std::move(g));
  }
  TextBitmap bitmap;
  bitmap.width = std::max(1, ink_right - ink_left);
  bitmap.height = std::max(1, ink_bottom - ink_top);
  bitmap.origin_x = -ink_left;
  bitmap.origin_y = -ink_top;
  bitmap.coverage.assign(static_cast<std::size_t>(bitmap.width) * bitmap.height, 0);
  for (const Glyph& g : glyphs) {
    for (int y = 0; y < g.rows; ++y) {
      const int row = bitmap.origin_y + g.top + y;
      for (int x = 0; x < g.width; ++x) {
        const int column = bitmap.origin_x + g.left + x;
        std::uint8_t& cell = bitmap.coverage[static_cast<std::size_t>(row) * bitmap.width + column];
        // Overlapping glyphs (kerned pairs) add up to full coverage at most.
        cell = static_cast<std::uint8_t>(
            std::min(255, cell + g.pixels[static_cast<std::size_t>(y) * g.width + x]));
      }
    }
  }
  return bitmap;
}

std::vector<std::string> WrapText(const Font& font, std::string_view text, double size,
                                  double width) {
  // The pieces between the spaces that may break.
  std::vector<std::string_view> pieces;
  int depth = 0;
  std::size_t start = 0;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (c == '(') ++depth;
    if (c == ')' && depth > 0) --depth;
    if (c != ' ' || depth > 0) continue;
    const bool beside_sign = (k > 0 && text[k - 1] == '=') ||
                             (k + 1 < text.size() && (text[k + 1] == '=' || text[k + 1] == '%'));
    if (beside_sign || k == start) continue;
    pieces.push_back(text.substr(start, k - start));
    start = k + 1;
  }
  pieces.push_back(text.substr(start));
  std::vector<std::string> lines;
  for (std::string_view piece : pieces) {
    if (!lines.empty()) {
      std::string longer = lines.back();
      longer += ' ';
      longer += piece;
      if (font.MeasureWidth(longer, size) <= width) {
        lines.back() = std::move(longer);
        continue;
      }
    }
    lines.emplace_back(piece);
  }
  return lines;
}

}  // namespace atlas
