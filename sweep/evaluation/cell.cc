#include "sweep/evaluation/cell.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <vector>

#include "core/batch.h"
#include "core/counter_rng.h"
#include "core/energy_surface_sampler.h"
#include "core/indicators.h"
#include "core/integrator.h"
#include "core/invariants.h"
#include "core/milnor.h"
#include "core/staude.h"
#include "sweep/evaluation/intervals.h"

namespace atlas {

// The per-thread engines: built once, re-initialised per orbit (and built
// again for a cell of another time scale, with ensemble.scale_time).
struct CellEvaluator::Engines {
  // Drift-only orbits (indicators off), one by one: a method the batch does
  // not run, or batching off.
  std::unique_ptr<Integrator> integrator;
  // Drift-only orbits as one batch (AdvanceBatch): the splitting's order, or 0.
  int batched_drift_order = 0;
  std::unique_ptr<IndicatorEngine> indicators;  // owns its own integrator
  BatchOptions batch;                           // the ensemble in SIMD lockstep, or one by one
  double time_scale = 1.0;                      // the unit of the times they were built with

  // The engine of the config's orbits, its times in units of `tau`.
  void Build(const SweepConfig& config, double tau);
};

void CellEvaluator::Engines::Build(const SweepConfig& config, double tau) {
  time_scale = tau;
  if (config.indicator_layer) {
    // The engine tracks the energy drift in the same pass (batch lanes too):
    // the integration's error |H(t) − H(0)|, as `atlas orbit` reports it.
    IndicatorOptions options = EnsembleIndicatorOptions(config, tau);
    options.energy_drift = true;
    try {
      indicators = std::make_unique<IndicatorEngine>(options);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("indicators: ") + e.what());
    }
  } else {
    std::string error;
    integrator = MakeIntegrator(IntegrationOptions(config, tau), &error);
    if (!integrator) throw std::runtime_error("integration: " + error);
    const IntegratorInfo* method = FindIntegrator(config.integrator);
    batched_drift_order = batch.enabled && method->batch_plan != nullptr ? method->order : 0;
  }
}

CellEvaluator::CellEvaluator(const SweepConfig& config)
    : config_(config), engines_(std::make_unique<Engines>()) {
  std::string error;
  if (!BatchOptions::FromEnvironment(&engines_->batch, &error)) throw std::runtime_error(error);
  engines_->Build(config, 1.0);
}

CellEvaluator::~CellEvaluator() = default;

CellResult CellEvaluator::Evaluate(const CellKey& key) {
  CellResult cell = Evaluate(CellBody(config_, key), key);
  // The grid's centres, exactly: I₂/I₁ of the body need not round back to them.
  cell.Set(Col("x"), GridX(config_, key.i));
  cell.Set(Col("y"), GridY(config_, key.j));
  return cell;
}

CellResult CellEvaluator::Evaluate(const Body& body, const CellKey& key) {
  const SweepConfig& c = config_;
  CellResult cell(c.samples, ResultColumnsOf(c));
  cell.Set(Col("panel"), key.panel);
  for (int k = 0; k < 3; ++k) cell.Set(Col("mu"), k, body.mu[k]);
  cell.Set(Col("i"), key.i);
  cell.Set(Col("j"), key.j);
  cell.Set(Col("x"), body.inertia[1] / body.inertia[0]);
  cell.Set(Col("y"), body.inertia[2] / body.inertia[0]);
  const double energy = SliceEnergy(c, key);
  // The unit of the cell's times (1 unless ensemble.scale_time).
  const double time_scale = CellTimeScale(c, key);
  if (time_scale != engines_->time_scale) engines_->Build(c, time_scale);
  if (cell.columns().Has(Layer::kTimeScale)) cell.Set(Col("time_scale"), time_scale);
  if (cell.columns().Has(Layer::kEnergy)) {
    cell.Set(Col("energy_index"), key.energy);
    cell.Set(Col("energy"), c.energy[static_cast<std::size_t>(key.energy)]);
    cell.Set(Col("energy_absolute"), energy);
  }
  int status = 0;
  auto flag = [&status](std::string_view reason) { status |= FlagBit(Col("status"), reason); };

  // The analytic layers: exact functions of I and μ.
  cell.Set(Col("physical"), IsPhysical(body.inertia) ? 1 : 0);
  cell.Set(Col("regime"), CategoryCode(Col("regime"), Regime(body)));
  if (c.analytic_layer) {
    const MilnorCurvature milnor = ComputeMilnorCurvature(body.inertia);
    for (int k = 0; k < 3; ++k) cell.Set(Col("ricci"), k, milnor.ricci[k]);
    cell.Set(Col("scalar_curvature"), milnor.scalar);
  } else {
    flag("analytic_off");
  }

  // The balance layer: every Staude rotation at the slice's energy.
  if (c.balance_layer) {
    StaudeOptions options;
    options.num_starts = c.balance_starts;
    options.seed = c.seed;
    const StaudeSearch found = StaudeRotationsAtEnergy(body, energy, options);
    int rotations = 0, stable = 0;
    int undecided = 0;  // a spectral collision: counted in n_staude, never as stable
    for (const StaudeRotation& rotation : found.rotations) {
      if (rotation.equilibrium) continue;
      ++rotations;
      if (rotation.spectrum.stable()) ++stable;
      if (!rotation.spectrum.decided()) ++undecided;
    }
    cell.Set(Col("n_staude"), rotations);
    cell.Set(Col("n_staude_stable"), stable);
    cell.Set(Col("balance_unmatched_starts"), found.multistart_unmatched);
    cell.Set(Col("n_staude_undecided"), undecided);
    if (!found.consistent) flag("balance_unmatched_starts");
    if (undecided > 0) flag("balance_undecided_stability");
  } else {
    flag("balance_off");
  }
  if (!c.indicator_layer) flag("indicators_off");
  cell.Set(Col("status"), status);

  if (engines_->indicators) {
    // The ensemble's orbits as one batch: each report is bitwise the one of
    // Run(body, x0) alone (IndicatorEngine::RunBatch), so the row does not
    // depend on the batching.
    const Ensemble ensemble = StartEnsemble(body, key, &cell);
    const std::vector<IndicatorReport> reports =
        engines_->indicators->RunBatch(body, ensemble.x0s, engines_->batch);
    for (std::size_t k = 0; k < reports.size(); ++k) {
      RecordSample(ensemble.samples[k], reports[k], &cell);
    }
  } else if (engines_->batched_drift_order > 0) {
    // The drift-only orbits as one batch too: each orbit and its drift are
    // bitwise those of EvaluateSample (AdvanceBatch).
    const Ensemble ensemble = StartEnsemble(body, key, &cell);
    std::vector<Orbit> orbits(ensemble.x0s.begin(), ensemble.x0s.end());
    std::vector<EnergyDrift> drifts(orbits.size());
    AdvanceBatch(body, engines_->batched_drift_order,
                 IntegrationOptions(c, engines_->time_scale).dt, orbits,
                 c.time * engines_->time_scale, engines_->batch.ResolvedLevel(), drifts);
    for (std::size_t k = 0; k < orbits.size(); ++k) {
      RecordDrift(ensemble.samples[k], drifts[k], orbits[k].x.allFinite(), &cell);
    }
  } else {
    for (int sample = 0; sample < c.samples; ++sample) EvaluateSample(body, key, sample, &cell);
  }
  SummarizeEnsemble(c, &cell);
  return cell;
}

std::optional<State> CellEvaluator::StartSample(const Body& body, const CellKey& key, int sample,
                                                CellResult* cell) const {
  const std::optional<State> x0 = DrawSample(config_, body, key, sample);
  if (!x0) {
    cell->SetSample(Col("sample_status"), sample,
                    CategoryCode(Col("sample_status"), "off_surface"));
    return x0;
  }
  for (int k = 0; k < 3; ++k) {
    cell->SetSample(Col("omega_0"), sample, k, (*x0)[k]);
    cell->SetSample(Col("gamma_0"), sample, k, (*x0)[3 + k]);
  }
  return x0;
}

CellEvaluator::Ensemble CellEvaluator::StartEnsemble(const Body& body, const CellKey& key,
                                                     CellResult* cell) const {
  Ensemble ensemble;
  for (int sample = 0; sample < config_.samples; ++sample) {
    const std::optional<State> x0 = StartSample(body, key, sample, cell);
    if (!x0) continue;
    ensemble.x0s.push_back(*x0);
    ensemble.samples.push_back(sample);
  }
  return ensemble;
}

bool CellEvaluator::RecordDrift(int sample, const EnergyDrift& drift, bool orbit_ok,
                                CellResult* cell) const {
  cell->SetSample(Col("sample_energy_drift"), sample,
                  drift.finite ? drift.max : std::numeric_limits<double>::quiet_NaN());
  const bool ok = orbit_ok && drift.finite && drift.max <= config_.blowup_energy_drift;
  cell->SetSample(Col("sample_status"), sample,
                  CategoryCode(Col("sample_status"), ok ? "ok" : "blowup"));
  return ok;
}

void CellEvaluator::RecordSample(int sample, const IndicatorReport& report,
                                 CellResult* cell) const {
  const bool orbit_ok = report.ok() && std::isfinite(report.mle) && std::isfinite(report.megno) &&
                        std::isfinite(report.fli);
  if (!RecordDrift(sample, {report.energy_drift, report.energy_finite}, orbit_ok, cell)) return;
  cell->SetSample(Col("sample_mle"), sample, report.mle);
  cell->SetSample(Col("sample_fli"), sample, report.fli);
  cell->SetSample(Col("sample_megno"), sample, report.megno);
  cell->SetSample(Col("sample_rqa_det"), sample, report.rqa.det);
  cell->SetSample(Col("sample_rqa_lam"), sample, report.rqa.lam);
  cell->SetSample(Col("sample_rqa_rte"), sample, report.rqa.rte);
  if (config_.gali_layer) {
    cell->SetSample(Col("sample_gali"), sample, report.gali.gali);
    cell->SetSample(Col("sample_gali_alignment_time"), sample, report.gali.alignment_time);
    cell->SetSample(Col("sample_gali_aligned"), sample, report.gali.aligned ? 1 : 0);
  }
  if (config_.ofli_layer) cell->SetSample(Col("sample_ofli"), sample, report.ofli);
}

void CellEvaluator::EvaluateSample(const Body& body, const CellKey& key, int sample,
                                   CellResult* cell) {
  const SweepConfig& c = config_;
  const std::optional<State> x0 = StartSample(body, key, sample, cell);
  if (!x0) return;
  // The indicators off: the orbit for its energy drift alone, |H(t) − H(0)|
  // as with them (H(0) differs from h by the sampler's rounding).
  EnergyDrift drift;
  const double h = Energy(body, x0->data());
  StepObserver observer = [&](const Orbit& o, double) {
    const double e = Energy(body, o.x.data());
    if (!std::isfinite(e)) drift.finite = false;
    drift.max = std::fmax(drift.max, std::fabs(e - h));
  };
  Orbit orbit(*x0);
  engines_->integrator->Reset();
  bool orbit_ok = true;
  try {
    engines_->integrator->Advance(body, orbit, c.time * engines_->time_scale, &observer);
    orbit_ok = orbit.x.allFinite();
  } catch (const std::runtime_error&) {
    // An adaptive method's step-size underflow: this sample blew up, as
    // the indicator engine reports it; the sweep goes on.
    orbit_ok = false;
  }
  RecordDrift(sample, drift, orbit_ok, cell);
}

namespace {

// numpy's linear quantile (its _lerp included, which takes the upper end
// for t ≥ 1/2), so that xarray's ds.X.quantile(q, "sample") gives the same.
double Quantile(const std::vector<double>& sorted, double q) {
  const double position = q * static_cast<double>(sorted.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  const double t = position - static_cast<double>(below);
  const double a = sorted[below], b = sorted[above], diff = b - a;
  return t >= 0.5 ? b - diff * (1 - t) : a + diff * t;
}

// An indicator: its per-sample column, the column of its mean, those of its
// spread and those of its mean's interval: the standard error `se` where its
// values are not skewed, the bootstrap bounds `lower` and `upper` where they
// are (the other unset).
struct Reduction {
  ColumnId sample, mean, std, q1, median, q3;
  std::optional<ColumnId> se, lower, upper;
};
constexpr Reduction kReductions[] = {
    {Col("sample_mle"), Col("mle_mean"), Col("mle_std"), Col("mle_q1"), Col("mle_median"),
     Col("mle_q3"), std::nullopt, Col("mle_mean_lower"), Col("mle_mean_upper")},
    {Col("sample_megno"), Col("megno_mean"), Col("megno_std"), Col("megno_q1"), Col("megno_median"),
     Col("megno_q3"), std::nullopt, Col("megno_mean_lower"), Col("megno_mean_upper")},
    {Col("sample_fli"), Col("fli_mean"), Col("fli_std"), Col("fli_q1"), Col("fli_median"),
     Col("fli_q3"), std::nullopt, Col("fli_mean_lower"), Col("fli_mean_upper")},
    {Col("sample_rqa_det"), Col("rqa_det"), Col("rqa_det_std"), Col("rqa_det_q1"),
     Col("rqa_det_median"), Col("rqa_det_q3"), Col("rqa_det_se"), std::nullopt, std::nullopt},
    {Col("sample_rqa_lam"), Col("rqa_lam"), Col("rqa_lam_std"), Col("rqa_lam_q1"),
     Col("rqa_lam_median"), Col("rqa_lam_q3"), Col("rqa_lam_se"), std::nullopt, std::nullopt},
    {Col("sample_rqa_rte"), Col("rqa_rte"), Col("rqa_rte_std"), Col("rqa_rte_q1"),
     Col("rqa_rte_median"), Col("rqa_rte_q3"), Col("rqa_rte_se"), std::nullopt, std::nullopt},
};
// The opt-in layer's, after the others: where layers.ofli is on.
constexpr Reduction kOfliReduction = {
    Col("sample_ofli"), Col("ofli_mean"),       Col("ofli_std"),
    Col("ofli_q1"),     Col("ofli_median"),     Col("ofli_q3"),
    std::nullopt,       Col("ofli_mean_lower"), Col("ofli_mean_upper")};
// Which interval a mean has is the schema row's `skewed`.
constexpr bool IntervalOfItsSkew(const Reduction& r) {
  return r.sample.descriptor().skewed ? !r.se && r.lower && r.upper : r.se && !r.lower && !r.upper;
}
static_assert(std::ranges::all_of(kReductions, IntervalOfItsSkew) &&
              IntervalOfItsSkew(kOfliReduction));
// The schema's descriptions of the bootstrap bounds say B = 1999, ranks 50 and 1950.
static_assert(kBootstrapResamples == 1999 && kBootstrapLowerRank == 50 &&
              kBootstrapUpperRank == 1950);

// The mean of `values` (their sum in their order over their count) and
// Σ (x − x̄)² in the same order.
struct Moments {
  double mean, squares;
};
Moments MomentsOf(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v;
  const double mean = sum / static_cast<double>(values.size());
  double squares = 0.0;
  for (double v : values) squares += (v - mean) * (v - mean);
  return {mean, squares};
}

// The interval of a fraction `count`/`ok`: its Wilson bounds.
void SetFractionInterval(int count, int ok, ColumnId lower, ColumnId upper, CellResult* cell) {
  const Interval wilson = WilsonInterval(count, ok);
  cell->Set(lower, wilson.lower);
  cell->Set(upper, wilson.upper);
}

// The bootstrap intervals of the means of `columns` (the cell's ok values of
// each, n ≥ 2, in sample order), keyed by its panel, i and j.
std::vector<Interval> CellBootstrap(const SweepConfig& config, const CellResult& cell,
                                    std::span<const std::vector<double>> columns) {
  for (ColumnId index : {Col("panel"), Col("i"), Col("j")}) {
    if (std::isnan(cell.Get(index))) {
      throw std::logic_error(
          "SummarizeEnsemble: the cell has no panel, i and j to key its bootstrap");
    }
  }
  return BootstrapMeanIntervals(config.seed, cell.key(), columns);
}

}  // namespace

void SummarizeEnsemble(const SweepConfig& config, CellResult* cell) {
  const int ok_code = CategoryCode(Col("sample_status"), "ok");
  const int blowup_code = CategoryCode(Col("sample_status"), "blowup");
  // A sample is chaotic where MLE·τ exceeds the threshold: its exponent in
  // units of the cell's time scale (τ = 1 unless ensemble.scale_time).
  const double time_scale = config.scale_time ? cell->Get(Col("time_scale")) : 1.0;
  if (std::isnan(time_scale)) {
    throw std::logic_error("SummarizeEnsemble: ensemble.scale_time and no time_scale column");
  }
  std::vector<int> ok_samples;  // in sample order
  int blown_up = 0, off_surface = 0, chaotic = 0;
  double worst_drift = 0.0;
  for (int s = 0; s < cell->samples(); ++s) {
    const double status = cell->GetSample(Col("sample_status"), s);
    if (status == ok_code) {
      ok_samples.push_back(s);
      worst_drift = std::fmax(worst_drift, cell->GetSample(Col("sample_energy_drift"), s));
      if (cell->GetSample(Col("sample_mle"), s) * time_scale > config.chaos_threshold) ++chaotic;
    } else if (status == blowup_code) {
      ++blown_up;
    } else {
      ++off_surface;
    }
  }
  const int ok = static_cast<int>(ok_samples.size());
  cell->Set(Col("n_ok"), ok);
  cell->Set(Col("n_blowup"), blown_up);
  cell->Set(Col("n_off_surface"), off_surface);
  int status = static_cast<int>(cell->Get(Col("status")));
  if (blown_up > 0) status |= FlagBit(Col("status"), "blowup");
  if (off_surface > 0) status |= FlagBit(Col("status"), "off_surface");
  cell->Set(Col("status"), status);
  if (ok == 0) return;
  cell->Set(Col("energy_drift_max"), worst_drift);
  if (!config.indicator_layer) return;
  // The ok samples' values of a per-sample column, in sample order.
  auto ok_values = [&](ColumnId column) {
    std::vector<double> values;
    values.reserve(ok_samples.size());
    for (int s : ok_samples) values.push_back(cell->GetSample(column, s));
    return values;
  };
  cell->Set(Col("chaotic_fraction"), static_cast<double>(chaotic) / ok);
  SetFractionInterval(chaotic, ok, Col("chaotic_fraction_lower"), Col("chaotic_fraction_upper"),
                      cell);
  if (config.gali_layer) {
    // Aligned: GALI_k fell below indicators.gali_threshold by T, as the
    // engine saw it (an alignment time of T is also a sample never aligned).
    const std::vector<double> aligned_flags = ok_values(Col("sample_gali_aligned"));
    const int aligned = static_cast<int>(std::ranges::count(aligned_flags, 1.0));
    cell->Set(Col("gali_aligned_fraction"), static_cast<double>(aligned) / ok);
    SetFractionInterval(aligned, ok, Col("gali_aligned_fraction_lower"),
                        Col("gali_aligned_fraction_upper"), cell);
    const Moments time = MomentsOf(ok_values(Col("sample_gali_alignment_time")));
    cell->Set(Col("gali_alignment_time_mean"), time.mean);
    cell->Set(Col("gali_alignment_time_mean_se"), StandardErrorOfMean(time.squares, ok));
  }

  std::vector<Reduction> reductions(std::begin(kReductions), std::end(kReductions));
  if (config.ofli_layer) reductions.push_back(kOfliReduction);
  std::vector<const Reduction*> skewed;
  std::vector<std::vector<double>> skewed_values;  // in sample order, for the bootstrap
  for (const Reduction& r : reductions) {
    std::vector<double> values = ok_values(r.sample);
    const Moments moments = MomentsOf(values);
    cell->Set(r.mean, moments.mean);
    cell->Set(r.std, std::sqrt(moments.squares / ok));
    if (r.se) cell->Set(*r.se, StandardErrorOfMean(moments.squares, ok));
    if (r.lower) {
      skewed.push_back(&r);
      skewed_values.push_back(values);  // before the sort
    }
    std::sort(values.begin(), values.end());
    cell->Set(r.q1, Quantile(values, 0.25));
    cell->Set(r.median, Quantile(values, 0.5));
    cell->Set(r.q3, Quantile(values, 0.75));
  }
  if (ok < 2) return;  // one value has no spread to resample
  // One set of resamples for every skewed mean of the cell.
  const std::vector<Interval> bootstraps = CellBootstrap(config, *cell, skewed_values);
  for (std::size_t k = 0; k < skewed.size(); ++k) {
    cell->Set(*skewed[k]->lower, bootstraps[k].lower);
    cell->Set(*skewed[k]->upper, bootstraps[k].upper);
  }
}

}  // namespace atlas
