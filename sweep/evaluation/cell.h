// One cell of the atlas: a body I = I1·(1, x, y) with one panel's μ, its
// analytic layers (regime, physical region, Milnor curvature), its balance
// layer (Staude rotations at the slice's energy) and the indicators of an
// ensemble of orbits on the slice's energy surface (docs/model.md).
//
// A CellEvaluator owns everything that is expensive to build (the
// integrator, the indicator engine), so each thread builds one and evaluates
// many cells with it. A cell's result depends only on (config, panel, energy,
// i, j):
//
//   atlas::CellEvaluator evaluator(config);
//   atlas::CellResult cell = evaluator.Evaluate({.panel = 0, .i = 3, .j = 5});
//   double mle = cell.Get(atlas::Col("mle_mean"));
//   std::string row = atlas::FormatCsvRow(cell);
//
// The result is typed by the schema (sweep/config/result_schema.h). Evaluation is
// in two steps kept apart: the ensemble's orbits fill the per-sample columns
// (as one batch of SIMD lanes, or one orbit at a time: the same bits), then
// SummarizeEnsemble reduces them to the
// per-cell columns (means, spread, intervals, counts, status), a pure
// function of the per-sample values and, through the bootstrap's stream, of
// (seed, panel, i, j). Layers switched off in [layers] leave their columns
// missing (NaN) and say so in `status`.
#ifndef ATLAS_SWEEP_EVALUATION_CELL_H_
#define ATLAS_SWEEP_EVALUATION_CELL_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/batch.h"
#include "core/energy_surface_sampler.h"
#include "core/indicators.h"
#include "core/model.h"
#include "sweep/config/cell_setup.h"
#include "sweep/config/config.h"
#include "sweep/config/result_schema.h"

namespace atlas {

// The per-cell columns of the ensemble from its per-sample columns: n_ok,
// n_blowup, n_off_surface, the means (summed in sample order), the chaotic
// and GALI-aligned fractions, energy_drift_max, the spread, the 95 %
// intervals (sweep/evaluation/intervals.h: Wilson for the fractions, the standard error
// of a mean whose values are not skewed, the bootstrap bounds of a skewed
// one), and the blowup / off_surface bits of the status. Missing where no
// sample is ok (the indicator columns also where the indicator layer is off,
// the standard errors and bootstrap bounds where fewer than 2 are). The
// bootstrap is keyed by (config.seed, panel, i, j), so the result depends on
// them too, not on the per-sample values alone: the cell's panel, i and j
// columns must be set (std::logic_error otherwise, where there is a
// bootstrap to draw).
void SummarizeEnsemble(const SweepConfig& config, CellResult* cell);

class CellEvaluator {
 public:
  explicit CellEvaluator(const SweepConfig& config);
  ~CellEvaluator();
  CellEvaluator(const CellEvaluator&) = delete;
  CellEvaluator& operator=(const CellEvaluator&) = delete;

  CellResult Evaluate(const CellKey& cell);
  // The cell's ensemble for `body` instead of the grid's: everything else
  // (the slice's energy, the sampler's and the bootstrap's key) is `cell`'s
  // of the config, and its x and y columns are the body's I₂/I₁ and I₃/I₁.
  // With the cell's own body (CellBody) its columns are Evaluate(cell)'s,
  // bit for bit, but x and y, which Evaluate(cell) gives as the grid's
  // centres (sweep/evaluation/profile.h evaluates one body so).
  CellResult Evaluate(const Body& body, const CellKey& cell);

 private:
  // Sample s's initial condition into `cell` (or its status off_surface: none).
  std::optional<State> StartSample(const Body& body, const CellKey& key, int sample,
                                   CellResult* cell) const;
  // The samples on the surface, in sample order, and their initial conditions.
  struct Ensemble {
    std::vector<State> x0s;
    std::vector<int> samples;
  };
  Ensemble StartEnsemble(const Body& body, const CellKey& key, CellResult* cell) const;
  // Sample s's energy drift and status; true if it is ok.
  bool RecordDrift(int sample, const EnergyDrift& drift, bool orbit_ok, CellResult* cell) const;
  // Sample s's status, indicators and energy drift from its report.
  void RecordSample(int sample, const IndicatorReport& report, CellResult* cell) const;
  // Sample s with the indicators off, alone: its status and energy drift.
  void EvaluateSample(const Body& body, const CellKey& key, int sample, CellResult* cell);

  struct Engines;
  SweepConfig config_;
  std::unique_ptr<Engines> engines_;
};

}  // namespace atlas

#endif  // ATLAS_SWEEP_EVALUATION_CELL_H_
