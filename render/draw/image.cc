#include "draw/image.h"

#include <algorithm>
#include <cassert>
#include <cstring>

namespace atlas {

Image::Image(int width, int height, Rgba8 fill)
    : width_(width), height_(height), bytes_(static_cast<std::size_t>(width) * height * 4) {
  for (std::size_t k = 0; k < bytes_.size(); k += 4) {
    bytes_[k] = fill.r;
    bytes_[k + 1] = fill.g;
    bytes_[k + 2] = fill.b;
    bytes_[k + 3] = fill.a;
  }
}

Rgba8 Image::At(int x, int y) const {
  assert(x >= 0 && x < width_ && y >= 0 && y < height_);
  const std::uint8_t* p = &bytes_[(static_cast<std::size_t>(y) * width_ + x) * 4];
  return {p[0], p[1], p[2], p[3]};
}

void Image::Set(int x, int y, Rgba8 colour) {
  assert(x >= 0 && x < width_ && y >= 0 && y < height_);
  std::uint8_t* p = &bytes_[(static_cast<std::size_t>(y) * width_ + x) * 4];
  p[0] = colour.r;
  p[1] = colour.g;
  p[2] = colour.b;
  p[3] = colour.a;
}

void Image::Blit(const Image& source, int x, int y) {
  const int x0 = std::max(0, x), x1 = std::min(width_, x + source.width());
  if (x1 <= x0) return;
  for (int row = std::max(0, y); row < std::min(height_, y + source.height()); ++row) {
    std::memcpy(&bytes_[(static_cast<std::size_t>(row) * width_ + x0) * 4],
                &source.bytes_[(static_cast<std::size_t>(row - y) * source.width() + (x0 - x)) * 4],
                static_cast<std::size_t>(x1 - x0) * 4);
  }
}

}  // namespace atlas
