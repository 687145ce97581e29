#include "draw/png_io.h"

#include <png.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "draw/render_error.h"

namespace atlas {
namespace {

// libpng reports errors by calling this and expecting it not to return; we
// keep the message and jump back to the setjmp in the encoder or decoder.
struct PngErrorSink {
  char message[256] = "unknown libpng error";
};

void OnPngError(png_structp png, png_const_charp message) {
  auto* sink = static_cast<PngErrorSink*>(png_get_error_ptr(png));
  std::snprintf(sink->message, sizeof(sink->message), "%s", message);
  png_longjmp(png, 1);
}

void OnPngWarning(png_structp, png_const_charp) {}

bool IsAscii(const std::string& text) {
  for (unsigned char c : text) {
    if (c >= 0x80) return false;
  }
  return true;
}

void AppendBytes(png_structp png, png_bytep data, png_size_t length) {
  static_cast<std::string*>(png_get_io_ptr(png))
      ->append(reinterpret_cast<const char*>(data), length);
}

void NoFlush(png_structp) {}

// The libpng calls proper. Only raw pointers and trivially destructible
// locals live here, so that the longjmp out of libpng on an error skips no
// destructor and clobbers nothing the caller still needs.
bool EncodeRows(std::string* out, int width, int height, png_bytep* rows, png_text* chunks,
                int chunk_count, png_uint_32 pixels_per_metre, PngErrorSink* sink) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, sink, OnPngError, OnPngWarning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, out, AppendBytes, NoFlush);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (pixels_per_metre > 0) {
    png_set_pHYs(png, info, pixels_per_metre, pixels_per_metre, PNG_RESOLUTION_METER);
  }
  if (chunk_count > 0) png_set_text(png, info, chunks, chunk_count);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

// What DecodeRows hands back; the caller frees both buffers.
struct DecodedPng {
  int width = 0, height = 0;
  png_uint_32 pixels_per_metre = 0;
  png_bytep pixels = nullptr;  // malloc'ed width × height × 4
  png_bytep* rows = nullptr;   // malloc'ed row pointers into `pixels`
};

bool DecodeRows(std::FILE* file, DecodedPng* out, void (*on_text)(void*, const png_text&),
                void* text_sink, PngErrorSink* sink) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, sink, OnPngError, OnPngWarning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_init_io(png, file);
  png_read_info(png, info);
  // Normalise every colour type and depth to 8-bit RGBA.
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  out->width = static_cast<int>(png_get_image_width(png, info));
  out->height = static_cast<int>(png_get_image_height(png, info));
  png_uint_32 res_x = 0, res_y = 0;
  int unit = 0;
  if (png_get_pHYs(png, info, &res_x, &res_y, &unit) != 0 && unit == PNG_RESOLUTION_METER) {
    out->pixels_per_metre = res_x;
  }
  out->pixels =
      static_cast<png_bytep>(std::malloc(static_cast<std::size_t>(out->width) * out->height * 4));
  out->rows = static_cast<png_bytep*>(std::malloc(sizeof(png_bytep) * out->height));
  if (out->pixels == nullptr || out->rows == nullptr) png_error(png, "out of memory");
  for (int y = 0; y < out->height; ++y) {
    out->rows[y] = out->pixels + static_cast<std::size_t>(y) * out->width * 4;
  }
  png_read_image(png, out->rows);
  png_read_end(png, info);
  png_textp chunks = nullptr;
  const int count = png_get_text(png, info, &chunks, nullptr);
  for (int k = 0; k < count; ++k) on_text(text_sink, chunks[k]);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

void AppendText(void* sink, const png_text& chunk) {
  const std::size_t length =
      chunk.compression >= PNG_ITXT_COMPRESSION_NONE ? chunk.itxt_length : chunk.text_length;
  static_cast<std::vector<PngText>*>(sink)->push_back({chunk.key, std::string(chunk.text, length)});
}

}  // namespace

void WritePngAtomically(const std::filesystem::path& path, const Image& image,
                        const std::vector<PngText>& text, double dpi) {
  if (image.empty()) throw RenderError(path.string() + ": refusing to write an empty image");
  if (dpi < 0 || !std::isfinite(dpi)) throw RenderError(path.string() + ": dpi must be >= 0");
  for (const PngText& chunk : text) {
    // PNG spec §11.3.4: a keyword is 1–79 printable Latin-1 characters.
    const bool printable = std::all_of(chunk.key.begin(), chunk.key.end(), [](char c) {
      const auto u = static_cast<unsigned char>(c);
      return (u >= 32 && u <= 126) || u >= 161;
    });
    if (chunk.key.empty() || chunk.key.size() > 79 || !printable) {
      throw RenderError(path.string() + ": PNG text keyword '" + chunk.key +
                        "' is not 1-79 printable characters");
    }
  }
  std::vector<png_bytep> rows(image.height());
  for (int y = 0; y < image.height(); ++y) {
    rows[y] =
        const_cast<png_bytep>(&image.bytes()[static_cast<std::size_t>(y) * image.width() * 4]);
  }
  std::vector<png_text> chunks(text.size());
  for (std::size_t k = 0; k < text.size(); ++k) {
    std::memset(&chunks[k], 0, sizeof(png_text));
    const bool ascii = IsAscii(text[k].value);
    chunks[k].compression = ascii ? PNG_TEXT_COMPRESSION_NONE : PNG_ITXT_COMPRESSION_NONE;
    chunks[k].key = const_cast<png_charp>(text[k].key.c_str());
    chunks[k].text = const_cast<png_charp>(text[k].value.c_str());
    if (ascii) {
      chunks[k].text_length = text[k].value.size();
    } else {
      chunks[k].itxt_length = text[k].value.size();
    }
  }
  const auto pixels_per_metre = static_cast<png_uint_32>(std::lround(dpi / 0.0254));
  std::string bytes;
  PngErrorSink sink;
  if (!EncodeRows(&bytes, image.width(), image.height(), rows.data(), chunks.data(),
                  static_cast<int>(chunks.size()), pixels_per_metre, &sink)) {
    throw RenderError(path.string() + ": libpng: " + sink.message);
  }
  WriteRenderedFile(path, bytes);
}

PngFile ReadPng(const std::filesystem::path& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) throw RenderError(path.string() + ": " + std::strerror(errno));
  PngFile result;
  PngErrorSink sink;
  DecodedPng decoded;
  const bool ok = DecodeRows(file, &decoded, AppendText, &result.text, &sink);
  std::fclose(file);
  if (ok) {
    result.image = Image(decoded.width, decoded.height);
    std::memcpy(result.image.bytes().data(), decoded.pixels, result.image.bytes().size());
    result.dpi = decoded.pixels_per_metre * 0.0254;
  }
  std::free(decoded.pixels);
  std::free(decoded.rows);
  if (!ok) throw RenderError(path.string() + ": libpng: " + sink.message);
  return result;
}

}  // namespace atlas
