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
// atomically: a temporary file renamed into place.
//
//   atlas::OrbitSeriesRecorder recorder(body, x0, /*interval=*/0.0);  // every step
//   atlas::StepObserver observer = recorder.Observer();
//   atlas::OrbitAnalysis orbit = atlas::AnalyseOrbit(body, x0, options, &observer);
//   recorder.Finish(orbit.indicators.history);
//   atlas::WriteOrbitSeries("orbit.nc", recorder.series(), {{"title", "one orbit"}});
//
// In Python: xr.open_dataset("orbit.nc").energy_error.plot().
//
// The renormalisation series holds the convergence of the indicators: ln|δ|,
// MEGNO Y and ⟨Y⟩, MLE(t) and FLI(t), one row each of kRenormalizationColumns
// (sweep/orbit_series.cc).
#ifndef ATLAS_SWEEP_ORBIT_SERIES_H_
#define ATLAS_SWEEP_ORBIT_SERIES_H_

#include <string>
#include <utility>
#include <vector>

#include "core/integrator.h"
#include "core/lyapunov.h"
#include "core/model.h"

namespace atlas {

struct OrbitSeries {
  struct Point {
    double t;
    State x;
    double energy, casimir, area;
  };
  std::vector<Point> points;                     // the state series, t ascending
  std::vector<LyapunovSample> renormalizations;  // empty without tangent indicators
};

// Records the state series of one orbit from the steps it observes.
class OrbitSeriesRecorder {
 public:
  // `interval` > 0 keeps the first step at or after each multiple of it
  // (and the last step); 0 keeps every step. x0 is the point at t = 0.
  OrbitSeriesRecorder(const Body& body, const State& x0, double interval);

  // The observer to pass to the integration; it refers to this recorder.
  StepObserver Observer();
  // Ends the series: the last step observed (if thinned away) and the
  // engine's renormalisation samples.
  void Finish(std::vector<LyapunovSample> renormalizations);

  const OrbitSeries& series() const { return series_; }

 private:
  OrbitSeries::Point PointAt(double t, const State& x) const;

  Body body_;
  double interval_;
  double next_ = 0.0;  // the next multiple of the interval to keep
  long multiple_ = 1;  // next_ = multiple_ · interval, free of summed rounding
  OrbitSeries series_;
  bool last_kept_ = true;
  OrbitSeries::Point last_{};
};

// Writes `series` to `path`: netCDF-4 if it ends in ".nc", CSV if it ends in
// ".csv" (and then the renormalisation series, if any, to
// PATH-without-.csv + ".renormalization.csv"). The attributes (name, text)
// become global attributes of the netCDF file. Throws std::runtime_error
// with one line naming the file; nothing is left half-written.
void WriteOrbitSeries(const std::string& path, const OrbitSeries& series,
                      const std::vector<std::pair<std::string, std::string>>& attributes);

// The file the CSV output puts the renormalisation series in.
std::string RenormalizationCsvPath(const std::string& csv_path);

}  // namespace atlas

#endif  // ATLAS_SWEEP_ORBIT_SERIES_H_
