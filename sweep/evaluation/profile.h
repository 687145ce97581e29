// One body over a range of energies: its cell's ensemble evaluated at each
// energy h_k by the sweep's own CellEvaluator, with the sampler's key of one
// atlas cell, and what the slices say together, the onset of chaos and its
// peak (sweep/evaluation/onset.h). Per energy: the chaotic fraction f(h) with
// its 95 % Wilson bounds, ⟨MLE⟩(h) with its bootstrap interval, the Staude
// counts (all and stable), n_ok, n_blowup and the largest energy drift —
// the columns of atlas.csv, the same bits.
//
//   atlas::ProfileOptions options;
//   options.body = {{2, 2, 1}, {1, 0, 0}};  // the Kovalevskaya top
//   options.energies = {-0.5, 0.5, 1.5, 3};
//   options.config.samples = 16;            // the sweep's settings otherwise
//   atlas::ProfileResult profile = atlas::ComputeProfile(options);
//   double f = profile.Value(atlas::Col("chaotic_fraction"), 2);  // at h = 1.5
//   std::printf("h_c = %g (%s)\n", profile.onset->energy, profile.onset->status.data());
//   std::puts(profile.Report().c_str());
//
// ProfileOptionsForCell gives the options that repeat cell (panel, i, j) of
// a sweep with an energy axis, slice by slice: its body, its energies, its
// key (seed, panel, i, j) and the config's settings, so that every slice's
// row and the cell's onset_* columns come out bit for bit as the run's.
//
// The key: the samples of slice k are the sampler's draws (seed, i, j,
// sample) on H = h_k (the same uniforms at every energy: common random
// numbers), and the bootstrap of ⟨MLE⟩'s interval is keyed by (seed, panel,
// i, j). The panel names no μ here (the body's is given); it is only part of
// the key, so that a cell of panel 1 is repeated with panel = 1.
#ifndef ATLAS_SWEEP_EVALUATION_PROFILE_H_
#define ATLAS_SWEEP_EVALUATION_PROFILE_H_

#include <functional>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/model.h"
#include "sweep/config/cell_key.h"
#include "sweep/config/config.h"
#include "sweep/config/result_schema.h"
#include "sweep/evaluation/onset.h"

namespace atlas {

struct ProfileOptions {
  Body body{{2, 2, 1}, {1, 0, 0}};
  // The energies, increasing: h, or with `relative` e = (h + |μ|)/|μ| of the
  // body's μ, as ensemble.energy_relative reads them
  // (sweep/config/energy_axis.h).
  std::vector<double> energies{-0.5, 0.5, 1.5, 3.0};
  bool relative = false;
  // The key of the samples: the sampler's stream (seed, cell.i, cell.j) and
  // the bootstrap's (seed, cell.panel, cell.i, cell.j); cell.energy is not used.
  CellKey cell{};
  // Every setting of a sweep but its grid, μ panels and energy axis: seed,
  // ensemble (samples, measure, area), integration, indicators, analysis
  // (onset_fraction), layers.
  SweepConfig config;

  bool IsValid(std::string* error) const;
};

struct ProfileResult {
  ProfileOptions options;
  std::vector<double> energy;      // h of each slice
  std::vector<CellResult> slices;  // each energy's cell, as CellEvaluator gives it
  // Over the slices (ChaosOnset at analysis.onset_fraction); none when the
  // indicator layer is off.
  std::optional<Onset> onset;

  // The per-cell column `column` of slice k.
  double Value(ColumnId column, std::size_t k) const;
  // The body, the key, a line per energy (h, f and its bounds, ⟨MLE⟩ and
  // its interval, the Staude counts, n_ok, n_blowup) and the onset.
  std::string Report() const;
  // {"inertia", "mu", "relative", "seed", "cell": [i, j], "panel",
  //  "onset_fraction", "energy": […], "energy_value": […], one array per
  //  ProfileColumns() name, "onset": {"energy", "energy_lower", "status",
  //  "peak_energy", "peak_fraction"} or null}; a missing value is null,
  //  every other number round-trips exactly (indented by 2).
  std::string ToJson() const;
  // A header row and a row per energy: energy, energy_value, then the
  // ProfileColumns(); doubles to 17 digits, a missing value "nan".
  std::string ToCsv() const;
};

// The energies of `atlas profile --energy TEXT --spacing SPACING`: a list
// "a,b,c", or a range "from:to:count" (both ends included) spaced "linear"
// or "log" as ensemble.energy's range is (EnergyRangeValues,
// sweep/config/energy_axis.h). False with a one-line reason naming
// `option` (the list's order and energies are ProfileOptions::IsValid's).
//   std::vector<double> h;
//   std::string error;
//   atlas::ParseProfileEnergies("0.1:10:5", "log", "--energy", &h, &error);  // 0.1 … 10
bool ParseProfileEnergies(const std::string& text, const std::string& spacing,
                          const std::string& option, std::vector<double>* energies,
                          std::string* error);

// The per-energy columns of a profile, in the order of its files.
std::span<const ColumnId> ProfileColumns();

// Throws std::invalid_argument with IsValid's reason, std::runtime_error
// where the config's integrator or indicators cannot be built.
// `after_slice`, if given, is called after each energy (the Python module's
// check for Ctrl-C; an exception it throws leaves the computation).
ProfileResult ComputeProfile(const ProfileOptions& options,
                             const std::function<void(std::size_t slice)>& after_slice = {});

// The options that repeat cell (panel, i, j) of `config` over its energy
// axis: the cell's body, the axis's values and reading, the key and the
// config itself. cell.energy is not used.
ProfileOptions ProfileOptionsForCell(const SweepConfig& config, const CellKey& cell);

// Writes the profile to `path` as netCDF-4, atomically: the dimension
// energy with its coordinate variable (h), energy_value, and a variable per
// ProfileColumns() with the schema's units, long_name and definition; the
// onset and peak as scalar variables (onset_status a CF flag variable);
// the body, key and settings as global attributes, and `attributes` (name,
// text). Throws std::runtime_error naming the file; nothing is left
// half-written.
void WriteProfileNetcdf(const std::string& path, const ProfileResult& profile,
                        const std::vector<std::pair<std::string, std::string>>& attributes = {});

}  // namespace atlas

#endif  // ATLAS_SWEEP_EVALUATION_PROFILE_H_
