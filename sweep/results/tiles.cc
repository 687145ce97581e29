#include "sweep/results/tiles.h"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <stdexcept>

#include "files/digest.h"
#include "files/owned_files.h"
#include "sweep/results/cell_codec.h"
#include "sweep/results/run_directory.h"

namespace atlas {
namespace {

constexpr std::string_view kMagic = "atlas-tile 3";

}  // namespace

TileLayout::TileLayout(const SweepConfig& config)
    : nx_(config.nx),
      ny_(config.ny),
      tile_(config.tile),
      panels_(static_cast<int>(config.mu.size())),
      energies_(config.EnergyCount()),
      tiles_x_((config.nx + config.tile - 1) / config.tile),
      tiles_y_((config.ny + config.tile - 1) / config.tile) {}

TileRect TileLayout::Rect(int tile) const {
  TileRect rect;
  const int per_slice = tiles_x_ * tiles_y_;
  const int slice = tile / per_slice;
  rect.panel = slice / energies_;
  rect.energy = slice % energies_;
  const int within = tile % per_slice;
  const int ty = within / tiles_x_, tx = within % tiles_x_;
  rect.i0 = tx * tile_;
  rect.ni = std::min(tile_, nx_ - rect.i0);
  rect.j0 = ty * tile_;
  rect.nj = std::min(tile_, ny_ - rect.j0);
  return rect;
}

std::string TilePath(const std::string& dir, int tile) {
  char name[32];
  std::snprintf(name, sizeof name, "tile-%06d.bin", tile);
  return dir + "/" + kTilesFolderName + "/" + name;
}

namespace {

constexpr std::size_t kHeaderSize = kMagic.size() + 1 + 8 + 8 + 8 * 4 + 8;

void Put(std::uint64_t bits, int bytes, std::string* out) {
  for (int k = 0; k < bytes; ++k) out->push_back(static_cast<char>((bits >> (8 * k)) & 0xFF));
}

std::uint64_t Get(std::string_view bytes, std::size_t* offset, int size) {
  std::uint64_t bits = 0;
  for (int k = 0; k < size; ++k) {
    bits |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[*offset + k])) << (8 * k);
  }
  *offset += static_cast<std::size_t>(size);
  return bits;
}

std::int32_t GetInt32(std::string_view bytes, std::size_t* offset) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(Get(bytes, offset, 4)));
}

}  // namespace

std::string SerializeTile(const TileData& tile) {
  const TileRect& r = tile.rect;
  std::string bytes = std::string(kMagic) + "\n";
  Put(SchemaDigest(tile.columns), 8, &bytes);
  Put(tile.config_hash, 8, &bytes);
  for (int value : {tile.index, r.panel, r.energy, r.i0, r.ni, r.j0, r.nj, tile.samples}) {
    Put(static_cast<std::uint32_t>(value), 4, &bytes);
  }
  Put(std::bit_cast<std::uint64_t>(tile.seconds), 8, &bytes);
  for (const CellResult& cell : tile.cells) {
    if (cell.columns() != tile.columns) {
      throw std::logic_error("SerializeTile: a cell of tile " + std::to_string(tile.index) +
                             " has other columns than its tile");
    }
    EncodeCell(cell, &bytes);
  }
  Put(Fnv1a64(bytes), 8, &bytes);
  return bytes;
}

bool ReadTile(const std::string& path, int expected_index, const TileRect& expected_rect,
              std::uint64_t config_hash, int samples, TileData* tile, std::string* reason,
              const ResultColumns& columns) {
  // The size is known before a byte is read: a tile that is a FIFO, a link
  // to /dev/zero or merely too long is refused without reading it.
  InputFile file;
  std::string error;
  if (!file.Open(path, &error)) {
    *reason = file.missing() ? "missing" : error.substr(path.size() + 2);  // "is a FIFO, …"
    return false;
  }
  const auto expected_size =
      static_cast<std::size_t>(TileFileBytes(expected_rect.cells(), samples, columns));
  std::string bytes;
  if (file.size() != expected_size || !file.ReadAll(expected_size, &bytes, &error) ||
      bytes.size() != expected_size) {
    const std::uint64_t size = bytes.empty() ? file.size() : bytes.size();
    *reason = "truncated (" + std::to_string(size) + " bytes, expected " +
              std::to_string(expected_size) + ")";
    return false;
  }
  std::size_t offset = bytes.size() - 8;
  const std::uint64_t checksum = Get(bytes, &offset, 8);
  if (checksum != Fnv1a64(std::string_view(bytes).substr(0, bytes.size() - 8))) {
    *reason = "checksum mismatch";
    return false;
  }
  if (std::string_view(bytes).substr(0, kMagic.size() + 1) != std::string(kMagic) + "\n") {
    *reason = "not a tile file";
    return false;
  }
  offset = kMagic.size() + 1;
  if (Get(bytes, &offset, 8) != SchemaDigest(columns)) {
    *reason = "written with another result schema";
    return false;
  }
  if (Get(bytes, &offset, 8) != config_hash) {
    *reason = "written by another configuration";
    return false;
  }
  const TileRect& r = expected_rect;
  for (int value : {expected_index, r.panel, r.energy, r.i0, r.ni, r.j0, r.nj, samples}) {
    if (GetInt32(bytes, &offset) != value) {
      *reason = "holds another tile";
      return false;
    }
  }
  TileData result;
  result.index = expected_index;
  result.config_hash = config_hash;
  result.rect = expected_rect;
  result.samples = samples;
  result.columns = columns;
  result.seconds = std::bit_cast<double>(Get(bytes, &offset, 8));
  result.cells.reserve(static_cast<std::size_t>(r.cells()));
  for (int k = 0; k < r.cells(); ++k) {
    CellResult cell;
    std::string error;
    if (!DecodeCell(bytes, &offset, samples, columns, &cell, &error)) {
      *reason = "cell " + std::to_string(k) + ": " + error;
      return false;
    }
    result.cells.push_back(std::move(cell));
  }
  *tile = std::move(result);
  return true;
}

double TileFileBytes(double cells, int samples, const ResultColumns& columns) {
  // The header, the cells, the checksum.
  return static_cast<double>(kHeaderSize) +
         cells * static_cast<double>(EncodedCellSize(samples, columns)) + 8;
}

}  // namespace atlas
