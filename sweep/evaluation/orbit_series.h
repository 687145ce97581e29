// One orbit as data: the time series that `atlas orbit --output` writes.
//
// Two series on two time axes. The state series, at every accepted step (or
// thinned to one step per output interval): t, Ω, Γ, the energy
// H = ½⟨IΩ, Ω⟩ − ⟨μ, Γ⟩ and the two Casimirs of the Lie–Poisson bracket,
// |Γ|² and the area ⟨IΩ, Γ⟩, each with its error against t = 0 (value − value
// at t = 0, the integrator's drift). The renormalisation series, at every
// renormalisation of the tangent vector and at T, as the indicator engine
// records it (core/lyapunov.h LyapunovSample): ln|δ(t)| of the tangent
// vector (|δ(0)| = 1; with no transient the finite-time MLE is
// ln|δ(t)| / t), MEGNO Y(t) and its time average ⟨Y⟩(t).
//
// Written as netCDF-4 (dimensions time, renormalization, component; CF
// units and long names; the run's inputs as global attributes) or as CSV
// (FILE.csv the state series, FILE.renormalization.csv the other), each
// atomically: a temporary file renamed into place. The state series streams
// into the temporary as the steps come, kOrbitSeriesChunkRows rows at a
// time, so an orbit of 10⁹ steps needs no more memory than one of 10³:
//
//   const atlas::OrbitOptions options;  // all five indicators, T = 200
//   atlas::OrbitSeriesWriter writer("orbit.nc", body, x0, /*interval=*/0.0);  // every step
//   atlas::StepObserver observer = writer.Observer();
//   atlas::OrbitAnalysis orbit = atlas::AnalyseOrbit(body, x0, options, &observer);
//   writer.Finish(orbit.indicators.history, {{"title", "one orbit"}});  // renamed into place
//
// In Python: xr.open_dataset("orbit.nc").energy_error.plot().
//
// The renormalisation series holds the convergence of the indicators: ln|δ|,
// MEGNO Y and ⟨Y⟩, MLE(t) and FLI(t), one row each of kRenormalizationColumns
// (sweep/evaluation/orbit_series.cc).
#ifndef ATLAS_SWEEP_EVALUATION_ORBIT_SERIES_H_
#define ATLAS_SWEEP_EVALUATION_ORBIT_SERIES_H_

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/integrator.h"
#include "core/lyapunov.h"
#include "core/model.h"

namespace atlas {

// A piece of the series: the point at t = 0 (the errors are against it) and
// the rows held until they are written.
struct OrbitSeries {
  struct Point {
    double t;
    State x;
    double energy, casimir, area;
  };
  Point origin{};                                // t = 0
  std::vector<Point> points;                     // state rows, t ascending
  std::vector<LyapunovSample> renormalizations;  // empty without tangent indicators
};

// The state rows held in memory before they go to the file.
inline constexpr std::size_t kOrbitSeriesChunkRows = 4096;

// Streams the series of one orbit to `path`: netCDF-4 if it ends in ".nc",
// CSV if it ends in ".csv" (and then the renormalisation series, if any, to
// PATH-without-.csv + ".renormalization.csv"). Throws std::runtime_error with
// one line naming the file; nothing is left half-written (destroyed without
// Finish, the temporaries go).
class OrbitSeriesWriter {
 public:
  // `interval` > 0 keeps the first step at or after each multiple of it
  // (and the last step); 0 keeps every step. x0 is the point at t = 0.
  OrbitSeriesWriter(const std::string& path, const Body& body, const State& x0, double interval);
  ~OrbitSeriesWriter();
  OrbitSeriesWriter(const OrbitSeriesWriter&) = delete;
  OrbitSeriesWriter& operator=(const OrbitSeriesWriter&) = delete;

  // The observer to pass to the integration; it refers to this writer.
  StepObserver Observer();
  // Ends the series (the last step observed, if thinned away, and the
  // engine's renormalisation samples), writes the attributes (name, text:
  // global attributes of the netCDF file) and renames the file into place.
  void Finish(std::vector<LyapunovSample> renormalizations,
              const std::vector<std::pair<std::string, std::string>>& attributes);

  // State rows written so far (the thinning's count, for tests).
  std::size_t rows() const { return written_ + series_.points.size(); }

 private:
  struct Output;
  OrbitSeries::Point PointAt(double t, const State& x) const;
  void Keep(const OrbitSeries::Point& point);
  void Flush();

  std::string path_;
  Body body_;
  double interval_;
  double next_ = 0.0;  // the next multiple of the interval to keep
  long multiple_ = 1;  // next_ = multiple_ · interval, free of summed rounding
  OrbitSeries series_;
  std::size_t written_ = 0;  // rows already in the file
  bool last_kept_ = true;
  OrbitSeries::Point last_{};
  std::unique_ptr<Output> output_;
};

// The file the CSV output puts the renormalisation series in.
std::string RenormalizationCsvPath(const std::string& csv_path);

}  // namespace atlas

#endif  // ATLAS_SWEEP_EVALUATION_ORBIT_SERIES_H_
