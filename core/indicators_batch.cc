// The indicator engine's batch: the orbits of one body in SIMD lockstep on
// the splitting kernel (core/orbit_lanes.h, instantiated per instruction-set
// level in core/isa/batch_kernels.cc), each lane repeating the scalar
// engine's arithmetic (core/indicators.cc) to the bit — its schedule of
// integrator calls, their rounding at each hand-over, Eigen's norm, the C
// library's logarithm — so that a batch lane's report is the report of
// Run(body, x0).
#include <algorithm>
#include <cmath>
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
  job.tangents = want.NeedsTangents();
  job.watch_steps = want.Has(Indicator::kFli) || want.Has(Indicator::kMegno);
  job.sampling = want.Has(Indicator::kRqa);
  job.energy = options.energy_drift;
  for (int i = 0; i < 6; ++i) job.initial_tangent[i] = frame(i, 0);
  return job;
}

// The report of lane l of a group, as Run reports it.
IndicatorReport ReportOfLane(const IndicatorOptions& options, const sp::LaneJob& job,
                             const internal::LaneBuffers& b, int w, int l, double sample_interval,
                             RqaAnalyzer& rqa,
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
      reports.push_back(
          ReportOfLane(options_, job, buffers, w, l, s.sample_interval, rqa_, samples_));
    }
  }
  return reports;
}

}  // namespace atlas
