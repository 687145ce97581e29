#include "draw/font.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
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
  ~Impl() {
    if (face != nullptr) FT_Done_Face(face);
    if (library != nullptr) FT_Done_FreeType(library);
  }
};

namespace {

// One glyph laid out on the line: its coverage bitmap and where it goes.
struct PlacedGlyph {
  int left = 0, top = 0;  // bitmap origin relative to the pen origin on the baseline
  int pen_x = 0;
  int width = 0, rows = 0;
  std::vector<std::uint8_t> pixels;
};

void SetSize(FT_Face face, int pixel_size, const std::string& path) {
  if (pixel_size < 1 || pixel_size > 512) {
    throw RenderError("text: pixel size " + std::to_string(pixel_size) + " out of range 1…512");
  }
  if (FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(pixel_size)) != 0) {
    throw RenderError(path + ": cannot set pixel size " + std::to_string(pixel_size));
  }
}

// Lays out `text`: glyph bitmaps (if `render`) and the advance of the line.
int LayOut(FT_Face face, const std::string& path, std::string_view text, bool render,
           std::vector<PlacedGlyph>* glyphs) {
  const std::u32string codes = internal::DecodeUtf8(text);
  const bool kerning = FT_HAS_KERNING(face);
  FT_UInt previous = 0;
  long pen = 0;  // 26.6 fixed point
  for (char32_t code : codes) {
    const FT_UInt index = FT_Get_Char_Index(face, code);
    if (index == 0) {
      char hex[16];
      std::snprintf(hex, sizeof(hex), "U+%04X", static_cast<unsigned>(code));
      throw RenderError(path + ": the font has no glyph for " + hex + " in '" + std::string(text) +
                        "'");
    }
    if (kerning && previous != 0) {
      FT_Vector delta;
      if (FT_Get_Kerning(face, previous, index, FT_KERNING_DEFAULT, &delta) == 0) pen += delta.x;
    }
    if (FT_Load_Glyph(face, index, render ? FT_LOAD_RENDER : FT_LOAD_DEFAULT) != 0) {
      throw RenderError(path + ": cannot load the glyph for code point " + std::to_string(code));
    }
    const FT_GlyphSlot slot = face->glyph;
    if (render) {
      PlacedGlyph glyph;
      glyph.pen_x = static_cast<int>((pen + 32) >> 6);
      glyph.left = slot->bitmap_left;
      glyph.top = slot->bitmap_top;
      glyph.width = static_cast<int>(slot->bitmap.width);
      glyph.rows = static_cast<int>(slot->bitmap.rows);
      glyph.pixels.resize(static_cast<std::size_t>(glyph.width) * glyph.rows);
      for (int y = 0; y < glyph.rows; ++y) {
        std::copy_n(slot->bitmap.buffer + static_cast<std::ptrdiff_t>(y) * slot->bitmap.pitch,
                    glyph.width, glyph.pixels.begin() + static_cast<std::ptrdiff_t>(y) * glyph.width);
      }
      glyphs->push_back(std::move(glyph));
    }
    pen += slot->advance.x;
    previous = index;
  }
  return static_cast<int>((pen + 32) >> 6);
}

}  // namespace

Font::Font(const std::string& path) : path_(path), impl_(std::make_unique<Impl>()) {
  if (FT_Init_FreeType(&impl_->library) != 0) throw RenderError("FreeType: cannot initialise");
  const FT_Error status = FT_New_Face(impl_->library, path.c_str(), 0, &impl_->face);
  if (status == FT_Err_Cannot_Open_Resource) {
    throw RenderError("font '" + path + "': cannot open the file (is fonts-dejavu-core installed?)");
  }
  if (status != 0) {
    throw RenderError("font '" + path + "': not a font FreeType can read (error " +
                      std::to_string(status) + ")");
  }
}

Font::~Font() = default;

TextBitmap Font::Rasterize(std::string_view text, int pixel_size) const {
  FT_Face face = impl_->face;
  SetSize(face, pixel_size, path_);
  std::vector<PlacedGlyph> glyphs;
  const int advance = LayOut(face, path_, text, /*render=*/true, &glyphs);
  TextBitmap bitmap;
  bitmap.baseline = static_cast<int>((face->size->metrics.ascender + 63) >> 6);
  const int descent = static_cast<int>((-face->size->metrics.descender + 63) >> 6);
  bitmap.height = bitmap.baseline + descent;
  // The box spans the advance; a glyph's ink may stick out by a pixel or two
  // (italic overhang, a leading bearing below zero), so widen to the ink.
  int ink_left = 0, ink_right = advance;
  for (const PlacedGlyph& g : glyphs) {
    ink_left = std::min(ink_left, g.pen_x + g.left);
    ink_right = std::max(ink_right, g.pen_x + g.left + g.width);
  }
  bitmap.width = std::max(1, ink_right - ink_left);
  bitmap.coverage.assign(static_cast<std::size_t>(bitmap.width) * bitmap.height, 0);
  for (const PlacedGlyph& g : glyphs) {
    for (int y = 0; y < g.rows; ++y) {
      const int row = bitmap.baseline - g.top + y;
      if (row < 0 || row >= bitmap.height) continue;
      for (int x = 0; x < g.width; ++x) {
        const int column = g.pen_x + g.left + x - ink_left;
        std::uint8_t& cell = bitmap.coverage[static_cast<std::size_t>(row) * bitmap.width + column];
        cell = std::max(cell, g.pixels[static_cast<std::size_t>(y) * g.width + x]);
      }
    }
  }
  return bitmap;
}

int Font::MeasureWidth(std::string_view text, int pixel_size) const {
  return Rasterize(text, pixel_size).width;
}

}  // namespace atlas
