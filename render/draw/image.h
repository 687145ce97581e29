// An 8-bit RGBA raster, rows top first: what a Canvas reads back and what a
// PNG holds. Colours are straight (not premultiplied) sRGB-encoded bytes.
//
//   atlas::Image image(640, 480);
//   image.Set(10, 20, {255, 0, 0, 255});
//   atlas::Rgba8 pixel = image.At(10, 20);
#ifndef ATLAS_DRAW_IMAGE_H_
#define ATLAS_DRAW_IMAGE_H_

#include <cstdint>
#include <vector>

namespace atlas {

struct Rgba8 {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  friend bool operator==(const Rgba8&, const Rgba8&) = default;
};

class Image {
 public:
  Image() = default;
  // A width × height image filled with `fill` (opaque white by default).
  Image(int width, int height, Rgba8 fill = {255, 255, 255, 255});

  int width() const { return width_; }
  int height() const { return height_; }
  bool empty() const { return width_ == 0 || height_ == 0; }

  // (x, y) in pixels from the top-left corner; no bounds checks beyond debug.
  Rgba8 At(int x, int y) const;
  void Set(int x, int y, Rgba8 colour);

  // Copies `source` with its top-left corner at (x, y), clipped to this image.
  void Blit(const Image& source, int x, int y);

  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  std::vector<std::uint8_t>& bytes() { return bytes_; }

 private:
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> bytes_;  // width × height × RGBA, rows top first
};

}  // namespace atlas

#endif  // ATLAS_DRAW_IMAGE_H_
