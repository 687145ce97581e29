// curvature_atlas._core: the Python face of the core and the sweep's cell,
// built with pybind11 (Debian pybind11-dev) over the same library calls as
// the atlas commands, so that for the same inputs it returns the same bits:
//
//   orbit(...)            AnalyseOrbit, as `atlas orbit` (plus the trajectory
//                         and the convergence series as NumPy arrays)
//   section(...)          ComputeSection, as `atlas section`
//   staude_rotations(...) StaudeRotationsAtEnergy, the balance layer's count
//   cell(...)             CellEvaluator::Evaluate, one cell of `atlas run`
//   profile(...)          ComputeProfile, as `atlas profile`: one body over a
//                         range of energies
//
// The Python package (curvature_atlas/__init__.py) re-exports these and adds
// load(), which opens a finished result. Options are keyword arguments with
// the commands' defaults; bad values raise ValueError with the commands'
// one-line reasons.
#include <pybind11/complex.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "core/balance.h"
#include "core/balance_analysis.h"
#include "core/indicators.h"
#include "core/integrator.h"
#include "core/invariants.h"
#include "core/model.h"
#include "core/orbit_analysis.h"
#include "core/poincare.h"
#include "core/staude.h"
#include "sweep/config/cell_setup.h"
#include "sweep/config/config.h"
#include "sweep/config/result_schema.h"
#include "sweep/evaluation/cell.h"
#include "sweep/evaluation/profile.h"
#include "sweep/evaluation/section.h"
#include "sweep/results/cell_codec.h"
#include "sweep/results/manifest_keys.h"
#include "sweep/results/result.h"

namespace py = pybind11;

namespace atlas {
namespace {

using Array = py::array_t<double>;

Array Vector(const std::vector<double>& values) {
  Array out(static_cast<py::ssize_t>(values.size()));
  auto view = out.mutable_unchecked<1>();
  for (std::size_t k = 0; k < values.size(); ++k) view(k) = values[k];
  return out;
}

// Rows of three: Ω or Γ of a list of states, shape (n, 3).
Array Rows(const std::vector<Vec3>& rows) {
  Array out({static_cast<py::ssize_t>(rows.size()), py::ssize_t{3}});
  auto view = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    for (int c = 0; c < 3; ++c) view(k, c) = rows[k][c];
  }
  return out;
}

Array Vec3Array(const Vec3& v) { return Vector({v[0], v[1], v[2]}); }

// Three finite numbers, checked as the command line checks --omega.
Vec3 ToVec3(const std::vector<double>& v, const char* name) {
  if (v.size() != 3) {
    throw py::value_error(std::string(name) + ": expected 3 numbers, got " +
                          std::to_string(v.size()));
  }
  std::string error;
  for (double value : v) {
    if (!CheckFinite(value, name, &error)) throw py::value_error(error);
  }
  return {v[0], v[1], v[2]};
}

// Ctrl-C during a computation, which runs without the GIL: every
// kStepsPerSignalCheck steps the observer takes the GIL and lets Python run
// its signal handlers; a KeyboardInterrupt (or any exception they raise)
// leaves the computation as that exception. 2¹⁶ steps are a few
// milliseconds to a few tens of them; the GIL's round trip costs about a
// microsecond.
constexpr long kStepsPerSignalCheck = 1 << 16;

void CheckSignals() {
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

StepObserver SignalCheckingObserver() {
  return [steps = 0L](const atlas::Orbit&, double) mutable {
    if (++steps % kStepsPerSignalCheck == 0) CheckSignals();
  };
}

// The trajectory points ca.orbit keeps by default (trajectory_every=None:
// every k-th step with k = ceil(steps / this)): 10⁵ points are 5.6 MB of
// (t, omega, gamma), whatever the orbit's length.
constexpr double kDefaultTrajectoryPoints = 1e5;
// The most it keeps at all: 10⁷ points are 560 MB.
constexpr double kMaxTrajectoryPoints = 1e7;

py::dict StateDict(const State& x) {
  py::dict d;
  d["omega"] = Vec3Array(x.head<3>());
  d["gamma"] = Vec3Array(x.tail<3>());
  return d;
}

IntegratorOptions IntegratorFrom(const std::string& name, double dt, double rtol, double atol) {
  IntegratorOptions options;
  options.name = name;
  options.dt = dt;
  options.rtol = rtol;
  options.atol = atol;
  std::string error;
  if (!options.IsValid(&error)) throw py::value_error("integrator: " + error);
  return options;
}

IndicatorSet Indicators(const std::string& list) {
  IndicatorSet set;
  std::string error;
  if (!ParseIndicatorList(list, &set, &error)) throw py::value_error("indicators: " + error);
  return set;
}

// --- orbit ------------------------------------------------------------------

// The fields of `atlas orbit --json` (one source: IndicatorReportJson), the
// spectrum as a NumPy array.
py::dict IndicatorDict(const IndicatorReport& r) {
  py::dict d = py::module_::import("json").attr("loads")(IndicatorReportJson(r));
  if (r.computed.Has(Indicator::kSpectrum)) {
    d["lyapunov_spectrum"] =
        Vector(std::vector<double>(r.lyapunov_spectrum.begin(), r.lyapunov_spectrum.end()));
  }
  return d;
}

py::dict SeriesDict(const IndicatorSeries& s) {
  py::dict d;
  d["t"] = Vector(s.t);
  d["mle"] = Vector(s.mle);
  d["fli"] = Vector(s.fli);
  d["megno"] = Vector(s.megno);
  d["megno_y"] = Vector(s.megno_y);
  d["gali"] = Vector(s.gali);
  return d;
}

py::dict OrbitCall(const Body& body, const std::vector<double>& omega,
                   const std::vector<double>& gamma, double time, const std::string& integrator,
                   double dt, double rtol, double atol, const std::string& indicators, double tau,
                   double transient, double rqa_interval, double rqa_rate, int theiler, int gali_k,
                   double gali_threshold, std::optional<long> every, bool series) {
  std::string error;
  if (!body.IsValid(&error)) throw py::value_error("body: " + error);
  const Vec3 g = UnitFieldDirection(ToVec3(gamma, "gamma"));
  if (!(g.norm() > 0)) throw py::value_error("gamma: the field direction must not be zero");
  if (every && *every < 0) throw py::value_error("trajectory_every: must be >= 0");
  OrbitOptions options;
  IndicatorOptions& ind = options.indicators;
  ind.indicators = Indicators(indicators);
  ind.integrator = IntegratorFrom(integrator, dt, rtol, atol);
  ind.time = time;
  ind.renormalization_interval = tau;
  ind.transient = transient;
  ind.rqa.sample_interval = rqa_interval;
  ind.rqa.recurrence_rate = rqa_rate;
  ind.rqa.theiler_window = theiler;
  ind.gali.k = gali_k;
  ind.gali.threshold = gali_threshold;
  ind.record_history = series;                                 // only records: no value changes
  if (!options.IsValid(&error)) throw py::value_error(error);  // the step limit among them
  const double steps = time / dt;
  const long trajectory_every =
      every ? *every : std::max(1L, static_cast<long>(std::ceil(steps / kDefaultTrajectoryPoints)));
  if (trajectory_every > 0 &&
      steps / static_cast<double>(trajectory_every) > kMaxTrajectoryPoints) {
    char message[200];
    std::snprintf(message, sizeof message,
                  "trajectory_every: %ld keeps %.3g points of the trajectory, more than %.3g; "
                  "raise it, or leave it None",
                  trajectory_every, steps / static_cast<double>(trajectory_every),
                  kMaxTrajectoryPoints);
    throw py::value_error(message);
  }

  const State x0 = MakeState(ToVec3(omega, "omega"), g);
  // The trajectory: x0, then every trajectory_every-th accepted step.
  std::vector<double> times;
  std::vector<Vec3> omegas, gammas;
  long step = 0;
  const StepObserver check_signals = SignalCheckingObserver();
  const StepObserver record = [&](const atlas::Orbit& o, double h) {
    check_signals(o, h);
    if (trajectory_every == 0 || ++step % trajectory_every != 0) return;
    times.push_back(o.t);
    omegas.push_back(o.x.head<3>());
    gammas.push_back(o.x.tail<3>());
  };
  if (trajectory_every > 0) {
    times.push_back(0.0);
    omegas.push_back(x0.head<3>());
    gammas.push_back(x0.tail<3>());
  }
  OrbitAnalysis orbit;
  {
    py::gil_scoped_release release;
    orbit = AnalyseOrbit(body, x0, options, &record);
  }

  py::dict d = IndicatorDict(orbit.indicators);
  d["regime"] = orbit.regime;
  d["integrator"] = orbit.integrator;
  d["time"] = orbit.time;
  d["failure"] = orbit.ok() ? py::object(py::none()) : py::object(py::str(orbit.failure));
  d["initial_state"] = StateDict(orbit.initial_state);
  d["final_state"] = StateDict(orbit.final_state);
  py::dict invariants;
  for (const auto& track : orbit.invariants) {
    py::dict t;
    t["initial"] = track.initial;
    t["final"] = track.final;
    t["max_abs_drift"] = track.max_abs_drift;
    invariants[py::str(std::string(InvariantName(track.invariant)))] = t;
  }
  d["invariants"] = invariants;
  py::dict trajectory;
  trajectory["t"] = Vector(times);
  trajectory["omega"] = Rows(omegas);
  trajectory["gamma"] = Rows(gammas);
  d["trajectory"] = trajectory;
  d["series"] = SeriesDict(orbit.indicators.Series());
  d["json"] = orbit.ToJson();  // the very text of `atlas orbit --json`
  d["report"] = orbit.FullReport();
  return d;
}

// --- Staude rotations -----------------------------------------------------

py::list StaudeRotationsCall(const Body& body, double energy, int starts, std::uint64_t seed) {
  std::string error;
  if (!body.IsValid(&error)) throw py::value_error("body: " + error);
  if (!std::isfinite(energy)) throw py::value_error("energy: must be finite");
  StaudeOptions options;
  options.num_starts = starts;
  options.seed = seed;
  if (!options.IsValid(&error)) throw py::value_error(error);  // the bound on starts among them
  StaudeSearch search;
  {
    py::gil_scoped_release release;
    search = StaudeRotationsAtEnergy(body, energy, options);
  }
  py::list out;
  for (const StaudeRotation& r : search.rotations) {
    py::dict d;
    d["omega"] = Vec3Array(r.omega);
    d["gamma"] = Vec3Array(r.gamma);
    d["energy"] = r.energy;
    d["area"] = r.area;
    d["branch"] = r.branch;
    d["parameter"] = r.parameter;
    d["equilibrium"] = r.equilibrium;
    d["representative"] = r.representative;
    d["cone_residual"] = r.cone_residual;
    d["balance_residual"] = r.balance_residual;
    py::array_t<std::complex<double>> eigenvalues(4);
    auto view = eigenvalues.mutable_unchecked<1>();
    for (int k = 0; k < 4; ++k) view(k) = r.spectrum.eigenvalues[k];
    d["eigenvalues"] = eigenvalues;
    d["verdict"] = std::string(SpectralVerdictName(r.spectrum.verdict));
    d["stable"] = r.spectrum.stable();
    out.append(d);
  }
  return out;
}

// --- section ----------------------------------------------------------------

py::dict SectionDict(const SectionResult& section) {
  std::vector<double> sample, index, t;
  std::vector<Vec3> omega, gamma;
  py::list orbits;
  for (const SectionOrbit& o : section.orbits) {
    for (std::size_t k = 0; k < o.crossings.size(); ++k) {
      sample.push_back(o.sample);
      index.push_back(static_cast<double>(k));
      t.push_back(o.crossings[k].t);
      omega.push_back(o.crossings[k].x.head<3>());
      gamma.push_back(o.crossings[k].x.tail<3>());
    }
    py::dict d = IndicatorDict(o.orbit.indicators);
    d["sample"] = o.sample;
    d["on_surface"] = o.on_surface;
    d["initial_state"] = StateDict(o.orbit.initial_state);
    d["final_state"] = StateDict(o.orbit.final_state);
    d["crossings"] = static_cast<int>(o.crossings.size());
    d["failed_crossings"] = o.failed_crossings;
    d["failure"] = o.orbit.ok() ? py::object(py::none()) : py::object(py::str(o.orbit.failure));
    orbits.append(d);
  }
  py::dict out;
  py::dict crossings;
  crossings["sample"] = py::array_t<int>(py::cast(std::vector<int>(sample.begin(), sample.end())));
  crossings["index"] = py::array_t<int>(py::cast(std::vector<int>(index.begin(), index.end())));
  crossings["t"] = Vector(t);
  crossings["omega"] = Rows(omega);
  crossings["gamma"] = Rows(gamma);
  out["crossings"] = crossings;
  out["orbits"] = orbits;
  out["energy"] = section.options.energy;
  out["inertia"] = Vec3Array(section.options.body.inertia);
  out["mu"] = Vec3Array(section.options.body.mu);
  out["csv"] = section.ToCsv();  // the very text of `atlas section --csv`
  out["report"] = section.BriefReport();
  return out;
}

py::dict SectionCall(const Body& body, double energy, int samples, std::uint64_t seed,
                     std::pair<int, int> cell, double time, const std::string& integrator,
                     double dt, double rtol, double atol, const std::string& indicators, double tau,
                     const std::vector<double>& normal, double offset, const std::string& direction,
                     std::optional<double> area) {
  SectionOptions options;
  options.body = body;
  options.energy = energy;
  options.area = area;
  options.samples = samples;
  options.seed = seed;
  if (cell.first < 0 || cell.second < 0) throw py::value_error("cell: expected i, j >= 0");
  options.cell = {.panel = 0, .i = cell.first, .j = cell.second};
  IndicatorOptions& ind = options.orbit.indicators;
  ind.indicators = Indicators(indicators);
  ind.integrator = IntegratorFrom(integrator, dt, rtol, atol);
  ind.time = time;
  ind.renormalization_interval = tau;
  if (normal.size() != 6) throw py::value_error("normal: expected 6 numbers (n1, ..., n6)");
  for (int k = 0; k < 6; ++k) options.plane.normal[k] = normal[k];
  options.plane.offset = offset;
  if (!ParseDirection(direction, &options.plane.direction)) {
    throw py::value_error("direction: expected increasing, decreasing or both, got '" + direction +
                          "'");
  }
  std::string error;
  if (!options.IsValid(&error)) throw py::value_error(error);
  SectionResult section;
  {
    py::gil_scoped_release release;
    const StepObserver check_signals = SignalCheckingObserver();
    section = ComputeSection(options, &check_signals);
  }
  return SectionDict(section);
}

// --- one cell of a sweep ----------------------------------------------------

SweepConfig ConfigFrom(const std::string& path, const std::vector<std::string>& set) {
  SweepConfig config;
  std::string source, error;
  if (!LoadSweepConfigFile(path, set, &config, &source, &error)) throw py::value_error(error);
  return config;
}

// The cell of the keyword arguments panel, i, j and energy (the slice),
// checked against the grid.
CellKey CheckedCell(const SweepConfig& config, int panel, int i, int j, int energy) {
  const CellKey cell{.panel = panel, .energy = energy, .i = i, .j = j};
  if (!ContainsCell(config, cell)) {
    std::string message = "cell ";
    message += CellName(cell);
    message += " is outside the grid (";
    message += std::to_string(config.mu.size());
    message += " panels, ";
    if (config.HasEnergyAxis()) message += std::to_string(config.EnergyCount()) + " energies, ";
    message += std::to_string(config.nx);
    message += " x ";
    message += std::to_string(config.ny);
    message += ")";
    throw py::value_error(message);
  }
  return cell;
}

py::object ColumnValue(const ColumnDescriptor& c, double value) {
  if (c.type == ValueType::kCategory) {
    const ColumnId id{static_cast<int>(&c - kResultColumns)};
    return py::str(std::string(CategoryMeaning(id, value)));
  }
  return py::float_(value);
}

py::dict CellCall(int panel, int i, int j, const std::string& config_path,
                  const std::vector<std::string>& set, int energy) {
  const SweepConfig config = ConfigFrom(config_path, set);
  const CellKey key = CheckedCell(config, panel, i, j, energy);
  CellResult cell;
  {
    py::gil_scoped_release release;
    CellEvaluator evaluator(config);
    cell = evaluator.Evaluate(key);
  }
  CheckSignals();  // a cell is one ensemble of the sweep: seconds at most
  py::dict values, samples;
  for (int k = 0; k < kResultColumnCount; ++k) {
    const ColumnDescriptor& c = kResultColumns[k];
    const ColumnId id{k};
    if (!cell.columns().Has(c)) continue;  // an opt-in layer the config leaves off
    if (IsPerSample(c)) {
      Array a = c.components == 1 ? Array(cell.samples())
                                  : Array({py::ssize_t{cell.samples()}, py::ssize_t{c.components}});
      double* data = a.mutable_data();
      for (int s = 0; s < cell.samples(); ++s) {
        for (int m = 0; m < c.components; ++m) {
          data[s * c.components + m] = cell.GetSample(id, s, m);
        }
      }
      samples[py::str(std::string(c.name))] = a;
    } else if (c.components == 1) {
      values[py::str(std::string(c.name))] = ColumnValue(c, cell.Get(id));
    } else {
      std::vector<double> v(c.components);
      for (int m = 0; m < c.components; ++m) v[m] = cell.Get(id, m);
      values[py::str(std::string(c.name))] = Vector(v);
    }
  }
  values["status"] = StatusText(cell);
  py::dict out;
  out["values"] = values;
  out["samples"] = samples;
  out["csv_row"] = FormatCsvRow(cell);  // the cell's row of atlas.csv
  out["csv_header"] = CsvHeader(cell.columns());
  // What ca.orbit needs to integrate one of its samples again.
  py::dict integration;
  integration["integrator"] = config.integrator;
  integration["dt"] = config.dt;
  integration["time"] = config.time;
  out["integration"] = integration;
  return out;
}

py::dict CellSectionCall(int panel, int i, int j, const std::string& config_path,
                         const std::vector<std::string>& set, int energy) {
  const SweepConfig config = ConfigFrom(config_path, set);
  const SectionOptions options =
      SectionOptionsForCell(config, CheckedCell(config, panel, i, j, energy));
  SectionResult section;
  {
    py::gil_scoped_release release;
    const StepObserver check_signals = SignalCheckingObserver();
    section = ComputeSection(options, &check_signals);
  }
  return SectionDict(section);
}

// --- one body over a range of energies -------------------------------------

// `atlas profile`'s options as keyword arguments: the energies a list of h
// (or relative values), or the command's text "a,b,c" / "from:to:count";
// None, the config's own axis. seed, samples, time, dt and integrator, if
// given, are --set overrides of their config keys, after `set`, as the
// command's options are.
py::dict ProfileCall(const Body& body,
                     const std::optional<std::variant<std::vector<double>, std::string>>& energy,
                     const std::string& spacing, bool relative, std::optional<std::uint64_t> seed,
                     std::pair<int, int> cell, int panel, const std::string& config_path,
                     std::vector<std::string> set, std::optional<int> samples,
                     std::optional<double> time, std::optional<double> dt,
                     const std::optional<std::string>& integrator) {
  auto number = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", v);
    return std::string(text);
  };
  if (seed) set.push_back("ensemble.seed=" + std::to_string(*seed));
  if (samples) set.push_back("ensemble.samples=" + std::to_string(*samples));
  if (time) set.push_back("integration.time=" + number(*time));
  if (dt) set.push_back("integration.dt=" + number(*dt));
  if (integrator) set.push_back("integration.integrator=\"" + *integrator + "\"");
  ProfileOptions options;
  options.config = ConfigFrom(config_path, set);
  options.body = body;
  std::string error;
  if (!energy) {
    options.energies = options.config.energy;
    options.relative = options.config.energy_relative || relative;
  } else {
    if (const auto* values = std::get_if<std::vector<double>>(&*energy)) {
      options.energies = *values;
    } else if (!ParseProfileEnergies(std::get<std::string>(*energy), spacing, "energy",
                                     &options.energies, &error)) {
      throw py::value_error(error);
    }
    options.relative = relative;
  }
  options.cell = {.panel = panel, .i = cell.first, .j = cell.second};
  if (!options.IsValid(&error)) throw py::value_error(error);
  ProfileResult profile;
  {
    py::gil_scoped_release release;
    profile = ComputeProfile(options, [](std::size_t) { CheckSignals(); });
  }
  py::dict out;
  out["energy"] = Vector(profile.energy);
  out["energy_value"] = Vector(options.energies);
  for (ColumnId column : ProfileColumns()) {
    std::vector<double> values;
    for (std::size_t k = 0; k < profile.slices.size(); ++k) {
      values.push_back(profile.Value(column, k));
    }
    out[py::str(std::string(column.descriptor().name))] = Vector(values);
  }
  if (profile.onset) {
    py::dict onset;
    onset["energy"] = profile.onset->energy;
    onset["energy_lower"] = profile.onset->energy_lower;
    onset["status"] = std::string(profile.onset->status);
    onset["peak_energy"] = profile.onset->peak_energy;
    onset["peak_fraction"] = profile.onset->peak_fraction;
    out["onset"] = onset;
  } else {
    out["onset"] = py::none();
  }
  out["inertia"] = Vec3Array(body.inertia);
  out["mu"] = Vec3Array(body.mu);
  out["relative"] = options.relative;
  out["json"] = profile.ToJson();  // the very text of `atlas profile --json`
  out["csv"] = profile.ToCsv();
  out["report"] = profile.Report();
  return out;
}

// VerifyResult, as `atlas render` and `run --resume` trust a result: the
// manifest, its config and hash, every file's size and digest. A result it
// refuses is a ValueError with its one line.
py::dict VerifyResultCall(const std::string& directory) {
  VerifiedResult verified;
  std::string problem;
  bool ok = false;
  {
    py::gil_scoped_release release;  // digests of files of gigabytes
    ok = VerifyResult(directory, &verified, &problem);
  }
  if (!ok) throw py::value_error(problem);
  py::dict out;
  out["config_toml"] = CanonicalToml(verified.config);
  out["config_hash"] = verified.manifest.value(manifest_key::kConfigHash, std::string());
  out["cells"] = verified.config.CellCount();
  out["manifest"] = verified.manifest.dump();
  return out;
}

py::list SchemaCall() {
  py::list out;
  for (const ColumnDescriptor& c : kResultColumns) {
    py::dict d;
    d["name"] = std::string(c.name);
    d["type"] = std::string(ValueTypeName(c.type));
    d["extent"] = std::string(ExtentName(c.extent));
    d["components"] = c.components;
    d["layer"] = std::string(LayerName(c.layer));
    d["opt_in"] = IsOptIn(c.layer);  // in a result only when layers.<layer> = true
    d["units"] = std::string(c.units);
    d["long_name"] = std::string(c.long_name);
    d["description"] = std::string(c.description);
    out.append(d);
  }
  return out;
}

}  // namespace
}  // namespace atlas

PYBIND11_MODULE(_core, m) {
  using namespace atlas;
  m.doc() = "Curvature Atlas: heavy rigid-body dynamics on SU(2), the core as a Python module";
  m.attr("__version__") = ATLAS_VERSION;

  py::class_<Body>(m, "Body", "A heavy rigid body: principal moments I and the moment arm mu.")
      .def(py::init([](const std::vector<double>& inertia, const std::vector<double>& mu) {
             Body body{ToVec3(inertia, "inertia"), ToVec3(mu, "mu")};
             std::string error;
             if (!body.IsValid(&error)) throw py::value_error("body: " + error);
             return body;
           }),
           py::arg("inertia"), py::arg("mu") = std::vector<double>{0, 0, 0})
      .def_property_readonly("inertia", [](const Body& b) { return Vec3Array(b.inertia); })
      .def_property_readonly("mu", [](const Body& b) { return Vec3Array(b.mu); })
      .def(
          "regime",
          [](const Body& b, double tolerance) { return std::string(Regime(b, tolerance)); },
          py::arg("tolerance") = kDefaultCaseTolerance,
          "The integrable case the body is in: generic, euler, lagrange, kovalevskaya, ...")
      .def(
          "energy",
          [](const Body& b, const std::vector<double>& omega, const std::vector<double>& gamma) {
            const State x = MakeState(ToVec3(omega, "omega"), ToVec3(gamma, "gamma"));
            return Energy(b, x.data());
          },
          py::arg("omega"), py::arg("gamma"), "H = <I omega, omega>/2 - <mu, gamma>")
      .def("__repr__", [](const Body& b) {
        return "Body(inertia=[" + std::to_string(b.inertia[0]) + ", " +
               std::to_string(b.inertia[1]) + ", " + std::to_string(b.inertia[2]) + "], mu=[" +
               std::to_string(b.mu[0]) + ", " + std::to_string(b.mu[1]) + ", " +
               std::to_string(b.mu[2]) + "])";
      });

  m.def("integrators", [] {
    py::list out;
    for (const IntegratorInfo& info : IntegratorTable()) {
      py::dict d;
      d["name"] = std::string(info.name);
      d["order"] = info.order;
      d["adaptive"] = info.adaptive;
      d["description"] = std::string(info.description);
      out.append(d);
    }
    return out;
  });

  const IndicatorOptions ind;  // the defaults of `atlas orbit`
  m.def("orbit", &OrbitCall, py::arg("body"), py::arg("omega"), py::arg("gamma"),
        py::arg("time") = 10.0, py::arg("integrator") = ind.integrator.name,
        py::arg("dt") = ind.integrator.dt, py::arg("rtol") = ind.integrator.rtol,
        py::arg("atol") = ind.integrator.atol, py::arg("indicators") = "all",
        py::arg("tau") = ind.renormalization_interval, py::arg("transient") = ind.transient,
        py::arg("rqa_interval") = ind.rqa.sample_interval,
        py::arg("rqa_rate") = ind.rqa.recurrence_rate, py::arg("theiler") = ind.rqa.theiler_window,
        py::arg("gali_k") = ind.gali.k, py::arg("gali_threshold") = ind.gali.threshold,
        py::arg("trajectory_every") = py::none(), py::arg("series") = true,
        "Integrates one orbit as `atlas orbit` does: its indicators, invariants, the trajectory "
        "(t, omega, gamma at every trajectory_every-th step; 0: none) and the convergence series "
        "(mle, fli, megno, gali at every renormalisation), as NumPy arrays. trajectory_every=None "
        "(the default) keeps every step up to 100000 steps and beyond that every k-th, "
        "k = ceil(time / dt / 100000): about 10^5 points (5.6 MB) however long the orbit; 1 keeps "
        "every step, and more than 10^7 points is refused. The work is limited as atlas orbit's "
        "(time / dt at most 10^9 steps); Ctrl-C raises KeyboardInterrupt.");

  m.def("staude_rotations", &StaudeRotationsCall, py::arg("body"), py::arg("energy"),
        py::arg("starts") = StaudeOptions{}.num_starts, py::arg("seed") = 1,
        "Every Staude (permanent) rotation at H = energy with its stability on the leaf.");

  const SectionOptions section;
  const IndicatorOptions& sind = section.orbit.indicators;
  m.def("section", &SectionCall, py::arg("body"), py::arg("energy") = section.energy,
        py::arg("samples") = section.samples, py::arg("seed") = section.seed,
        py::arg("cell") = std::pair<int, int>{0, 0}, py::arg("time") = sind.time,
        py::arg("integrator") = sind.integrator.name, py::arg("dt") = sind.integrator.dt,
        py::arg("rtol") = sind.integrator.rtol, py::arg("atol") = sind.integrator.atol,
        py::arg("indicators") = "mle,fli", py::arg("tau") = sind.renormalization_interval,
        py::arg("normal") = std::vector<double>{0, 0, 0, 0, 0, 1}, py::arg("offset") = 0.0,
        py::arg("direction") = "increasing", py::arg("area") = py::none(),
        "The Poincare section of an ensemble on one energy surface, as `atlas section` "
        "(area: every orbit on the leaf <I omega, gamma> = area, as --area).");

  m.def("cell", &CellCall, py::arg("panel"), py::arg("i"), py::arg("j"), py::arg("config") = "",
        py::arg("set") = std::vector<std::string>{}, py::arg("energy") = 0,
        "One cell of `atlas run` (config: a TOML file, '' the default; set: key=value "
        "overrides; energy: the slice of an energy axis): its columns and per-sample values, "
        "and its atlas.csv row (an opt-in layer's columns only with layers.<layer> = true; "
        "the layers over the energy axis are the result's, not a cell's).");

  m.def("cell_section", &CellSectionCall, py::arg("panel"), py::arg("i"), py::arg("j"),
        py::arg("config") = "", py::arg("set") = std::vector<std::string>{}, py::arg("energy") = 0,
        "The Poincare section of the orbits of one cell (energy: its slice), with the cell's "
        "very indicators.");

  m.def("profile", &ProfileCall, py::arg("body"), py::arg("energy") = py::none(),
        py::arg("spacing") = "linear", py::arg("relative") = false, py::arg("seed") = py::none(),
        py::arg("cell") = std::pair<int, int>{0, 0}, py::arg("panel") = 0, py::arg("config") = "",
        py::arg("set") = std::vector<std::string>{}, py::arg("samples") = py::none(),
        py::arg("time") = py::none(), py::arg("dt") = py::none(),
        py::arg("integrator") = py::none(),
        "One body over a range of energies, as `atlas profile`: energy a list (h, or with "
        "relative (h + |mu|)/|mu|) or the command's 'a,b,c' / 'from:to:count' (spaced by "
        "spacing), None the config's axis; the key seed, cell (i, j) and panel; the settings "
        "of config and set. A dict of NumPy arrays per energy (energy, chaotic_fraction and "
        "its bounds, mle_mean and its interval, n_staude, n_staude_stable, n_ok, n_blowup, "
        "...), the onset, and the command's json, csv and report text.");

  m.def("verify_result", &VerifyResultCall, py::arg("directory"),
        "Verifies a finished result as `atlas render` does (its manifest, config and hash, and "
        "the size and digest of every file it names): a dict of config_toml, config_hash, cells "
        "and the manifest's JSON text, or ValueError with the one-line reason.");

  m.def("schema", &SchemaCall,
        "The columns of a result: name, extent, layer, opt_in (in a result only when "
        "layers.<layer> = true), units, description.");
}
