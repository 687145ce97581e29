#include "sweep/evaluation/onset.h"

#include <cmath>
#include <limits>
#include <optional>

namespace atlas {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The lowest energy at which bound(slice) exceeds `threshold`, interpolated
// between that slice and the one below; `first` is set when it is the
// lowest slice with a value.
std::optional<double> Crossing(std::span<const SliceFraction> slices, double threshold,
                               double SliceFraction::*bound, bool* first) {
  const SliceFraction* below = nullptr;
  for (const SliceFraction& slice : slices) {
    if (std::isnan(slice.fraction)) continue;
    if (slice.*bound > threshold) {
      *first = below == nullptr;
      if (below == nullptr) return slice.energy;
      const double t = (threshold - below->*bound) / (slice.*bound - below->*bound);
      return below->energy + t * (slice.energy - below->energy);
    }
    below = &slice;
  }
  return std::nullopt;
}

}  // namespace

Onset ChaosOnset(std::span<const SliceFraction> slices, double threshold) {
  Onset onset{kNaN, kNaN, "never", kNaN, kNaN, 0, 0};
  for (const SliceFraction& slice : slices) {
    if (slice.blowup) ++onset.blowup_slices;
    if (std::isnan(slice.fraction)) continue;
    if (std::isnan(onset.peak_fraction) || slice.fraction > onset.peak_fraction) {
      onset.peak_fraction = slice.fraction;
      onset.peak_energy = slice.energy;
    }
  }
  bool at_lowest = false, upper_at_lowest = false;
  if (const std::optional<double> h =
          Crossing(slices, threshold, &SliceFraction::lower, &at_lowest)) {
    onset.energy = *h;
    onset.status = at_lowest ? "at_lowest" : "found";
    // L ≤ U, so the upper bound crosses at or below the lower one.
    onset.energy_lower = *Crossing(slices, threshold, &SliceFraction::upper, &upper_at_lowest);
  }
  // The slices the onset rests on: up to the first whose L exceeds f0, or all.
  for (const SliceFraction& slice : slices) {
    if (slice.blowup) ++onset.onset_blowup_slices;
    if (!std::isnan(slice.fraction) && slice.lower > threshold) break;
  }
  return onset;
}

SliceFraction SliceFractionOf(const CellResult& cell, double energy) {
  return {.energy = energy,
          .fraction = cell.Get(Col("chaotic_fraction")),
          .lower = cell.Get(Col("chaotic_fraction_lower")),
          .upper = cell.Get(Col("chaotic_fraction_upper")),
          .blowup = cell.Get(Col("n_blowup")) > 0};
}

void PutOnset(const Onset& onset, bool indicators, CellResult* cell) {
  cell->Set(Col("blowup_slices"), onset.blowup_slices);
  if (!indicators) return;
  cell->Set(Col("onset_blowup_slices"), onset.onset_blowup_slices);
  cell->Set(Col("onset_energy"), onset.energy);
  cell->Set(Col("onset_energy_lower"), onset.energy_lower);
  cell->Set(Col("onset_status"), CategoryCode(Col("onset_status"), onset.status));
  cell->Set(Col("peak_chaos_energy"), onset.peak_energy);
  cell->Set(Col("peak_chaotic_fraction"), onset.peak_fraction);
}

}  // namespace atlas
