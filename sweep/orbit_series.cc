#include "sweep/orbit_series.h"

#include <netcdf.h>

#include <stdexcept>

#include "sweep/netcdf_io.h"
#include "sweep/tiles.h"

#ifndef ATLAS_GIT_COMMIT
#define ATLAS_GIT_COMMIT "unknown"
#endif

namespace atlas {
namespace {

using netcdf::Check;
using netcdf::PutText;
// A variable of the file (and a CSV column): sweep/netcdf_io.h.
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

void WriteNetcdf(const std::string& path, const OrbitSeries& s,
                 const std::vector<std::pair<std::string, std::string>>& attributes) {
  netcdf::AtomicNetcdf file(path);
  const int ncid = file.id();
  int time_dim = -1, renormalization_dim = -1;
  Check(nc_def_dim(ncid, "t", s.points.size(), &time_dim), path, "dimension t");
  const netcdf::ComponentDimension components = netcdf::DefineComponents(ncid, path);
  const std::vector<int> state_vars =
      netcdf::DefineColumns<OrbitSeries>(ncid, time_dim, components.dim, kStateColumns, path);
  std::vector<int> renormalization_vars;
  if (!s.renormalizations.empty()) {
    Check(nc_def_dim(ncid, "t_renormalization", s.renormalizations.size(), &renormalization_dim),
          path, "dimension t_renormalization");
    renormalization_vars = netcdf::DefineColumns<OrbitSeries>(
        ncid, renormalization_dim, components.dim, kRenormalizationColumns, path);
  }
  PutText(ncid, NC_GLOBAL, "Conventions", "CF-1.8", path);
  PutText(ncid, NC_GLOBAL, "git_commit", ATLAS_GIT_COMMIT, path);
  for (const auto& [name, text] : attributes) PutText(ncid, NC_GLOBAL, name.c_str(), text, path);
  Check(nc_enddef(ncid), path, "cannot define");
  netcdf::PutComponents(ncid, components, path);
  netcdf::PutColumns<OrbitSeries>(ncid, state_vars, s, s.points.size(), kStateColumns, path);
  if (!s.renormalizations.empty()) {
    netcdf::PutColumns<OrbitSeries>(ncid, renormalization_vars, s, s.renormalizations.size(),
                                    kRenormalizationColumns, path);
  }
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
    WriteFileAtomically(
        path, netcdf::ColumnsCsv<OrbitSeries>(series, series.points.size(), kStateColumns));
    if (!series.renormalizations.empty()) {
      WriteFileAtomically(RenormalizationCsvPath(path),
                          netcdf::ColumnsCsv<OrbitSeries>(series, series.renormalizations.size(),
                                                          kRenormalizationColumns));
    }
  } else {
    throw std::runtime_error(path + ": the output must end in .nc (netCDF) or .csv");
  }
}

}  // namespace atlas
