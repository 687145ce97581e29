// The netCDF C calls every writer and reader here wraps: a status check
// that throws one line naming the file, text and number attributes; and,
// for the small files of one computation (atlas orbit --output, atlas
// section --output), a file written atomically and a table of columns, each
// a variable with its CF units, long name and definition.
//
//   int ncid = -1;
//   const std::string path = "orbit.nc";
//   atlas::netcdf::Check(nc_open(path.c_str(), NC_WRITE, &ncid), path, "cannot open");
//   atlas::netcdf::PutText(ncid, NC_GLOBAL, "title", "one orbit", path);
//
//   struct Crossings { std::vector<double> t; };   // what the rows come from
//   const Crossings rows{{0.5, 1.5, 2.5}};
//   static constexpr atlas::netcdf::Column<Crossings> kColumns[] = {
//       {"t", 1, "1", "time", "Time of the crossing.",
//        [](const Crossings& r, std::size_t row, int) { return r.t[row]; }}};
//   atlas::netcdf::AtomicNetcdf file("out.nc");         // a temporary beside out.nc
//   int dim = -1;
//   nc_def_dim(file.id(), "crossing", rows.t.size(), &dim);
//   const auto xyz = atlas::netcdf::DefineComponents(file.id(), file.path());  // (x, y, z)
//   const std::string& path = file.path();
//   auto vars = atlas::netcdf::DefineColumns<Crossings>(file.id(), dim, xyz.dim, kColumns, path);
//   nc_enddef(file.id());
//   atlas::netcdf::PutColumns<Crossings>(file.id(), vars, rows, rows.t.size(), kColumns, path);
//   file.Commit();  // closed and renamed onto out.nc
#ifndef ATLAS_SWEEP_RESULTS_NETCDF_IO_H_
#define ATLAS_SWEEP_RESULTS_NETCDF_IO_H_

#include <netcdf.h>

#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/model.h"

namespace atlas::netcdf {

// Throws std::runtime_error "PATH: WHAT: netCDF's message" unless NC_NOERR.
// HDF5 reports a failed write as "NetCDF: HDF error"; the system's reason (a
// full disk, a quota) is then in errno, added in brackets; errno is cleared
// after every call that succeeds so that a stale reason is never blamed.
inline void Check(int status, const std::string& path, const std::string& what) {
  const int reason = errno;
  if (status != NC_NOERR) {
    std::string message = path + ": " + what + ": " + nc_strerror(status);
    if (reason == ENOSPC || reason == EDQUOT || reason == EFBIG || reason == EIO ||
        reason == EROFS) {
      message += std::string(" (") + std::strerror(reason) + ")";
    }
    throw std::runtime_error(message);
  }
  errno = 0;
}

inline void PutText(int ncid, int varid, const char* name, std::string_view text,
                    const std::string& path) {
  Check(nc_put_att_text(ncid, varid, name, text.size(), text.data()), path,
        std::string("attribute ") + name);
}

inline void PutNumbers(int ncid, int varid, const char* name, std::span<const double> values,
                       const std::string& path) {
  Check(nc_put_att_double(ncid, varid, name, NC_DOUBLE, values.size(), values.data()), path,
        std::string("attribute ") + name);
}

// The body as global attributes: inertia and mu (three numbers each) and
// its regime (core/invariants.h), as the files of one computation (atlas
// section, atlas profile) record it.
void PutBodyAttributes(int ncid, const Body& body, const std::string& path);

// A netCDF-4 file that appears at `path` whole or not at all: created as a
// temporary beside it (files/owned_files.h's TemporaryPathFor, which a run
// directory's cleanup knows), closed and renamed onto `path` by Commit;
// destroyed without Commit, it is closed and removed.
class AtomicNetcdf {
 public:
  explicit AtomicNetcdf(std::string path);  // throws naming `path`
  ~AtomicNetcdf();
  AtomicNetcdf(const AtomicNetcdf&) = delete;
  AtomicNetcdf& operator=(const AtomicNetcdf&) = delete;

  int id() const { return ncid_; }
  const std::string& path() const { return path_; }
  void Commit();  // throws naming `path`

 private:
  std::string path_, temporary_;
  int ncid_ = -1;
};

// A variable of a table whose rows are read from a `Source`: its name (and
// CSV column), components (3: a second dimension `component`; in CSV one
// column per component, name_1 … name_3), CF units and long name, its
// definition (the comment attribute), its value at a row, and its type
// (NC_INT for counts and indices; the values are then whole numbers).
template <class Source>
struct Column {
  const char* name;
  int components;
  const char* units;
  const char* long_name;
  const char* comment;
  double (*value)(const Source& source, std::size_t row, int component);
  nc_type type = NC_DOUBLE;
};

// The dimension `component` (3) and its coordinate variable; its values
// are put by PutComponents once the file is in data mode.
struct ComponentDimension {
  int dim = -1, var = -1;
};
ComponentDimension DefineComponents(int ncid, const std::string& path);
void PutComponents(int ncid, const ComponentDimension& components, const std::string& path);

// Defines the columns as variables along `dim` (and `component_dim` for
// vectors), deflated, with units, long_name and comment; returns their ids.
template <class Source>
std::vector<int> DefineColumns(int ncid, int dim, int component_dim,
                               std::span<const Column<Source>> columns, const std::string& path) {
  std::vector<int> varids;
  for (const Column<Source>& c : columns) {
    const int dims[2] = {dim, component_dim};
    int varid = -1;
    Check(nc_def_var(ncid, c.name, c.type, c.components > 1 ? 2 : 1, dims, &varid), path,
          std::string("variable ") + c.name);
    Check(nc_def_var_deflate(ncid, varid, 1, 1, 4), path, std::string("deflate of ") + c.name);
    PutText(ncid, varid, "units", c.units, path);
    PutText(ncid, varid, "long_name", c.long_name, path);
    PutText(ncid, varid, "comment", c.comment, path);
    varids.push_back(varid);
  }
  return varids;
}

// The values of rows 0 … rows − 1 of `source` into rows first … first +
// rows − 1 of every column's variable (in data mode; along an unlimited
// dimension the file grows to hold them).
template <class Source>
void PutColumnRows(int ncid, const std::vector<int>& varids, const Source& source,
                   std::size_t first, std::size_t rows, std::span<const Column<Source>> columns,
                   const std::string& path) {
  std::vector<double> values;
  for (std::size_t n = 0; n < columns.size(); ++n) {
    const Column<Source>& c = columns[n];
    values.clear();
    for (std::size_t r = 0; r < rows; ++r) {
      for (int k = 0; k < c.components; ++k) values.push_back(c.value(source, r, k));
    }
    const std::size_t start[2] = {first, 0};
    const std::size_t count[2] = {rows, static_cast<std::size_t>(c.components)};
    // netCDF converts to the variable's type (exactly, for whole numbers).
    if (rows > 0) {
      Check(nc_put_vara_double(ncid, varids[n], start, count, values.data()), path, c.name);
    }
  }
}

// The values of `rows` rows of every column (in data mode).
template <class Source>
void PutColumns(int ncid, const std::vector<int>& varids, const Source& source, std::size_t rows,
                std::span<const Column<Source>> columns, const std::string& path) {
  PutColumnRows<Source>(ncid, varids, source, 0, rows, columns, path);
}

// The CSV header of the columns (vectors as name_1 … name_3), and `rows`
// rows, every double to 17 significant digits (it reads back exactly).
template <class Source>
std::string ColumnsCsvHeader(std::span<const Column<Source>> columns) {
  std::string out;
  const char* separator = "";
  for (const Column<Source>& c : columns) {
    for (int k = 0; k < c.components; ++k) {
      out += separator;
      out += c.name;
      if (c.components > 1) {
        out += '_';
        out += static_cast<char>('1' + k);
      }
      separator = ",";
    }
  }
  return out + '\n';
}
template <class Source>
std::string ColumnsCsvRows(const Source& source, std::size_t rows,
                           std::span<const Column<Source>> columns) {
  std::string out;
  const char* separator = "";
  char number[32];
  for (std::size_t r = 0; r < rows; ++r) {
    separator = "";
    for (const Column<Source>& c : columns) {
      for (int k = 0; k < c.components; ++k) {
        std::snprintf(number, sizeof number, "%s%.17g", separator, c.value(source, r, k));
        out += number;
        separator = ",";
      }
    }
    out += '\n';
  }
  return out;
}

// The header and the rows.
template <class Source>
std::string ColumnsCsv(const Source& source, std::size_t rows,
                       std::span<const Column<Source>> columns) {
  return ColumnsCsvHeader<Source>(columns) + ColumnsCsvRows<Source>(source, rows, columns);
}

}  // namespace atlas::netcdf

#endif  // ATLAS_SWEEP_RESULTS_NETCDF_IO_H_
