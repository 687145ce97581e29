#include "draw/png_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <png.h>
#include <unistd.h>

#include <algorithm>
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

// The libpng calls proper. Only raw pointers and trivially destructible
// locals live here, so that the longjmp out of libpng on an error skips no
// destructor and clobbers nothing the caller still needs.
bool EncodeRows(std::FILE* file, int width, int height, png_bytep* rows, png_text* chunks,
                int chunk_count, PngErrorSink* sink) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, sink, OnPngError, OnPngWarning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (chunk_count > 0) png_set_text(png, info, chunks, chunk_count);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

bool EncodePng(std::FILE* file, const Image& image, const std::vector<PngText>& text,
               std::string* error) {
  std::vector<png_bytep> rows(image.height());
  for (int y = 0; y < image.height(); ++y) {
    rows[y] = const_cast<png_bytep>(&image.bytes()[static_cast<std::size_t>(y) * image.width() * 4]);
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
  PngErrorSink sink;
  if (!EncodeRows(file, image.width(), image.height(), rows.data(), chunks.data(),
                  static_cast<int>(chunks.size()), &sink)) {
    *error = std::string("libpng: ") + sink.message;
    return false;
  }
  return true;
}

// What DecodeRows hands back; the caller frees both buffers.
struct DecodedPng {
  int width = 0, height = 0;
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
  out->pixels = static_cast<png_bytep>(
      std::malloc(static_cast<std::size_t>(out->width) * out->height * 4));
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

bool DecodePng(std::FILE* file, PngFile* out, std::string* error) {
  PngErrorSink sink;
  DecodedPng decoded;
  const bool ok = DecodeRows(file, &decoded, AppendText, &out->text, &sink);
  if (ok) {
    out->image = Image(decoded.width, decoded.height);
    std::memcpy(out->image.bytes().data(), decoded.pixels, out->image.bytes().size());
  } else {
    *error = std::string("libpng: ") + sink.message;
  }
  std::free(decoded.pixels);
  std::free(decoded.rows);
  return ok;
}

}  // namespace

void WritePngAtomically(const std::filesystem::path& path, const Image& image,
                        const std::vector<PngText>& text) {
  if (image.empty()) throw RenderError(path.string() + ": refusing to write an empty image");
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
  const std::filesystem::path directory =
      path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::string name = ".";
  name += path.filename().string();
  name += ".XXXXXX";
  std::string pattern = (directory / name).string();
  const int fd = mkstemp(pattern.data());
  if (fd < 0) {
    throw RenderError(path.string() + ": cannot create a temporary file in '" +
                      directory.string() + "': " + std::strerror(errno));
  }
  const std::string temporary = pattern;
  // mkstemp makes the file 0600; give it the mode a plain create would have.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  std::FILE* file = fdopen(fd, "wb");
  std::string error;
  bool ok = file != nullptr;
  if (!ok) error = std::string("fdopen: ") + std::strerror(errno);
  if (ok) ok = EncodePng(file, image, text, &error);
  if (ok && std::fflush(file) != 0) {
    ok = false;
    error = std::string("write: ") + std::strerror(errno);
  }
  if (ok && fsync(fileno(file)) != 0) {
    ok = false;
    error = std::string("fsync: ") + std::strerror(errno);
  }
  if (file != nullptr) {
    if (std::fclose(file) != 0 && ok) {
      ok = false;
      error = std::string("close: ") + std::strerror(errno);
    }
  } else {
    ::close(fd);
  }
  if (ok && std::rename(temporary.c_str(), path.c_str()) != 0) {
    ok = false;
    error = std::string("rename: ") + std::strerror(errno);
  }
  if (!ok) {
    std::remove(temporary.c_str());
    throw RenderError(path.string() + ": " + error);
  }
  // Make the rename itself durable.
  const int directory_fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY);
  if (directory_fd >= 0) {
    fsync(directory_fd);
    ::close(directory_fd);
  }
}

PngFile ReadPng(const std::filesystem::path& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) throw RenderError(path.string() + ": " + std::strerror(errno));
  PngFile result;
  std::string error;
  const bool ok = DecodePng(file, &result, &error);
  std::fclose(file);
  if (!ok) throw RenderError(path.string() + ": " + error);
  return result;
}

}  // namespace atlas
