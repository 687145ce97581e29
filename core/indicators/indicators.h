// The indicator engine: one pass along one trajectory of the Euler–Poisson
// flow computes the chaos indicators (docs/output-columns.md) — the maximal Lyapunov
// exponent, the spectrum of 6 exponents, FLI, MEGNO (core/lyapunov.h, from
// the integrator's exact tangent map), GALI_k (core/gali.h, opt-in) and RQA
// on the sampled states (Ω, Γ) (core/rqa.h) — and only those that were asked
// for: the spectrum costs six tangent vectors, MLE/FLI/MEGNO share one,
// GALI_k adds k of its own, RQA none.
//
// An engine owns its integrator and all buffers; a sweep builds one per
// thread and calls Run for every orbit (Run re-initialises everything, and
// the result depends only on the options, the body and x0).
//
//   atlas::IndicatorOptions options;                 // all indicators, T = 200
//   std::string error;
//   atlas::ParseIndicatorList("mle,megno", &options.indicators, &error);
//   atlas::IndicatorEngine engine(options);          // throws if not IsValid
//   atlas::IndicatorReport r = engine.Run(body, x0);
//   if (r.ok()) std::printf("MLE %.4f  MEGNO %.3f\n", r.mle, r.megno);
//
// The schedule of one run. A fixed-step method takes N = ⌈T/dt⌉ equal steps
// h = T/N, and the events — a renormalisation every round(τ/h) steps, the
// end of the transient, an RQA sample every round(Δs/h) steps — fall on whole
// steps: the orbit, and so every indicator, is bitwise the same whichever
// others are selected. An adaptive method advances from event to event
// (multiples of τ and Δs, the transient, T) and lands on each; its error
// control also sees the tangents, so its steps depend on the selection.
#ifndef ATLAS_CORE_INDICATORS_H_
#define ATLAS_CORE_INDICATORS_H_

#include <array>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/batch.h"
#include "core/event_driver.h"
#include "core/gali.h"
#include "core/integrator.h"
#include "core/lyapunov.h"
#include "core/model.h"
#include "core/rqa.h"

namespace atlas {
namespace internal {
struct RunObservers;
}  // namespace internal

// The indicators, in the order of their registry rows (kIndicatorTable).
enum class Indicator : int { kMle, kSpectrum, kFli, kMegno, kRqa, kGali, kOfli };
inline constexpr int kIndicatorCount = 7;

// One indicator's registry row: all that the engine, the command line and
// `atlas orbit --json` need to know of it. The engine's observer of each
// (core/indicators/indicators.cc) is bound to its row there.
struct IndicatorInfo {
  Indicator id;
  std::string_view name;  // in --indicators and `atlas orbit --json`'s "indicators"
  bool in_all;            // part of "all" (and of the default set)
  // Tangent vectors it needs: 0 none, −1 GaliOptions::k of its own; MLE,
  // FLI and MEGNO share the one vector of Benettin's column 0, which the
  // spectrum's 6 include.
  int tangents;
  bool batched;                  // the batch lanes (core/orbit_lanes.h) compute it too
  std::string_view config_keys;  // the IndicatorOptions fields it reads
  std::string_view columns;      // its keys in `atlas orbit --json`
};

inline constexpr std::array<IndicatorInfo, kIndicatorCount> kIndicatorTable = {{
    {Indicator::kMle, "mle", true, 1, true, "renormalization_interval, transient", "mle"},
    // Not batched: its QR renormalises column 0 too, so MLE, FLI and MEGNO
    // would have to leave the lanes' own column-0 arithmetic for it.
    {Indicator::kSpectrum, "lyapunov_spectrum", true, 6, false,
     "renormalization_interval, transient", "lyapunov_spectrum"},
    {Indicator::kFli, "fli", true, 1, true, "renormalization_interval", "fli"},
    {Indicator::kMegno, "megno", true, 1, true, "renormalization_interval", "megno, megno_y"},
    {Indicator::kRqa, "rqa", true, 0, true, "rqa", "rqa"},
    // Not in All(): it costs k more tangent vectors.
    {Indicator::kGali, "gali", false, -1, true, "gali", "gali"},
    // Not in All(): opt-in, a vector of its own.
    {Indicator::kOfli, "ofli", false, 1, false, "renormalization_interval", "ofli"},
}};

// A set of indicators; the names are those of `atlas orbit --json`.
class IndicatorSet {
 public:
  constexpr IndicatorSet() : on_(AllOn()) {}  // All()
  // The rows in "all": for `atlas orbit --json`'s contract MLE, spectrum, FLI, MEGNO, RQA.
  static constexpr IndicatorSet All() { return IndicatorSet(AllOn()); }
  static constexpr IndicatorSet None() { return IndicatorSet(Flags{}); }

  constexpr bool Has(Indicator i) const { return on_[static_cast<int>(i)]; }
  constexpr IndicatorSet& Add(Indicator i) {
    on_[static_cast<int>(i)] = true;
    return *this;
  }
  constexpr bool empty() const { return on_ == Flags{}; }
  // True if any indicator needs tangent vectors (its row's `tangents`).
  constexpr bool NeedsTangents() const {
    for (const IndicatorInfo& row : kIndicatorTable) {
      if (Has(row.id) && row.tangents != 0) return true;
    }
    return false;
  }
  constexpr bool operator==(const IndicatorSet&) const = default;

 private:
  using Flags = std::array<bool, kIndicatorCount>;
  static constexpr Flags AllOn() {
    Flags on{};
    for (const IndicatorInfo& row : kIndicatorTable) on[static_cast<int>(row.id)] = row.in_all;
    return on;
  }
  constexpr explicit IndicatorSet(Flags on) : on_(on) {}
  Flags on_;
};

// "mle", "lyapunov_spectrum" (or "spectrum"), "fli", "megno", "rqa", "gali",
// "ofli"; "all" is All() (add ",gali" or ",ofli" for those as well).
std::string_view IndicatorName(Indicator indicator);

// A comma-separated list of the names above, e.g. "mle,rqa". False, with a
// one-line reason, for an unknown or empty name.
bool ParseIndicatorList(std::string_view list, IndicatorSet* set, std::string* error);

// The canonical list of a set, e.g. "mle,fli" (empty set: "").
std::string IndicatorListString(const IndicatorSet& set);

struct IndicatorOptions {
  IndicatorSet indicators = IndicatorSet::All();
  IntegratorOptions integrator;           // the method and its steps
  double time = 200.0;                    // T, time units
  double renormalization_interval = 1.0;  // τ of Benettin and of the QR, time units
  double transient = 0.0;                 // time before the exponents accumulate (MLE, spectrum)
  bool record_history = false;            // Lyapunov and GALI samples at every renormalisation
  RqaOptions rqa;                         // threshold, window, Δs, cap on samples
  GaliOptions gali;                       // k and the alignment threshold (record_history above)
  // Also track the integration's energy error max over the steps of
  // |H(x_n) − H(x_0)| (IndicatorReport::energy_drift), in the same pass.
  bool energy_drift = false;

  bool IsValid(std::string* error) const;
};

inline constexpr int kStateDimension = 6;

// The convergence of the indicators along one orbit: their values at every
// renormalisation t_k = kτ < T and at T, each the value a run ending at t_k
// would report (the last entry is the report's own, bit for bit). Columns of
// indicators not computed are NaN; the MLE is NaN within the transient.
// Recorded when IndicatorOptions::record_history is set (empty otherwise).
struct IndicatorSeries {
  std::vector<double> t;
  std::vector<double> mle;      // Benettin's running estimate
  std::vector<double> fli;      // sup ln |δ| so far
  std::vector<double> megno;    // ⟨Y⟩(t), the time-averaged MEGNO
  std::vector<double> megno_y;  // Y(t)
  std::vector<double> gali;     // GALI_k(t)

  std::size_t size() const { return t.size(); }
};

struct IndicatorReport {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  IndicatorSet computed = IndicatorSet::None();
  double mle = kNaN;
  // Sorted descending. It tends to (λ, 0, 0, 0, 0, −λ) as T → ∞: on each
  // symplectic leaf (the Casimirs |Γ|², ⟨IΩ, Γ⟩ fixed, 4 dimensions) the
  // exponents come in pairs ±, the flow and the energy give a pair of
  // zeros, and the two directions across the leaves give two more. mle
  // above is Benettin's column-0 growth, one of these six (the first once
  // the spectrum has converged).
  std::array<double, kStateDimension> lyapunov_spectrum = {kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
  double fli = kNaN;
  double ofli = kNaN;     // OFLI, sup ln |δ⊥| over the steps
  double megno = kNaN;    // ⟨Y⟩(T), the time-averaged MEGNO
  double megno_y = kNaN;  // Y(T)
  RqaResult rqa;
  double rqa_sample_interval = 0.0;  // the Δs used: rounded to whole steps, wider if capped
  GaliResult gali;                   // k = 0 unless computed
  std::vector<LyapunovSample> history;

  double energy_drift = kNaN;  // max |H(x_n) − H(x_0)| over the steps, if asked
  bool energy_finite = true;   // false if H(x_n) was ever non-finite

  double time = 0.0;  // how far the orbit was integrated
  State final_state = State::Zero();
  std::string failure;  // empty, or why the orbit stopped (blow-up, non-finite state)

  bool ok() const { return failure.empty(); }
  // The history as columns (IndicatorSeries above).
  IndicatorSeries Series() const;
};

class IndicatorEngine {
 public:
  // Throws std::invalid_argument with the one-line reason of IsValid.
  explicit IndicatorEngine(const IndicatorOptions& options);
  ~IndicatorEngine();
  IndicatorEngine(IndicatorEngine&&) noexcept;
  IndicatorEngine& operator=(IndicatorEngine&&) noexcept;

  // One orbit from x0 = (Ω, Γ) over [0, T]. The optional observer sees every
  // accepted step, e.g. to monitor invariants in the same pass. Failures of
  // the orbit are reported in `failure`, not thrown.
  IndicatorReport Run(const Body& body, const State& x0, const StepObserver* observer = nullptr);

  // Several orbits of one body: one report per x0, each bitwise the report
  // of Run(body, x0). With a splitting integrator, no history and only
  // indicators whose row is `batched` (Batchable), the orbits run in SIMD
  // lockstep on the batched kernel (core/batch.h) at the options' level;
  // otherwise, or with batching off, one by one.
  std::vector<IndicatorReport> RunBatch(const Body& body, std::span<const State> x0s,
                                        const BatchOptions& batch = {});
  bool Batchable() const;

  const IndicatorOptions& options() const { return options_; }

 private:
  // The fixed-step schedule of a run and its events, in whole steps.
  struct Schedule {
    EventGrid grid;              // N = ⌈T/dt⌉ steps and the events among them
    double h = 0;                // T/N
    long sample_count = 0;       // RQA samples at 0, Δs, …, ≤ T
    double sample_interval = 0;  // Δs rounded to whole steps (wider if capped)
  };
  Schedule FixedScheduleOf() const;

  IndicatorOptions options_;
  std::unique_ptr<Integrator> integrator_;
  bool fixed_step_ = false;
  // The splitting kernel's plan of a body (the batch), or null: a method the
  // batched kernel does not run.
  splitting::SplitPlan (*batch_plan_)(const Body&) = nullptr;
  // The observers of the selected indicators (core/indicators/indicators.cc), built
  // once and started afresh by every run.
  std::unique_ptr<internal::RunObservers> observers_;
  RqaAnalyzer rqa_;
  Eigen::Matrix<double, kStateDimension, Eigen::Dynamic> samples_;
};

namespace internal {

// "non-finite state or tangent at t = …" with the likely cause.
std::string NonFiniteMessage(double t, bool with_tangents);

}  // namespace internal

}  // namespace atlas

#endif  // ATLAS_CORE_INDICATORS_H_
