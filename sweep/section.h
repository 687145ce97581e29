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
//     for (const atlas::SectionCrossing& c : orbit.crossings) { c.t, c.x }
//
// SectionOptionsForCell gives the options that reproduce the orbits of one
// atlas cell (its body, energy, seed, samples and indicator settings), so
// that the section of a cell comes with the very MLEs the cell averaged.
#ifndef ATLAS_SWEEP_SECTION_H_
#define ATLAS_SWEEP_SECTION_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/orbit_analysis.h"
#include "core/poincare.h"
#include "sweep/config.h"

namespace atlas {

struct SectionOptions {
  Body body{{2, 2, 1}, {1, 0, 0}};
  double energy = 1.5;         // H = h of every orbit
  int samples = 8;             // orbits
  std::uint64_t seed = 1;      // the sampler's key
  int cell_i = 0, cell_j = 0;  // the sampler's stream: (seed, i, j, sample) as in cell (i, j)
  OrbitOptions orbit = DefaultOrbitOptions();  // indicators, integrator, time T
  SectionPlane plane;                          // default Γ₃ = 0, Γ̇₃ > 0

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
// kept, with their `failure`.
SectionResult ComputeSection(const SectionOptions& options);

// The options that redo cell (panel, i, j) of a sweep: its body, energy,
// seed, sample count, integrator and the sweep's indicator settings.
SectionOptions SectionOptionsForCell(const SweepConfig& config, int panel, int i, int j);

}  // namespace atlas

#endif  // ATLAS_SWEEP_SECTION_H_
