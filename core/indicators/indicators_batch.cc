// The indicator engine's batch: the orbits of one body in SIMD lockstep on
// the splitting kernel (core/orbit_lanes.h, instantiated per instruction-set
// level in core/isa/batch_kernels.cc), each lane repeating the scalar
// engine's arithmetic (core/indicators/indicators.cc) to the bit — its schedule of
// integrator calls, their rounding at each hand-over, Eigen's norm, the C
// library's logarithm — so that a batch lane's report is the report of
// Run(body, x0). GALI's vectors ride in the lanes too, and at each
// renormalisation go lane by lane through the scalar GaliAccumulator
// (GaliLanes below), the very code of Run.
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "core/batch_internal.h"
#include "core/indicators.h"
#include "core/lane_buffers.h"
#include "core/lie_poisson.h"
#include "core/orbit_lanes.h"

namespace atlas {

bool IndicatorEngine::Batchable() const {
  if (batch_plan_ == nullptr || options_.record_history) return false;
  for (const IndicatorInfo& row : kIndicatorTable) {
    if (options_.indicators.Has(row.id) && !row.batched) return false;
  }
  return true;
}

namespace {

namespace sp = splitting;

static_assert(kLeafDimension <= sp::kMaxLaneVectors, "the lanes carry GALI's k vectors");

bool LyapunovSelected(const IndicatorSet& want) {
  return want.Has(Indicator::kMle) || want.Has(Indicator::kSpectrum) || want.Has(Indicator::kFli) ||
         want.Has(Indicator::kMegno);
}

// GALI on a group of lanes: one scalar accumulator per lane, started on its
// orbit's leaf frame as Run's GaliObserver starts it, renormalising that
// lane's k vectors when the lanes hand them over (LaneGroup::renormalize_vectors).
// Every call goes through a 6 × k Eigen matrix of its own, aligned and
// strided as Run's columns of Orbit::tangents, so that Eigen's norms and QR
// take the same path.
class GaliLanes {
 public:
  GaliLanes(const GaliOptions& options, int w)
      : options_(options),
        w_(w),
        accumulators_(w),
        columns_(6, options.k),
        initial_(6 * options.k * w),
        final_(6 * options.k * w) {}

  // Lane l's start at x0 (live lanes; the others are parked from the start).
  void Start(const Body& body, int l, const State& x0) {
    accumulators_[l].Start(options_, body, x0, columns_, 0.0);
    for (int j = 0; j < options_.k; ++j) {
      for (int c = 0; c < 6; ++c) initial_[(6 * j + c) * w_ + l] = columns_(c, j);
    }
  }
  void Bind(sp::LaneGroup& group) {
    group.vectors0 = initial_.data();
    group.final_vectors = final_.data();
    group.renormalize_vectors = &GaliLanes::Renormalize;
    group.vectors_context = this;
  }
  // GaliObserver::Finish on lane l's vectors where it ended, at time t.
  GaliResult Finish(int l, double t) {
    for (int j = 0; j < options_.k; ++j) {
      for (int c = 0; c < 6; ++c) columns_(c, j) = final_[(6 * j + c) * w_ + l];
    }
    return accumulators_[l].Finish(t, columns_);
  }

 private:
  static void Renormalize(void* context, int lane, double t, double* vectors) {
    GaliLanes& self = *static_cast<GaliLanes*>(context);
    const int size = 6 * self.options_.k;
    std::copy(vectors, vectors + size, self.columns_.data());
    self.accumulators_[lane].Renormalize(t, self.columns_);
    std::copy(self.columns_.data(), self.columns_.data() + size, vectors);
  }

  GaliOptions options_;
  int w_;
  std::vector<GaliAccumulator> accumulators_;
  Eigen::MatrixXd columns_;  // 6 × k
  std::vector<double> initial_, final_;
};

// The job of a batch of the engine's options.
sp::LaneJob JobOf(const sp::SplitPlan& plan, const IndicatorOptions& options, const EventGrid& grid,
                  double h, const Eigen::MatrixXd& frame) {
  const IndicatorSet want = options.indicators;
  sp::LaneJob job;
  job.plan = plan;
  job.grid = grid;
  job.h = h;
  job.dt = options.integrator.dt;
  job.engine_segments = true;
  job.transient = options.transient;
  job.tangents = LyapunovSelected(want);  // column 0's growth; GALI's are its own
  job.watch_steps = want.Has(Indicator::kFli) || want.Has(Indicator::kMegno);
  job.sampling = want.Has(Indicator::kRqa);
  job.energy = options.energy_drift;
  job.vectors = want.Has(Indicator::kGali) ? options.gali.k : 0;
  for (int i = 0; i < 6; ++i) job.initial_tangent[i] = frame(i, 0);
  return job;
}

// The report of lane l of a group, as Run reports it.
IndicatorReport ReportOfLane(const IndicatorOptions& options, const sp::LaneJob& job,
                             const internal::LaneBuffers& b, int w, int l, double sample_interval,
                             GaliLanes* gali, RqaAnalyzer& rqa,
                             Eigen::Matrix<double, kStateDimension, Eigen::Dynamic>& points) {
  const IndicatorSet want = options.indicators;
  IndicatorReport report;
  report.time = b.time[l];
  for (int c = 0; c < 6; ++c) report.final_state[c] = b.final_x[c * w + l];
  if (job.energy) {
    report.energy_drift = b.energy_drift[l];
    report.energy_finite = b.energy_finite[l] != 0;
  }
  if (b.failed_at[l] >= 0) report.failure = internal::NonFiniteMessage(report.time, job.tangents);
  const long samples = b.samples_taken[l];
  // Only when nothing failed before: a blown-up orbit has few samples too,
  // and its own failure is the one worth reporting.
  if (report.ok() && job.sampling && samples <= options.rqa.theiler_window) {
    report.failure =
        "rqa: " + std::to_string(samples) + " samples leave no pair outside the Theiler window";
  }
  if (!report.ok()) return report;

  if (job.tangents) {
    // LyapunovAccumulator::Finish: the exponent over the measured time, ⟨Y⟩
    // over the time of the last step observed.
    const double t = report.time;
    if (want.Has(Indicator::kMle) && b.group.measuring && t > b.group.measure_start) {
      report.mle = (b.log_sum[l] + b.log_final[l]) / (t - b.group.measure_start);
    }
    if (want.Has(Indicator::kFli)) report.fli = b.fli[l];
    if (want.Has(Indicator::kMegno)) {
      const double elapsed = b.group.last_step_time;
      report.megno = elapsed > 0 ? b.megno_integral[l] / elapsed : 0.0;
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
  if (gali != nullptr) report.gali = gali->Finish(l, report.time);
  report.computed = want;
  return report;
}

}  // namespace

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
  const Schedule s = FixedScheduleOf();
  // The initial frame of Run: LyapunovAccumulator::Start's column 0.
  Eigen::MatrixXd frame(kStateDimension, 1);
  LyapunovAccumulator().Start(LyapunovOptions(), frame, 0.0);
  const sp::LaneJob job = JobOf(batch_plan_(body), options_, s.grid, s.h, frame);
  const int w = kernel->lanes;
  internal::LaneBuffers buffers(w, s.sample_count, job.sampling);
  std::unique_ptr<GaliLanes> gali;
  if (job.vectors > 0) {
    GaliOptions gali_options = options_.gali;
    gali_options.record_history = false;  // Batchable: no history
    gali = std::make_unique<GaliLanes>(gali_options, w);
    gali->Bind(buffers.group);
  }
  for (std::size_t first = 0; first < x0s.size(); first += w) {
    const int count = static_cast<int>(std::min<std::size_t>(w, x0s.size() - first));
    std::fill(buffers.x0.begin(), buffers.x0.end(), 0.0);
    for (int l = 0; l < w; ++l) {
      buffers.live[l] = l < count;
      if (l < count) {
        for (int c = 0; c < 6; ++c) buffers.x0[c * w + l] = x0s[first + l][c];
        if (gali != nullptr) gali->Start(body, l, x0s[first + l]);
      }
    }
    kernel->run(job, buffers.group);
    for (int l = 0; l < count; ++l) {
      reports.push_back(ReportOfLane(options_, job, buffers, w, l, s.sample_interval, gali.get(),
                                     rqa_, samples_));
    }
  }
  return reports;
}

}  // namespace atlas
