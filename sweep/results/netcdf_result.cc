#include "sweep/results/netcdf_result.h"

#include <netcdf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "files/digest.h"
#include "files/owned_files.h"
#include "sweep/config/cell_setup.h"
#include "sweep/results/netcdf_io.h"
#include "sweep/results/result.h"

namespace atlas {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A chunk holds at most this many values (8 MiB of doubles), so the chunk
// cache (16 MiB per variable by default) holds the one being filled.
constexpr std::size_t kChunkValues = std::size_t{1} << 20;
constexpr int kDeflateLevel = 4;

using netcdf::Check;
using netcdf::PutText;

bool IsInteger(ValueType type) { return type != ValueType::kFloat64; }

// The netCDF dimensions, in the order a variable lies on them.
enum class Axis { kPanel, kEnergy, kY, kX, kSample, kComponent };
constexpr int kAxes = 6;
constexpr const char* kAxisNames[kAxes] = {"panel", "energy", "y", "x", "sample", "component"};

// The axes of a column's variable (sweep/config/result_schema.h Extent);
// `energy_axis`: the result has one, so cells and samples lie on it too.
std::vector<Axis> AxesOf(const ColumnDescriptor& c, bool energy_axis) {
  std::vector<Axis> axes;
  switch (c.extent) {
    case Extent::kPanel:
      axes = {Axis::kPanel};
      break;
    case Extent::kAlongX:
      axes = {Axis::kX};
      break;
    case Extent::kAlongY:
      axes = {Axis::kY};
      break;
    case Extent::kAlongEnergy:
      axes = {Axis::kEnergy};
      break;
    case Extent::kSlice:
      axes = {Axis::kPanel, Axis::kEnergy};
      break;
    case Extent::kCellOverEnergy:
      axes = {Axis::kPanel, Axis::kY, Axis::kX};
      break;
    case Extent::kCell:
    case Extent::kSample:
      axes = {Axis::kPanel, Axis::kY, Axis::kX};
      if (energy_axis) axes.insert(axes.begin() + 1, Axis::kEnergy);
      if (c.extent == Extent::kSample) axes.push_back(Axis::kSample);
      break;
  }
  if (c.components > 1) axes.push_back(Axis::kComponent);
  return axes;
}

// The result's dimensions: their ids in the file and their lengths.
struct Dimensions {
  std::array<int, kAxes> ids{};
  std::array<std::size_t, kAxes> lengths{};
  bool energy_axis = false;

  Dimensions() = default;
  explicit Dimensions(const SweepConfig& config) : energy_axis(config.HasEnergyAxis()) {
    lengths = {config.mu.size(),
               config.energy.size(),
               static_cast<std::size_t>(config.ny),
               static_cast<std::size_t>(config.nx),
               static_cast<std::size_t>(config.samples),
               3};
  }
  bool Has(Axis axis) const { return axis != Axis::kEnergy || energy_axis; }
  int Id(Axis axis) const { return ids[static_cast<std::size_t>(axis)]; }
  std::size_t Length(Axis axis) const { return lengths[static_cast<std::size_t>(axis)]; }
  std::vector<int> IdsOf(const ColumnDescriptor& c) const {
    std::vector<int> dims;
    for (Axis axis : AxesOf(c, energy_axis)) dims.push_back(Id(axis));
    return dims;
  }
};

// A cell's place on an axis: where its value starts (all samples and
// components from 0).
std::size_t CoordinateOf(Axis axis, const CellKey& cell) {
  switch (axis) {
    case Axis::kPanel:
      return static_cast<std::size_t>(cell.panel);
    case Axis::kEnergy:
      return static_cast<std::size_t>(cell.energy);
    case Axis::kY:
      return static_cast<std::size_t>(cell.j);
    case Axis::kX:
      return static_cast<std::size_t>(cell.i);
    default:
      return 0;
  }
}

// The hyperslab of a cell's values of `c`: one place on every axis but the
// sample and component ones, which are whole; and on x, with `row`, the
// whole row of the grid from the cell's i.
void CellHyperslab(const ColumnDescriptor& c, const Dimensions& d, const CellKey& cell, bool row,
                   std::vector<std::size_t>* start, std::vector<std::size_t>* count) {
  start->clear();
  count->clear();
  for (Axis axis : AxesOf(c, d.energy_axis)) {
    const bool whole = axis == Axis::kSample || axis == Axis::kComponent;
    start->push_back(CoordinateOf(axis, cell));
    count->push_back(whole ? d.Length(axis) : axis == Axis::kX && row ? d.Length(Axis::kX) : 1);
  }
}

}  // namespace

struct NetcdfResultWriter::State {
  std::string path;
  SweepConfig config;
  ResultColumns columns;  // the config's: the variables defined
  int ncid = -1;
  std::vector<int> varids;  // by column; -1 for a column the result does not hold
  Dimensions dims;          // the config's, with the file's ids
  std::int64_t next = 0;
  std::vector<CellResult> row;  // the cells of the grid row being filled

  void WriteRow();
};

NetcdfResultWriter::NetcdfResultWriter(const std::string& path, const SweepConfig& config)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.path = path;
  s.config = config;
  s.columns = ResultColumnsOf(config);
  Check(nc_create(path.c_str(), NC_NETCDF4 | NC_CLOBBER, &s.ncid), path, "cannot create");
  s.dims = Dimensions(config);
  Dimensions& d = s.dims;
  for (int a = 0; a < kAxes; ++a) {
    if (!d.Has(static_cast<Axis>(a))) continue;
    Check(nc_def_dim(s.ncid, kAxisNames[a], d.lengths[a], &d.ids[a]), path,
          std::string("dimension ") + kAxisNames[a]);
  }
  const std::size_t nx = d.Length(Axis::kX), ny = d.Length(Axis::kY),
                    samples = d.Length(Axis::kSample);

  // Chunks: whole rows of x of one panel and slice, as many rows as fit in a
  // chunk; a small variable in one chunk.
  auto chunking = [&](const ColumnDescriptor& c) {
    const std::size_t per_cell =
        (c.extent == Extent::kSample ? samples : 1) * static_cast<std::size_t>(c.components);
    const std::size_t columns = std::min(nx, std::max<std::size_t>(1, kChunkValues / per_cell));
    const std::size_t rows =
        std::min(ny, std::max<std::size_t>(1, kChunkValues / (per_cell * columns)));
    std::vector<std::size_t> chunk;
    for (Axis axis : AxesOf(c, d.energy_axis)) {
      const bool grid = c.extent == Extent::kCell || c.extent == Extent::kSample ||
                        c.extent == Extent::kCellOverEnergy;
      if (!grid || axis == Axis::kSample || axis == Axis::kComponent) {
        chunk.push_back(d.Length(axis));
      } else {
        chunk.push_back(axis == Axis::kX ? columns : axis == Axis::kY ? rows : 1);
      }
    }
    return chunk;
  };

  s.varids.assign(kResultColumnCount, -1);
  for (int k = 0; k < kResultColumnCount; ++k) {
    const ColumnDescriptor& c = kResultColumns[k];
    if (!s.columns.Has(c)) continue;  // an opt-in layer left off: no variable
    const std::string name(c.name);
    const std::vector<int> dims = d.IdsOf(c);
    int& varid = s.varids[static_cast<std::size_t>(k)];
    Check(nc_def_var(s.ncid, name.c_str(), IsInteger(c.type) ? NC_INT : NC_DOUBLE,
                     static_cast<int>(dims.size()), dims.data(), &varid),
          path, "variable " + name);
    const std::vector<std::size_t> chunk = chunking(c);
    Check(nc_def_var_chunking(s.ncid, varid, NC_CHUNKED, chunk.data()), path, "chunks of " + name);
    Check(nc_def_var_deflate(s.ncid, varid, 1, 1, kDeflateLevel), path, "deflate of " + name);
    if (c.type == ValueType::kFloat64) {
      Check(nc_def_var_fill(s.ncid, varid, 0, &kNaN), path, "_FillValue of " + name);
    } else if ((c.type == ValueType::kInt32 &&
                (c.extent == Extent::kCell || c.extent == Extent::kSample)) ||
               c.extent == Extent::kCellOverEnergy) {
      // Indices (panel, i, j) are never missing: no fill value, so they stay
      // integers; onset_status is missing where the indicators were off.
      Check(nc_def_var_fill(s.ncid, varid, 0, &kMissingInt32), path, "_FillValue of " + name);
    }
    PutColumnAttributes(s.ncid, varid, c, path);
    if (name == "x" || name == "y") PutText(s.ncid, varid, "axis", name == "x" ? "X" : "Y", path);
    // One energy: a scalar coordinate of every cell value (CF 5.7), so
    // xarray reads ds.mle_mean.energy as the result's h.
    const bool on_cells = c.extent == Extent::kCell || c.extent == Extent::kSample;
    if (!d.energy_axis && on_cells) PutText(s.ncid, varid, "coordinates", "energy", path);
  }
  int scalar_energy = -1;
  if (!d.energy_axis) {
    Check(nc_def_var(s.ncid, "energy", NC_DOUBLE, 0, nullptr, &scalar_energy), path,
          "variable energy");
    PutText(s.ncid, scalar_energy, "units", "1", path);
    PutText(s.ncid, scalar_energy, "long_name",
            config.energy_relative ? "energy of the samples as configured, (h + |mu|)/|mu|"
                                   : "energy h of the samples",
            path);
    PutText(s.ncid, scalar_energy, "comment",
            "ensemble.energy: the one energy of this result, a scalar coordinate. A result with "
            "several energies has the dimension energy instead.",
            path);
  }
  // Coordinates of the two index dimensions.
  int sample_var = -1, component_var = -1;
  const int sample_dim = d.Id(Axis::kSample), component_dim = d.Id(Axis::kComponent);
  Check(nc_def_var(s.ncid, "sample", NC_INT, 1, &sample_dim, &sample_var), path, "variable sample");
  PutText(s.ncid, sample_var, "long_name", "sample of the cell's ensemble", path);
  PutText(s.ncid, sample_var, "units", "1", path);
  Check(nc_def_var(s.ncid, "component", NC_INT, 1, &component_dim, &component_var), path,
        "variable component");
  PutText(s.ncid, component_var, "long_name", "vector component in the body frame (1, 2, 3)", path);
  PutText(s.ncid, component_var, "units", "1", path);

  // The values the config fixes: the coordinates, μ, the index variables
  // and, with an energy axis, each slice's energy.
  auto put_ints = [&](int varid, const std::vector<int>& values, const char* what) {
    Check(nc_put_var_int(s.ncid, varid, values.data()), path, what);
  };
  auto put_doubles = [&](ColumnId column, const std::vector<double>& values) {
    Check(
        nc_put_var_double(s.ncid, s.varids[static_cast<std::size_t>(column.index)], values.data()),
        path, std::string(column.descriptor().name));
  };
  std::vector<int> index(
      std::max({d.Length(Axis::kPanel), nx, ny, samples, d.Length(Axis::kEnergy)}));
  for (std::size_t k = 0; k < index.size(); ++k) index[k] = static_cast<int>(k);
  put_ints(s.varids[static_cast<std::size_t>(Col("panel").index)], index, "panel");
  put_ints(s.varids[static_cast<std::size_t>(Col("i").index)], index, "i");
  put_ints(s.varids[static_cast<std::size_t>(Col("j").index)], index, "j");
  put_ints(sample_var, index, "sample");
  put_ints(component_var, {1, 2, 3}, "component");
  std::vector<double> x(nx), y(ny), mu;
  for (int i = 0; i < config.nx; ++i) x[static_cast<std::size_t>(i)] = GridX(config, i);
  for (int j = 0; j < config.ny; ++j) y[static_cast<std::size_t>(j)] = GridY(config, j);
  for (const Vec3& m : config.mu) mu.insert(mu.end(), {m[0], m[1], m[2]});
  put_doubles(Col("x"), x);
  put_doubles(Col("y"), y);
  put_doubles(Col("mu"), mu);
  if (scalar_energy >= 0) {
    Check(nc_put_var_double(s.ncid, scalar_energy, &config.energy[0]), path, "energy");
  }
  if (d.energy_axis) {
    put_ints(s.varids[static_cast<std::size_t>(Col("energy_index").index)], index, "energy_index");
    put_doubles(Col("energy"), config.energy);
    std::vector<double> absolute;  // (panel, energy)
    for (int p = 0; p < static_cast<int>(config.mu.size()); ++p) {
      for (int e = 0; e < config.EnergyCount(); ++e) {
        absolute.push_back(SliceEnergy(config, {.panel = p, .energy = e}));
      }
    }
    put_doubles(Col("energy_absolute"), absolute);
  }
}

NetcdfResultWriter::~NetcdfResultWriter() {
  if (state_ && state_->ncid >= 0) nc_close(state_->ncid);
}

void PutColumnAttributes(int ncid, int varid, const ColumnDescriptor& c, const std::string& path) {
  const std::string name(c.name);
  if (!c.units.empty()) PutText(ncid, varid, "units", c.units, path);
  PutText(ncid, varid, "long_name", c.long_name, path);
  if (!c.standard_name.empty()) PutText(ncid, varid, "standard_name", c.standard_name, path);
  PutText(ncid, varid, "comment", c.description, path);
  if (!c.flags.empty()) {
    std::vector<int> values;
    std::string meanings;
    for (const FlagMeaning& f : c.flags) {
      values.push_back(f.value);
      meanings.append(meanings.empty() ? "" : " ").append(f.meaning);
    }
    const char* key = c.type == ValueType::kFlagMask ? "flag_masks" : "flag_values";
    Check(nc_put_att_int(ncid, varid, key, NC_INT, values.size(), values.data()), path,
          std::string(key) + " of " + name);
    PutText(ncid, varid, "flag_meanings", meanings, path);
  }
}

void NetcdfResultWriter::Append(const CellResult& cell) {
  State& s = *state_;
  s.row.push_back(cell);
  ++s.next;
  if (static_cast<int>(s.row.size()) == s.config.nx) s.WriteRow();
}

void NetcdfResultWriter::State::WriteRow() {
  const CellKey first = CellAt(config, next - config.nx);
  const std::size_t samples = static_cast<std::size_t>(config.samples);
  std::vector<double> doubles;
  std::vector<int> ints;
  std::vector<std::size_t> start, count;
  for (int k = 0; k < kResultColumnCount; ++k) {
    const ColumnDescriptor& c = kResultColumns[k];
    // Over-energy values are the same in every slice's row: written once.
    const bool over_energy = c.extent == Extent::kCellOverEnergy;
    if (c.extent != Extent::kCell && c.extent != Extent::kSample && !over_energy) continue;
    if (!columns.Has(c) || (over_energy && first.energy != 0)) continue;
    const ColumnId column{k};
    const bool per_sample = c.extent == Extent::kSample;
    doubles.clear();
    for (const CellResult& cell : row) {
      for (std::size_t s = 0; s < (per_sample ? samples : 1); ++s) {
        for (int m = 0; m < c.components; ++m) {
          doubles.push_back(per_sample ? cell.GetSample(column, static_cast<int>(s), m)
                                       : cell.Get(column, m));
        }
      }
    }
    CellHyperslab(c, dims, first, /*row=*/true, &start, &count);
    const int varid = varids[static_cast<std::size_t>(k)];
    const std::string name(c.name);
    if (IsInteger(c.type)) {
      ints.resize(doubles.size());
      for (std::size_t n = 0; n < doubles.size(); ++n) {
        ints[n] = std::isnan(doubles[n]) ? kMissingInt32 : static_cast<int>(doubles[n]);
      }
      Check(nc_put_vara_int(ncid, varid, start.data(), count.data(), ints.data()), path, name);
    } else {
      Check(nc_put_vara_double(ncid, varid, start.data(), count.data(), doubles.data()), path,
            name);
    }
  }
  row.clear();
}

void NetcdfResultWriter::Close(const std::vector<std::pair<std::string, std::string>>& attributes) {
  State& s = *state_;
  if (s.next != s.config.CellCount()) {
    throw std::logic_error("NetcdfResultWriter: " + std::to_string(s.next) + " of " +
                           std::to_string(s.config.CellCount()) + " cells written");
  }
  for (const auto& [name, text] : attributes)
    PutText(s.ncid, NC_GLOBAL, name.c_str(), text, s.path);
  const int ncid = s.ncid;
  s.ncid = -1;
  Check(nc_close(ncid), s.path, "cannot close");
}

namespace {

// An atlas.nc opened for reading, closed when it goes out of scope.
struct OpenResultFile {
  explicit OpenResultFile(const SweepConfig& config) : dims(config) {}
  int ncid = -1;
  Dimensions dims;  // the config's, with the file's ids
  ~OpenResultFile() {
    if (ncid >= 0) nc_close(ncid);
  }
};

// Opens `path` and checks that it is a result of this schema, of the config
// with `config_hash`, with the config's dimensions.
void OpenResult(const std::string& path, std::uint64_t config_hash, const SweepConfig& config,
                OpenResultFile* file) {
  const std::uint64_t schema = SchemaDigest(ResultColumnsOf(config));
  // netCDF opens by name and would block on a FIFO: a regular file first.
  if (std::string why; !IsReadableRegularFile(path, &why)) throw std::runtime_error(why);
  Check(nc_open(path.c_str(), NC_NOWRITE, &file->ncid), path, "not a readable netCDF file");
  const int ncid = file->ncid;
  auto attribute = [&](const char* name) {
    std::size_t length = 0;
    if (nc_inq_attlen(ncid, NC_GLOBAL, name, &length) != NC_NOERR) return std::string();
    std::string text(length, '\0');
    if (nc_get_att_text(ncid, NC_GLOBAL, name, text.data()) != NC_NOERR) return std::string();
    return text;
  };
  if (attribute("result_schema") != Hex64(schema)) {
    throw std::runtime_error(path + ": not an atlas result of this schema (result_schema '" +
                             attribute("result_schema") + "')");
  }
  if (attribute("config_digest") != Hex64(config_hash)) {
    throw std::runtime_error(path + ": written by another configuration (config_digest '" +
                             attribute("config_digest") + "')");
  }
  for (int a = 0; a < kAxes; ++a) {
    if (!file->dims.Has(static_cast<Axis>(a))) continue;
    const std::size_t size = file->dims.lengths[a];
    std::size_t length = 0;
    if (nc_inq_dimid(ncid, kAxisNames[a], &file->dims.ids[a]) != NC_NOERR ||
        nc_inq_dimlen(ncid, file->dims.ids[a], &length) != NC_NOERR || length != size) {
      throw std::runtime_error(path + ": dimension '" + kAxisNames[a] + "' is not the config's " +
                               std::to_string(size));
    }
  }
}

// Checks that variable `name` of `c` lies on the dimensions of its extent.
void CheckDimensions(const OpenResultFile& file, const ColumnDescriptor& c, int varid,
                     const std::string& path) {
  const std::string name(c.name);
  int ndims = 0;
  int dimids[NC_MAX_VAR_DIMS];
  Check(nc_inq_var(file.ncid, varid, nullptr, nullptr, &ndims, dimids, nullptr), path, name);
  if (std::vector<int>(dimids, dimids + ndims) != file.dims.IdsOf(c)) {
    throw std::runtime_error(path + ": variable '" + name + "' is not on the dimensions of " +
                             std::string(ExtentName(c.extent)) + " values");
  }
}

}  // namespace

void ReadNetcdfResult(const std::string& path, std::uint64_t config_hash, ResultTable* table) {
  const SweepConfig& config = table->config();
  OpenResultFile file(config);
  OpenResult(path, config_hash, config, &file);
  const int ncid = file.ncid;
  std::vector<double> values;
  for (int k = 0; k < kResultColumnCount; ++k) {
    const ColumnDescriptor& c = kResultColumns[k];
    // An opt-in layer's columns are read only where the config computed them.
    if (c.extent == Extent::kSample || !table->columns().Has(c)) continue;
    const std::string name(c.name);
    int varid = -1;
    Check(nc_inq_varid(ncid, name.c_str(), &varid), path, "variable " + name);
    // The variable must have the shape of its extent before it is read.
    CheckDimensions(file, c, varid, path);
    const std::vector<Axis> axes = AxesOf(c, file.dims.energy_axis);
    std::size_t size = 1;
    for (Axis axis : axes) size *= file.dims.Length(axis);
    values.resize(size);
    Check(nc_get_var_double(ncid, varid, values.data()), path, "variable " + name);
    if (IsInteger(c.type)) {
      for (double& v : values) {
        if (v == kMissingInt32) v = kNaN;
      }
    }
    // Each cell's values: its place on the variable's axes, row-major.
    const ColumnId column{k};
    for (std::int64_t order = 0; order < table->cells(); ++order) {
      const CellKey cell = CellAt(config, order);
      std::size_t at = 0;
      for (Axis axis : axes) {
        if (axis != Axis::kComponent) at = at * file.dims.Length(axis) + CoordinateOf(axis, cell);
      }
      for (int m = 0; m < c.components; ++m) {
        table->Set(
            column, cell, m,
            values[at * static_cast<std::size_t>(c.components) + static_cast<std::size_t>(m)]);
      }
    }
  }
  // The coordinates are the config's centres, μ and energies, bit for bit.
  for (int p = 0; p < table->panels(); ++p) {
    for (int m = 0; m < 3; ++m) {
      if (table->Get(Col("mu"), {.panel = p}, m) != config.mu[static_cast<std::size_t>(p)][m]) {
        throw std::runtime_error(path + ": mu of panel " + std::to_string(p) +
                                 " is not the config's");
      }
    }
  }
  for (int i = 0; i < config.nx; ++i) {
    if (table->Get(Col("x"), {.i = i}) != GridX(config, i) || table->Get(Col("i"), {.i = i}) != i) {
      throw std::runtime_error(path + ": x[" + std::to_string(i) + "] is not the config's centre");
    }
  }
  for (int j = 0; j < config.ny; ++j) {
    if (table->Get(Col("y"), {.j = j}) != GridY(config, j) || table->Get(Col("j"), {.j = j}) != j) {
      throw std::runtime_error(path + ": y[" + std::to_string(j) + "] is not the config's centre");
    }
  }
  if (!config.HasEnergyAxis()) {
    int varid = -1;
    double energy = kNaN;
    Check(nc_inq_varid(ncid, "energy", &varid), path, "variable energy");
    Check(nc_get_var_double(ncid, varid, &energy), path, "variable energy");
    if (energy != config.energy[0]) {
      throw std::runtime_error(path + ": energy is not the config's");
    }
  }
  for (int e = 0; e < config.EnergyCount() && config.HasEnergyAxis(); ++e) {
    if (table->Get(Col("energy"), {.energy = e}) != config.energy[static_cast<std::size_t>(e)] ||
        table->Get(Col("energy_index"), {.energy = e}) != e) {
      throw std::runtime_error(path + ": energy[" + std::to_string(e) +
                               "] is not the config's slice");
    }
  }
}

CellResult ReadNetcdfCell(const std::string& path, std::uint64_t config_hash,
                          const SweepConfig& config, const CellKey& key) {
  if (!ContainsCell(config, key)) {
    std::string message = path;
    message += ": no cell ";
    message += CellName(key);
    message += " in its ";
    message += std::to_string(config.mu.size()) + " x ";
    if (config.HasEnergyAxis()) message += std::to_string(config.EnergyCount()) + " x ";
    message += std::to_string(config.nx) + " x " + std::to_string(config.ny) + " grid";
    throw std::runtime_error(message);
  }
  OpenResultFile file(config);
  OpenResult(path, config_hash, config, &file);
  CellResult cell(config.samples, ResultColumnsOf(config));
  const std::size_t samples = static_cast<std::size_t>(config.samples);
  std::vector<double> values;
  std::vector<std::size_t> start, count;
  for (int k = 0; k < kResultColumnCount; ++k) {
    const ColumnDescriptor& c = kResultColumns[k];
    if (!cell.columns().Has(c)) continue;  // not computed: missing
    const std::string name(c.name);
    int varid = -1;
    Check(nc_inq_varid(file.ncid, name.c_str(), &varid), path, "variable " + name);
    CheckDimensions(file, c, varid, path);
    CellHyperslab(c, file.dims, key, /*row=*/false, &start, &count);
    values.resize((c.extent == Extent::kSample ? samples : 1) *
                  static_cast<std::size_t>(c.components));
    Check(nc_get_vara_double(file.ncid, varid, start.data(), count.data(), values.data()), path,
          "variable " + name);
    const ColumnId column{k};
    for (std::size_t n = 0; n < values.size(); ++n) {
      double v = values[n];
      if (IsInteger(c.type) && v == kMissingInt32) v = kNaN;
      const int m = static_cast<int>(n % static_cast<std::size_t>(c.components));
      if (c.extent == Extent::kSample) {
        cell.SetSample(column, static_cast<int>(n / static_cast<std::size_t>(c.components)), m, v);
      } else {
        cell.Set(column, m, v);
      }
    }
  }
  // The cell is where the config puts it, bit for bit.
  const Vec3& mu = config.mu[static_cast<std::size_t>(key.panel)];
  const bool energy_ok =
      !config.HasEnergyAxis() ||
      (cell.Get(Col("energy_index")) == key.energy &&
       cell.Get(Col("energy")) == config.energy[static_cast<std::size_t>(key.energy)]);
  if (cell.Get(Col("panel")) != key.panel || cell.Get(Col("i")) != key.i ||
      cell.Get(Col("j")) != key.j || cell.Get(Col("x")) != GridX(config, key.i) ||
      cell.Get(Col("y")) != GridY(config, key.j) || cell.Get(Col("mu"), 0) != mu[0] ||
      cell.Get(Col("mu"), 1) != mu[1] || cell.Get(Col("mu"), 2) != mu[2] || !energy_ok) {
    std::string message = path;
    message += ": cell ";
    message += CellName(key);
    message += " is not at the config's place and mu";
    throw std::runtime_error(message);
  }
  return cell;
}

}  // namespace atlas
