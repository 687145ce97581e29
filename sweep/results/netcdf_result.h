// atlas.nc: the result as netCDF-4 with CF metadata, written and read through
// the result schema (sweep/config/result_schema.h) with the netCDF C library.
//
// Dimensions panel, y, x, sample and component (3), and energy with an
// energy axis; coordinate variables panel(panel), y(y), x(x) — exactly the
// cell centres of the CSV, bit for bit — sample(sample),
// component(component) and energy(energy), or with one energy a scalar
// `energy` that every cell variable names as its coordinate; every column of the
// config's result (sweep/config/cell_setup.h ResultColumnsOf: none of an opt-in layer it
// left off) is one variable on the dimensions of its extent (mu(panel, component),
// mle_mean(panel[, energy], y, x), omega_0(panel[, energy], y, x, sample,
// component), onset_energy(panel, y, x), …) with
// units, long_name, standard_name where CF has one, comment (the
// definition), flag_values or flag_masks with flag_meanings for categories
// and status bits, and a _FillValue where a value can be missing (NaN for
// doubles, NC_FILL_INT for integers). Variables are deflated (level 4,
// shuffled) in chunks of whole rows of one panel, so reading a panel touches
// only its chunks. Global attributes: the CF conventions, the resolved
// config (TOML) and its digest, the result schema's digest, the program
// version and git commit, the command line, host, start and end time.
//
// In Python: xr.open_dataset("out/atlas/atlas.nc").mle_mean.sel(panel=0).
//
// The data are bitwise deterministic; only the global attributes
// kRunAttributes (host, command line, times) differ between runs that give
// the same result, so two results are compared on their data and the other
// attributes (tools/check_atlas_nc.py --same).
//
//   atlas::NetcdfResultWriter nc("out/atlas.nc", config);  // throws std::runtime_error
//   for (const atlas::CellResult& cell : cells) nc.Append(cell);  // in result order
//   nc.Close({{"title", "Curvature atlas"}});
#ifndef ATLAS_SWEEP_RESULTS_NETCDF_RESULT_H_
#define ATLAS_SWEEP_RESULTS_NETCDF_RESULT_H_

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "sweep/config/cell_key.h"
#include "sweep/config/config.h"
#include "sweep/config/result_schema.h"

namespace atlas {

class ResultTable;

// The global attributes that say how and when a run happened, not what it
// computed.
inline constexpr const char* kRunAttributes[] = {"history", "command_line", "host", "start_time",
                                                 "end_time"};

class NetcdfResultWriter {
 public:
  // Creates `path` (replacing it) and defines every dimension and variable.
  NetcdfResultWriter(const std::string& path, const SweepConfig& config);
  ~NetcdfResultWriter();  // closes the file if Close was not called
  NetcdfResultWriter(const NetcdfResultWriter&) = delete;
  NetcdfResultWriter& operator=(const NetcdfResultWriter&) = delete;

  // The next cell (panel-major, then j, then i); a finished row of the grid
  // is written at once.
  void Append(const CellResult& cell);
  // Writes the global attributes (name, text), then closes the file.
  void Close(const std::vector<std::pair<std::string, std::string>>& attributes);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// The CF attributes of column `c` on variable `varid` (in define mode): its
// units (where it has any), long_name, standard_name (where CF has one),
// comment (its definition) and, for a category or a flag mask, flag_values
// or flag_masks with flag_meanings. Throws std::runtime_error naming `path`.
void PutColumnAttributes(int ncid, int varid, const ColumnDescriptor& c, const std::string& path);

// Reads the per-cell values of `path` into `table`, whose config must be
// the file's: its result schema and config digest attributes, its
// dimensions and its coordinates (bit for bit) are checked first. Throws
// std::runtime_error with one line naming the file.
void ReadNetcdfResult(const std::string& path, std::uint64_t config_hash, ResultTable* table);

// The values of one cell of `path`, per-sample ones included, checked as
// ReadNetcdfResult checks the file, and the cell's coordinates and μ
// against `config` (the file's). Throws std::runtime_error naming the file.
CellResult ReadNetcdfCell(const std::string& path, std::uint64_t config_hash,
                          const SweepConfig& config, const CellKey& cell);

}  // namespace atlas

#endif  // ATLAS_SWEEP_RESULTS_NETCDF_RESULT_H_
