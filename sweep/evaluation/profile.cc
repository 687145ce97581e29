#include "sweep/evaluation/profile.h"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/integrator.h"
#include "core/invariants.h"
#include "core/report_format.h"
#include "sweep/config/cell_setup.h"
#include "sweep/config/energy_axis.h"
#include "sweep/evaluation/cell.h"
#include "sweep/results/netcdf_io.h"
#include "sweep/results/netcdf_result.h"

#ifndef ATLAS_GIT_COMMIT
#define ATLAS_GIT_COMMIT "unknown"
#endif

namespace atlas {
namespace {

constexpr ColumnId kProfileColumns[] = {
    Col("chaotic_fraction"), Col("chaotic_fraction_lower"), Col("chaotic_fraction_upper"),
    Col("mle_mean"),         Col("mle_mean_lower"),         Col("mle_mean_upper"),
    Col("n_staude"),         Col("n_staude_stable"),        Col("n_ok"),
    Col("n_blowup"),         Col("n_off_surface"),          Col("energy_drift_max"),
};

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The config the evaluator sees: the options' settings with the body's μ on
// every panel up to the key's (SliceEnergy reads a relative value with the
// μ of the key's panel) and the options' energies as its axis, so that slice
// k of the key is the profile's energy k.
SweepConfig EvaluatorConfig(const ProfileOptions& options) {
  SweepConfig config = options.config;
  config.mu.assign(static_cast<std::size_t>(options.cell.panel) + 1, options.body.mu);
  config.energy = options.energies;
  config.energy_range.reset();
  config.energy_relative = options.relative;
  config.render.slice = 0;
  return config;
}

nlohmann::json NumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}
nlohmann::json Vec3Json(const Vec3& v) { return {v[0], v[1], v[2]}; }

// The energies as given (relative values or h).
const std::vector<double>& EnergyValues(const ProfileResult& p) { return p.options.energies; }

// A finite number that is the whole of `text`.
bool Number(const std::string& text, double* value) {
  char* end = nullptr;
  errno = 0;
  *value = std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size() && errno != ERANGE &&
         std::isfinite(*value);
}

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = text.find(separator, start);
    parts.push_back(text.substr(start, at - start));
    if (at == std::string::npos) return parts;
    start = at + 1;
  }
}

}  // namespace

bool ParseProfileEnergies(const std::string& text, const std::string& spacing,
                          const std::string& option, std::vector<double>* energies,
                          std::string* error) {
  auto fail = [&](const std::string& message) {
    *error = option + message;
    return false;
  };
  const bool log = spacing == "log";
  if (!log && spacing != "linear")
    return fail(": spacing must be linear or log, got '" + spacing + "'");
  energies->clear();
  if (text.find(':') == std::string::npos) {
    if (log) return fail(": the spacing log needs a range FROM:TO:COUNT, got '" + text + "'");
    for (const std::string& part : Split(text, ',')) {
      double value = 0;
      if (!Number(part, &value)) return fail(": expected a finite number, got '" + part + "'");
      energies->push_back(value);
    }
    return true;
  }
  const std::vector<std::string> parts = Split(text, ':');
  EnergyRange range{.logarithmic = log};
  double count = 0;
  if (parts.size() != 3 || !Number(parts[0], &range.from) || !Number(parts[1], &range.to) ||
      !Number(parts[2], &count)) {
    return fail(": expected a range FROM:TO:COUNT of numbers, got '" + text + "'");
  }
  // The bounds of ensemble.energy's range (sweep/config/config.cc).
  if (count != std::floor(count) || count < 2 || count > 4096) {
    return fail(": the range's COUNT must be an integer from 2 to 4096, got '" + parts[2] + "'");
  }
  range.count = static_cast<int>(count);
  if (!(range.from < range.to)) return fail(": a range needs FROM < TO, got '" + text + "'");
  if (log && !(range.from > 0)) {
    return fail(": the spacing log needs FROM > 0, got '" + text + "'");
  }
  *energies = EnergyRangeValues(range);
  return true;
}

std::span<const ColumnId> ProfileColumns() { return kProfileColumns; }

bool ProfileOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  std::string inner;
  if (!body.IsValid(&inner)) return fail("profile: " + inner);
  if (energies.empty()) return fail("profile: no energy");
  for (std::size_t k = 0; k < energies.size(); ++k) {
    if (!std::isfinite(energies[k])) return fail("profile: the energies must be finite");
    if (k > 0 && !(energies[k] > energies[k - 1])) {
      char text[128];
      std::snprintf(text, sizeof text, "profile: the energies must increase, got %.17g after %.17g",
                    energies[k], energies[k - 1]);
      return fail(text);
    }
  }
  const double mu_norm = body.mu.norm();
  char text[200];
  if (relative) {
    if (!(mu_norm > 0)) {
      return fail("profile: relative energies (h + |mu|)/|mu| need |mu| > 0: give h instead");
    }
    if (!(energies.front() > 0)) {
      std::snprintf(text, sizeof text,
                    "profile: the lowest relative energy, %.17g, must exceed 0 ((h + |mu|)/|mu| "
                    "= 0 is the hanging equilibrium alone)",
                    energies.front());
      return fail(text);
    }
  } else if (!(energies.front() > -mu_norm)) {
    // Some draw lands on H = h only if h + ⟨μ, Γ⟩ > 0 somewhere on the sphere.
    std::snprintf(text, sizeof text,
                  "profile: the lowest energy, %.17g, must exceed -|mu| = %.17g (the energy "
                  "surface is empty)",
                  energies.front(), -mu_norm);
    return fail(text);
  }
  if (cell.panel < 0 || cell.i < 0 || cell.j < 0) {
    return fail("profile: the key's panel, i and j must be >= 0");
  }
  if (config.samples < 1 || config.samples > kMaxSamples) {
    return fail("profile: samples must be in [1, " + std::to_string(kMaxSamples) + "], got " +
                std::to_string(config.samples));
  }
  // The sweep's bounds, for its orbits: per orbit and in all.
  if (!CheckOrbitSteps(config.time, config.dt, &inner) ||
      !CheckCommandSteps(static_cast<double>(energies.size()) * config.samples,
                         "energies x samples", config.time, config.dt, &inner)) {
    return fail("profile: " + inner);
  }
  return true;
}

ProfileOptions ProfileOptionsForCell(const SweepConfig& config, const CellKey& cell) {
  ProfileOptions options;
  options.body = CellBody(config, cell);
  options.energies = config.energy;
  options.relative = config.energy_relative;
  options.cell = {.panel = cell.panel, .i = cell.i, .j = cell.j};
  options.config = config;
  return options;
}

ProfileResult ComputeProfile(const ProfileOptions& options,
                             const std::function<void(std::size_t slice)>& after_slice) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  const SweepConfig config = EvaluatorConfig(options);
  ProfileResult result;
  result.options = options;
  CellEvaluator evaluator(config);
  std::vector<SliceFraction> fractions;
  for (std::size_t k = 0; k < options.energies.size(); ++k) {
    const CellKey key{.panel = options.cell.panel,
                      .energy = static_cast<int>(k),
                      .i = options.cell.i,
                      .j = options.cell.j};
    const double h = SliceEnergy(config, key);
    result.energy.push_back(h);
    result.slices.push_back(evaluator.Evaluate(options.body, key));
    fractions.push_back(SliceFractionOf(result.slices.back(), h));
    if (after_slice) after_slice(k);
  }
  // As the sweep's assembly does (PutOnset): no onset without the indicators.
  if (config.indicator_layer) result.onset = ChaosOnset(fractions, config.onset_fraction);
  return result;
}

double ProfileResult::Value(ColumnId column, std::size_t k) const {
  return slices.at(k).Get(column);
}

std::string ProfileResult::Report() const {
  const ProfileOptions& o = options;
  const Vec3& I = o.body.inertia;
  const Vec3& mu = o.body.mu;
  std::string out;
  AppendFormat(&out,
               "profile: I = (%g, %g, %g), mu = (%g, %g, %g) (%s); seed %llu, panel %d, cell "
               "(%d, %d); %zu energies, %d samples each\n",
               I[0], I[1], I[2], mu[0], mu[1], mu[2], std::string(Regime(o.body)).c_str(),
               static_cast<unsigned long long>(o.config.seed), o.cell.panel, o.cell.i, o.cell.j,
               energy.size(), o.config.samples);
  AppendFormat(&out, "%12s %8s %17s %11s %23s %6s %6s %4s %6s\n", "h", "f", "f 95% interval",
               "<MLE>", "<MLE> 95% interval", "staude", "stable", "ok", "blowup");
  for (std::size_t k = 0; k < energy.size(); ++k) {
    auto v = [&](ColumnId column) { return Value(column, k); };
    AppendFormat(&out, "%12.6g %8.4f [%6.4f, %6.4f] %11.4e [%10.4e, %10.4e] %6g %6g %4g %6g\n",
                 energy[k], v(Col("chaotic_fraction")), v(Col("chaotic_fraction_lower")),
                 v(Col("chaotic_fraction_upper")), v(Col("mle_mean")), v(Col("mle_mean_lower")),
                 v(Col("mle_mean_upper")), v(Col("n_staude")), v(Col("n_staude_stable")),
                 v(Col("n_ok")), v(Col("n_blowup")));
  }
  if (!onset) {
    out += "onset: none (layers.indicators is off)\n";
  } else {
    AppendFormat(&out,
                 "onset (f lower bound > %g): h_c = %g (%s), lower end %g; peak f = %g at h = %g\n",
                 o.config.onset_fraction, onset->energy, std::string(onset->status).c_str(),
                 onset->energy_lower, onset->peak_fraction, onset->peak_energy);
  }
  return out;
}

std::string ProfileResult::ToJson() const {
  const ProfileOptions& o = options;
  nlohmann::json out;
  out["inertia"] = Vec3Json(o.body.inertia);
  out["mu"] = Vec3Json(o.body.mu);
  out["relative"] = o.relative;
  out["seed"] = o.config.seed;
  out["panel"] = o.cell.panel;
  out["cell"] = {o.cell.i, o.cell.j};
  out["samples"] = o.config.samples;
  out["onset_fraction"] = o.config.onset_fraction;
  out["energy"] = energy;
  out["energy_value"] = EnergyValues(*this);
  for (ColumnId column : kProfileColumns) {
    nlohmann::json values = nlohmann::json::array();
    for (std::size_t k = 0; k < slices.size(); ++k)
      values.push_back(NumberOrNull(Value(column, k)));
    out[std::string(column.descriptor().name)] = values;
  }
  if (onset) {
    out["onset"] = {{"energy", NumberOrNull(onset->energy)},
                    {"energy_lower", NumberOrNull(onset->energy_lower)},
                    {"status", std::string(onset->status)},
                    {"peak_energy", NumberOrNull(onset->peak_energy)},
                    {"peak_fraction", NumberOrNull(onset->peak_fraction)}};
  } else {
    out["onset"] = nullptr;
  }
  return out.dump(2);
}

std::string ProfileResult::ToCsv() const {
  std::string out = "energy,energy_value";
  for (ColumnId column : kProfileColumns) {
    out += ',';
    out += column.descriptor().name;
  }
  out += '\n';
  for (std::size_t k = 0; k < slices.size(); ++k) {
    AppendFormat(&out, "%.17g,%.17g", energy[k], EnergyValues(*this)[k]);
    for (ColumnId column : kProfileColumns) AppendFormat(&out, ",%.17g", Value(column, k));
    out += '\n';
  }
  return out;
}

namespace {

// A variable of the schema's column `column`: its type (NC_INT for counts
// and categories, missing as kMissingInt32; NaN for doubles) and its CF
// attributes (PutColumnAttributes); along `dims` (none: a scalar).
int DefineSchemaVariable(int ncid, const char* name, ColumnId column, std::span<const int> dims,
                         const std::string& path) {
  using netcdf::Check;
  using netcdf::PutText;
  const ColumnDescriptor& c = column.descriptor();
  const bool integer = c.type != ValueType::kFloat64;
  int varid = -1;
  Check(nc_def_var(ncid, name, integer ? NC_INT : NC_DOUBLE, static_cast<int>(dims.size()),
                   dims.data(), &varid),
        path, std::string("variable ") + name);
  if (integer) {
    Check(nc_def_var_fill(ncid, varid, 0, &kMissingInt32), path,
          std::string("_FillValue of ") + name);
  } else {
    Check(nc_def_var_fill(ncid, varid, 0, &kNaN), path, std::string("_FillValue of ") + name);
  }
  PutColumnAttributes(ncid, varid, c, path);
  return varid;
}

// `values` into the variable (a count's missing value as kMissingInt32).
void PutValues(int ncid, int varid, ColumnId column, const std::vector<double>& values,
               const std::string& path) {
  if (column.descriptor().type == ValueType::kFloat64) {
    netcdf::Check(nc_put_var_double(ncid, varid, values.data()), path,
                  std::string(column.descriptor().name));
    return;
  }
  std::vector<int> whole;
  for (double v : values) whole.push_back(std::isnan(v) ? kMissingInt32 : static_cast<int>(v));
  netcdf::Check(nc_put_var_int(ncid, varid, whole.data()), path,
                std::string(column.descriptor().name));
}

}  // namespace

void WriteProfileNetcdf(const std::string& path, const ProfileResult& profile,
                        const std::vector<std::pair<std::string, std::string>>& attributes) {
  using netcdf::Check;
  using netcdf::PutNumbers;
  using netcdf::PutText;
  const ProfileOptions& o = profile.options;
  netcdf::AtomicNetcdf file(path);
  const int ncid = file.id();
  int energy_dim = -1;
  Check(nc_def_dim(ncid, "energy", profile.energy.size(), &energy_dim), path, "dimension energy");
  const int along[1] = {energy_dim};
  // The coordinate h and the energies as given.
  const int energy_var = DefineSchemaVariable(ncid, "energy", Col("energy_absolute"), along, path);
  PutText(ncid, energy_var, "axis", "X", path);
  const int value_var = DefineSchemaVariable(ncid, "energy_value", Col("energy"), along, path);
  // The schema's comment is the atlas's, where this is the coordinate.
  PutText(ncid, value_var, "comment",
          "The energies as given: h (units of |mu|), or with --relative (h + |mu|)/|mu| (0 at "
          "the hanging equilibrium). The coordinate energy holds h.",
          path);
  std::vector<int> column_vars;
  for (ColumnId column : kProfileColumns) {
    const std::string name(column.descriptor().name);
    column_vars.push_back(DefineSchemaVariable(ncid, name.c_str(), column, along, path));
  }
  // The onset and peak: scalars, missing where the indicators are off.
  constexpr ColumnId kOnsetColumns[] = {Col("onset_energy"), Col("onset_energy_lower"),
                                        Col("onset_status"), Col("peak_chaos_energy"),
                                        Col("peak_chaotic_fraction")};
  std::vector<int> onset_vars;
  for (ColumnId column : kOnsetColumns) {
    const std::string name(column.descriptor().name);
    onset_vars.push_back(DefineSchemaVariable(ncid, name.c_str(), column, {}, path));
  }

  PutText(ncid, NC_GLOBAL, "Conventions", "CF-1.8", path);
  PutText(ncid, NC_GLOBAL, "title", "One body over a range of energies (atlas profile)", path);
  PutText(ncid, NC_GLOBAL, "git_commit", ATLAS_GIT_COMMIT, path);
  netcdf::PutBodyAttributes(ncid, o.body, path);
  PutText(ncid, NC_GLOBAL, "energy_relative", o.relative ? "true" : "false", path);
  const unsigned long long seed = o.config.seed;
  Check(nc_put_att_ulonglong(ncid, NC_GLOBAL, "seed", NC_UINT64, 1, &seed), path, "attribute seed");
  Check(nc_put_att_int(ncid, NC_GLOBAL, "panel", NC_INT, 1, &o.cell.panel), path,
        "attribute panel");
  const int cell[2] = {o.cell.i, o.cell.j};
  Check(nc_put_att_int(ncid, NC_GLOBAL, "cell", NC_INT, 2, cell), path, "attribute cell");
  Check(nc_put_att_int(ncid, NC_GLOBAL, "samples", NC_INT, 1, &o.config.samples), path,
        "attribute samples");
  PutText(ncid, NC_GLOBAL, "measure", EnsembleMeasureName(o.config.measure), path);
  PutNumbers(ncid, NC_GLOBAL, "chaos_threshold",
             std::span<const double>(&o.config.chaos_threshold, 1), path);
  PutNumbers(ncid, NC_GLOBAL, "onset_fraction",
             std::span<const double>(&o.config.onset_fraction, 1), path);
  PutText(ncid, NC_GLOBAL, "integrator", o.config.integrator, path);
  PutNumbers(ncid, NC_GLOBAL, "dt", std::span<const double>(&o.config.dt, 1), path);
  PutNumbers(ncid, NC_GLOBAL, "time", std::span<const double>(&o.config.time, 1), path);
  // The config the evaluator ran: the settings, the body's mu and these energies.
  PutText(ncid, NC_GLOBAL, "config", CanonicalToml(EvaluatorConfig(o)), path);
  for (const auto& [name, text] : attributes) PutText(ncid, NC_GLOBAL, name.c_str(), text, path);
  Check(nc_enddef(ncid), path, "cannot define");

  PutValues(ncid, energy_var, Col("energy_absolute"), profile.energy, path);
  PutValues(ncid, value_var, Col("energy"), EnergyValues(profile), path);
  for (std::size_t n = 0; n < column_vars.size(); ++n) {
    std::vector<double> values;
    for (std::size_t k = 0; k < profile.slices.size(); ++k) {
      values.push_back(profile.Value(kProfileColumns[n], k));
    }
    PutValues(ncid, column_vars[n], kProfileColumns[n], values, path);
  }
  if (profile.onset) {
    const Onset& onset = *profile.onset;
    const double values[] = {onset.energy, onset.energy_lower,
                             static_cast<double>(CategoryCode(Col("onset_status"), onset.status)),
                             onset.peak_energy, onset.peak_fraction};
    for (std::size_t n = 0; n < onset_vars.size(); ++n) {
      PutValues(ncid, onset_vars[n], kOnsetColumns[n], {values[n]}, path);
    }
  }
  file.Commit();
}

}  // namespace atlas
