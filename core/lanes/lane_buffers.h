// Storage for the inputs and outputs of one group of batch lanes
// (splitting::LaneGroup), for the callers of the batched kernel.
#ifndef ATLAS_CORE_LANE_BUFFERS_H_
#define ATLAS_CORE_LANE_BUFFERS_H_

#include <vector>

#include "core/orbit_lanes.h"

namespace atlas::internal {

// The arrays of a group of W lanes; `group` points into them.
struct LaneBuffers {
  LaneBuffers(int w, long sample_count, bool sampling)
      : x0(6 * w),
        live(w),
        samples(sampling ? 6 * w * static_cast<std::size_t>(sample_count) : 0),
        final_x(6 * w),
        time(w),
        failed_at(w),
        samples_taken(w),
        log_sum(w),
        log_final(w),
        fli(w),
        megno_y(w),
        megno_integral(w),
        energy_drift(w),
        energy_finite(w) {
    group.x0 = x0.data();
    group.live = live.data();
    group.samples = samples.data();
    group.final_x = final_x.data();
    group.time = time.data();
    group.failed_at = failed_at.data();
    group.samples_taken = samples_taken.data();
    group.log_sum = log_sum.data();
    group.log_final = log_final.data();
    group.fli = fli.data();
    group.megno_y = megno_y.data();
    group.megno_integral = megno_integral.data();
    group.energy_drift = energy_drift.data();
    group.energy_finite = energy_finite.data();
  }
  LaneBuffers(const LaneBuffers&) = delete;  // `group` points into this one's arrays
  LaneBuffers& operator=(const LaneBuffers&) = delete;
  std::vector<double> x0;
  std::vector<unsigned char> live;
  std::vector<double> samples, final_x, time;
  std::vector<long> failed_at, samples_taken;
  std::vector<double> log_sum, log_final, fli, megno_y, megno_integral, energy_drift;
  std::vector<unsigned char> energy_finite;
  splitting::LaneGroup group;
};

}  // namespace atlas::internal

#endif  // ATLAS_CORE_LANE_BUFFERS_H_
