// The fixed-step methods' step count of a span, in a header of its own (no
// Eigen) so that the batched kernel's per-level translation units, which
// repeat the engine's schedule (core/orbit_lanes.h), use the one definition.
#ifndef ATLAS_CORE_FIXED_STEPS_H_
#define ATLAS_CORE_FIXED_STEPS_H_

#include <algorithm>
#include <cmath>

namespace atlas {

// The fixed-step methods' schedule: n = ⌈span/dt⌉ equal steps of span/n (at
// least one). The 1e-12 keeps span = k·dt to k steps despite rounding of the
// quotient. Everything that must reproduce a fixed-step orbit uses this
// (FixedSchedule, the indicator engine, the batch). The count saturates instead of overflowing the
// cast (undefined behaviour beyond long's range, and in practice one step of
// length span).
inline long FixedStepCount(double span, double dt) {
  const double steps = std::ceil(span / dt * (1 - 1e-12));
  if (!(steps < 9.0e18)) return steps > 0 ? 9'000'000'000'000'000'000L : 1L;
  return std::max(1L, static_cast<long>(steps));
}

}  // namespace atlas

#endif  // ATLAS_CORE_FIXED_STEPS_H_
