#include "sweep/cell.h"

#include <cmath>
#include <cstdio>

#include "core/integrator.h"
#include "core/invariants.h"
#include "core/milnor.h"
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

// The per-thread engines: built once, re-initialised per orbit.
struct CellEvaluator::Engines {
  std::unique_ptr<Integrator> integrator;
};

CellEvaluator::CellEvaluator(const SweepConfig& config)
    : config_(config), engines_(std::make_unique<Engines>()) {
  IntegratorOptions options;
  options.name = config.integrator;
  options.dt = config.dt;
  options.rtol = config.rtol;
  options.atol = config.atol;
  std::string error;
  engines_->integrator = MakeIntegrator(options, &error);
  if (!engines_->integrator) throw std::runtime_error("integration: " + error);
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

  // The balance layer.
  AppendStatus(&status, c.balance_layer ? "balance:not_built" : "balance:off");

  // The ensemble. Until the indicator engine is built, each orbit is
  // integrated for its energy drift alone.
  int valid = 0, blown_up = 0, off_surface = 0;
  double worst_drift = 0.0;
  for (int sample = 0; sample < c.samples; ++sample) {
    const std::optional<State> x0 = DrawSample(c, body, i, j, sample);
    if (!x0) {
      ++off_surface;
      continue;
    }
    Orbit orbit(*x0);
    engines_->integrator->Reset();
    double drift = 0.0;
    bool finite = true;
    const double h = c.energy;
    StepObserver observer = [&](const Orbit& o, double) {
      const double e = Energy(body, o.x.data());
      if (!std::isfinite(e)) finite = false;
      drift = std::fmax(drift, std::fabs(e - h));
    };
    engines_->integrator->Advance(body, orbit, c.time, &observer);
    if (!finite || !orbit.x.allFinite() || !(drift <= c.blowup_energy_drift)) {
      ++blown_up;
      continue;
    }
    ++valid;
    worst_drift = std::fmax(worst_drift, drift);
  }
  if (valid > 0) cell.energy_drift_max = worst_drift;
  if (c.indicator_layer) AppendStatus(&status, "indicators:not_built");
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
  if (layer == "balance") return config.balance_layer ? "not built" : "off";
  if (layer == "indicators") return config.indicator_layer ? "not built" : "off";
  return "unknown";
}

}  // namespace atlas
