// A finished result on disk, written in one commit and verified before it is
// trusted.
//
// A result directory DIR holds atlas.csv (one row per panel, slice and cell, the
// per-cell columns of sweep/config/result_schema.h), atlas.nc (every column, the
// per-sample ones included: sweep/results/netcdf_result.h) — of an opt-in layer only
// if the config computed it (ResultTable::columns) —, config.toml and
// manifest.json, which is
// written LAST and names the size, FNV-1a 64 digest and row count of every
// result file, the schema digest and the resolved config. So DIR holds a
// finished result exactly when manifest.json exists and every file it names
// has its size and digest: ResultWriter removes the old manifest before it
// writes anything, writes the files under temporary names, renames them into
// place, and only then writes the manifest. A kill at any moment leaves
// either the whole new result or no result (never a new atlas.csv beside an
// old manifest). `run --resume`, `render` and `merge` trust a result only
// through VerifyResult / LoadResult:
//
//   atlas::ResultTable result = atlas::LoadResult("out/atlas");  // throws ResultError
//   for (int j = 0; j < result.ny(); ++j)
//     for (int i = 0; i < result.nx(); ++i)
//       double mle = result.Get(atlas::Col("mle_mean"), {.panel = 0, .i = i, .j = j});
//
// LoadResult reads the typed values from atlas.nc and takes the grid from the
// verified config, never from the file: the file's dimensions must be the
// config's and its coordinates and μ the config's, bit for bit, so a file
// cannot make a reader index (or allocate) beyond the grid its config
// declares; and a config claiming more cells than its atlas.csv could hold
// is refused before anything is allocated.
#ifndef ATLAS_SWEEP_RESULTS_RESULT_H_
#define ATLAS_SWEEP_RESULTS_RESULT_H_

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "sweep/config/cell_key.h"
#include "sweep/config/config.h"
#include "sweep/config/result_schema.h"

namespace atlas {

// A result that is not there, not whole, or not what its manifest says. The
// message is one line naming the file.
class ResultError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Every per-cell (and per-panel) value of a result, indexed by cell.
class ResultTable {
 public:
  // The table of `config`'s grid, every value missing.
  explicit ResultTable(const SweepConfig& config);

  const SweepConfig& config() const { return config_; }
  // The columns the result holds (sweep/config/cell_setup.h ResultColumnsOf): the values
  // of the others, opt-in layers not computed, stay missing.
  const ResultColumns& columns() const { return columns_; }
  int panels() const { return static_cast<int>(config_.mu.size()); }
  int nx() const { return config_.nx; }
  int ny() const { return config_.ny; }
  std::int64_t cells() const { return config_.CellCount(); }
  int energies() const { return config_.EnergyCount(); }
  // CellOrder (sweep/config/cell_setup.h): the row of the cell in atlas.csv,
  // less the header.
  std::int64_t CellIndex(const CellKey& cell) const;

  double Get(ColumnId column, const CellKey& cell, int component = 0) const;
  void Set(ColumnId column, const CellKey& cell, int component, double value);
  // Stores a cell's per-cell values at its own (panel, i, j).
  void Put(const CellResult& cell);

 private:
  SweepConfig config_;
  ResultColumns columns_;
  std::vector<std::vector<double>> slots_;  // kCellSlots columns of cells() values
};

// Writes a result into `dir` cell by cell, in result order.
class ResultWriter {
 public:
  // Removes DIR/manifest.json (so DIR holds no result from here on until
  // Commit) and the figures of an earlier result, then opens atlas.csv under
  // a temporary name. Throws std::runtime_error on I/O failure.
  ResultWriter(const std::string& dir, const SweepConfig& config);
  ~ResultWriter();  // without Commit: the temporaries are removed
  ResultWriter(const ResultWriter&) = delete;
  ResultWriter& operator=(const ResultWriter&) = delete;

  // The next cell; throws std::logic_error if it is not the one expected.
  void Append(const CellResult& cell);
  // Renames the files into place (config.toml, the resolved config, too),
  // then writes DIR/manifest.json: `manifest` plus "result_schema",
  // "config_toml", "config_hash", "cells" and "files" (size, digest and rows
  // of each).
  void Commit(nlohmann::json manifest);

 private:
  struct Files;
  std::string dir_;
  SweepConfig config_;
  std::int64_t next_ = 0;
  std::unique_ptr<Files> files_;
};

// The most bytes a manifest.json is read to (a manifest holds a shard
// record's keys and a merge's timings of its shards, far below it): a shard
// record's bound, kMaxShardRecordBytes (sweep/results/run_directory.cc, which reads
// either file with one bound, asserts that the two are equal).
inline constexpr std::uint64_t kMaxManifestBytes = std::uint64_t{1} << 28;

// Size and FNV-1a 64 (the digest of a manifest's `files`) of the regular
// file `path`, read in pieces and never beyond one byte past `max_bytes`
// (what its record says it holds: a larger file reports its size and is not
// read); false with why if it cannot be read.
bool DigestFile(const std::string& path, std::uint64_t max_bytes, std::uint64_t* bytes,
                std::uint64_t* digest, std::string* error);

// What VerifyResult found.
struct VerifiedResult {
  SweepConfig config;
  std::uint64_t config_hash = 0;
  nlohmann::json manifest;
};

// True when DIR holds a finished result: manifest.json parses, was written
// with this schema, its config matches its hash and cell count, and every
// file it names has its size and digest. Otherwise false with one line
// saying what is wrong ("DIR/atlas.csv: 712 bytes, its manifest says …").
bool VerifyResult(const std::string& dir, VerifiedResult* result, std::string* problem);

// The current time in UTC, ISO 8601 to the second ("2026-12-15T07:30:00Z").
std::string UtcNow();

// VerifyResult, then the per-cell values of atlas.nc, checked against the
// config's grid. Throws ResultError.
ResultTable LoadResult(const std::string& dir);

// VerifyResult, then every value of one cell of atlas.nc, the per-sample ones
// (each orbit's initial condition and indicators) included:
//
//   atlas::CellResult cell = atlas::LoadResultCell("out/atlas", {.panel = 0, .i = 3, .j = 5});
//   double mle = cell.GetSample(atlas::Col("sample_mle"), /*sample=*/2);
//
// Throws ResultError (also for a cell outside the result's grid).
CellResult LoadResultCell(const std::string& dir, const CellKey& cell,
                          VerifiedResult* verified = nullptr);

}  // namespace atlas

#endif  // ATLAS_SWEEP_RESULTS_RESULT_H_
