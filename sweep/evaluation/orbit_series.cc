#include "sweep/evaluation/orbit_series.h"

#include <netcdf.h>

#include <cmath>
#include <stdexcept>

#include "files/atomic_file.h"
#include "sweep/results/netcdf_io.h"

#ifndef ATLAS_GIT_COMMIT
#define ATLAS_GIT_COMMIT "unknown"
#endif

namespace atlas {
namespace {

using netcdf::Check;
using netcdf::PutText;
// A variable of the file (and a CSV column): sweep/results/netcdf_io.h.
using SeriesColumn = netcdf::Column<OrbitSeries>;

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
     [](const OrbitSeries& s, std::size_t r, int) { return P(s, r).energy - s.origin.energy; }},
    {"casimir", 1, "1", "Casimir |Gamma|^2", "|Gamma|^2, a Casimir of the Lie-Poisson bracket.",
     [](const OrbitSeries& s, std::size_t r, int) { return P(s, r).casimir; }},
    {"casimir_error", 1, "1", "error of the Casimir |Gamma|^2", "|Gamma(t)|^2 - |Gamma(0)|^2.",
     [](const OrbitSeries& s, std::size_t r, int) { return P(s, r).casimir - s.origin.casimir; }},
    {"area", 1, "1", "area integral <I Omega, Gamma>",
     "<I Omega, Gamma>, the other Casimir of the Lie-Poisson bracket.",
     [](const OrbitSeries& s, std::size_t r, int) { return P(s, r).area; }},
    {"area_error", 1, "1", "error of the area integral",
     "<I Omega, Gamma>(t) - <I Omega, Gamma>(0).",
     [](const OrbitSeries& s, std::size_t r, int) { return P(s, r).area - s.origin.area; }},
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
     "transient divided by (t - transient), in 1/t0 (t0 = sqrt(I1/|mu|), docs/model.md); nan "
     "inside the transient; at "
     "t = T the value atlas orbit reports as mle.",
     [](const OrbitSeries& s, std::size_t r, int) { return R(s, r).mle; }},
    {"fli", 1, "1", "fast Lyapunov indicator up to t",
     "sup over the accepted steps s <= t of ln|delta(s)|, |delta(0)| = 1 (Froeschle, Lega & "
     "Gonczi 1997); at t = T the value atlas orbit reports as fli.",
     [](const OrbitSeries& s, std::size_t r, int) { return R(s, r).fli; }},
};

bool EndsWith(const std::string& text, const std::string& end) {
  return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
}

}  // namespace

// The temporary file the rows stream into: a netCDF-4 file whose dimension
// t is unlimited, or the CSV text.
struct OrbitSeriesWriter::Output {
  std::unique_ptr<netcdf::AtomicNetcdf> nc;
  netcdf::ComponentDimension components;
  std::vector<int> state_vars;
  std::unique_ptr<AtomicFile> csv;
};

OrbitSeriesWriter::OrbitSeriesWriter(const std::string& path, const Body& body, const State& x0,
                                     double interval)
    : path_(path), body_(body), interval_(interval), output_(std::make_unique<Output>()) {
  if (EndsWith(path, ".nc")) {
    output_->nc = std::make_unique<netcdf::AtomicNetcdf>(path);
    const int ncid = output_->nc->id();
    int time_dim = -1;
    Check(nc_def_dim(ncid, "t", NC_UNLIMITED, &time_dim), path, "dimension t");
    output_->components = netcdf::DefineComponents(ncid, path);
    output_->state_vars = netcdf::DefineColumns<OrbitSeries>(
        ncid, time_dim, output_->components.dim, kStateColumns, path);
    // Chunks of one write along the growing t (netCDF's default for an
    // unlimited dimension is far smaller, and slow), each written once: a
    // cache of two chunks per variable, not netCDF's 16 MiB, which fills
    // with the written chunks and grew the memory with the orbit.
    for (std::size_t n = 0; n < output_->state_vars.size(); ++n) {
      const std::size_t chunk[2] = {kOrbitSeriesChunkRows, 3};
      const int varid = output_->state_vars[n];
      Check(nc_def_var_chunking(ncid, varid, NC_CHUNKED, chunk), path,
            std::string("chunks of ") + kStateColumns[n].name);
      Check(nc_set_var_chunk_cache(ncid, varid, 2 * kOrbitSeriesChunkRows * 3 * sizeof(double), 7,
                                   1.0f),
            path, std::string("chunk cache of ") + kStateColumns[n].name);
    }
    PutText(ncid, NC_GLOBAL, "Conventions", "CF-1.8", path);
    PutText(ncid, NC_GLOBAL, "git_commit", ATLAS_GIT_COMMIT, path);
    Check(nc_enddef(ncid), path, "cannot define");
    netcdf::PutComponents(ncid, output_->components, path);
  } else if (EndsWith(path, ".csv")) {
    output_->csv = std::make_unique<AtomicFile>(path);
    output_->csv->Write(netcdf::ColumnsCsvHeader<OrbitSeries>(kStateColumns));
  } else {
    throw std::runtime_error(path + ": the output must end in .nc (netCDF) or .csv");
  }
  series_.origin = PointAt(0.0, x0);
  Keep(series_.origin);
  next_ = interval_;
}

OrbitSeriesWriter::~OrbitSeriesWriter() = default;

OrbitSeries::Point OrbitSeriesWriter::PointAt(double t, const State& x) const {
  const Vec3 omega = x.head<3>(), gamma = x.tail<3>();
  return {t, x, Energy(body_, x.data()), gamma.squaredNorm(),
          body_.inertia.cwiseProduct(omega).dot(gamma)};
}

void OrbitSeriesWriter::Keep(const OrbitSeries::Point& point) {
  series_.points.push_back(point);
  if (series_.points.size() >= kOrbitSeriesChunkRows) Flush();
}

void OrbitSeriesWriter::Flush() {
  const std::size_t rows = series_.points.size();
  if (rows == 0) return;
  if (output_->nc) {
    netcdf::PutColumnRows<OrbitSeries>(output_->nc->id(), output_->state_vars, series_, written_,
                                       rows, kStateColumns, path_);
  } else {
    output_->csv->Write(netcdf::ColumnsCsvRows<OrbitSeries>(series_, rows, kStateColumns));
  }
  written_ += rows;
  series_.points.clear();
}

StepObserver OrbitSeriesWriter::Observer() {
  return [this](const Orbit& o, double) {
    if (interval_ > 0 && o.t < next_) {
      last_ = PointAt(o.t, o.x);
      last_kept_ = false;
      return;
    }
    Keep(PointAt(o.t, o.x));
    last_kept_ = true;
    if (!(interval_ > 0) || next_ > o.t) return;
    // The next multiple of the interval after this step: the smallest
    // m·interval > t. Every m up to t/interval − 1 lies at or below t (for
    // t/interval far below 1/ε), so the search starts there, whatever the
    // step's length, instead of one multiple at a time.
    const double below = std::floor(o.t / interval_) - 1;
    if (below > static_cast<double>(multiple_) && below < 9e18) {
      multiple_ = static_cast<long>(below);
    }
    while (next_ <= o.t) next_ = interval_ * static_cast<double>(++multiple_);
  };
}

void OrbitSeriesWriter::Finish(std::vector<LyapunovSample> renormalizations,
                               const std::vector<std::pair<std::string, std::string>>& attributes) {
  if (!last_kept_) Keep(last_);
  last_kept_ = true;
  Flush();
  series_.renormalizations = std::move(renormalizations);
  const std::vector<LyapunovSample>& renormalization = series_.renormalizations;
  if (output_->nc) {
    const int ncid = output_->nc->id();
    Check(nc_redef(ncid), path_, "cannot define");
    std::vector<int> renormalization_vars;
    if (!renormalization.empty()) {
      int dim = -1;
      Check(nc_def_dim(ncid, "t_renormalization", renormalization.size(), &dim), path_,
            "dimension t_renormalization");
      renormalization_vars = netcdf::DefineColumns<OrbitSeries>(ncid, dim, output_->components.dim,
                                                                kRenormalizationColumns, path_);
    }
    for (const auto& [name, text] : attributes) {
      PutText(ncid, NC_GLOBAL, name.c_str(), text, path_);
    }
    Check(nc_enddef(ncid), path_, "cannot define");
    if (!renormalization.empty()) {
      netcdf::PutColumns<OrbitSeries>(ncid, renormalization_vars, series_, renormalization.size(),
                                      kRenormalizationColumns, path_);
    }
    output_->nc->Commit();
  } else {
    output_->csv->Commit();
    if (!renormalization.empty()) {
      WriteFileAtomically(RenormalizationCsvPath(path_),
                          netcdf::ColumnsCsv<OrbitSeries>(series_, renormalization.size(),
                                                          kRenormalizationColumns));
    }
  }
}

std::string RenormalizationCsvPath(const std::string& csv_path) {
  return csv_path.substr(0, csv_path.size() - 4) + ".renormalization.csv";
}

}  // namespace atlas
