// One cell of the atlas: a body I = I1·(1, x, y) with one panel's μ, its
// analytic layers (regime, physical region, Milnor curvature), its balance
// layer (Staude rotations at the ensemble's energy) and the indicators of an
// ensemble of orbits on the energy surface (SPEC §4, §5).
//
// A CellEvaluator owns everything that is expensive to build (the
// integrator, the indicator engine), so each thread builds one and evaluates
// many cells with it. A cell's result depends only on (config, panel, i, j):
//
//   atlas::CellEvaluator evaluator(config);
//   atlas::CellResult cell = evaluator.Evaluate(/*panel=*/0, /*i=*/3, /*j=*/5);
//   std::string row = atlas::FormatCsvRow(cell);
//
// Layers that are not built yet (or switched off in [layers]) leave their
// columns NaN and say so in `status`.
#ifndef ATLAS_SWEEP_CELL_H_
#define ATLAS_SWEEP_CELL_H_

#include <memory>
#include <optional>
#include <string>

#include "core/indicators.h"
#include "core/model.h"
#include "sweep/config.h"

namespace atlas {

// Cell centres span the configured ranges (SPEC §5: "cell centres span it").
double GridX(const SweepConfig& config, int i);
double GridY(const SweepConfig& config, int j);
Body CellBody(const SweepConfig& config, int panel, int i, int j);

// Sample `sample` of cell (i, j): Γ uniform on S², Ω = |Ω| n with n uniform
// on S² and |Ω| = √(2(h + ⟨μ,Γ⟩)/⟨In,n⟩), so that H = h; Γ and n are drawn
// again while h + ⟨μ,Γ⟩ ≤ 0. Nothing when no draw lands on the surface
// within a bounded number of attempts.
std::optional<State> DrawSample(const SweepConfig& config, const Body& body, int i, int j,
                                int sample);

// The indicator engine's options of a sweep's ensemble: MLE, FLI, MEGNO and
// RQA from one trajectory and one tangent vector (not the spectrum).
IndicatorOptions EnsembleIndicatorOptions(const SweepConfig& config);

struct CellResult {
  int panel = 0;
  Vec3 mu = Vec3::Zero();
  int i = 0, j = 0;
  double x = 0, y = 0;
  bool physical = false;
  std::string regime;
  Vec3 ricci = Vec3::Constant(kNaN());
  double scalar_curvature = kNaN();
  int n_staude = -1;          // −1: layer absent
  int n_staude_stable = -1;
  double mle_mean = kNaN();
  double chaotic_fraction = kNaN();
  double megno_mean = kNaN();
  double fli_mean = kNaN();
  double rqa_det = kNaN();
  double rqa_lam = kNaN();
  double energy_drift_max = kNaN();
  std::string status;  // "ok", or ';'-separated reasons

  static constexpr double kNaN() { return __builtin_nan(""); }
};

class CellEvaluator {
 public:
  explicit CellEvaluator(const SweepConfig& config);
  ~CellEvaluator();
  CellEvaluator(const CellEvaluator&) = delete;
  CellEvaluator& operator=(const CellEvaluator&) = delete;

  CellResult Evaluate(int panel, int i, int j);

 private:
  struct Engines;
  SweepConfig config_;
  std::unique_ptr<Engines> engines_;
};

// The header row and one row of atlas.csv (SPEC §5 columns, in order);
// doubles are printed with %.17g so that they read back bit for bit.
std::string CsvHeader();
std::string FormatCsvRow(const CellResult& cell);

// Whether each layer is built into this binary ("on", "off", "not built").
std::string LayerState(const SweepConfig& config, const std::string& layer);

}  // namespace atlas

#endif  // ATLAS_SWEEP_CELL_H_
