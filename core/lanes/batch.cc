#include "core/batch.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#include "core/batch_internal.h"
#include "core/lane_buffers.h"
#include "core/lie_poisson.h"

namespace atlas {
namespace internal {

const BatchKernel* KernelOf(IsaLevel level) {
  switch (level) {
    case IsaLevel::kBaseline:
      return &batch_baseline::kKernel;
    case IsaLevel::kAvx2:
#if defined(ATLAS_BATCH_HAS_AVX2)
      if (CpuRunsIsaLevel(level)) return &batch_avx2::kKernel;
#endif
      return nullptr;
    case IsaLevel::kAvx512:
#if defined(ATLAS_BATCH_HAS_AVX512)
      if (CpuRunsIsaLevel(level)) return &batch_avx512::kKernel;
#endif
      return nullptr;
  }
  return nullptr;
}

}  // namespace internal

bool IsaLevelAvailable(IsaLevel level) { return internal::KernelOf(level) != nullptr; }

std::vector<IsaLevel> AvailableIsaLevels() {
  std::vector<IsaLevel> levels;
  for (IsaLevel level : kIsaLevels) {
    if (IsaLevelAvailable(level)) levels.push_back(level);
  }
  return levels;
}

IsaLevel BestIsaLevel() {
  static const IsaLevel best = AvailableIsaLevels().back();
  return best;
}

int BatchLanes(IsaLevel level) {
  const internal::BatchKernel* kernel = internal::KernelOf(level);
  return kernel != nullptr ? kernel->lanes : 0;
}

bool BatchOptions::FromEnvironment(BatchOptions* options, std::string* error) {
  const char* value = std::getenv("ATLAS_BATCH");
  BatchOptions parsed;
  const std::string text = value != nullptr ? value : "";
  if (text.empty() || text == "auto") {
    *options = parsed;
    return true;
  }
  if (text == "off") {
    parsed.enabled = false;
    *options = parsed;
    return true;
  }
  if (const std::optional<IsaLevel> level = IsaLevelNamed(text)) {
    if (!IsaLevelAvailable(*level)) {
      if (error != nullptr) {
        *error = "ATLAS_BATCH=" + text + ": this binary or this CPU has no " + text + " kernel";
      }
      return false;
    }
    parsed.level = *level;
    *options = parsed;
    return true;
  }
  if (error != nullptr) {
    *error = "ATLAS_BATCH=" + text + ": expected auto, off, baseline, avx2 or avx512";
  }
  return false;
}

void AdvanceBatch(const Body& body, int order, double dt, std::span<Orbit> orbits, double span,
                  IsaLevel level, std::span<EnergyDrift> drifts) {
  const internal::BatchKernel* kernel = internal::KernelOf(level);
  if (kernel == nullptr) {
    throw std::invalid_argument("AdvanceBatch: level " + std::string(IsaLevelName(level)) +
                                " is not available");
  }
  if (!drifts.empty() && drifts.size() != orbits.size()) {
    throw std::invalid_argument("AdvanceBatch: one energy drift per orbit");
  }
  if (span <= 0 || orbits.empty()) return;
  // The indicator run with nothing to watch and no events but the last step.
  const FixedSchedule schedule = FixedSchedule::Over(span, dt);
  splitting::LaneJob job;
  job.plan = SplitPlanFor(body, order);
  job.grid.steps = schedule.steps;
  job.h = schedule.h;
  job.grid.renormalize_every = job.grid.sample_every = schedule.steps + 1;
  job.engine_segments = false;  // the integrator's Advance: every step span/N
  job.energy = !drifts.empty();
  const int w = kernel->lanes;
  internal::LaneBuffers buffers(w, 0, false);
  std::vector<double> tangent0(6 * w), final_tangent(6 * w);
  // Orbits without a tangent: the kernel steps the state alone.
  const bool with_tangent = orbits.front().tangents.cols() > 0;
  if (with_tangent) {
    buffers.group.tangent0 = tangent0.data();
    buffers.group.final_tangent = final_tangent.data();
  }
  for (std::size_t first = 0; first < orbits.size(); first += w) {
    const int count = static_cast<int>(std::min<std::size_t>(w, orbits.size() - first));
    std::fill(buffers.x0.begin(), buffers.x0.end(), 0.0);
    std::fill(tangent0.begin(), tangent0.end(), 0.0);
    for (int l = 0; l < w; ++l) {
      buffers.live[l] = l < count;
      if (l >= count) continue;
      const Orbit& o = orbits[first + l];
      for (int c = 0; c < 6; ++c) {
        buffers.x0[c * w + l] = o.x[c];
        if (o.tangents.cols() > 0) tangent0[c * w + l] = o.tangents(c, 0);
      }
    }
    kernel->run(job, buffers.group);
    for (int l = 0; l < count; ++l) {
      Orbit& o = orbits[first + l];
      for (int c = 0; c < 6; ++c) {
        o.x[c] = buffers.final_x[c * w + l];
        if (o.tangents.cols() > 0) o.tangents(c, 0) = final_tangent[c * w + l];
      }
      o.t += span;
      if (job.energy) {
        drifts[first + l] = {buffers.energy_drift[l], buffers.energy_finite[l] != 0};
      }
    }
  }
}

}  // namespace atlas
