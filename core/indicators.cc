#include "core/indicators.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace atlas {
namespace {

constexpr Indicator kAllIndicators[] = {Indicator::kMle,   Indicator::kSpectrum, Indicator::kFli,
                                        Indicator::kMegno, Indicator::kRqa,      Indicator::kGali};

// Times of events agree within this much (t = n·τ against sums of spans).
double Slack(double t) { return 1e-9 * std::max(1.0, std::abs(t)); }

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
  switch (indicator) {
    case Indicator::kMle:
      return "mle";
    case Indicator::kSpectrum:
      return "lyapunov_spectrum";
    case Indicator::kFli:
      return "fli";
    case Indicator::kMegno:
      return "megno";
    case Indicator::kRqa:
      return "rqa";
    case Indicator::kGali:
      return "gali";
  }
  return "";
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
    for (Indicator indicator : kAllIndicators) {
      if (name == IndicatorName(indicator)) {
        parsed.Add(indicator);
        known = true;
      }
    }
    if (!known) {
      if (error != nullptr) {
        *error = (name.empty() ? std::string("empty indicator name")
                               : "unknown indicator '" + name + "'") +
                 " in '" + std::string(list) +
                 "' (expected a comma-separated list of mle, lyapunov_spectrum, fli, megno, rqa, "
                 "gali, all)";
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
  for (Indicator indicator : kAllIndicators) {
    if (!set.Has(indicator)) continue;
    if (!out.empty()) out += ',';
    out += IndicatorName(indicator);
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

IndicatorEngine::IndicatorEngine(const IndicatorOptions& options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument(error);
  integrator_ = MakeIntegrator(options_.integrator, &error);
  if (!integrator_) throw std::invalid_argument("integrator: " + error);
  const IntegratorInfo* info = FindIntegrator(options_.integrator.name);
  fixed_step_ = !info->adaptive;
  batch_plan_ = info->batch_plan;
}

IndicatorEngine::~IndicatorEngine() = default;
IndicatorEngine::IndicatorEngine(IndicatorEngine&&) noexcept = default;
IndicatorEngine& IndicatorEngine::operator=(IndicatorEngine&&) noexcept = default;

IndicatorEngine::Schedule IndicatorEngine::FixedScheduleOf() const {
  // One step h = T/N throughout (N = ⌈T/dt⌉); the events fall on whole
  // steps and are the same whatever is selected, so is the orbit.
  const FixedSchedule fixed = FixedSchedule::Over(options_.time, options_.integrator.dt);
  Schedule s;
  s.steps = fixed.steps;
  s.h = fixed.h;
  s.renormalize_every = internal::StepsPerEvent(options_.renormalization_interval, s.h);
  s.transient_step = internal::TransientEndStep(options_.transient, s.h);
  s.sample_every = internal::StepsPerEvent(options_.rqa.sample_interval, s.h);
  if (s.steps / s.sample_every + 1 > options_.rqa.max_samples) {
    s.sample_every = (s.steps + options_.rqa.max_samples - 2) / (options_.rqa.max_samples - 1);
  }
  s.sample_count = s.steps / s.sample_every + 1;
  s.sample_interval = static_cast<double>(s.sample_every) * s.h;
  return s;
}

IndicatorReport IndicatorEngine::Run(const Body& body, const State& x0,
                                     const StepObserver* observer) {
  const IndicatorSet want = options_.indicators;
  const double end = options_.time;
  // The spectrum needs the whole frame; MLE, FLI and MEGNO share its column 0.
  // GALI's k vectors follow in columns of their own: the tangent map acts on
  // each column alone, so they change nothing of the others.
  const bool lyapunov = want.Has(Indicator::kSpectrum) || want.Has(Indicator::kMle) ||
                        want.Has(Indicator::kFli) || want.Has(Indicator::kMegno);
  const int vectors = want.Has(Indicator::kSpectrum) ? kStateDimension : lyapunov ? 1 : 0;
  const int gali_vectors = want.Has(Indicator::kGali) ? options_.gali.k : 0;
  integrator_->Reset();
  Orbit orbit(x0, vectors + gali_vectors);
  auto lyapunov_vectors = [&](auto& tangents) { return tangents.leftCols(vectors); };
  auto gali_columns = [&](auto& tangents) { return tangents.rightCols(gali_vectors); };
  if (vectors > 0) {
    LyapunovOptions lyapunov_options;
    lyapunov_options.num_exponents = vectors;
    lyapunov_options.renormalization_interval = options_.renormalization_interval;
    lyapunov_options.transient = options_.transient;
    lyapunov_options.record_history = options_.record_history;
    lyapunov_.Start(lyapunov_options, lyapunov_vectors(orbit.tangents), 0.0);
    lyapunov_.SetStartRate(TangentLogRate(body, orbit.x.data(), orbit.tangents.col(0).data()));
  }
  if (gali_vectors > 0) {
    GaliOptions gali_options = options_.gali;
    gali_options.record_history = options_.record_history;
    gali_.Start(gali_options, body, x0, gali_columns(orbit.tangents), 0.0);
  }
  // Every τ (not at T, where Finish takes the last growth).
  auto renormalize_all = [&](double at) {
    if (vectors > 0) lyapunov_.Renormalize(at, lyapunov_vectors(orbit.tangents));
    if (gali_vectors > 0) gali_.Renormalize(at, gali_columns(orbit.tangents));
  };
  const bool sampling = want.Has(Indicator::kRqa);
  long samples = 0;
  auto take_sample = [&] {
    if (sampling) samples_.col(samples) = orbit.x;
    ++samples;
  };
  // FLI and MEGNO need every step; the exponents only the renormalisations.
  const bool watch_steps = want.Has(Indicator::kFli) || want.Has(Indicator::kMegno);
  const bool energy = options_.energy_drift;
  const double energy0 = Energy(body, x0.data());
  IndicatorReport report;
  double drift = 0.0;
  const StepObserver inner = [&](const Orbit& o, double h) {
    if (watch_steps) {
      lyapunov_.ObserveStep(o.t, h, lyapunov_vectors(o.tangents),
                            TangentLogRate(body, o.x.data(), o.tangents.col(0).data()));
    }
    if (energy) {
      const double e = Energy(body, o.x.data());
      if (!std::isfinite(e)) report.energy_finite = false;
      drift = std::fmax(drift, std::fabs(e - energy0));
    }
    if (observer != nullptr) (*observer)(o, h);
  };
  const StepObserver* per_step = watch_steps || energy || observer != nullptr ? &inner : nullptr;
  auto finite = [&](double t) {
    if (orbit.x.allFinite() && orbit.tangents.allFinite()) return true;
    report.failure = internal::NonFiniteMessage(t, vectors > 0);
    return false;
  };

  double t = 0.0;
  SampleGrid grid{0, 0.0};
  if (fixed_step_) {
    const Schedule schedule = FixedScheduleOf();
    const long steps = schedule.steps, sample_every = schedule.sample_every;
    const double h = schedule.h;
    grid = {schedule.sample_count, schedule.sample_interval};
    if (sampling) samples_.resize(kStateDimension, grid.count);
    take_sample();
    try {
      long n = 0;
      while (n < steps) {
        // The next event: a renormalisation, the end of the transient, a sample, or N.
        long next =
            std::min(steps, (n / schedule.renormalize_every + 1) * schedule.renormalize_every);
        next = std::min(next, (n / sample_every + 1) * sample_every);
        if (schedule.transient_step > n) next = std::min(next, schedule.transient_step);
        // next − n whole steps: Advance divides the span into ⌈span/dt⌉ = next − n
        // steps, since h ≤ dt and h > dt (1 − 1/N). The batch (RunBatch)
        // repeats exactly this schedule, rounding included.
        integrator_->Advance(body, orbit,
                             static_cast<double>(next) * h - static_cast<double>(n) * h, per_step);
        n = next;
        orbit.t = static_cast<double>(n) * h;
        if (!finite(orbit.t)) break;
        if (n % sample_every == 0) take_sample();
        const bool renormalize =
            n % schedule.renormalize_every == 0 || n == schedule.transient_step;
        if (renormalize && n < steps) renormalize_all(orbit.t);
      }
    } catch (const std::runtime_error& e) {
      report.failure = e.what();
    }
    t = orbit.t;
  } else {
    // Adaptive: advance from event to event (multiples of τ and Δs, the end
    // of the transient, T), landing on each.
    const double tau = options_.renormalization_interval;
    grid = SampleGridFor(end, options_.rqa);
    if (sampling) samples_.resize(kStateDimension, grid.count);
    take_sample();
    long next_renormalization = 1;  // at next_renormalization · τ
    bool transient_pending = options_.transient > 0;
    try {
      while (end - t > Slack(end)) {
        double next = std::min(end, static_cast<double>(next_renormalization) * tau);
        if (transient_pending) next = std::min(next, options_.transient);
        if (samples < grid.count) {
          next = std::min(next, static_cast<double>(samples) * grid.interval);
        }
        integrator_->Advance(body, orbit, next - t, per_step);
        t = orbit.t = next;  // the event's own time, free of summed rounding
        if (!finite(t)) break;
        const double slack = Slack(t);
        if (samples < grid.count && static_cast<double>(samples) * grid.interval <= t + slack) {
          take_sample();
        }
        bool renormalize = false;
        if (static_cast<double>(next_renormalization) * tau <= t + slack) {
          renormalize = true;
          ++next_renormalization;
        }
        if (transient_pending && options_.transient <= t + slack) {
          renormalize = true;
          transient_pending = false;
        }
        // At T itself Finish takes the last growth without renormalising.
        if (renormalize && end - t > slack) renormalize_all(t);
      }
    } catch (const std::runtime_error& e) {
      report.failure = e.what();
    }
  }
  report.time = t;
  report.final_state = orbit.x;
  if (energy) report.energy_drift = drift;
  // Only when nothing failed before: a blown-up orbit has few samples too,
  // and its own failure is the one worth reporting.
  if (report.ok() && sampling && samples <= options_.rqa.theiler_window) {
    report.failure =
        "rqa: " + std::to_string(samples) + " samples leave no pair outside the Theiler window";
  }
  if (!report.ok()) return report;

  if (vectors > 0) {
    const LyapunovResult r = lyapunov_.Finish(t, lyapunov_vectors(orbit.tangents));
    if (want.Has(Indicator::kMle)) report.mle = r.mle;
    if (want.Has(Indicator::kSpectrum)) {
      std::copy(r.exponents.begin(), r.exponents.end(), report.lyapunov_spectrum.begin());
      // Descending: at finite T the QR's columns need not come out in order
      // (the four near-zero exponents least of all).
      auto& spectrum = report.lyapunov_spectrum;
      if (std::all_of(spectrum.begin(), spectrum.end(),
                      [](double l) { return std::isfinite(l); })) {
        std::sort(spectrum.begin(), spectrum.end(), std::greater<double>());
      }
    }
    if (want.Has(Indicator::kFli)) report.fli = r.fli;
    if (want.Has(Indicator::kMegno)) {
      report.megno = r.megno;
      report.megno_y = r.megno_y;
    }
    report.history = r.history;
  }
  if (gali_vectors > 0) report.gali = gali_.Finish(t, gali_columns(orbit.tangents));
  if (want.Has(Indicator::kRqa)) {
    report.rqa = rqa_.Analyze(samples_.leftCols(samples), options_.rqa);
    report.rqa_sample_interval = grid.interval;
  }
  report.computed = want;
  return report;
}

}  // namespace atlas
