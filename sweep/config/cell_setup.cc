#include "sweep/config/cell_setup.h"

#include <cmath>

#include "sweep/config/grid.h"

namespace atlas {

double GridX(const SweepConfig& config, int i) { return GridCentre(config.x, config.nx, i); }
double GridY(const SweepConfig& config, int j) { return GridCentre(config.y, config.ny, j); }

Body CellBody(const SweepConfig& config, const CellKey& cell) {
  Body body;
  body.inertia = config.I1 * Vec3(1.0, GridX(config, cell.i), GridY(config, cell.j));
  body.mu = config.mu[cell.panel];
  return body;
}

double SliceEnergy(const SweepConfig& config, const CellKey& cell) {
  return AbsoluteEnergy(config.energy[static_cast<std::size_t>(cell.energy)],
                        config.energy_relative,
                        config.mu[static_cast<std::size_t>(cell.panel)].norm());
}

EnsembleSampler ConfigSampler(const SweepConfig& config, const CellKey& cell) {
  return {config.measure, SliceEnergy(config, cell), config.area.value_or(0.0)};
}

std::optional<State> DrawSample(const SweepConfig& config, const Body& body, const CellKey& cell,
                                int sample) {
  return ConfigSampler(config, cell).Draw(body, config.seed, cell.i, cell.j, sample);
}

double TimeScale(const Body& body, double energy) {
  return std::sqrt(body.inertia.minCoeff() / (2 * (energy + body.mu.norm())));
}

double CellTimeScale(const SweepConfig& config, const CellKey& cell) {
  return config.scale_time ? TimeScale(CellBody(config, cell), SliceEnergy(config, cell)) : 1.0;
}

IntegratorOptions IntegrationOptions(const SweepConfig& config, double time_scale) {
  IntegratorOptions options;
  options.name = config.integrator;
  options.dt = config.dt * time_scale;
  options.rtol = config.rtol;
  options.atol = config.atol;
  return options;
}

IndicatorOptions EnsembleIndicatorOptions(const SweepConfig& config, double time_scale) {
  IndicatorOptions options;
  options.indicators = IndicatorSet::None()
                           .Add(Indicator::kMle)
                           .Add(Indicator::kFli)
                           .Add(Indicator::kMegno)
                           .Add(Indicator::kRqa);
  options.integrator = IntegrationOptions(config, time_scale);
  options.time = config.time * time_scale;
  options.renormalization_interval = config.renormalization_interval * time_scale;
  options.transient = config.transient * time_scale;
  options.rqa.threshold = RqaOptions::Threshold::kRecurrenceRate;
  options.rqa.recurrence_rate = config.rqa_recurrence_rate;
  options.rqa.theiler_window = config.rqa_theiler;
  options.rqa.min_diagonal = config.rqa_min_diagonal;
  options.rqa.min_vertical = config.rqa_min_vertical;
  options.rqa.min_white = config.rqa_min_white;
  options.rqa.sample_interval = config.rqa_sample_interval * time_scale;
  if (config.gali_layer) {
    // Its own k tangent vectors: the fixed-step orbit and the other
    // indicators are the same bits with the layer on or off.
    options.indicators.Add(Indicator::kGali);
    options.gali.k = config.gali_k;
    options.gali.threshold = config.gali_threshold;
  }
  // A vector of its own too: the other indicators keep their bits.
  if (config.ofli_layer) options.indicators.Add(Indicator::kOfli);
  return options;
}

std::string LayerState(const SweepConfig& config, const std::string& layer) {
  if (layer == "analytic") return config.analytic_layer ? "on" : "off";
  if (layer == "balance") return config.balance_layer ? "on" : "off";
  if (layer == "indicators") return config.indicator_layer ? "on" : "off";
  if (layer == "gali") return config.gali_layer ? "on" : "off";
  if (layer == "ofli") return config.ofli_layer ? "on" : "off";
  if (layer == "energy") return config.HasEnergyAxis() ? "on" : "off";
  if (layer == "time_scale") return config.scale_time ? "on" : "off";
  return "unknown";
}

bool ContainsCell(const SweepConfig& config, const CellKey& cell) {
  return cell.panel >= 0 && cell.panel < static_cast<int>(config.mu.size()) && cell.energy >= 0 &&
         cell.energy < config.EnergyCount() && cell.i >= 0 && cell.i < config.nx && cell.j >= 0 &&
         cell.j < config.ny;
}

std::int64_t CellOrder(const SweepConfig& config, const CellKey& cell) {
  if (!ContainsCell(config, cell)) {
    std::string message = "no cell ";
    message += CellName(cell);
    message += " in the sweep's grid";
    throw std::out_of_range(message);
  }
  const std::int64_t slice =
      static_cast<std::int64_t>(cell.panel) * config.EnergyCount() + cell.energy;
  return (slice * config.ny + cell.j) * config.nx + cell.i;
}

CellKey CellAt(const SweepConfig& config, std::int64_t order) {
  const std::int64_t plane = static_cast<std::int64_t>(config.nx) * config.ny;
  const std::int64_t slice = order / plane;
  return {.panel = static_cast<int>(slice / config.EnergyCount()),
          .energy = static_cast<int>(slice % config.EnergyCount()),
          .i = static_cast<int>(order % config.nx),
          .j = static_cast<int>(order % plane / config.nx)};
}

ResultColumns ResultColumnsOf(const SweepConfig& config) {
  ResultColumns columns;
  for (const LayerInfo& row : kLayerTable) {
    if (row.opt_in && LayerState(config, std::string(row.name)) == "on") columns.Add(row.layer);
  }
  return columns;
}

}  // namespace atlas
