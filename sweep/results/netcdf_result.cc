#include "sweep/results/netcdf_result.h"

#include <netcdf.h>

#include <algorithm>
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

// The variable's dimensions (ids in the order panel, y, x, sample, component).
struct Dimensions {
  int panel, y, x, sample, component;
};

std::vector<int> DimensionsOf(const ColumnDescriptor& c, const Dimensions& d) {
  std::vector<int> dims;
  switch (c.extent) {
    case Extent::kPanel:
      dims = {d.panel};
      break;
    case Extent::kAlongX:
      dims = {d.x};
      break;
    case Extent::kAlongY:
      dims = {d.y};
      break;
    case Extent::kCell:
      dims = {d.panel, d.y, d.x};
      break;
    case Extent::kSample:
      dims = {d.panel, d.y, d.x, d.sample};
      break;
  }
  if (c.components > 1) dims.push_back(d.component);
  return dims;
}

}  // namespace

struct NetcdfResultWriter::State {
  std::string path;
  SweepConfig config;
  ResultColumns columns;  // the config's: the variables defined
  int ncid = -1;
  std::vector<int> varids;  // by column; -1 for a column the result does not hold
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
  const std::size_t panels = config.mu.size(), nx = static_cast<std::size_t>(config.nx),
                    ny = static_cast<std::size_t>(config.ny),
                    samples = static_cast<std::size_t>(config.samples);
  Dimensions d{};
  Check(nc_def_dim(s.ncid, "panel", panels, &d.panel), path, "dimension panel");
  Check(nc_def_dim(s.ncid, "y", ny, &d.y), path, "dimension y");
  Check(nc_def_dim(s.ncid, "x", nx, &d.x), path, "dimension x");
  Check(nc_def_dim(s.ncid, "sample", samples, &d.sample), path, "dimension sample");
  Check(nc_def_dim(s.ncid, "component", 3, &d.component), path, "dimension component");

  // Chunks: whole rows of x of one panel, as many rows as fit in a chunk.
  auto chunking = [&](const ColumnDescriptor& c) {
    const std::size_t per_cell =
        (c.extent == Extent::kSample ? samples : 1) * static_cast<std::size_t>(c.components);
    std::vector<std::size_t> chunk;
    switch (c.extent) {
      case Extent::kPanel:
        chunk = {panels};
        break;
      case Extent::kAlongX:
        chunk = {nx};
        break;
      case Extent::kAlongY:
        chunk = {ny};
        break;
      case Extent::kCell:
      case Extent::kSample: {
        const std::size_t columns = std::min(nx, std::max<std::size_t>(1, kChunkValues / per_cell));
        const std::size_t rows =
            std::min(ny, std::max<std::size_t>(1, kChunkValues / (per_cell * columns)));
        chunk = {1, rows, columns};
        if (c.extent == Extent::kSample) chunk.push_back(samples);
        break;
      }
    }
    if (c.components > 1) chunk.push_back(3);
    return chunk;
  };

  s.varids.assign(kResultColumnCount, -1);
  for (int k = 0; k < kResultColumnCount; ++k) {
    const ColumnDescriptor& c = kResultColumns[k];
    if (!s.columns.Has(c)) continue;  // an opt-in layer left off: no variable
    const std::string name(c.name);
    const std::vector<int> dims = DimensionsOf(c, d);
    int& varid = s.varids[static_cast<std::size_t>(k)];
    Check(nc_def_var(s.ncid, name.c_str(), IsInteger(c.type) ? NC_INT : NC_DOUBLE,
                     static_cast<int>(dims.size()), dims.data(), &varid),
          path, "variable " + name);
    const std::vector<std::size_t> chunk = chunking(c);
    Check(nc_def_var_chunking(s.ncid, varid, NC_CHUNKED, chunk.data()), path, "chunks of " + name);
    Check(nc_def_var_deflate(s.ncid, varid, 1, 1, kDeflateLevel), path, "deflate of " + name);
    if (c.type == ValueType::kFloat64) {
      Check(nc_def_var_fill(s.ncid, varid, 0, &kNaN), path, "_FillValue of " + name);
    } else if (c.type == ValueType::kInt32 &&
               (c.extent == Extent::kCell || c.extent == Extent::kSample)) {
      // Indices (panel, i, j) are never missing: no fill value, so they stay integers.
      Check(nc_def_var_fill(s.ncid, varid, 0, &kMissingInt32), path, "_FillValue of " + name);
    }
    if (!c.units.empty()) PutText(s.ncid, varid, "units", c.units, path);
    PutText(s.ncid, varid, "long_name", c.long_name, path);
    if (!c.standard_name.empty()) PutText(s.ncid, varid, "standard_name", c.standard_name, path);
    PutText(s.ncid, varid, "comment", c.description, path);
    if (!c.flags.empty()) {
      std::vector<int> values;
      std::string meanings;
      for (const FlagMeaning& f : c.flags) {
        values.push_back(f.value);
        meanings.append(meanings.empty() ? "" : " ").append(f.meaning);
      }
      const char* key = c.type == ValueType::kFlagMask ? "flag_masks" : "flag_values";
      Check(nc_put_att_int(s.ncid, varid, key, NC_INT, values.size(), values.data()), path,
            std::string(key) + " of " + name);
      PutText(s.ncid, varid, "flag_meanings", meanings, path);
    }
    if (name == "x" || name == "y") PutText(s.ncid, varid, "axis", name == "x" ? "X" : "Y", path);
  }
  // Coordinates of the two index dimensions.
  int sample_var = -1, component_var = -1;
  Check(nc_def_var(s.ncid, "sample", NC_INT, 1, &d.sample, &sample_var), path, "variable sample");
  PutText(s.ncid, sample_var, "long_name", "sample of the cell's ensemble", path);
  PutText(s.ncid, sample_var, "units", "1", path);
  Check(nc_def_var(s.ncid, "component", NC_INT, 1, &d.component, &component_var), path,
        "variable component");
  PutText(s.ncid, component_var, "long_name", "vector component in the body frame (1, 2, 3)", path);
  PutText(s.ncid, component_var, "units", "1", path);

  // The values the config fixes: the coordinates, μ and the index variables.
  auto put_ints = [&](int varid, const std::vector<int>& values, const char* what) {
    Check(nc_put_var_int(s.ncid, varid, values.data()), path, what);
  };
  auto put_doubles = [&](ColumnId column, const std::vector<double>& values) {
    Check(
        nc_put_var_double(s.ncid, s.varids[static_cast<std::size_t>(column.index)], values.data()),
        path, std::string(column.descriptor().name));
  };
  std::vector<int> index(std::max({panels, nx, ny, samples}));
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
}

NetcdfResultWriter::~NetcdfResultWriter() {
  if (state_ && state_->ncid >= 0) nc_close(state_->ncid);
}

void NetcdfResultWriter::Append(const CellResult& cell) {
  State& s = *state_;
  s.row.push_back(cell);
  ++s.next;
  if (static_cast<int>(s.row.size()) == s.config.nx) s.WriteRow();
}

void NetcdfResultWriter::State::WriteRow() {
  const std::int64_t first = next - config.nx;
  const std::int64_t per_panel = static_cast<std::int64_t>(config.nx) * config.ny;
  const std::size_t panel = static_cast<std::size_t>(first / per_panel);
  const std::size_t j = static_cast<std::size_t>(first % per_panel / config.nx);
  const std::size_t nx = static_cast<std::size_t>(config.nx);
  const std::size_t samples = static_cast<std::size_t>(config.samples);
  std::vector<double> doubles;
  std::vector<int> ints;
  for (int k = 0; k < kResultColumnCount; ++k) {
    const ColumnDescriptor& c = kResultColumns[k];
    if (c.extent != Extent::kCell && c.extent != Extent::kSample) continue;
    if (!columns.Has(c)) continue;
    const ColumnId column{k};
    const bool per_sample = c.extent == Extent::kSample;
    const std::size_t components = static_cast<std::size_t>(c.components);
    doubles.clear();
    for (const CellResult& cell : row) {
      for (std::size_t s = 0; s < (per_sample ? samples : 1); ++s) {
        for (int m = 0; m < c.components; ++m) {
          doubles.push_back(per_sample ? cell.GetSample(column, static_cast<int>(s), m)
                                       : cell.Get(column, m));
        }
      }
    }
    std::vector<std::size_t> start = {panel, j, 0}, count = {1, 1, nx};
    if (per_sample) {
      start.push_back(0);
      count.push_back(samples);
    }
    if (components > 1) {
      start.push_back(0);
      count.push_back(components);
    }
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
  int ncid = -1;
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
  const std::pair<const char*, std::size_t> dims[] = {
      {"panel", config.mu.size()},
      {"y", static_cast<std::size_t>(config.ny)},
      {"x", static_cast<std::size_t>(config.nx)},
      {"sample", static_cast<std::size_t>(config.samples)},
      {"component", 3}};
  for (const auto& [name, size] : dims) {
    int dimid = -1;
    std::size_t length = 0;
    if (nc_inq_dimid(ncid, name, &dimid) != NC_NOERR ||
        nc_inq_dimlen(ncid, dimid, &length) != NC_NOERR || length != size) {
      throw std::runtime_error(path + ": dimension '" + name + "' is not the config's " +
                               std::to_string(size));
    }
  }
}

}  // namespace

void ReadNetcdfResult(const std::string& path, std::uint64_t config_hash, ResultTable* table) {
  const SweepConfig& config = table->config();
  OpenResultFile file;
  OpenResult(path, config_hash, config, &file);
  const int ncid = file.ncid;
  const std::int64_t cells = table->cells();
  std::vector<double> values;
  for (int k = 0; k < kResultColumnCount; ++k) {
    const ColumnDescriptor& c = kResultColumns[k];
    // An opt-in layer's columns are read only where the config computed them.
    if (c.extent == Extent::kSample || !table->columns().Has(c)) continue;
    const std::string name(c.name);
    int varid = -1;
    Check(nc_inq_varid(ncid, name.c_str(), &varid), path, "variable " + name);
    std::size_t expected = static_cast<std::size_t>(c.components);
    switch (c.extent) {
      case Extent::kPanel:
        expected *= config.mu.size();
        break;
      case Extent::kAlongX:
        expected *= static_cast<std::size_t>(config.nx);
        break;
      case Extent::kAlongY:
        expected *= static_cast<std::size_t>(config.ny);
        break;
      default:
        expected *= static_cast<std::size_t>(cells);
        break;
    }
    // The variable must have the shape of its extent before it is read.
    int ndims = 0;
    int dimids[NC_MAX_VAR_DIMS];
    Check(nc_inq_var(ncid, varid, nullptr, nullptr, &ndims, dimids, nullptr), path, name);
    std::size_t size = 1;
    for (int n = 0; n < ndims; ++n) {
      std::size_t length = 0;
      Check(nc_inq_dimlen(ncid, dimids[n], &length), path, name);
      size *= length;
    }
    if (size != expected) {
      throw std::runtime_error(path + ": variable '" + name + "' has " + std::to_string(size) +
                               " values, expected " + std::to_string(expected));
    }
    values.resize(expected);
    Check(nc_get_var_double(ncid, varid, values.data()), path, "variable " + name);
    if (IsInteger(c.type)) {
      for (double& v : values) {
        if (v == kMissingInt32) v = kNaN;
      }
    }
    const ColumnId column{k};
    for (int p = 0; p < table->panels(); ++p) {
      for (int j = 0; j < config.ny; ++j) {
        for (int i = 0; i < config.nx; ++i) {
          const CellKey cell{.panel = p, .i = i, .j = j};
          for (int m = 0; m < c.components; ++m) {
            std::size_t at = 0;
            switch (c.extent) {
              case Extent::kPanel:
                at = static_cast<std::size_t>(p);
                break;
              case Extent::kAlongX:
                at = static_cast<std::size_t>(i);
                break;
              case Extent::kAlongY:
                at = static_cast<std::size_t>(j);
                break;
              default:
                at = static_cast<std::size_t>(table->CellIndex(cell));
                break;
            }
            table->Set(
                column, cell, m,
                values[at * static_cast<std::size_t>(c.components) + static_cast<std::size_t>(m)]);
          }
        }
      }
    }
  }
  // The coordinates are the config's centres and μ, bit for bit.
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
}

CellResult ReadNetcdfCell(const std::string& path, std::uint64_t config_hash,
                          const SweepConfig& config, const CellKey& key) {
  const auto [panel, i, j] = key;
  if (panel < 0 || panel >= static_cast<int>(config.mu.size()) || i < 0 || i >= config.nx ||
      j < 0 || j >= config.ny) {
    std::string message = path;
    message += ": no cell ";
    message += CellName(key);
    message += " in its ";
    message += std::to_string(config.mu.size()) + " x " + std::to_string(config.nx) + " x " +
               std::to_string(config.ny) + " grid";
    throw std::runtime_error(message);
  }
  OpenResultFile file;
  OpenResult(path, config_hash, config, &file);
  Dimensions d{};
  Check(nc_inq_dimid(file.ncid, "panel", &d.panel), path, "dimension panel");
  Check(nc_inq_dimid(file.ncid, "y", &d.y), path, "dimension y");
  Check(nc_inq_dimid(file.ncid, "x", &d.x), path, "dimension x");
  Check(nc_inq_dimid(file.ncid, "sample", &d.sample), path, "dimension sample");
  Check(nc_inq_dimid(file.ncid, "component", &d.component), path, "dimension component");
  CellResult cell(config.samples, ResultColumnsOf(config));
  const std::size_t samples = static_cast<std::size_t>(config.samples);
  std::vector<double> values;
  for (int k = 0; k < kResultColumnCount; ++k) {
    const ColumnDescriptor& c = kResultColumns[k];
    if (!cell.columns().Has(c)) continue;  // not computed: missing
    const std::string name(c.name);
    int varid = -1, ndims = 0;
    int dimids[NC_MAX_VAR_DIMS];
    Check(nc_inq_varid(file.ncid, name.c_str(), &varid), path, "variable " + name);
    Check(nc_inq_var(file.ncid, varid, nullptr, nullptr, &ndims, dimids, nullptr), path, name);
    if (std::vector<int>(dimids, dimids + ndims) != DimensionsOf(c, d)) {
      throw std::runtime_error(path + ": variable '" + name + "' is not on the dimensions of " +
                               std::string(ExtentName(c.extent)) + " values");
    }
    // The hyperslab of the cell in the variable's dimensions (DimensionsOf).
    std::vector<std::size_t> start, count;
    switch (c.extent) {
      case Extent::kPanel:
        start = {static_cast<std::size_t>(panel)};
        break;
      case Extent::kAlongX:
        start = {static_cast<std::size_t>(i)};
        break;
      case Extent::kAlongY:
        start = {static_cast<std::size_t>(j)};
        break;
      case Extent::kCell:
      case Extent::kSample:
        start = {static_cast<std::size_t>(panel), static_cast<std::size_t>(j),
                 static_cast<std::size_t>(i)};
        break;
    }
    count.assign(start.size(), 1);
    if (c.extent == Extent::kSample) {
      start.push_back(0);
      count.push_back(samples);
    }
    if (c.components > 1) {
      start.push_back(0);
      count.push_back(static_cast<std::size_t>(c.components));
    }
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
  const Vec3& mu = config.mu[static_cast<std::size_t>(panel)];
  if (cell.Get(Col("panel")) != panel || cell.Get(Col("i")) != i || cell.Get(Col("j")) != j ||
      cell.Get(Col("x")) != GridX(config, i) || cell.Get(Col("y")) != GridY(config, j) ||
      cell.Get(Col("mu"), 0) != mu[0] || cell.Get(Col("mu"), 1) != mu[1] ||
      cell.Get(Col("mu"), 2) != mu[2]) {
    std::string message = path;
    message += ": cell ";
    message += CellName(key);
    message += " is not at the config's place and mu";
    throw std::runtime_error(message);
  }
  return cell;
}

}  // namespace atlas
