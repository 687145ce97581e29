// The batched kernel of one instruction-set level: compiled once per level
// (core/CMakeLists.txt sets ATLAS_BATCH_LEVEL and the -m flags; every level
// keeps -ffp-contract=off), each copy's templates in its own namespace (see
// core/lanes.h). The lane type: P native vectors per value, enough
// independent chains to hide the latency of a step (P measured on the
// development machine: 2 × 8 lanes for AVX-512, 2 × 4 for AVX2 — 4 × 4 spilt
// the 16 ymm registers and was 1.25× slower on lie_poisson4 —, 4 × 2 for the
// SSE2 baseline; at AVX-512, 1 × 8, 3 × 8 and 4 × 8 were 1.4×, 1.06× and
// 1.4× slower per orbit-step than 2 × 8).
#include <array>

#include "core/batch_internal.h"
#include "core/lane_math.h"
#include "core/lanes.h"
#include "core/orbit_lanes.h"
#include "core/splitting_kernel.h"

#ifndef ATLAS_BATCH_LEVEL
#error "ATLAS_BATCH_LEVEL names the level (batch_baseline, batch_avx2, batch_avx512)"
#endif

namespace atlas::internal::ATLAS_BATCH_LEVEL {
namespace {

namespace sp = splitting;
#if defined(__AVX512F__)
using Lane = lanes::Lanes<lanes::Vector8, 2>;
#elif defined(__AVX2__)
using Lane = lanes::Lanes<lanes::Vector4, 2>;
#else
using Lane = lanes::Lanes<lanes::Vector2, 4>;
#endif
constexpr int kLanes = Lane::kWidth;

// The first tangent alone, the default sweep's path. flatten: the whole
// step, with every substep and its sine and cosine, inlined into one loop
// whose state stays in registers.
__attribute__((flatten)) void RunGroupAlone(const sp::LaneJob& job, sp::LaneGroup& group) {
  std::array<sp::Tangent<Lane>, 1> tangents;
  sp::WithAxes(job.plan,
               [&](auto axes) { sp::RunLaneGroup<decltype(axes), Lane>(job, group, tangents); });
}

// No tangent: the state alone, for a job that reads no δ (the energy drift
// alone, AdvanceBatch of orbits without tangents). Flattened as the above.
__attribute__((flatten)) void RunGroupStateOnly(const sp::LaneJob& job, sp::LaneGroup& group) {
  std::array<sp::Tangent<Lane>, 0> none;
  sp::WithAxes(job.plan,
               [&](auto axes) { sp::RunLaneGroup<decltype(axes), Lane>(job, group, none); });
}

// With an observer's vectors (GALI's, opt-in): one instantiation for every
// count, its loops over the tangents run to job.vectors + 1, and only its
// step flattened (orbit_lanes.h's FlatStep): a flattened copy per count made
// this file's compile 4× longer.
void RunGroupWithVectors(const sp::LaneJob& job, sp::LaneGroup& group) {
  sp::LiveTangents<Lane, sp::kMaxLaneVectors + 1> tangents;
  tangents.count = job.vectors + 1;
  sp::WithAxes(job.plan,
               [&](auto axes) { sp::RunLaneGroup<decltype(axes), Lane>(job, group, tangents); });
}

void RunGroup(const sp::LaneJob& job, sp::LaneGroup& group) {
  if (job.vectors > 0) return RunGroupWithVectors(job, group);
  // δ never feeds back into (M, Γ): stepping it or not, the orbit is the same bits.
  const bool reads_tangent = job.tangents || job.watch_steps || group.final_tangent != nullptr;
  if (!reads_tangent) return RunGroupStateOnly(job, group);
  RunGroupAlone(job, group);
}

void Math(const double* x, long n, double* sin_x, double* cos_x, double* log_x) {
  for (long k = 0; k + kLanes <= n; k += kLanes) {
    const Lane v = Lane::Load(x + k);
    Lane s, c;
    lanes::SinCos(v, &s, &c);
    s.Store(sin_x + k);
    c.Store(cos_x + k);
    lanes::Log(v).Store(log_x + k);
  }
}

}  // namespace

extern const BatchKernel kKernel = {kLanes, &RunGroup, &Math};

}  // namespace atlas::internal::ATLAS_BATCH_LEVEL
