// What a body's energy slices say together: where its chaos begins and where
// it is largest (docs/indicators.md, "Over the energy axis").
//
// From each slice k its energy h_k (increasing) and its chaotic fraction f_k
// with the 95 % Wilson bounds [L_k, U_k] (sweep/evaluation/intervals.h), and
// a threshold f0 (analysis.onset_fraction):
//   - the onset h_c is the lowest energy at which L exceeds f0: between the
//     first slice k with L_k > f0 and slice k − 1, linearly interpolated,
//         h_c = h_(k−1) + (f0 − L_(k−1))·(h_k − h_(k−1))/(L_k − L_(k−1));
//     h_0 ("at_lowest") when L_0 > f0 already; none ("never") when no slice
//     has L > f0;
//   - its interval's lower end is the same crossing of U (the lowest energy
//     at which the fraction may exceed f0), so the slices in between are
//     those whose intervals straddle f0;
//   - the peak is the slice of the largest f (the lowest on a tie).
// A slice without ok samples (f missing) is skipped, as if not on the axis.
// The onset rests on the slices up to the first with L > f0 (all of them when
// never): a sample that blew up in one of them (its drift past
// integration.blowup_energy_drift) left it, so its fraction is over fewer,
// the more regular samples, and such slices are counted; so are those of the
// whole axis, on which the peak rests.
// Nothing here branches on the body's regime: an integrable body's h_c is
// "never" because its samples say so.
//
//   const std::vector<atlas::SliceFraction> slices{
//       {.energy = 0.0, .fraction = 0.0, .lower = 0.0, .upper = 0.19},
//       {.energy = 1.0, .fraction = 0.5, .lower = 0.28, .upper = 0.72}};
//   atlas::Onset onset = atlas::ChaosOnset(slices, /*threshold=*/0.1);
//   // onset.energy = 0 + (0.1 − 0)·1/0.28 ≈ 0.357, onset.status = "found"
#ifndef ATLAS_SWEEP_EVALUATION_ONSET_H_
#define ATLAS_SWEEP_EVALUATION_ONSET_H_

#include <span>
#include <string_view>

#include "sweep/config/result_schema.h"

namespace atlas {

struct SliceFraction {
  double energy = 0;    // h of the slice
  double fraction = 0;  // chaotic_fraction (NaN: no ok sample)
  double lower = 0;     // chaotic_fraction_lower
  double upper = 0;     // chaotic_fraction_upper
  bool blowup = false;  // a sample of the slice blew up (n_blowup > 0)
};

struct Onset {
  double energy;            // h_c; NaN when never
  double energy_lower;      // the crossing of the upper bound; NaN when never
  std::string_view status;  // a meaning of onset_status: "found", "at_lowest", "never"
  double peak_energy;       // NaN when no slice has a fraction
  double peak_fraction;
  int onset_blowup_slices;  // slices with a blow-up among those the onset rests on
  int blowup_slices;        // slices with a blow-up, of all
};

// The onset and peak of `slices`, in increasing energy.
Onset ChaosOnset(std::span<const SliceFraction> slices, double threshold);

// The slice's values from a cell's columns (chaotic_fraction and its bounds,
// n_blowup) at energy h.
SliceFraction SliceFractionOf(const CellResult& cell, double energy);

// Sets the energy layer's over-energy columns (onset_*, peak_*, blowup_slices)
// of `cell`. Where `indicators` is false (the layer was off) those of the
// fraction stay missing; blowup_slices is set anyway.
void PutOnset(const Onset& onset, bool indicators, CellResult* cell);

}  // namespace atlas

#endif  // ATLAS_SWEEP_EVALUATION_ONSET_H_
