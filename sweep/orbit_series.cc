#include "sweep/orbit_series.h"

#include <netcdf.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "sweep/netcdf_io.h"

#ifndef ATLAS_GIT_COMMIT
#define ATLAS_GIT_COMMIT "unknown"
#endif

namespace atlas {
namespace {

using netcdf::Check;
using netcdf::PutText;

// A variable of the file: its name (and CSV column), components (3: one
// CSV column per component, name_1 … name_3), CF units and long name, the
// definition, and its value at a row.
struct SeriesColumn {
  const char* name;
  int components;
  const char* units;
  const char* long_name;
  const char* comment;
  double (*value)(const OrbitSeries& s, std::size_t row, int component);
};

const OrbitSeries::Point& P(const OrbitSeries& s, std::size_t row) { return s.points[row]; }

// The state series, on the dimension t. The model's units: time in units of
// the body's time scale, Ω in its inverse, H in units of I1 Ω² (data/config.md).
constexpr SeriesColumn kStateColumns[] = {
    {"t", 1, "1", "time", "Time of the accepted step (t = 0 the initial condition).",
     [](const OrbitSeries& s, std::size_t r, int) { return P(s, r).t; }},
    {"omega", 3, "1", "angular velocity in the body frame", "Omega(t), body frame.",
     [](const OrbitSeries& s, std::size_t r, int k) { return P(s, r).x[k]; }},
    {"gamma", 3, "1", "direction of the field in the body frame",
     "Gamma(t), body frame (a unit vector).",
     [](const OrbitSeries& s, std::size_t r, int k) { return P(s, r).x[3 + k]; }},
    {"energy", 1, "1", "energy", "H = <I Omega, Omega>/2 - <mu, Gamma>.",
     [](const OrbitSeries& s, std::size_t r, int) { return P(s, r).energy; }},
    {"energy_error", 1, "1", "energy error", "H(t) - H(0): the integration's drift.",
     [](const OrbitSeries& s, std::size_t r, int) { return P(s, r).energy - P(s, 0).energy; }},
    {"casimir", 1, "1", "Casimir |Gamma|^2", "|Gamma|^2, a Casimir of the Lie-Poisson bracket.",
     [](const OrbitSeries& s, std::size_t r, int) { return P(s, r).casimir; }},
    {"casimir_error", 1, "1", "error of the Casimir |Gamma|^2", "|Gamma(t)|^2 - |Gamma(0)|^2.",
     [](const OrbitSeries& s, std::size_t r, int) { return P(s, r).casimir - P(s, 0).casimir; }},
    {"area", 1, "1", "area integral <I Omega, Gamma>",
     "<I Omega, Gamma>, the other Casimir of the Lie-Poisson bracket.",
     [](const OrbitSeries& s, std::size_t r, int) { return P(s, r).area; }},
    {"area_error", 1, "1", "error of the area integral",
     "<I Omega, Gamma>(t) - <I Omega, Gamma>(0).",
     [](const OrbitSeries& s, std::size_t r, int) { return P(s, r).area - P(s, 0).area; }},
};

const LyapunovSample& R(const OrbitSeries& s, std::size_t row) { return s.renormalizations[row]; }

// The renormalisation series, on the dimension t_renormalization: the
// indicators' convergence, one LyapunovSample per renormalisation and at T.
constexpr SeriesColumn kRenormalizationColumns[] = {
    {"t_renormalization", 1, "1", "time of the renormalisation",
     "Every renormalisation interval tau of the tangent vector, and T.",
     [](const OrbitSeries& s, std::size_t r, int) { return R(s, r).t; }},
    {"ln_tangent_growth", 1, "1", "logarithm of the tangent vector's growth",
     "ln |delta(t)| of the tangent vector, |delta(0)| = 1, summed over the renormalisations; "
     "with no transient the finite-time maximal Lyapunov exponent is ln_tangent_growth / t.",
     [](const OrbitSeries& s, std::size_t r, int) { return R(s, r).log_growth; }},
    {"megno_y", 1, "1", "MEGNO Y(t)",
     "Y(t) = (2/t) int_0^t s (d/ds) ln|delta(s)| ds (Cincotta & Simo 2000), from every step.",
     [](const OrbitSeries& s, std::size_t r, int) { return R(s, r).megno; }},
    {"megno", 1, "1", "mean MEGNO <Y>(t)",
     "<Y>(t) = (1/t) int_0^t Y(s) ds, the value atlas orbit reports as megno at t = T (-> 2 on "
     "quasi-periodic orbits, grows like lambda t / 2 on chaotic ones).",
     [](const OrbitSeries& s, std::size_t r, int) { return R(s, r).mean_megno; }},
    {"mle", 1, "1", "finite-time maximal Lyapunov exponent",
     "Benettin's estimate at t: the sum of ln|delta| over the renormalisations after the "
     "transient divided by (t - transient), per model time unit; nan inside the transient; at "
     "t = T the value atlas orbit reports as mle.",
     [](const OrbitSeries& s, std::size_t r, int) { return R(s, r).mle; }},
    {"fli", 1, "1", "fast Lyapunov indicator up to t",
     "sup over the accepted steps s <= t of ln|delta(s)|, |delta(0)| = 1 (Froeschle, Lega & "
     "Gonczi 1997); at t = T the value atlas orbit reports as fli.",
     [](const OrbitSeries& s, std::size_t r, int) { return R(s, r).fli; }},
};

// A temporary beside `path`, renamed onto it by Commit, removed otherwise.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path)
      : path_(std::move(path)), temporary_(path_ + ".tmp" + std::to_string(::getpid())) {}
  ~AtomicFile() {
    if (!committed_) std::remove(temporary_.c_str());
  }
  const std::string& temporary() const { return temporary_; }
  void Commit() {
    std::error_code error;
    std::filesystem::rename(temporary_, path_, error);
    if (error) throw std::runtime_error(path_ + ": cannot write: " + error.message());
    committed_ = true;
  }

 private:
  std::string path_, temporary_;
  bool committed_ = false;
};

template <std::size_t N>
void WriteCsv(const std::string& path, const OrbitSeries& s, std::size_t rows,
              const SeriesColumn (&columns)[N]) {
  AtomicFile file(path);
  std::FILE* out = std::fopen(file.temporary().c_str(), "w");
  if (out == nullptr) throw std::runtime_error(path + ": cannot create");
  const char* separator = "";
  for (const SeriesColumn& c : columns) {
    for (int k = 0; k < c.components; ++k) {
      if (c.components == 1) {
        std::fprintf(out, "%s%s", separator, c.name);
      } else {
        std::fprintf(out, "%s%s_%d", separator, c.name, k + 1);
      }
      separator = ",";
    }
  }
  std::fputc('\n', out);
  for (std::size_t r = 0; r < rows; ++r) {
    separator = "";
    for (const SeriesColumn& c : columns) {
      for (int k = 0; k < c.components; ++k) {
        std::fprintf(out, "%s%.17g", separator, c.value(s, r, k));
        separator = ",";
      }
    }
    std::fputc('\n', out);
  }
  const bool ok = std::ferror(out) == 0;
  if (std::fclose(out) != 0 || !ok) throw std::runtime_error(path + ": cannot write");
  file.Commit();
}

// The variables of one dimension `dim` (named as the first column, its
// coordinate), then their values once the file is in data mode.
template <std::size_t N>
std::vector<int> DefineVariables(int ncid, int dim, int component_dim,
                                 const SeriesColumn (&columns)[N], const std::string& path) {
  std::vector<int> varids;
  for (const SeriesColumn& c : columns) {
    const int dims[2] = {dim, component_dim};
    int varid = -1;
    Check(nc_def_var(ncid, c.name, NC_DOUBLE, c.components > 1 ? 2 : 1, dims, &varid), path,
          std::string("variable ") + c.name);
    Check(nc_def_var_deflate(ncid, varid, 1, 1, 4), path, std::string("deflate of ") + c.name);
    PutText(ncid, varid, "units", c.units, path);
    PutText(ncid, varid, "long_name", c.long_name, path);
    PutText(ncid, varid, "comment", c.comment, path);
    varids.push_back(varid);
  }
  return varids;
}

template <std::size_t N>
void PutVariables(int ncid, const std::vector<int>& varids, const OrbitSeries& s, std::size_t rows,
                  const SeriesColumn (&columns)[N], const std::string& path) {
  std::vector<double> values;
  for (std::size_t n = 0; n < N; ++n) {
    const SeriesColumn& c = columns[n];
    values.clear();
    for (std::size_t r = 0; r < rows; ++r) {
      for (int k = 0; k < c.components; ++k) values.push_back(c.value(s, r, k));
    }
    if (rows > 0) Check(nc_put_var_double(ncid, varids[n], values.data()), path, c.name);
  }
}

void WriteNetcdf(const std::string& path, const OrbitSeries& s,
                 const std::vector<std::pair<std::string, std::string>>& attributes) {
  AtomicFile file(path);
  int ncid = -1;
  Check(nc_create(file.temporary().c_str(), NC_NETCDF4 | NC_CLOBBER, &ncid), path, "cannot create");
  struct Closer {
    int& id;
    ~Closer() {
      if (id >= 0) nc_close(id);
    }
  } closer{ncid};
  int time_dim = -1, renormalization_dim = -1, component_dim = -1, component_var = -1;
  Check(nc_def_dim(ncid, "t", s.points.size(), &time_dim), path, "dimension t");
  Check(nc_def_dim(ncid, "component", 3, &component_dim), path, "dimension component");
  Check(nc_def_var(ncid, "component", NC_INT, 1, &component_dim, &component_var), path,
        "variable component");
  PutText(ncid, component_var, "long_name", "vector component in the body frame (1, 2, 3)", path);
  PutText(ncid, component_var, "units", "1", path);
  const std::vector<int> state_vars =
      DefineVariables(ncid, time_dim, component_dim, kStateColumns, path);
  std::vector<int> renormalization_vars;
  if (!s.renormalizations.empty()) {
    Check(nc_def_dim(ncid, "t_renormalization", s.renormalizations.size(), &renormalization_dim),
          path, "dimension t_renormalization");
    renormalization_vars =
        DefineVariables(ncid, renormalization_dim, component_dim, kRenormalizationColumns, path);
  }
  PutText(ncid, NC_GLOBAL, "Conventions", "CF-1.8", path);
  PutText(ncid, NC_GLOBAL, "git_commit", ATLAS_GIT_COMMIT, path);
  for (const auto& [name, text] : attributes) PutText(ncid, NC_GLOBAL, name.c_str(), text, path);
  Check(nc_enddef(ncid), path, "cannot define");
  const int components[3] = {1, 2, 3};
  Check(nc_put_var_int(ncid, component_var, components), path, "component");
  PutVariables(ncid, state_vars, s, s.points.size(), kStateColumns, path);
  if (!s.renormalizations.empty()) {
    PutVariables(ncid, renormalization_vars, s, s.renormalizations.size(), kRenormalizationColumns,
                 path);
  }
  const int id = ncid;
  ncid = -1;
  Check(nc_close(id), path, "cannot close");
  file.Commit();
}

bool EndsWith(const std::string& text, const std::string& end) {
  return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
}

}  // namespace

OrbitSeriesRecorder::OrbitSeriesRecorder(const Body& body, const State& x0, double interval)
    : body_(body), interval_(interval) {
  series_.points.push_back(PointAt(0.0, x0));
  next_ = interval_;
}

OrbitSeries::Point OrbitSeriesRecorder::PointAt(double t, const State& x) const {
  const Vec3 omega = x.head<3>(), gamma = x.tail<3>();
  return {t, x, Energy(body_, x.data()), gamma.squaredNorm(),
          body_.inertia.cwiseProduct(omega).dot(gamma)};
}

StepObserver OrbitSeriesRecorder::Observer() {
  return [this](const Orbit& o, double) {
    if (interval_ > 0 && o.t < next_) {
      last_ = PointAt(o.t, o.x);
      last_kept_ = false;
      return;
    }
    series_.points.push_back(PointAt(o.t, o.x));
    last_kept_ = true;
    // The next multiple of the interval after this step.
    while (interval_ > 0 && next_ <= o.t) next_ = interval_ * static_cast<double>(++multiple_);
  };
}

void OrbitSeriesRecorder::Finish(std::vector<LyapunovSample> renormalizations) {
  if (!last_kept_) series_.points.push_back(last_);
  last_kept_ = true;
  series_.renormalizations = std::move(renormalizations);
}

std::string RenormalizationCsvPath(const std::string& csv_path) {
  return csv_path.substr(0, csv_path.size() - 4) + ".renormalization.csv";
}

void WriteOrbitSeries(const std::string& path, const OrbitSeries& series,
                      const std::vector<std::pair<std::string, std::string>>& attributes) {
  if (EndsWith(path, ".nc")) {
    WriteNetcdf(path, series, attributes);
  } else if (EndsWith(path, ".csv")) {
    WriteCsv(path, series, series.points.size(), kStateColumns);
    if (!series.renormalizations.empty()) {
      WriteCsv(RenormalizationCsvPath(path), series, series.renormalizations.size(),
               kRenormalizationColumns);
    }
  } else {
    throw std::runtime_error(path + ": the output must end in .nc (netCDF) or .csv");
  }
}

}  // namespace atlas
