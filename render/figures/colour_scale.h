// How a layer's values become colours, chosen from the data a reader is
// meant to see — the physical cells — and stated on the colour bar.
//
//   - Continuous values: limits set in the config, else the layer's own fixed
//     limits, else robust percentiles (default the 2nd and 98th) of the
//     physical cells' finite values, so that a few extreme cells (or the
//     non-physical region, where the curvature runs to −160) do not squeeze
//     the data into a sliver of the map. Cells beyond the limits take the end
//     colours; the colour bar then ends in a pointed tip on that side.
//   - A diverging map (cool-warm, neutral at 0, symmetric ±L) only when the
//     limits straddle zero, i.e. the data change sign; else sequential viridis.
//   - One rule decides a discrete bar against a continuous one: a layer
//     whose values are levels (LayerValues from its schema row: integers,
//     such as counts and 0/1 flags, or k/n of an ensemble of n samples) gets
//     one block per level — every integer from the smallest to the largest
//     physical value, or k = 0…n — however many levels there are, when every
//     physical value is a level and no limits are set; every other layer
//     gets a continuous bar.
//
//   atlas::ColourScaleSpec spec{.values = atlas::LayerValues::kFraction, .samples = 4};
//   atlas::ColourScale scale = atlas::ChooseColourScale(physical_values, spec);
//   atlas::Rgb c = scale.ColourOf(0.25);      // the colour of the level 1/4
#ifndef ATLAS_FIGURES_COLOUR_SCALE_H_
#define ATLAS_FIGURES_COLOUR_SCALE_H_

#include <array>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "draw/colormap.h"
#include "sweep/config/result_schema.h"  // LayerValues: what a column's values are

namespace atlas {

struct ColourScaleSpec {
  LayerValues values = LayerValues::kContinuous;
  // Limits set by the user (the config): they win over everything.
  std::optional<std::pair<double, double>> limits{};
  // The layer's natural range (a fraction's [0, 1]) for a continuous bar
  // when no limits are set; unset: robust percentiles of the physical cells.
  std::optional<std::pair<double, double>> natural_limits{};
  std::string colormap{};  // "viridis", "cool-warm"; empty: by the data's sign
  std::array<double, 2> percentiles{2, 98};
  int samples = 0;  // kFraction: n
};

struct ColourScale {
  const Colormap* map = nullptr;
  bool discrete = false;
  std::vector<double> levels;                      // discrete: the values, increasing
  double lo = 0, hi = 1;                           // continuous: the limits
  bool clipped_low = false, clipped_high = false;  // physical cells beyond the limits
  std::string note;                                // e.g. "2–98 % of physical cells"

  // Position along the bar in [0, 1]: continuous (v − lo)/(hi − lo), clamped;
  // discrete the centre of v's block (the nearest level's).
  double Position(double v) const;
  // NaN: the map's failed colour.
  Rgb ColourOf(double v) const;
};

// The q-th percentile (0 ≤ q ≤ 100) by linear interpolation between order
// statistics (Hyndman & Fan's type 7, numpy's default); NaN if empty.
double Percentile(std::vector<double> values, double q);

// `physical_values`: the finite values of the physical cells.
ColourScale ChooseColourScale(std::span<const double> physical_values, const ColourScaleSpec& spec);

}  // namespace atlas

#endif  // ATLAS_FIGURES_COLOUR_SCALE_H_
