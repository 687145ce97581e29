#include "draw/colormap.h"

#include <algorithm>
#include <cmath>

#include "draw/colormap_tables.h"

namespace atlas {

Rgba8 ToRgba8(const Rgb& colour, float alpha) {
  auto byte = [](float v) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
  };
  return {byte(colour.r), byte(colour.g), byte(colour.b), byte(alpha)};
}

Colormap::Colormap(std::string_view name, std::string_view citation,
                   std::span<const std::array<float, 3>> table, Rgb failed_colour)
    : name_(name), citation_(citation), table_(table), failed_colour_(failed_colour) {}

Rgb Colormap::Entry(std::size_t k) const { return {table_[k][0], table_[k][1], table_[k][2]}; }

Rgb Colormap::Map(double t) const {
  if (std::isnan(t)) return failed_colour_;
  const double position = std::clamp(t, 0.0, 1.0) * static_cast<double>(table_.size() - 1);
  const std::size_t below = std::min(static_cast<std::size_t>(position), table_.size() - 2);
  const float w = static_cast<float>(position - static_cast<double>(below));
  const auto& a = table_[below];
  const auto& b = table_[below + 1];
  return {a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2])};
}

const Colormap& Viridis() {
  // Failed cells in a saturated red: viridis has no red in its gamut.
  static const Colormap map(ColormapName(ColormapId::kViridis),
                            "van der Walt & Smith, matplotlib viridis table (2015, CC0)",
                            internal::kViridisTable, Rgb{0.86f, 0.08f, 0.24f});
  return map;
}

const Colormap& CoolWarm() {
  // Failed cells in a saturated green: the cool-warm map spans blue, grey
  // and red only.
  static const Colormap map(ColormapName(ColormapId::kCoolWarm),
                            "Moreland, Diverging Color Maps for Scientific Visualization (2009)",
                            internal::kCoolWarmTable, Rgb{0.10f, 0.75f, 0.20f});
  return map;
}

const Colormap& ColormapOf(ColormapId id) {
  switch (id) {
    case ColormapId::kViridis:
      return Viridis();
    case ColormapId::kCoolWarm:
      return CoolWarm();
  }
  return Viridis();
}

std::vector<const Colormap*> Colormaps() {
  std::vector<const Colormap*> maps;
  for (const ColormapEntry& entry : kColormaps) maps.push_back(&ColormapOf(entry.id));
  return maps;
}

const Colormap* FindColormap(std::string_view name) {
  const std::optional<ColormapId> id = ParseColormapName(name);
  return id ? &ColormapOf(*id) : nullptr;
}

}  // namespace atlas
