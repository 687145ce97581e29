#include "sweep/evaluation/section.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/report_format.h"
#include "sweep/config/cell_setup.h"
#include "sweep/results/netcdf_io.h"

#ifndef ATLAS_GIT_COMMIT
#define ATLAS_GIT_COMMIT "unknown"
#endif

namespace atlas {
namespace {

nlohmann::json Vec3Json(const Vec3& v) { return {v[0], v[1], v[2]}; }
nlohmann::json StateJson(const State& x) {
  return {{"omega", Vec3Json(x.head<3>())}, {"gamma", Vec3Json(x.tail<3>())}};
}
nlohmann::json NumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

// The sweep's sampler of the options' draws (the leaf's when measure is leaf).
EnsembleSampler SamplerOf(const SectionOptions& options) {
  return {options.measure, options.energy, options.area.value_or(0.0)};
}

}  // namespace

OrbitOptions SectionOptions::DefaultOrbitOptions() {
  OrbitOptions options;
  options.indicators.indicators = IndicatorSet::None().Add(Indicator::kMle).Add(Indicator::kFli);
  options.indicators.time = 500;
  return options;
}

bool SectionOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  std::string inner;
  if (!body.IsValid(&inner)) return fail("section: " + inner);
  if (!std::isfinite(energy)) return fail("section: energy must be finite");
  // Some draw lands on H = h only if h + ⟨μ, Γ⟩ > 0 somewhere on the sphere.
  if (!(energy > -body.mu.norm())) {
    return fail("section: energy must exceed -|mu| (the lowest potential), or no state has H = h");
  }
  if (samples < 1) return fail("section: samples must be at least 1");
  if (samples > kMaxSamples) {
    return fail("section: samples = " + std::to_string(samples) + " is more than the " +
                std::to_string(kMaxSamples) + " of one ensemble");
  }
  if (cell.panel < 0 || cell.i < 0 || cell.j < 0) {
    return fail("section: the cell indices must be non-negative");
  }
  if (!(orbit.indicators.time > 0)) return fail("section: time must be positive");
  if (!orbit.IsValid(&inner)) return fail(inner);
  if (!CheckCommandSteps(samples, "samples", orbit.indicators.time, orbit.indicators.integrator.dt,
                         &inner)) {
    return fail("section: " + inner);
  }
  if (!plane.IsValid(&inner)) return fail(inner);
  if (area && !std::isfinite(*area)) return fail("section: the area must be finite");
  // On H = h: ⟨IΩ, Γ⟩² ≤ ⟨IΩ, Ω⟩⟨IΓ, Γ⟩ (Cauchy–Schwarz in the metric I)
  // ≤ 2(h + |μ|)·max I, since ½⟨IΩ, Ω⟩ = h + ⟨μ, Γ⟩ and |Γ| = 1. Beyond it
  // no draw lands on the leaf: every one of the 10⁴ attempts per sample
  // would be spent for nothing.
  if (area) {
    const double largest = std::sqrt(2 * (energy + body.mu.norm()) * body.inertia.maxCoeff());
    if (!(std::fabs(*area) <= largest)) {
      char text[200];
      std::snprintf(text, sizeof text,
                    "section: |area| = %g is more than sqrt(2 (h + |mu|) max I) = %g, the "
                    "largest <I omega, gamma> on the energy surface",
                    std::fabs(*area), largest);
      return fail(text);
    }
  }
  if (measure == EnsembleMeasure::kLeaf && !area) {
    return fail("section: the leaf measure needs its area");
  }
  return true;
}

SectionResult ComputeSection(const SectionOptions& options, const StepObserver* also_observe) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  SectionResult result;
  result.options = options;
  const EnsembleSampler sampler = SamplerOf(options);
  const bool moved_onto_leaf = options.area && options.measure != EnsembleMeasure::kLeaf;
  SectionRecorder recorder(options.body, options.plane);
  const StepObserver record = recorder.Observer();
  const StepObserver observer = [&](const Orbit& o, double h) {
    record(o, h);
    if (also_observe != nullptr) (*also_observe)(o, h);
  };
  for (int sample = 0; sample < options.samples; ++sample) {
    SectionOrbit orbit;
    orbit.sample = sample;
    const std::optional<State> x0 =
        moved_onto_leaf
            ? DrawLegacyOnLeaf(options.body, options.energy, *options.area, options.seed,
                               options.cell.i, options.cell.j, sample)
            : sampler.Draw(options.body, options.seed, options.cell.i, options.cell.j, sample);
    if (x0) {
      orbit.on_surface = true;
      recorder.Start(*x0);
      orbit.orbit = AnalyseOrbit(options.body, *x0, options.orbit, &observer);
      orbit.crossings = recorder.crossings();
      orbit.failed_crossings = recorder.failed();
    }
    result.orbits.push_back(std::move(orbit));
  }
  return result;
}

SectionOptions SectionOptionsForCell(const SweepConfig& config, const CellKey& cell) {
  SectionOptions options;
  options.body = CellBody(config, cell);
  options.energy = SliceEnergy(config, cell);
  options.samples = config.samples;
  options.seed = config.seed;
  options.measure = config.measure;
  options.area = config.area;
  options.cell = cell;
  // The cell's orbits as the sweep integrates them: in its time scale with
  // ensemble.scale_time.
  options.orbit.indicators = EnsembleIndicatorOptions(config, CellTimeScale(config, cell));
  return options;
}

int SectionResult::CrossingCount() const {
  int count = 0;
  for (const SectionOrbit& orbit : orbits) count += static_cast<int>(orbit.crossings.size());
  return count;
}

std::string SectionResult::BriefReport() const {
  const Body& body = options.body;
  std::string out;
  int analysed = 0;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const SectionOrbit& orbit : orbits) {
    if (!orbit.on_surface || !orbit.orbit.ok()) continue;
    ++analysed;
    const double mle = orbit.orbit.indicators.mle;
    if (std::isfinite(mle)) {
      lo = std::min(lo, mle);
      hi = std::max(hi, mle);
    }
  }
  AppendFormat(
      &out, "section %s = %g (%s) of I = (%g, %g, %g), mu = (%g, %g, %g) [%s], H = %g: ", "<n,x>",
      options.plane.offset, std::string(DirectionName(options.plane.direction)).c_str(),
      body.inertia[0], body.inertia[1], body.inertia[2], body.mu[0], body.mu[1], body.mu[2],
      std::string(Regime(body)).c_str(), options.energy);
  if (options.area) AppendFormat(&out, "area <I omega, gamma> = %g: ", *options.area);
  AppendFormat(&out, "%d of %d orbits, %d crossings over T = %g", analysed,
               static_cast<int>(orbits.size()), CrossingCount(), options.orbit.indicators.time);
  if (lo <= hi) AppendFormat(&out, ", mle in [%.3g, %.3g]", lo, hi);
  return out;
}

std::string SectionResult::FullReport() const {
  std::string out = BriefReport() + "\n";
  const State& n = options.plane.normal;
  AppendFormat(&out, "plane normal (%g, %g, %g, %g, %g, %g) over (omega, gamma), offset %g\n\n",
               n[0], n[1], n[2], n[3], n[4], n[5], options.plane.offset);
  AppendFormat(&out, "%-6s %-58s %12s %12s %9s\n", "sample", "initial (omega, gamma)", "mle", "fli",
               "crossings");
  for (const SectionOrbit& orbit : orbits) {
    if (!orbit.on_surface) {
      AppendFormat(&out, "%-6d no draw landed on the energy surface\n", orbit.sample);
      continue;
    }
    const State& x = orbit.orbit.initial_state;
    AppendFormat(&out, "%-6d (% .5f,% .5f,% .5f) (% .5f,% .5f,% .5f) % 12.5e % 12.5e %9zu%s\n",
                 orbit.sample, x[0], x[1], x[2], x[3], x[4], x[5], orbit.orbit.indicators.mle,
                 orbit.orbit.indicators.fli, orbit.crossings.size(),
                 orbit.orbit.ok() ? "" : (" FAILED: " + orbit.orbit.failure).c_str());
  }
  return out;
}

std::string SectionResult::ToJson() const {
  nlohmann::json out;
  out["body"] = {{"inertia", Vec3Json(options.body.inertia)},
                 {"mu", Vec3Json(options.body.mu)},
                 {"regime", std::string(Regime(options.body))}};
  out["energy"] = options.energy;
  out["seed"] = options.seed;
  out["cell"] = {options.cell.i, options.cell.j};
  out["integrator"] = options.orbit.indicators.integrator.name;
  out["time"] = options.orbit.indicators.time;
  out["indicators"] = IndicatorListString(options.orbit.indicators.indicators);
  if (options.area) out["area"] = *options.area;
  const State& n = options.plane.normal;
  out["plane"] = {{"normal", {n[0], n[1], n[2], n[3], n[4], n[5]}},
                  {"offset", options.plane.offset},
                  {"direction", std::string(DirectionName(options.plane.direction))}};
  out["crossings"] = CrossingCount();
  out["orbits"] = nlohmann::json::array();
  for (const SectionOrbit& orbit : orbits) {
    nlohmann::json entry;
    entry["sample"] = orbit.sample;
    entry["on_surface"] = orbit.on_surface;
    if (orbit.on_surface) {
      const OrbitAnalysis& a = orbit.orbit;
      entry["initial_state"] = StateJson(a.initial_state);
      entry["final_state"] = StateJson(a.final_state);
      entry["mle"] = NumberOrNull(a.indicators.mle);
      entry["fli"] = NumberOrNull(a.indicators.fli);
      entry["megno"] = NumberOrNull(a.indicators.megno);
      entry["crossings"] = orbit.crossings.size();
      entry["failed_crossings"] = orbit.failed_crossings;
      if (!a.ok()) entry["failure"] = a.failure;
    }
    out["orbits"].push_back(entry);
  }
  return out.dump(2);
}

std::string SectionResult::ToCsv() const {
  std::string out =
      "sample,crossing,t,omega_1,omega_2,omega_3,gamma_1,gamma_2,gamma_3,mle,fli,megno\n";
  for (const SectionOrbit& orbit : orbits) {
    const IndicatorReport& r = orbit.orbit.indicators;
    for (std::size_t k = 0; k < orbit.crossings.size(); ++k) {
      const SectionCrossing& c = orbit.crossings[k];
      AppendFormat(&out, "%d,%zu,%.17g", orbit.sample, k, c.t);
      for (int i = 0; i < 6; ++i) AppendFormat(&out, ",%.17g", c.x[i]);
      AppendFormat(&out, ",%.17g,%.17g,%.17g\n", r.mle, r.fli, r.megno);
    }
  }
  return out;
}

namespace {

// The crossings, orbit by orbit: row r is crossing `index[r].second` of
// orbit `index[r].first`.
struct CrossingRows {
  const SectionResult& section;
  std::vector<std::pair<std::size_t, std::size_t>> index;

  explicit CrossingRows(const SectionResult& s) : section(s) {
    for (std::size_t o = 0; o < s.orbits.size(); ++o) {
      for (std::size_t k = 0; k < s.orbits[o].crossings.size(); ++k) index.emplace_back(o, k);
    }
  }
  const SectionCrossing& At(std::size_t r) const {
    return section.orbits[index[r].first].crossings[index[r].second];
  }
};

using CrossingColumn = netcdf::Column<CrossingRows>;
constexpr CrossingColumn kCrossingColumns[] = {
    {"sample", 1, "1", "orbit of the crossing",
     "The sample number of the crossing's orbit: its index along the dimension orbit.",
     [](const CrossingRows& c, std::size_t r, int) {
       return static_cast<double>(c.section.orbits[c.index[r].first].sample);
     },
     NC_INT},
    {"crossing_number", 1, "1", "number of the crossing along its orbit",
     "0 for the orbit's first crossing (the CSV's column crossing).",
     [](const CrossingRows& c, std::size_t r, int) {
       return static_cast<double>(c.index[r].second);
     },
     NC_INT},
    {"t", 1, "1", "time of the crossing",
     "In the model's time unit; located by Henon's step to the plane.",
     [](const CrossingRows& c, std::size_t r, int) { return c.At(r).t; }},
    {"omega", 3, "1", "angular velocity in the body frame at the crossing",
     "Omega on the plane, body frame, in 1 / time unit.",
     [](const CrossingRows& c, std::size_t r, int k) { return c.At(r).x[k]; }},
    {"gamma", 3, "1", "direction of the field in the body frame at the crossing",
     "Gamma on the plane, body frame (a unit vector).",
     [](const CrossingRows& c, std::size_t r, int k) { return c.At(r).x[3 + k]; }},
};

const SectionOrbit& O(const SectionResult& s, std::size_t r) { return s.orbits[r]; }
constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();
// A value of an orbit that was analysed, else NaN.
double Analysed(const SectionResult& s, std::size_t r, double value) {
  return O(s, r).on_surface ? value : kMissing;
}

using OrbitColumn = netcdf::Column<SectionResult>;
constexpr OrbitColumn kOrbitColumns[] = {
    {"orbit", 1, "1", "sample number of the orbit",
     "The sampler's draw (seed, cell i, cell j, sample) that started the orbit.",
     [](const SectionResult& s, std::size_t r, int) { return static_cast<double>(O(s, r).sample); },
     NC_INT},
    {"on_surface", 1, "1", "whether a draw landed on the energy surface",
     "1: the orbit was analysed; 0: no draw of this sample had H = h (and the leaf's area), "
     "its values are NaN.",
     [](const SectionResult& s, std::size_t r, int) { return O(s, r).on_surface ? 1.0 : 0.0; },
     NC_INT},
    {"crossing_count", 1, "1", "number of crossings of the orbit",
     "Crossings of orbit k are rows sum(crossing_count[:k]) ... of the dimension crossing.",
     [](const SectionResult& s, std::size_t r, int) {
       return static_cast<double>(O(s, r).crossings.size());
     },
     NC_INT},
    {"failed_crossings", 1, "1", "sign changes not located",
     "Sign changes of <n, x> - c whose location failed (the flow grazing the plane).",
     [](const SectionResult& s, std::size_t r, int) {
       return static_cast<double>(O(s, r).failed_crossings);
     },
     NC_INT},
    {"omega_0", 3, "1", "initial angular velocity in the body frame", "Omega(0), 1 / time unit.",
     [](const SectionResult& s, std::size_t r, int k) {
       return Analysed(s, r, O(s, r).orbit.initial_state[k]);
     }},
    {"gamma_0", 3, "1", "initial direction of the field in the body frame", "Gamma(0).",
     [](const SectionResult& s, std::size_t r, int k) {
       return Analysed(s, r, O(s, r).orbit.initial_state[3 + k]);
     }},
    {"omega_final", 3, "1", "final angular velocity in the body frame", "Omega(T).",
     [](const SectionResult& s, std::size_t r, int k) {
       return Analysed(s, r, O(s, r).orbit.final_state[k]);
     }},
    {"gamma_final", 3, "1", "final direction of the field in the body frame", "Gamma(T).",
     [](const SectionResult& s, std::size_t r, int k) {
       return Analysed(s, r, O(s, r).orbit.final_state[3 + k]);
     }},
    {"energy", 1, "1", "energy of the initial state",
     "H = <I Omega, Omega>/2 - <mu, Gamma> at t = 0.",
     [](const SectionResult& s, std::size_t r, int) {
       return Analysed(s, r, Energy(s.options.body, O(s, r).orbit.initial_state.data()));
     }},
    {"area", 1, "1", "area integral <I Omega, Gamma> of the initial state",
     "The Casimir l that names the orbit's symplectic leaf.",
     [](const SectionResult& s, std::size_t r, int) {
       const State& x = O(s, r).orbit.initial_state;
       return Analysed(s, r, s.options.body.inertia.cwiseProduct(x.head<3>()).dot(x.tail<3>()));
     }},
    {"mle", 1, "1", "maximal Lyapunov exponent of the orbit",
     "Benettin's finite-time estimate at T, per time unit, as atlas orbit reports it.",
     [](const SectionResult& s, std::size_t r, int) {
       return Analysed(s, r, O(s, r).orbit.indicators.mle);
     }},
    {"fli", 1, "1", "fast Lyapunov indicator of the orbit",
     "sup over the steps of ln|delta|, |delta(0)| = 1, as atlas orbit reports it.",
     [](const SectionResult& s, std::size_t r, int) {
       return Analysed(s, r, O(s, r).orbit.indicators.fli);
     }},
    {"megno", 1, "1", "mean MEGNO <Y>(T) of the orbit", "NaN unless computed (--indicators).",
     [](const SectionResult& s, std::size_t r, int) {
       return Analysed(s, r, O(s, r).orbit.indicators.megno);
     }},
};

}  // namespace

void WriteSectionNetcdf(const std::string& path, const SectionResult& section,
                        const std::vector<std::pair<std::string, std::string>>& attributes) {
  using netcdf::Check;
  using netcdf::PutNumbers;
  using netcdf::PutText;
  const CrossingRows rows(section);
  const SectionOptions& o = section.options;
  netcdf::AtomicNetcdf file(path);
  const int ncid = file.id();
  int crossing_dim = -1, orbit_dim = -1;
  Check(nc_def_dim(ncid, "crossing", rows.index.size(), &crossing_dim), path, "dimension crossing");
  Check(nc_def_dim(ncid, "orbit", section.orbits.size(), &orbit_dim), path, "dimension orbit");
  const netcdf::ComponentDimension components = netcdf::DefineComponents(ncid, path);
  const std::vector<int> crossing_vars = netcdf::DefineColumns<CrossingRows>(
      ncid, crossing_dim, components.dim, kCrossingColumns, path);
  const std::vector<int> orbit_vars =
      netcdf::DefineColumns<SectionResult>(ncid, orbit_dim, components.dim, kOrbitColumns, path);
  // crossing_count is the count variable of a CF contiguous ragged array.
  PutText(ncid, orbit_vars[2], "sample_dimension", "crossing", path);

  PutText(ncid, NC_GLOBAL, "Conventions", "CF-1.8", path);
  PutText(ncid, NC_GLOBAL, "title", "Poincare section of an ensemble of orbits (atlas section)",
          path);
  PutText(ncid, NC_GLOBAL, "git_commit", ATLAS_GIT_COMMIT, path);
  netcdf::PutBodyAttributes(ncid, o.body, path);
  PutNumbers(ncid, NC_GLOBAL, "energy", std::span<const double>(&o.energy, 1), path);
  if (o.area) PutNumbers(ncid, NC_GLOBAL, "area", std::span<const double>(&*o.area, 1), path);
  const State& n = o.plane.normal;
  const double normal[6] = {n[0], n[1], n[2], n[3], n[4], n[5]};
  PutNumbers(ncid, NC_GLOBAL, "plane_normal", normal, path);
  PutNumbers(ncid, NC_GLOBAL, "plane_offset", std::span<const double>(&o.plane.offset, 1), path);
  PutText(ncid, NC_GLOBAL, "plane_direction", DirectionName(o.plane.direction), path);
  PutText(ncid, NC_GLOBAL, "plane_comment",
          "the plane is <n, x> = offset over x = (omega_1, omega_2, omega_3, gamma_1, gamma_2, "
          "gamma_3); crossings counted in plane_direction of <n, dx/dt>",
          path);
  const int cell[2] = {o.cell.i, o.cell.j};
  Check(nc_put_att_int(ncid, NC_GLOBAL, "cell", NC_INT, 2, cell), path, "attribute cell");
  const unsigned long long seed = o.seed;
  Check(nc_put_att_ulonglong(ncid, NC_GLOBAL, "seed", NC_UINT64, 1, &seed), path, "attribute seed");
  const IndicatorOptions& ind = o.orbit.indicators;
  PutText(ncid, NC_GLOBAL, "integrator", ind.integrator.name, path);
  PutNumbers(ncid, NC_GLOBAL, "dt", std::span<const double>(&ind.integrator.dt, 1), path);
  PutNumbers(ncid, NC_GLOBAL, "rtol", std::span<const double>(&ind.integrator.rtol, 1), path);
  PutNumbers(ncid, NC_GLOBAL, "atol", std::span<const double>(&ind.integrator.atol, 1), path);
  PutNumbers(ncid, NC_GLOBAL, "time", std::span<const double>(&ind.time, 1), path);
  PutNumbers(ncid, NC_GLOBAL, "renormalization_interval",
             std::span<const double>(&ind.renormalization_interval, 1), path);
  PutText(ncid, NC_GLOBAL, "indicators", IndicatorListString(ind.indicators), path);
  for (const auto& [name, text] : attributes) PutText(ncid, NC_GLOBAL, name.c_str(), text, path);
  Check(nc_enddef(ncid), path, "cannot define");
  netcdf::PutComponents(ncid, components, path);
  netcdf::PutColumns<CrossingRows>(ncid, crossing_vars, rows, rows.index.size(), kCrossingColumns,
                                   path);
  netcdf::PutColumns<SectionResult>(ncid, orbit_vars, section, section.orbits.size(), kOrbitColumns,
                                    path);
  file.Commit();
}

namespace {

double Azimuth(const Body&, const State& x) { return std::atan2(x[4], x[3]); }
template <int K>
double OmegaAt(const Body&, const State& x) {
  return x[K];
}
template <int K>
double GammaAt(const Body&, const State& x) {
  return x[3 + K];
}
template <int K>
double MomentumAt(const Body& body, const State& x) {
  return body.inertia[K] * x[K];
}

constexpr SectionCoordinate kCoordinates[] = {
    {"phi", "azimuth \u03c6 = atan2(\u0393\u2082, \u0393\u2081) (rad)", Azimuth},
    {"m_1", "M\u2081 = I\u2081\u03a9\u2081 (I\u2081 t\u2080\u207b\u00b9)", MomentumAt<0>},
    {"m_2", "M\u2082 = I\u2082\u03a9\u2082 (I\u2081 t\u2080\u207b\u00b9)", MomentumAt<1>},
    {"m_3", "M\u2083 = I\u2083\u03a9\u2083 (I\u2081 t\u2080\u207b\u00b9)", MomentumAt<2>},
    {"omega_1", "\u03a9\u2081 (t\u2080\u207b\u00b9)", OmegaAt<0>},
    {"omega_2", "\u03a9\u2082 (t\u2080\u207b\u00b9)", OmegaAt<1>},
    {"omega_3", "\u03a9\u2083 (t\u2080\u207b\u00b9)", OmegaAt<2>},
    {"gamma_1", "\u0393\u2081 (unit vector)", GammaAt<0>},
    {"gamma_2", "\u0393\u2082 (unit vector)", GammaAt<1>},
    {"gamma_3", "\u0393\u2083 (unit vector)", GammaAt<2>},
};

}  // namespace

std::span<const SectionCoordinate> SectionCoordinates() { return kCoordinates; }

const SectionCoordinate* FindSectionCoordinate(std::string_view name) {
  for (const SectionCoordinate& c : kCoordinates) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

}  // namespace atlas
