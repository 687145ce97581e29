// Tiles: the unit of work, of checkpointing and of distribution.
//
// A tile is a rectangle of at most tile × tile cells of one slice: one panel
// at one energy, so a tile (and a shard, which takes whole tiles) never
// spans two energies. Tiles are numbered slice by slice (the energies of
// panel 0, then of panel 1, …), row by row:
// t = ((panel·energies + energy)·ty_count + ty)·tx_count + tx.
// A finished tile is one file DIR/tiles/tile-<t>.bin, written atomically
// (temporary file, fsync, rename) so that a crash leaves either the whole
// tile or nothing. It holds the cells' typed values, bit for bit:
//
//   "atlas-tile 3\n"
//   u64 result schema digest of the config's columns, u64 config hash  (little-endian)
//   i32 tile, panel, energy, i0, ni, j0, nj, samples; f64 seconds of compute
//   ni·nj cells, row by row, each as EncodeCell (sweep/results/cell_codec.h): the
//     config's columns only (no opt-in layer it left off)
//   u64 FNV-1a 64 of every byte above
//
// ReadTile verifies all of it (size, checksum, schema, config, place, and
// that every value is one of its type); a tile that fails is treated as
// missing.
//
//   atlas::TileLayout layout(config);
//   for (int t = 0; t < layout.count(); ++t) atlas::TileRect r = layout.Rect(t);
#ifndef ATLAS_SWEEP_RESULTS_TILES_H_
#define ATLAS_SWEEP_RESULTS_TILES_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "sweep/config/config.h"
#include "sweep/config/result_schema.h"

namespace atlas {

struct TileRect {
  int panel = 0;
  int energy = 0;      // the slice of ensemble.energy
  int i0 = 0, ni = 0;  // cells i0 … i0 + ni − 1 along x
  int j0 = 0, nj = 0;  // cells j0 … j0 + nj − 1 along y
  int cells() const { return ni * nj; }
};

class TileLayout {
 public:
  explicit TileLayout(const SweepConfig& config);

  int count() const { return panels_ * energies_ * tiles_x_ * tiles_y_; }
  int tiles_x() const { return tiles_x_; }
  int tiles_y() const { return tiles_y_; }
  int panels() const { return panels_; }
  int energies() const { return energies_; }
  TileRect Rect(int tile) const;
  int Index(int panel, int energy, int tx, int ty) const {
    return ((panel * energies_ + energy) * tiles_y_ + ty) * tiles_x_ + tx;
  }

 private:
  int nx_, ny_, tile_, panels_, energies_, tiles_x_, tiles_y_;
};

// A finished tile: its cells in row-major order (j outer, i inner).
struct TileData {
  int index = -1;
  std::uint64_t config_hash = 0;
  TileRect rect;
  int samples = 0;        // per cell
  ResultColumns columns;  // the config's (sweep/config/cell_setup.h ResultColumnsOf); every cell's
  double seconds = 0;
  std::vector<CellResult> cells;
};

std::string TilePath(const std::string& dir, int tile);

// The file's bytes, checksum included; throws std::logic_error if a cell
// has other columns than the tile's.
std::string SerializeTile(const TileData& tile);

// True when `path` holds a complete tile `expected_index` of the layout and
// config with `samples` samples per cell and the config's `columns` (no
// opt-in layer: the default); otherwise false with the reason ("missing",
// "checksum mismatch", …).
bool ReadTile(const std::string& path, int expected_index, const TileRect& expected_rect,
              std::uint64_t config_hash, int samples, TileData* tile, std::string* reason,
              const ResultColumns& columns = {});

// The size in bytes of the file of a tile of `cells` cells with `samples`
// samples per cell of `columns` (a double: a planned tile may be beyond any
// size_t).
double TileFileBytes(double cells, int samples, const ResultColumns& columns);

}  // namespace atlas

#endif  // ATLAS_SWEEP_RESULTS_TILES_H_
