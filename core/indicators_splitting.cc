// The indicator engine on the Lie–Poisson splitting: the scalar run and the
// batch are one driver (core/orbit_lanes.h) instantiated for T = double here
// and for SIMD lanes in core/isa/batch_kernels.cc, so a batch lane's report
// is bitwise the scalar report of its initial condition.
#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/batch_internal.h"
#include "core/indicators.h"
#include "core/lane_buffers.h"
#include "core/lie_poisson.h"
#include "core/orbit_lanes.h"

namespace atlas {
namespace {

namespace sp = splitting;

// The scalar run's extras: more tangent vectors than one (the spectrum, QR
// of columns 1…k−1; column 0 is the driver's), the history, and the
// caller's step observer on the Orbit view.
struct ScalarHooks {
  static constexpr bool kActive = true;

  const sp::SplitPlan* plan = nullptr;
  const StepObserver* observer = nullptr;
  bool record_history = false;
  int vectors = 0;
  Orbit view;
  Eigen::VectorXd log_sums;  // columns 1…k−1
  Eigen::VectorXd final_logs;
  Eigen::HouseholderQR<Eigen::MatrixXd> qr;
  std::vector<LyapunovSample> history;

  template <typename Tangents>
  Eigen::MatrixXd OmegaForm(const Tangents& tangents) const {
    Eigen::MatrixXd a(6, tangents.size());
    for (std::size_t c = 0; c < tangents.size(); ++c) {
      for (int i = 0; i < 3; ++i) {
        a(i, c) = plan->inverse_inertia[i] * tangents[c].dm[i];
        a(3 + i, c) = tangents[c].dg[i];
      }
    }
    return a;
  }

  template <typename Tangents>
  void OnStep(long, double t, double h, const double* m, const double* g,
              const Tangents& tangents) {
    if (observer == nullptr) return;
    for (int i = 0; i < 3; ++i) {
      view.x[i] = m[i] / plan->inertia[i];
      view.x[3 + i] = g[i];
    }
    view.tangents = OmegaForm(tangents).leftCols(vectors);
    view.t = t;
    (*observer)(view, h);
  }

  template <typename Tangents>
  void OnRenormalize(double t, const double*, const double*, Tangents& tangents,
                     const TangentGrowth<double>& growth, bool accumulate) {
    if (vectors > 1) {
      // Columns 1…k−1 against the unit column 0: Householder QR, R_ii > 0.
      const Eigen::MatrixXd a = OmegaForm(tangents);
      qr.compute(a);
      const Eigen::MatrixXd& r = qr.matrixQR();
      const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(6, vectors);
      for (int c = 1; c < vectors; ++c) {
        const double sign = r(c, c) < 0 ? -1.0 : 1.0;
        if (accumulate) log_sums(c) += lanes::Log(std::abs(r(c, c)));
        for (int i = 0; i < 3; ++i) {
          tangents[c].dm[i] = plan->inertia[i] * (sign * q(i, c));
          tangents[c].dg[i] = sign * q(3 + i, c);
        }
      }
    }
    if (record_history) {
      history.push_back(
          {t, growth.log_growth, growth.megno_y, t > 0 ? growth.megno_integral / t : 0.0});
    }
  }

  template <typename Tangents>
  void OnFinish(const double*, const double*, const Tangents& tangents) {
    final_logs = Eigen::VectorXd::Zero(vectors);
    if (vectors > 1) {
      qr.compute(OmegaForm(tangents));
      for (int c = 1; c < vectors; ++c) final_logs(c) = lanes::Log(std::abs(qr.matrixQR()(c, c)));
    }
  }
};

// Runs one orbit's lanes at W = 1 (flatten: the substeps inlined, the state
// in registers, as in the batch).
template <typename Tangents>
__attribute__((flatten)) void RunScalar(const sp::LaneJob& job, sp::LaneGroup& group,
                                        Tangents& tangents, ScalarHooks& hooks) {
  sp::WithAxes(job.plan, [&](auto axes) {
    sp::RunLanes<decltype(axes), double>(job, group, tangents, hooks);
  });
}

}  // namespace

bool IndicatorEngine::Batchable() const {
  return batch_plan_ != nullptr && !options_.indicators.Has(Indicator::kSpectrum) &&
         !options_.indicators.Has(Indicator::kGali) && !options_.record_history;
}

namespace {

// The job of a splitting run of the engine's options.
sp::LaneJob JobOf(const sp::SplitPlan& plan, const IndicatorOptions& options, long steps, double h,
                  long renormalize_every, long transient_step, long sample_every,
                  const Eigen::MatrixXd& frame) {
  const IndicatorSet want = options.indicators;
  sp::LaneJob job;
  job.plan = plan;
  job.steps = steps;
  job.h = h;
  job.renormalize_every = renormalize_every;
  job.transient_step = transient_step;
  job.transient = options.transient;
  job.sample_every = sample_every;
  job.tangents = want.NeedsTangents();
  job.watch_steps = want.Has(Indicator::kFli) || want.Has(Indicator::kMegno);
  job.sampling = want.Has(Indicator::kRqa);
  job.energy = options.energy_drift;
  for (int i = 0; i < 6; ++i) job.initial_tangent[i] = frame(i, 0);
  return job;
}

// The report of lane l of a group, as the scalar engine reports (the same
// code serves both paths).
IndicatorReport ReportOfLane(const IndicatorOptions& options, int vectors, const sp::LaneJob& job,
                             const internal::LaneBuffers& b, int w, int l, double sample_interval,
                             RqaAnalyzer& rqa,
                             Eigen::Matrix<double, kStateDimension, Eigen::Dynamic>& points,
                             const ScalarHooks* hooks) {
  const IndicatorSet want = options.indicators;
  IndicatorReport report;
  report.time = b.time[l];
  for (int c = 0; c < 6; ++c) report.final_state[c] = b.final_x[c * w + l];
  if (job.energy) {
    report.energy_drift = b.energy_drift[l];
    report.energy_finite = b.energy_finite[l] != 0;
  }
  if (b.failed_at[l] >= 0) report.failure = internal::NonFiniteMessage(report.time, vectors > 0);
  const long samples = b.samples_taken[l];
  if (job.sampling && samples <= options.rqa.theiler_window) {
    report.failure =
        "rqa: " + std::to_string(samples) + " samples leave no pair outside the Theiler window";
  }
  if (!report.ok()) return report;

  if (vectors > 0) {
    const double t = report.time;
    const double exponent0 = b.group.measuring && t > b.group.measure_start
                                 ? (b.log_sum[l] + b.log_final[l]) / (t - b.group.measure_start)
                                 : IndicatorReport::kNaN;
    if (want.Has(Indicator::kMle)) report.mle = exponent0;
    if (want.Has(Indicator::kSpectrum) && hooks != nullptr) {
      report.lyapunov_spectrum[0] = exponent0;
      for (int c = 1; c < vectors; ++c) {
        report.lyapunov_spectrum[c] =
            b.group.measuring && t > b.group.measure_start
                ? (hooks->log_sums(c) + hooks->final_logs(c)) / (t - b.group.measure_start)
                : IndicatorReport::kNaN;
      }
    }
    if (want.Has(Indicator::kFli)) report.fli = b.fli[l];
    if (want.Has(Indicator::kMegno)) {
      // ⟨Y⟩(T) = (1/T) Σ h Y(t_k), Y(T) the last Y.
      report.megno = t > 0 ? b.megno_integral[l] / t : 0.0;
      report.megno_y = b.megno_y[l];
    }
  }
  if (want.Has(Indicator::kRqa)) {
    points.resize(kStateDimension, samples);
    for (long s = 0; s < samples; ++s) {
      for (int c = 0; c < 6; ++c) points(c, s) = b.samples[(s * 6 + c) * w + l];
    }
    report.rqa = rqa.Analyze(points, options.rqa);
    report.rqa_sample_interval = sample_interval;
  }
  report.computed = want;
  return report;
}

}  // namespace

IndicatorReport IndicatorEngine::RunSplitting(const Body& body, const State& x0,
                                              const StepObserver* observer) {
  const IndicatorSet want = options_.indicators;
  const int vectors = want.Has(Indicator::kSpectrum) ? kStateDimension
                      : want.NeedsTangents()         ? 1
                                                     : 0;
  const Schedule s = FixedScheduleOf();
  // The initial frame: column 0 along (1, …, 1)/√6, as LyapunovAccumulator::Start.
  Eigen::MatrixXd frame(kStateDimension, std::max(vectors, 1));
  LyapunovOptions lyapunov;
  lyapunov.num_exponents = std::max(vectors, 1);
  lyapunov_.Start(lyapunov, frame, 0.0);
  const sp::SplitPlan plan = batch_plan_(body);
  const sp::LaneJob job = JobOf(plan, options_, s.steps, s.h, s.renormalize_every, s.transient_step,
                                s.sample_every, frame);

  internal::LaneBuffers buffers(1, s.sample_count, job.sampling);
  for (int c = 0; c < 6; ++c) buffers.x0[c] = x0[c];
  buffers.live[0] = 1;
  ScalarHooks hooks;
  hooks.plan = &job.plan;
  hooks.observer = observer;
  hooks.record_history = options_.record_history;
  hooks.vectors = vectors;
  hooks.log_sums = Eigen::VectorXd::Zero(std::max(vectors, 1));
  if (vectors <= 1) {
    std::array<sp::Tangent<double>, 1> tangents;
    RunScalar(job, buffers.group, tangents, hooks);
  } else {
    std::vector<sp::Tangent<double>> tangents(vectors);
    for (int c = 1; c < vectors; ++c) {
      for (int i = 0; i < 3; ++i) {
        tangents[c].dm[i] = plan.inertia[i] * frame(i, c);
        tangents[c].dg[i] = frame(3 + i, c);
      }
    }
    RunScalar(job, buffers.group, tangents, hooks);
  }
  IndicatorReport report = ReportOfLane(options_, vectors, job, buffers, 1, 0, s.sample_interval,
                                        rqa_, samples_, &hooks);
  if (options_.record_history && report.ok() && vectors > 0) {
    // One sample per renormalisation, and one at T with the growth since the last.
    report.history = hooks.history;
    const double growth = hooks.history.empty() ? 0.0 : hooks.history.back().log_growth;
    const double t = report.time;
    const double mean_megno = job.watch_steps && t > 0 ? buffers.megno_integral[0] / t : 0.0;
    report.history.push_back({t, growth + buffers.log_final[0], buffers.megno_y[0], mean_megno});
  }
  return report;
}

std::vector<IndicatorReport> IndicatorEngine::RunBatch(const Body& body, std::span<const State> x0s,
                                                       const BatchOptions& batch) {
  std::vector<IndicatorReport> reports;
  reports.reserve(x0s.size());
  const internal::BatchKernel* kernel =
      batch.enabled && Batchable() ? internal::KernelOf(batch.ResolvedLevel()) : nullptr;
  if (kernel == nullptr) {
    for (const State& x0 : x0s) reports.push_back(Run(body, x0));
    return reports;
  }
  const IndicatorSet want = options_.indicators;
  const int vectors = want.NeedsTangents() ? 1 : 0;
  const Schedule s = FixedScheduleOf();
  Eigen::MatrixXd frame(kStateDimension, 1);
  LyapunovOptions lyapunov;
  lyapunov_.Start(lyapunov, frame, 0.0);
  const sp::LaneJob job = JobOf(batch_plan_(body), options_, s.steps, s.h, s.renormalize_every,
                                s.transient_step, s.sample_every, frame);
  const int w = kernel->lanes;
  internal::LaneBuffers buffers(w, s.sample_count, job.sampling);
  for (std::size_t first = 0; first < x0s.size(); first += w) {
    const int count = static_cast<int>(std::min<std::size_t>(w, x0s.size() - first));
    std::fill(buffers.x0.begin(), buffers.x0.end(), 0.0);
    for (int l = 0; l < w; ++l) {
      buffers.live[l] = l < count;
      if (l < count) {
        for (int c = 0; c < 6; ++c) buffers.x0[c * w + l] = x0s[first + l][c];
      }
    }
    kernel->run(job, buffers.group);
    for (int l = 0; l < count; ++l) {
      reports.push_back(ReportOfLane(options_, vectors, job, buffers, w, l, s.sample_interval, rqa_,
                                     samples_, nullptr));
    }
  }
  return reports;
}

}  // namespace atlas
