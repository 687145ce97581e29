#include "figures/colour_scale.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "draw/render_error.h"

namespace atlas {

double ColourScale::Position(double v) const {
  if (discrete) {
    if (levels.empty()) return 0.5;
    std::size_t best = 0;
    for (std::size_t k = 1; k < levels.size(); ++k) {
      if (std::abs(levels[k] - v) < std::abs(levels[best] - v)) best = k;
    }
    return (best + 0.5) / levels.size();
  }
  if (!(hi > lo)) return 0.5;
  return std::clamp((v - lo) / (hi - lo), 0.0, 1.0);
}

Rgb ColourScale::ColourOf(double v) const {
  if (std::isnan(v)) return map->failed_colour();
  if (discrete) {
    // Level k of L takes the map at k/(L − 1): the ends of the map at the
    // ends of the bar, evenly between.
    const double p = Position(v);
    const std::size_t k = std::min(levels.size() - 1, static_cast<std::size_t>(p * levels.size()));
    return map->Map(levels.size() > 1 ? static_cast<double>(k) / (levels.size() - 1) : 0.5);
  }
  return map->Map(Position(v));
}

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double h = (values.size() - 1) * std::clamp(q, 0.0, 100.0) / 100.0;
  const std::size_t below = static_cast<std::size_t>(std::floor(h));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (h - below) * (values[above] - values[below]);
}

namespace {

std::string FormatPercent(double p) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", p);
  return text;
}

bool AllOnLevels(std::span<const double> values, double step) {
  return std::all_of(values.begin(), values.end(), [step](double v) {
    return std::abs(v / step - std::round(v / step)) <= 1e-9 * std::max(1.0, std::abs(v / step));
  });
}

}  // namespace

ColourScale ChooseColourScale(std::span<const double> physical_values,
                              const ColourScaleSpec& spec) {
  std::vector<double> values;
  for (double v : physical_values) {
    if (std::isfinite(v)) values.push_back(v);
  }
  ColourScale scale;
  const bool named = !spec.colormap.empty();
  if (named) {
    scale.map = FindColormap(spec.colormap);
    if (scale.map == nullptr)
      throw RenderError("colour scale: unknown colour map '" + spec.colormap + "'");
  }
  const auto [data_lo, data_hi] = values.empty()
                                      ? std::pair{0.0, 1.0}
                                      : std::pair{*std::min_element(values.begin(), values.end()),
                                                  *std::max_element(values.begin(), values.end())};
  // Discrete levels, where the values are counts or k/n.
  if (!spec.limits && !values.empty()) {
    std::vector<double> levels;
    if (spec.values == LayerValues::kInteger && AllOnLevels(values, 1.0)) {
      for (double k = std::round(data_lo); k <= std::round(data_hi); k += 1) levels.push_back(k);
    } else if (spec.values == LayerValues::kFraction && spec.samples > 0 &&
               AllOnLevels(values, 1.0 / spec.samples)) {
      for (int k = 0; k <= spec.samples; ++k)
        levels.push_back(static_cast<double>(k) / spec.samples);
    }
    if (!levels.empty()) {
      scale.discrete = true;
      scale.levels = levels;
      scale.lo = levels.front();
      scale.hi = levels.back();
      if (!named) scale.map = &Viridis();
      scale.note = spec.values == LayerValues::kFraction
                       ? "of " + std::to_string(spec.samples) + " samples per cell"
                       : "";
      return scale;
    }
  }
  if (spec.limits) {
    scale.lo = spec.limits->first;
    scale.hi = spec.limits->second;
    scale.note = "limits set in the config";
  } else if (spec.natural_limits) {
    scale.lo = spec.natural_limits->first;
    scale.hi = spec.natural_limits->second;
    scale.note.clear();
  } else if (values.empty()) {
    scale.note = "no physical data";
  } else {
    scale.lo = Percentile(values, spec.percentiles[0]);
    scale.hi = Percentile(values, spec.percentiles[1]);
    scale.note = FormatPercent(spec.percentiles[0]) + "\u2013" +
                 FormatPercent(spec.percentiles[1]) + " % of physical cells";
  }
  if (!(scale.hi > scale.lo)) {
    // One value: a unit-wide scale centred on it.
    const double centre = scale.lo;
    scale.lo = centre - 0.5;
    scale.hi = centre + 0.5;
  }
  const bool changes_sign = scale.lo < 0 && scale.hi > 0;
  if (!named) scale.map = changes_sign ? &CoolWarm() : &Viridis();
  if (scale.map == &CoolWarm() && changes_sign) {
    const double l = std::max(-scale.lo, scale.hi);
    scale.lo = -l;
    scale.hi = l;
  }
  for (double v : values) {
    scale.clipped_low = scale.clipped_low || v < scale.lo;
    scale.clipped_high = scale.clipped_high || v > scale.hi;
  }
  return scale;
}

}  // namespace atlas
