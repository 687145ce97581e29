// libFuzzer harness of the tile reader: any bytes as a tile file, read
// twice — as they are (the checksum turns almost all away), and with the
// schema digest and the checksum made right and the reader told to expect
// the tile the header claims, so that the fuzzer reaches the cell decoder
// behind them (and seeds written under an older schema stay useful).
// Either way the reader must refuse or accept without crashing, leaking or
// undefined behaviour, and what it accepts must serialise back to the very
// same bytes.
//
//   build-sanitize/bin/tile_fuzzer -max_total_time=60 fuzz/corpus/tile
//
// The seeds in fuzz/corpus/tile are real tiles and damaged copies of them
// (fuzz/make-tile-seeds).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

#include "files/digest.h"
#include "sweep/config/result_schema.h"
#include "sweep/results/tiles.h"

namespace {

// The header of tiles.h: "atlas-tile 3\n", u64 schema digest, u64 config
// hash, then i32 tile, panel, i0, ni, j0, nj, samples; little-endian.
constexpr std::size_t kMagicSize = 13;
constexpr std::size_t kIntsOffset = kMagicSize + 16;

std::int32_t Int32At(const std::string& bytes, std::size_t offset) {
  std::uint32_t value = 0;
  for (int k = 3; k >= 0; --k) value = value << 8 | static_cast<unsigned char>(bytes[offset + k]);
  return static_cast<std::int32_t>(value);
}

std::uint64_t Uint64At(const std::string& bytes, std::size_t offset) {
  std::uint64_t value = 0;
  for (int k = 7; k >= 0; --k) value = value << 8 | static_cast<unsigned char>(bytes[offset + k]);
  return value;
}

const std::string& Path() {
  static const std::string path = "/tmp/atlas-tile-fuzz-" + std::to_string(::getpid()) + ".bin";
  return path;
}

void Read(const std::string& bytes, int index, const atlas::TileRect& rect, std::uint64_t hash,
          int samples) {
  if (std::FILE* file = std::fopen(Path().c_str(), "wb")) {
    std::fwrite(bytes.data(), 1, bytes.size(), file);
    std::fclose(file);
  }
  atlas::TileData tile;
  std::string reason;
  if (atlas::ReadTile(Path(), index, rect, hash, samples, &tile, &reason)) {
    if (atlas::SerializeTile(tile) != bytes) __builtin_trap();  // read back is not written back
  } else if (reason.empty()) {
    __builtin_trap();  // a refusal says why
  }
  std::remove(Path().c_str());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  // As they are, expected as tile 0 of a 1-cell panel 0, one sample.
  Read(bytes, 0, atlas::TileRect{.panel = 0, .energy = 0, .i0 = 0, .ni = 1, .j0 = 0, .nj = 1},
       0x1234, 1);
  // With the checksum made right and the header's own claims expected,
  // bounded so that a claim of a billion cells is not an allocation.
  if (bytes.size() < kIntsOffset + 8 * 4 + 8 + 8) return 0;
  atlas::TileRect rect;
  const int index = Int32At(bytes, kIntsOffset);
  rect.panel = Int32At(bytes, kIntsOffset + 4);
  rect.energy = Int32At(bytes, kIntsOffset + 8);
  rect.i0 = Int32At(bytes, kIntsOffset + 12);
  rect.ni = Int32At(bytes, kIntsOffset + 16);
  rect.j0 = Int32At(bytes, kIntsOffset + 20);
  rect.nj = Int32At(bytes, kIntsOffset + 24);
  const int samples = Int32At(bytes, kIntsOffset + 28);
  if (rect.ni < 0 || rect.nj < 0 || rect.ni > 64 || rect.nj > 64 || samples < 0 || samples > 64) {
    return 0;
  }
  const std::uint64_t schema = atlas::SchemaDigest();
  for (int k = 0; k < 8; ++k) bytes[kMagicSize + k] = static_cast<char>(schema >> (8 * k));
  bytes.resize(bytes.size() - 8);
  const std::uint64_t checksum = atlas::Fnv1a64(bytes);
  for (int k = 0; k < 8; ++k) bytes.push_back(static_cast<char>(checksum >> (8 * k)));
  Read(bytes, index, rect, Uint64At(bytes, kMagicSize + 8), samples);
  return 0;
}
