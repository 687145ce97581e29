#include "core/indicators.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <span>
#include <sstream>
#include <stdexcept>

#include "core/lane_math.h"

namespace atlas {
namespace {

// Row i is Indicator i: IndicatorSet and IndicatorName index the table.
constexpr bool RowsInOrder() {
  for (int i = 0; i < kIndicatorCount; ++i) {
    if (static_cast<int>(kIndicatorTable[i].id) != i) return false;
  }
  return true;
}
static_assert(RowsInOrder());

// Samples at 0, Δs, 2Δs, … ≤ T; beyond the cap, Δs widens so that n = cap.
struct SampleGrid {
  long count;
  double interval;
};

SampleGrid SampleGridFor(double time, const RqaOptions& rqa) {
  // Compared as a double: T/Δs can exceed the range of long (Δs = 1e-300),
  // and converting such a value is undefined.
  const double count = std::floor(time / rqa.sample_interval + 1e-9) + 1;
  if (count <= rqa.max_samples) return {static_cast<long>(count), rqa.sample_interval};
  return {rqa.max_samples, time / (rqa.max_samples - 1)};
}

std::string Trim(std::string_view text) {
  const auto begin = text.find_first_not_of(" \t");
  if (begin == std::string_view::npos) return "";
  const auto end = text.find_last_not_of(" \t");
  return std::string(text.substr(begin, end - begin + 1));
}

}  // namespace

namespace internal {

std::string NonFiniteMessage(double t, bool with_tangents) {
  std::ostringstream message;
  message << "non-finite state or tangent at t = " << t
          << (with_tangents ? " (blown up, or τ too long for the growth)" : " (blown up)");
  return message.str();
}

}  // namespace internal

std::string_view IndicatorName(Indicator indicator) {
  return kIndicatorTable[static_cast<int>(indicator)].name;
}

bool ParseIndicatorList(std::string_view list, IndicatorSet* set, std::string* error) {
  IndicatorSet parsed = IndicatorSet::None();
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = list.find(',', begin);
    const std::string name =
        Trim(list.substr(begin, comma == std::string_view::npos ? comma : comma - begin));
    bool known = false;
    if (name == "all") {
      parsed = IndicatorSet::All();
      known = true;
    } else if (name == "spectrum") {
      parsed.Add(Indicator::kSpectrum);
      known = true;
    }
    for (const IndicatorInfo& row : kIndicatorTable) {
      if (name == row.name) {
        parsed.Add(row.id);
        known = true;
      }
    }
    if (!known) {
      if (error != nullptr) {
        std::string names;
        for (const IndicatorInfo& row : kIndicatorTable) names += std::string(row.name) + ", ";
        *error = (name.empty() ? std::string("empty indicator name")
                               : "unknown indicator '" + name + "'") +
                 " in '" + std::string(list) + "' (expected a comma-separated list of " + names +
                 "all)";
      }
      return false;
    }
    if (comma == std::string_view::npos) break;
    begin = comma + 1;
  }
  *set = parsed;
  return true;
}

std::string IndicatorListString(const IndicatorSet& set) {
  std::string out;
  for (const IndicatorInfo& row : kIndicatorTable) {
    if (!set.Has(row.id)) continue;
    if (!out.empty()) out += ',';
    out += row.name;
  }
  return out;
}

bool IndicatorOptions::IsValid(std::string* error) const {
  std::ostringstream message;
  std::string inner;
  if (!integrator.IsValid(&inner)) {
    message << "integrator: " << inner;
  } else if (!(std::isfinite(time) && time > 0)) {
    message << "indicators: time = " << time << " must be finite and > 0";
  } else if (!(std::isfinite(renormalization_interval) && renormalization_interval > 0)) {
    message << "indicators: renormalization_interval = " << renormalization_interval
            << " must be finite and > 0";
  } else if (!(std::isfinite(transient) && transient >= 0 && transient < time)) {
    message << "indicators: transient = " << transient << " must lie in [0, time = " << time << ")";
  } else if (!rqa.IsValid(&inner)) {  // Δs shapes the schedule even without RQA
    message << inner;
  } else if (indicators.Has(Indicator::kGali) && !gali.IsValid(&inner)) {
    message << inner;
  } else if (indicators.Has(Indicator::kRqa) &&
             SampleGridFor(time, rqa).count <= rqa.theiler_window) {
    message << "rqa: " << SampleGridFor(time, rqa).count << " samples (time / sample_interval + 1)"
            << " leave no pair outside the Theiler window " << rqa.theiler_window;
  } else {
    return true;
  }
  if (error != nullptr) *error = message.str();
  return false;
}

IndicatorSeries IndicatorReport::Series() const {
  IndicatorSeries s;
  // The Lyapunov and GALI samples share their times (the same renormalisations).
  const std::size_t n = std::max(history.size(), gali.history.size());
  auto column = [&](bool computed, auto value) {
    std::vector<double> out(n, kNaN);
    if (computed) {
      for (std::size_t k = 0; k < n; ++k) out[k] = value(k);
    }
    return out;
  };
  const bool lyapunov = history.size() == n && n > 0;
  s.t = column(true, [&](std::size_t k) { return lyapunov ? history[k].t : gali.history[k].t; });
  s.mle = column(lyapunov && computed.Has(Indicator::kMle),
                 [&](std::size_t k) { return history[k].mle; });
  s.fli = column(lyapunov && computed.Has(Indicator::kFli),
                 [&](std::size_t k) { return history[k].fli; });
  s.megno = column(lyapunov && computed.Has(Indicator::kMegno),
                   [&](std::size_t k) { return history[k].mean_megno; });
  s.megno_y = column(lyapunov && computed.Has(Indicator::kMegno),
                     [&](std::size_t k) { return history[k].megno; });
  s.gali = column(gali.history.size() == n && computed.Has(Indicator::kGali),
                  [&](std::size_t k) { return gali.history[k].gali; });
  return s;
}

IndicatorEngine::Schedule IndicatorEngine::FixedScheduleOf() const {
  // One step h = T/N throughout (N = ⌈T/dt⌉); the events fall on whole
  // steps and are the same whatever is selected, so is the orbit.
  const FixedSchedule fixed = FixedSchedule::Over(options_.time, options_.integrator.dt);
  Schedule s;
  EventGrid& g = s.grid;
  g.steps = fixed.steps;
  s.h = fixed.h;
  g.renormalize_every = internal::StepsPerEvent(options_.renormalization_interval, s.h);
  g.transient_step = internal::TransientEndStep(options_.transient, s.h);
  g.sample_every = internal::StepsPerEvent(options_.rqa.sample_interval, s.h);
  if (g.steps / g.sample_every + 1 > options_.rqa.max_samples) {
    g.sample_every = (g.steps + options_.rqa.max_samples - 2) / (options_.rqa.max_samples - 1);
  }
  s.sample_count = g.steps / g.sample_every + 1;
  s.sample_interval = static_cast<double>(g.sample_every) * s.h;
  return s;
}

namespace internal {

// What the observers of one run share.
struct RunContext {
  const IndicatorOptions& options;
  const Body& body;
  Orbit& orbit;
  long sample_count;       // RQA samples the grid holds (at 0, Δs, …)
  double sample_interval;  // their Δs
  RqaAnalyzer& rqa;
  Eigen::Matrix<double, kStateDimension, Eigen::Dynamic>& samples;
};

// One indicator's lifecycle along a run: Start at t = 0 on its own tangent
// columns, Step after every accepted step (if it watches them), Event at
// every event of the grid (core/event_driver.h), Finish into the report.
// Each observer owns its columns and its state, so none changes another's
// bits.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // Whether the options select it, and the tangent columns it then needs.
  virtual bool Selected(const IndicatorOptions& options) const = 0;
  virtual int Tangents(const IndicatorOptions&) const { return 0; }
  virtual bool WatchesSteps(const IndicatorOptions&) const { return false; }
  virtual void Start(RunContext& run, int first_column) = 0;
  virtual void Step(const RunContext&, const Orbit&, double) {}
  virtual void Event(RunContext&, const GridEvent&) {}
  // At the end (report->time); a failed run leaves the report as it is,
  // except what an observer reports whatever happened (the energy drift).
  virtual void Finish(RunContext& run, IndicatorReport* report) = 0;
};

}  // namespace internal

namespace {

using internal::RunContext;

bool AnyLyapunov(const IndicatorSet& want) {
  return want.Has(Indicator::kSpectrum) || want.Has(Indicator::kMle) || want.Has(Indicator::kFli) ||
         want.Has(Indicator::kMegno);
}

// MLE, the spectrum, FLI and MEGNO (rows kMle … kMegno): the spectrum needs
// the whole frame; MLE, FLI and MEGNO share its column 0.
class LyapunovObserver final : public internal::RunObserver {
 public:
  bool Selected(const IndicatorOptions& o) const override { return AnyLyapunov(o.indicators); }
  int Tangents(const IndicatorOptions& o) const override {
    return o.indicators.Has(Indicator::kSpectrum) ? kStateDimension : 1;
  }
  // FLI and MEGNO need every step; the exponents only the renormalisations.
  bool WatchesSteps(const IndicatorOptions& o) const override {
    return o.indicators.Has(Indicator::kFli) || o.indicators.Has(Indicator::kMegno);
  }
  void Start(RunContext& run, int first_column) override {
    first_ = first_column;
    vectors_ = Tangents(run.options);
    LyapunovOptions options;
    options.num_exponents = vectors_;
    options.renormalization_interval = run.options.renormalization_interval;
    options.transient = run.options.transient;
    options.record_history = run.options.record_history;
    accumulator_.Start(options, Columns(run.orbit), 0.0);
    accumulator_.SetStartRate(
        TangentLogRate(run.body, run.orbit.x.data(), run.orbit.tangents.col(first_).data()));
  }
  void Step(const RunContext& run, const Orbit& o, double h) override {
    accumulator_.ObserveStep(o.t, h, o.tangents.middleCols(first_, vectors_),
                             TangentLogRate(run.body, o.x.data(), o.tangents.col(first_).data()));
  }
  void Event(RunContext& run, const GridEvent& e) override {
    if (e.renormalize) accumulator_.Renormalize(e.t, Columns(run.orbit));
  }
  void Finish(RunContext& run, IndicatorReport* report) override;

 private:
  Eigen::Ref<Eigen::MatrixXd> Columns(Orbit& orbit) {
    return orbit.tangents.middleCols(first_, vectors_);
  }

  LyapunovAccumulator accumulator_;
  int first_ = 0, vectors_ = 0;
};

void LyapunovObserver::Finish(RunContext& run, IndicatorReport* report) {
  if (!report->ok()) return;
  const IndicatorSet want = run.options.indicators;
  const LyapunovResult r = accumulator_.Finish(report->time, Columns(run.orbit));
  if (want.Has(Indicator::kMle)) report->mle = r.mle;
  if (want.Has(Indicator::kSpectrum)) {
    std::copy(r.exponents.begin(), r.exponents.end(), report->lyapunov_spectrum.begin());
    // Descending: at finite T the QR's columns need not come out in order
    // (the four near-zero exponents least of all).
    auto& spectrum = report->lyapunov_spectrum;
    if (std::all_of(spectrum.begin(), spectrum.end(), [](double l) { return std::isfinite(l); })) {
      std::sort(spectrum.begin(), spectrum.end(), std::greater<double>());
    }
  }
  if (want.Has(Indicator::kFli)) report->fli = r.fli;
  if (want.Has(Indicator::kMegno)) {
    report->megno = r.megno;
    report->megno_y = r.megno_y;
  }
  report->history = r.history;
}

// GALI_k on k vectors of its own: the tangent map acts on each column alone,
// so they change nothing of the others.
class GaliObserver final : public internal::RunObserver {
 public:
  bool Selected(const IndicatorOptions& o) const override {
    return o.indicators.Has(Indicator::kGali);
  }
  int Tangents(const IndicatorOptions& o) const override { return o.gali.k; }
  void Start(RunContext& run, int first_column) override {
    first_ = first_column;
    GaliOptions options = run.options.gali;
    options.record_history = run.options.record_history;
    accumulator_.Start(options, run.body, run.orbit.x, Columns(run), 0.0);
  }
  void Event(RunContext& run, const GridEvent& e) override {
    if (e.renormalize) accumulator_.Renormalize(e.t, Columns(run));
  }
  void Finish(RunContext& run, IndicatorReport* report) override {
    if (report->ok()) report->gali = accumulator_.Finish(report->time, Columns(run));
  }

 private:
  Eigen::Ref<Eigen::MatrixXd> Columns(RunContext& run) {
    return run.orbit.tangents.middleCols(first_, run.options.gali.k);
  }

  GaliAccumulator accumulator_;
  int first_ = 0;
};

// RQA's samples of (Ω, Γ) at 0, Δs, …, and their analysis at the end.
class SampleObserver final : public internal::RunObserver {
 public:
  bool Selected(const IndicatorOptions& o) const override {
    return o.indicators.Has(Indicator::kRqa);
  }
  void Start(RunContext& run, int) override {
    run.samples.resize(kStateDimension, run.sample_count);
    taken_ = 0;
    Take(run);
  }
  void Event(RunContext& run, const GridEvent& e) override {
    if (e.sample) Take(run);
  }
  void Finish(RunContext& run, IndicatorReport* report) override;

 private:
  void Take(RunContext& run) { run.samples.col(taken_++) = run.orbit.x; }

  long taken_ = 0;
};

void SampleObserver::Finish(RunContext& run, IndicatorReport* report) {
  // Only when nothing failed before: a blown-up orbit has few samples too,
  // and its own failure is the one worth reporting.
  if (!report->ok()) return;
  if (taken_ <= run.options.rqa.theiler_window) {
    report->failure =
        "rqa: " + std::to_string(taken_) + " samples leave no pair outside the Theiler window";
    return;
  }
  report->rqa = run.rqa.Analyze(run.samples.leftCols(taken_), run.options.rqa);
  report->rqa_sample_interval = run.sample_interval;
}

// The part of δ across the flow f(x): δ − (⟨δ, f⟩/⟨f, f⟩) f (δ itself at
// an equilibrium, f = 0).
Eigen::Matrix<double, 6, 1> AcrossFlow(const Body& body, const State& x,
                                       const Eigen::Matrix<double, 6, 1>& delta) {
  Eigen::Matrix<double, 6, 1> f;
  EulerPoissonRhs(body, x.data(), f.data());
  const double ff = f.squaredNorm();
  if (!(ff > 0)) return delta;
  return delta - (delta.dot(f) / ff) * f;
}

// OFLI (Fouchard, Lega, Froeschlé & Froeschlé 2002, Celest. Mech. Dyn.
// Astron. 83, 205): sup over the steps of ln |δ⊥|, δ⊥ the part of a tangent
// vector across the flow, on a vector of its own. It starts as the unit
// vector across the flow nearest a coordinate axis: e_k, k the component of
// least |f_k(x0)|, less its part along f, normalised; so OFLI(0) = 0.
// Renormalised at the events like the others, its growth carried along.
class OfliObserver final : public internal::RunObserver {
 public:
  bool Selected(const IndicatorOptions& o) const override {
    return o.indicators.Has(Indicator::kOfli);
  }
  int Tangents(const IndicatorOptions&) const override { return 1; }
  bool WatchesSteps(const IndicatorOptions&) const override { return true; }
  void Start(RunContext& run, int first_column) override {
    column_ = first_column;
    log_growth_ = 0.0;
    ofli_ = 0.0;
    Eigen::Matrix<double, 6, 1> f;
    EulerPoissonRhs(run.body, run.orbit.x.data(), f.data());
    Eigen::Index k = 0;
    f.cwiseAbs().minCoeff(&k);
    run.orbit.tangents.col(column_) =
        AcrossFlow(run.body, run.orbit.x, Eigen::Matrix<double, 6, 1>::Unit(k)).normalized();
  }
  void Step(const RunContext& run, const Orbit& o, double) override {
    const double across = AcrossFlow(run.body, o.x, o.tangents.col(column_)).norm();
    ofli_ = std::max(ofli_, log_growth_ + lanes::Log(across));
  }
  void Event(RunContext& run, const GridEvent& e) override {
    if (!e.renormalize) return;
    auto delta = run.orbit.tangents.col(column_);
    const double norm = delta.norm();
    delta /= norm;
    log_growth_ += lanes::Log(norm);
  }
  void Finish(RunContext&, IndicatorReport* report) override {
    if (report->ok()) report->ofli = ofli_;
  }

 private:
  int column_ = 0;
  double log_growth_ = 0.0;  // Σ ln |δ| at the renormalisations so far
  double ofli_ = 0.0;
};

// max over the steps of |H(x_n) − H(x_0)| (IndicatorOptions::energy_drift).
class EnergyObserver final : public internal::RunObserver {
 public:
  bool Selected(const IndicatorOptions& o) const override { return o.energy_drift; }
  bool WatchesSteps(const IndicatorOptions&) const override { return true; }
  void Start(RunContext& run, int) override {
    energy0_ = Energy(run.body, run.orbit.x.data());
    drift_ = 0.0;
    finite_ = true;
  }
  void Step(const RunContext& run, const Orbit& o, double) override {
    const double e = Energy(run.body, o.x.data());
    if (!std::isfinite(e)) finite_ = false;
    drift_ = std::fmax(drift_, std::fabs(e - energy0_));
  }
  void Finish(RunContext&, IndicatorReport* report) override {
    report->energy_drift = drift_;
    report->energy_finite = finite_;
  }

 private:
  double energy0_ = 0, drift_ = 0;
  bool finite_ = true;
};

}  // namespace

namespace internal {

// The engine's observers, in the order of Finish: the energy drift whatever
// happened, the samples' check before any indicator is reported; tangent
// columns are handed out in this order too.
struct RunObservers {
  EnergyObserver energy;
  SampleObserver samples;
  LyapunovObserver lyapunov;
  GaliObserver gali;
  OfliObserver ofli;

  static constexpr std::size_t kCount = 5;
  std::array<RunObserver*, kCount> All() { return {&energy, &samples, &lyapunov, &gali, &ofli}; }
};

}  // namespace internal

IndicatorEngine::IndicatorEngine(const IndicatorOptions& options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument(error);
  integrator_ = MakeIntegrator(options_.integrator, &error);
  if (!integrator_) throw std::invalid_argument("integrator: " + error);
  const IntegratorInfo* info = FindIntegrator(options_.integrator.name);
  fixed_step_ = !info->adaptive;
  batch_plan_ = info->batch_plan;
  observers_ = std::make_unique<internal::RunObservers>();
}

IndicatorEngine::~IndicatorEngine() = default;
IndicatorEngine::IndicatorEngine(IndicatorEngine&&) noexcept = default;
IndicatorEngine& IndicatorEngine::operator=(IndicatorEngine&&) noexcept = default;

namespace {

// One orbit on the engine's integrator, as a lane of the event driver
// (core/event_driver.h): it advances between events and hands each event to
// the selected observers.
class ScalarLane {
 public:
  ScalarLane(Integrator& integrator, RunContext& run, std::span<internal::RunObserver*> active,
             const StepObserver* per_step, bool with_tangents, IndicatorReport* report)
      : integrator_(integrator),
        run_(run),
        active_(active),
        per_step_(per_step),
        with_tangents_(with_tangents),
        report_(report) {}

  // next − n whole steps: Advance divides the span into ⌈span/dt⌉ = next − n
  // steps, since h ≤ dt and h > dt (1 − 1/N). The batch lanes
  // (core/orbit_lanes.h) repeat exactly this, rounding included.
  void Advance(long n, long next) {
    integrator_.Advance(run_.body, run_.orbit,
                        static_cast<double>(next) * h_ - static_cast<double>(n) * h_, per_step_);
  }
  void AdvanceTo(double t, double next) {
    integrator_.Advance(run_.body, run_.orbit, next - t, per_step_);
  }
  bool Event(const GridEvent& e) {
    event_time_ = run_.orbit.t = e.t;
    if (!run_.orbit.x.allFinite() || !run_.orbit.tangents.allFinite()) {
      report_->failure = internal::NonFiniteMessage(e.t, with_tangents_);
      return false;
    }
    for (internal::RunObserver* o : active_) o->Event(run_, e);
    return true;
  }

  double h_ = 0;           // the fixed grid's step
  double event_time_ = 0;  // the last event reached

 private:
  Integrator& integrator_;
  RunContext& run_;
  std::span<internal::RunObserver*> active_;
  const StepObserver* per_step_;
  bool with_tangents_;
  IndicatorReport* report_;
};

}  // namespace

IndicatorReport IndicatorEngine::Run(const Body& body, const State& x0,
                                     const StepObserver* observer) {
  std::array<internal::RunObserver*, internal::RunObservers::kCount> active{}, stepping{};
  std::size_t num_active = 0, num_stepping = 0;
  int columns = 0;
  for (internal::RunObserver* o : observers_->All()) {
    if (!o->Selected(options_)) continue;
    active[num_active++] = o;
    if (o->WatchesSteps(options_)) stepping[num_stepping++] = o;
    columns += o->Tangents(options_);
  }
  const Schedule fixed = fixed_step_ ? FixedScheduleOf() : Schedule{};
  const SampleGrid grid = fixed_step_ ? SampleGrid{fixed.sample_count, fixed.sample_interval}
                                      : SampleGridFor(options_.time, options_.rqa);
  integrator_->Reset();
  Orbit orbit(x0, columns);
  RunContext run{options_, body, orbit, grid.count, grid.interval, rqa_, samples_};
  int first = 0;
  for (std::size_t k = 0; k < num_active; ++k) {
    active[k]->Start(run, first);
    first += active[k]->Tangents(options_);
  }
  const StepObserver inner = [&](const Orbit& o, double h) {
    for (std::size_t k = 0; k < num_stepping; ++k) stepping[k]->Step(run, o, h);
    if (observer != nullptr) (*observer)(o, h);
  };
  IndicatorReport report;
  ScalarLane lane(*integrator_, run, std::span(active.data(), num_active),
                  num_stepping > 0 || observer != nullptr ? &inner : nullptr,
                  AnyLyapunov(options_.indicators), &report);
  try {
    if (fixed_step_) {
      lane.h_ = fixed.h;
      DriveFixed(fixed.grid, fixed.h, lane);
    } else {
      DriveAdaptive({options_.time, options_.renormalization_interval, options_.transient,
                     grid.count, grid.interval},
                    lane);
    }
  } catch (const std::runtime_error& e) {
    report.failure = e.what();
  }
  // A fixed-step run ends where its orbit is; an adaptive one at its last event.
  report.time = fixed_step_ ? orbit.t : lane.event_time_;
  report.final_state = orbit.x;
  for (std::size_t k = 0; k < num_active; ++k) active[k]->Finish(run, &report);
  if (report.ok()) report.computed = options_.indicators;
  return report;
}

}  // namespace atlas
