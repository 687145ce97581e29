// A cell of the config in core's terms: where it is on the grid, its body,
// its ensemble's sampler and the options of its integrator and indicator
// engine. Pure functions of the config, so that the config's validation, the
// evaluation of a cell and the readers of a result (which check a file's x
// and y against the grid) agree on them without depending on each other.
//
//   atlas::SweepConfig config;
//   atlas::Body body = atlas::CellBody(config, {.panel = 0, .i = 3, .j = 5});
//   atlas::IndicatorOptions options = atlas::EnsembleIndicatorOptions(config);
#ifndef ATLAS_SWEEP_CONFIG_CELL_SETUP_H_
#define ATLAS_SWEEP_CONFIG_CELL_SETUP_H_

#include <optional>
#include <string>

#include "core/energy_surface_sampler.h"
#include "core/indicators.h"
#include "core/integrator.h"
#include "core/model.h"
#include "sweep/config/cell_key.h"
#include "sweep/config/config.h"
#include "sweep/config/result_schema.h"

namespace atlas {

// Cell centres span the configured ranges, exactly (sweep/config/grid.h).
double GridX(const SweepConfig& config, int i);
double GridY(const SweepConfig& config, int j);
Body CellBody(const SweepConfig& config, const CellKey& cell);

// The energy h of the cell's slice: the value ensemble.energy[cell.energy],
// or, with ensemble.energy_relative, the h whose (h + |μ|)/|μ| on the cell's
// panel that value is (sweep/config/energy_axis.h).
double SliceEnergy(const SweepConfig& config, const CellKey& cell);

// The sampler of the cell's ensemble: ensemble.measure at the slice's energy
// (on the leaf ensemble.area).
EnsembleSampler ConfigSampler(const SweepConfig& config, const CellKey& cell);

// Sample `sample` of `cell`, drawn by ConfigSampler from the stream
// (seed, i, j, sample) (core/energy_surface_sampler.h; neither the panel nor
// the slice, see cell_key.h): a state with H = h. Nothing when
// the surface is empty or no draw landed on it within a bounded number of
// attempts.
std::optional<State> DrawSample(const SweepConfig& config, const Body& body, const CellKey& cell,
                                int sample);

// The time scale of a body at energy h: τ = 1/ω_max = √(I_min / (2(h + |μ|))),
// ω_max the rate of a spin about the axis of least moment I_min with all of
// the kinetic energy h + |μ| the surface H = h allows (Γ along μ), the fastest
// rotation on it (docs/model.md). Finite and positive for h > −|μ|.
double TimeScale(const Body& body, double energy);

// The unit of the cell's times: TimeScale of its body at its slice's energy
// with ensemble.scale_time, else 1 (the configured times as they are).
double CellTimeScale(const SweepConfig& config, const CellKey& cell);

// The integrator of integration.* (name, dt, rtol, atol), dt in units of
// `time_scale` (multiplied by it; the tolerances are left as they are).
IntegratorOptions IntegrationOptions(const SweepConfig& config, double time_scale = 1.0);

// The indicator engine's options of a sweep's ensemble: MLE, FLI, MEGNO and
// RQA from one trajectory and one tangent vector (not the spectrum). Every
// time — dt, T, the renormalisation interval, the transient, RQA's Δs — in
// units of `time_scale` (CellTimeScale); what is counted in samples or steps
// and the dimensionless thresholds (GALI's, RQA's rate) are left as they are.
IndicatorOptions EnsembleIndicatorOptions(const SweepConfig& config, double time_scale = 1.0);

// Whether each layer is built into this binary ("on", "off", "not built").
std::string LayerState(const SweepConfig& config, const std::string& layer);

// The cells in result order, the rows of atlas.csv: panel by panel, slice
// by slice, row by row (j), i fastest. CellOrder is the cell's place in it
// (std::out_of_range for a cell outside the config's grid), CellAt the
// inverse.
std::int64_t CellOrder(const SweepConfig& config, const CellKey& cell);
// Whether `cell` is one of the config's: its panel, slice, i and j in range.
bool ContainsCell(const SweepConfig& config, const CellKey& cell);
CellKey CellAt(const SweepConfig& config, std::int64_t order);

// The columns of the config's result: those of every layer, and of the
// opt-in layers (result_schema.h IsOptIn) those switched on.
ResultColumns ResultColumnsOf(const SweepConfig& config);

}  // namespace atlas

#endif  // ATLAS_SWEEP_CONFIG_CELL_SETUP_H_
