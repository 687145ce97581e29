#include "sweep/cell.h"

#include <cmath>
#include <cstdio>

#include "core/indicators.h"
#include "core/integrator.h"
#include "core/invariants.h"
#include "core/milnor.h"
#include "core/staude.h"
#include "sweep/rng.h"

namespace atlas {
namespace {

// Draws that miss the energy surface are repeated; with h > −|μ| (checked
// by the config) the chance of a hit per draw is positive, and 10⁴ misses in
// a row mean the surface is a sliver too thin to sample.
constexpr int kMaxDrawAttempts = 10000;

double Centre(const std::array<double, 2>& range, int n, int k) {
  if (n == 1) return 0.5 * (range[0] + range[1]);
  return range[0] + (range[1] - range[0]) * k / (n - 1);
}

void AppendStatus(std::string* status, const std::string& reason) {
  if (!status->empty()) *status += ';';
  *status += reason;
}

std::string Ratio(int part, int whole) {
  return std::to_string(part) + "/" + std::to_string(whole);
}

}  // namespace

double GridX(const SweepConfig& config, int i) { return Centre(config.x, config.nx, i); }
double GridY(const SweepConfig& config, int j) { return Centre(config.y, config.ny, j); }

Body CellBody(const SweepConfig& config, int panel, int i, int j) {
  Body body;
  body.inertia = config.I1 * Vec3(1.0, GridX(config, i), GridY(config, j));
  body.mu = config.mu[panel];
  return body;
}

std::optional<State> DrawSample(const SweepConfig& config, const Body& body, int i, int j,
                                int sample) {
  SampleStream stream(config.seed, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j),
                      static_cast<std::uint32_t>(sample));
  for (int attempt = 0; attempt < kMaxDrawAttempts; ++attempt) {
    const Vec3 gamma = stream.NextOnSphere();
    const Vec3 direction = stream.NextOnSphere();
    // ½⟨IΩ,Ω⟩ = h + ⟨μ,Γ⟩ on the energy surface H = h.
    const double kinetic = config.energy + body.mu.dot(gamma);
    if (!(kinetic > 0)) continue;
    const double inertia_along = direction.dot(body.inertia.cwiseProduct(direction));
    const double speed = std::sqrt(2.0 * kinetic / inertia_along);
    return MakeState(speed * direction, gamma);
  }
  return std::nullopt;
}

namespace {

IntegratorOptions IntegrationOptions(const SweepConfig& config) {
  IntegratorOptions options;
  options.name = config.integrator;
  options.dt = config.dt;
  options.rtol = config.rtol;
  options.atol = config.atol;
  return options;
}

}  // namespace

IndicatorOptions EnsembleIndicatorOptions(const SweepConfig& config) {
  IndicatorOptions options;
  options.indicators = IndicatorSet::None()
                           .Add(Indicator::kMle)
                           .Add(Indicator::kFli)
                           .Add(Indicator::kMegno)
                           .Add(Indicator::kRqa);
  options.integrator = IntegrationOptions(config);
  options.time = config.time;
  options.renormalization_interval = config.renormalization_interval;
  options.transient = config.transient;
  options.rqa.threshold = RqaOptions::Threshold::kRecurrenceRate;
  options.rqa.recurrence_rate = config.rqa_recurrence_rate;
  options.rqa.theiler_window = config.rqa_theiler;
  options.rqa.sample_interval = config.rqa_sample_interval;
  return options;
}

// The per-thread engines: built once, re-initialised per orbit.
struct CellEvaluator::Engines {
  std::unique_ptr<Integrator> integrator;      // drift-only orbits (indicators off)
  std::unique_ptr<IndicatorEngine> indicators;  // owns its own integrator
};

CellEvaluator::CellEvaluator(const SweepConfig& config)
    : config_(config), engines_(std::make_unique<Engines>()) {
  if (config.indicator_layer) {
    try {
      engines_->indicators = std::make_unique<IndicatorEngine>(EnsembleIndicatorOptions(config));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("indicators: ") + e.what());
    }
  } else {
    std::string error;
    engines_->integrator = MakeIntegrator(IntegrationOptions(config), &error);
    if (!engines_->integrator) throw std::runtime_error("integration: " + error);
  }
}

CellEvaluator::~CellEvaluator() = default;

CellResult CellEvaluator::Evaluate(int panel, int i, int j) {
  const SweepConfig& c = config_;
  const Body body = CellBody(c, panel, i, j);
  CellResult cell;
  cell.panel = panel;
  cell.mu = body.mu;
  cell.i = i;
  cell.j = j;
  cell.x = GridX(c, i);
  cell.y = GridY(c, j);
  std::string status;

  // The analytic layers: exact functions of I and μ.
  cell.physical = IsPhysical(body.inertia);
  cell.regime = std::string(Regime(body));
  if (c.analytic_layer) {
    const MilnorCurvature milnor = ComputeMilnorCurvature(body.inertia);
    cell.ricci = milnor.ricci;
    cell.scalar_curvature = milnor.scalar;
  } else {
    AppendStatus(&status, "analytic:off");
  }

  // The balance layer: every Staude rotation at the ensemble's energy.
  if (c.balance_layer) {
    StaudeOptions options;
    options.num_starts = c.balance_starts;
    options.seed = c.seed;
    const StaudeSearch found = StaudeRotationsAtEnergy(body, c.energy, options);
    cell.n_staude = cell.n_staude_stable = 0;
    for (const StaudeRotation& rotation : found.rotations) {
      if (rotation.equilibrium) continue;
      ++cell.n_staude;
      if (rotation.spectrum.stable) ++cell.n_staude_stable;
    }
    if (!found.consistent) {
      AppendStatus(&status, "balance:unmatched_starts=" + std::to_string(found.multistart_unmatched));
    }
  } else {
    AppendStatus(&status, "balance:off");
  }

  // The ensemble: one pass per orbit gives the indicators, and the observer
  // the energy drift, in the same integration.
  int valid = 0, blown_up = 0, off_surface = 0, chaotic = 0;
  double worst_drift = 0.0, mle = 0.0, megno = 0.0, fli = 0.0, det = 0.0, lam = 0.0;
  const double h = c.energy;
  for (int sample = 0; sample < c.samples; ++sample) {
    const std::optional<State> x0 = DrawSample(c, body, i, j, sample);
    if (!x0) {
      ++off_surface;
      continue;
    }
    double drift = 0.0;
    bool finite = true;
    StepObserver observer = [&](const Orbit& o, double) {
      const double e = Energy(body, o.x.data());
      if (!std::isfinite(e)) finite = false;
      drift = std::fmax(drift, std::fabs(e - h));
    };
    bool orbit_ok = true;
    if (engines_->indicators) {
      const IndicatorReport report = engines_->indicators->Run(body, *x0, &observer);
      orbit_ok = report.ok() && std::isfinite(report.mle) && std::isfinite(report.megno) &&
                 std::isfinite(report.fli);
      if (orbit_ok && finite && drift <= c.blowup_energy_drift) {
        mle += report.mle;
        megno += report.megno;
        fli += report.fli;
        det += report.rqa.det;
        lam += report.rqa.lam;
        if (report.mle > c.chaos_threshold) ++chaotic;
      }
    } else {
      Orbit orbit(*x0);
      engines_->integrator->Reset();
      engines_->integrator->Advance(body, orbit, c.time, &observer);
      orbit_ok = orbit.x.allFinite();
    }
    if (!orbit_ok || !finite || !(drift <= c.blowup_energy_drift)) {
      ++blown_up;
      continue;
    }
    ++valid;
    worst_drift = std::fmax(worst_drift, drift);
  }
  if (valid > 0) {
    cell.energy_drift_max = worst_drift;
    if (engines_->indicators) {
      cell.mle_mean = mle / valid;
      cell.megno_mean = megno / valid;
      cell.fli_mean = fli / valid;
      cell.rqa_det = det / valid;
      cell.rqa_lam = lam / valid;
      cell.chaotic_fraction = static_cast<double>(chaotic) / valid;
    }
  }
  if (!c.indicator_layer) AppendStatus(&status, "indicators:off");
  if (blown_up > 0) AppendStatus(&status, "blowup:" + Ratio(blown_up, c.samples));
  if (off_surface > 0) AppendStatus(&status, "off_surface:" + Ratio(off_surface, c.samples));
  cell.status = status.empty() ? "ok" : status;
  return cell;
}

std::string CsvHeader() {
  return "panel,mu_1,mu_2,mu_3,i,j,x,y,physical,regime,ricci_1,ricci_2,ricci_3,scalar_curvature,"
         "n_staude,n_staude_stable,mle_mean,chaotic_fraction,megno_mean,fli_mean,rqa_det,rqa_lam,"
         "energy_drift_max,status";
}

std::string FormatCsvRow(const CellResult& cell) {
  std::string row;
  auto number = [&row](double value) {
    char text[40];
    std::snprintf(text, sizeof text, "%.17g,", value);
    row += text;
  };
  auto integer = [&row](long long value) { row += std::to_string(value) + ","; };
  auto count = [&row](int value) { row += value < 0 ? std::string("nan,") : std::to_string(value) + ","; };
  integer(cell.panel);
  number(cell.mu[0]);
  number(cell.mu[1]);
  number(cell.mu[2]);
  integer(cell.i);
  integer(cell.j);
  number(cell.x);
  number(cell.y);
  integer(cell.physical ? 1 : 0);
  row += cell.regime + ",";
  number(cell.ricci[0]);
  number(cell.ricci[1]);
  number(cell.ricci[2]);
  number(cell.scalar_curvature);
  count(cell.n_staude);
  count(cell.n_staude_stable);
  number(cell.mle_mean);
  number(cell.chaotic_fraction);
  number(cell.megno_mean);
  number(cell.fli_mean);
  number(cell.rqa_det);
  number(cell.rqa_lam);
  number(cell.energy_drift_max);
  row += cell.status;
  return row;
}

std::string LayerState(const SweepConfig& config, const std::string& layer) {
  if (layer == "analytic") return config.analytic_layer ? "on" : "off";
  if (layer == "balance") return config.balance_layer ? "on" : "off";
  if (layer == "indicators") return config.indicator_layer ? "on" : "off";
  return "unknown";
}

}  // namespace atlas
