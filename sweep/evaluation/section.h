// The Poincaré section of an ensemble of orbits on one energy surface of one
// body: the initial conditions are those the sweep draws (DrawSample, keyed
// by (seed, i, j, sample)), each orbit is analysed by AnalyseOrbit — the
// engine of `atlas orbit`, so its indicators and final state are the same
// bits — with a SectionRecorder (core/poincare.h) watching the same pass.
//
//   atlas::SectionOptions options;
//   options.body = {{2, 2, 1}, {1, 0, 0}};    // the Kovalevskaya top
//   options.energy = 1.5;
//   options.samples = 8;
//   atlas::SectionResult section = atlas::ComputeSection(options);
//   std::puts(section.BriefReport().c_str());  // orbits, crossings, MLE range
//   for (const atlas::SectionOrbit& orbit : section.orbits)
//     for (const atlas::SectionCrossing& c : orbit.crossings) std::printf("%g\n", c.t);
//
// SectionOptionsForCell gives the options that reproduce the orbits of one
// atlas cell (its body, energy, seed, samples and indicator settings), so
// that the section of a cell comes with the very MLEs the cell averaged.
//
// The sweep's draws differ in the area integral ℓ = ⟨IΩ, Γ⟩, a Casimir: each
// orbit lives on its own symplectic leaf, and their sections are slices of
// different 2-degree-of-freedom systems. With `area` set the orbits start on
// the leaf ℓ = area, and the section of the ensemble is the Poincaré map of
// one system. With the measure "leaf" they are its draws (the leaf's
// invariant measure); with any other measure they are not that measure's
// draws but the LEGACY sampler's, moved onto the leaf (DrawLegacyOnLeaf: the
// legacy sweep's Γ, and Ω moved within the energy surface). A regular
// orbit traces a closed curve, a chaotic one fills an area of it. On the
// default plane Γ₃ = 0 that map is area-preserving in the coordinates
// (φ, M₃): φ = atan2(Γ₂, Γ₁), the azimuth of Γ in the plane, and M₃ = I₃Ω₃,
// the generator of rotations about e₃, so {φ, M₃} = 1 (docs/sections.md) —
// the projection the figure draws by default.
#ifndef ATLAS_SWEEP_EVALUATION_SECTION_H_
#define ATLAS_SWEEP_EVALUATION_SECTION_H_

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/energy_surface_sampler.h"
#include "core/orbit_analysis.h"
#include "core/poincare.h"
#include "sweep/config/cell_key.h"
#include "sweep/config/config.h"

namespace atlas {

struct SectionOptions {
  Body body{{2, 2, 1}, {1, 0, 0}};
  double energy = 1.5;     // H = h of every orbit
  int samples = 8;         // orbits
  std::uint64_t seed = 1;  // the sampler's key
  // The cell whose draws these are: the sampler's stream (seed, cell.i,
  // cell.j, sample), as in that cell of a sweep (its panel chose the body).
  CellKey cell{};
  // The sweep's sampler of the draws (core/energy_surface_sampler.h). With kLeaf, `area`
  // is its leaf and the draws are the leaf's invariant measure.
  EnsembleMeasure measure = EnsembleMeasure::kMicrocanonical;
  OrbitOptions orbit = DefaultOrbitOptions();  // indicators, integrator, time T
  SectionPlane plane;                          // default Γ₃ = 0, Γ̇₃ > 0
  // ℓ = ⟨IΩ, Γ⟩ of every orbit; unset: the sweep's draws, as they come.
  // Set with a measure other than kLeaf: not that measure's draws but the
  // legacy sampler's, moved onto the leaf (DrawLegacyOnLeaf, core/energy_surface_sampler.h).
  std::optional<double> area;

  // MLE and FLI (the colours of the figure) over T = 500 with the sweep's
  // default integrator, lie_poisson4 at dt = 0.01.
  static OrbitOptions DefaultOrbitOptions();

  bool IsValid(std::string* error) const;
};

struct SectionOrbit {
  int sample = 0;
  bool on_surface = false;  // false: no draw of this sample landed on H = h
  OrbitAnalysis orbit;      // initial state, invariants, indicators, final state
  std::vector<SectionCrossing> crossings;
  int failed_crossings = 0;  // sign changes not located (grazing)
};

struct SectionResult {
  SectionOptions options;
  std::vector<SectionOrbit> orbits;  // one per sample, in order

  int CrossingCount() const;
  // One line: body, energy, orbits, crossings, the range of the MLE.
  std::string BriefReport() const;
  // The brief report and a line per orbit: x0, its indicators, its crossings.
  std::string FullReport() const;
  // {"body", "energy", "plane", "orbits": [{"sample", "initial_state", "mle",
  //  "fli", "megno", "final_state", "crossings", …}]} (indented by 2).
  std::string ToJson() const;
  // One header row, then one row per crossing: sample, crossing index, t,
  // Ω, Γ, and the orbit's mle, fli, megno; doubles to 17 digits.
  std::string ToCsv() const;
};

// Throws std::invalid_argument with IsValid's reason. Failing orbits are
// kept, with their `failure`. `also_observe`, if given, watches every step
// of every orbit (the Python module's check for Ctrl-C; an exception it
// throws leaves the computation).
SectionResult ComputeSection(const SectionOptions& options,
                             const StepObserver* also_observe = nullptr);

// Writes the section to `path` as netCDF-4, atomically: dimensions crossing
// (every crossing, orbit by orbit), orbit (one per sample) and component;
// per crossing its orbit (`sample`), crossing_number, t, omega and gamma; per
// orbit its initial and final state, invariants, crossing_count (a CF
// contiguous ragged array: crossings of orbit k follow those of orbit k − 1),
// mle, fli and megno; the body, energy, plane, sampler and integrator as
// global attributes. `attributes` (name, text) are added to them. Throws
// std::runtime_error naming the file; nothing is left half-written.
void WriteSectionNetcdf(const std::string& path, const SectionResult& section,
                        const std::vector<std::pair<std::string, std::string>>& attributes = {});

// A coordinate of a crossing, for the figure: a component of Ω, Γ or the
// angular momentum M = IΩ, or the azimuth φ = atan2(Γ₂, Γ₁).
struct SectionCoordinate {
  std::string_view name;   // "phi", "m_3", "omega_1", "gamma_2", …
  std::string_view label;  // the axis label, with units: "M₃ = I₃Ω₃"
  double (*value)(const Body& body, const State& x);
};
std::span<const SectionCoordinate> SectionCoordinates();
// Nothing for an unknown name.
const SectionCoordinate* FindSectionCoordinate(std::string_view name);

// The options that redo cell (panel, i, j) of a sweep: its body, energy,
// seed, sample count, integrator and the sweep's indicator settings.
SectionOptions SectionOptionsForCell(const SweepConfig& config, const CellKey& cell);

}  // namespace atlas

#endif  // ATLAS_SWEEP_EVALUATION_SECTION_H_
