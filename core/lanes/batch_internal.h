// The per-level entry points of the batched kernel (one translation unit,
// core/isa/batch_kernels.cc, compiled once per instruction-set level) and
// their table. Internal to core: the public interface is core/batch.h and
// IndicatorEngine::RunBatch.
#ifndef ATLAS_CORE_BATCH_INTERNAL_H_
#define ATLAS_CORE_BATCH_INTERNAL_H_

#include "core/orbit_lanes.h"
#include "core/splitting_kernel.h"

namespace atlas {
enum class IsaLevel;  // core/batch.h
}  // namespace atlas

namespace atlas::internal {

struct BatchKernel {
  int lanes;  // orbits per group: a multiple of the level's SIMD width
  // The indicator run of one group (core/orbit_lanes.h), arrays of `lanes`.
  void (*run)(const splitting::LaneJob& job, splitting::LaneGroup& group);
  // core/lane_math.h's sine, cosine and logarithm of n values (n a multiple
  // of `lanes`), for the tests that compare the levels bit for bit.
  void (*math)(const double* x, long n, double* sin_x, double* cos_x, double* log_x);
};

// The level's kernel, or null if the binary lacks it or the CPU cannot run it.
const BatchKernel* KernelOf(IsaLevel level);

namespace batch_baseline {
extern const BatchKernel kKernel;
}
namespace batch_avx2 {
extern const BatchKernel kKernel;
}
namespace batch_avx512 {
extern const BatchKernel kKernel;
}

}  // namespace atlas::internal

#endif  // ATLAS_CORE_BATCH_INTERNAL_H_
