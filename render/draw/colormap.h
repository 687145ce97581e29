// Perceptually uniform colour maps from published tables: viridis for
// magnitudes (sequential) and Moreland's cool-to-warm for signed quantities
// (diverging, neutral grey at the centre). A value t ∈ [0, 1] maps by linear
// interpolation between the table's entries, t = k/(n−1) giving entry k
// exactly; t outside [0, 1] is clamped. Each map carries the colour used for
// failed cells, chosen outside the map's own gamut so that a failed cell can
// never be read as a value.
//
//   const atlas::Colormap& map = atlas::Viridis();
//   atlas::Rgb colour = map.Map(0.25);            // a quarter up the scale
//   atlas::Rgba8 pixel = atlas::ToRgba8(colour);
#ifndef ATLAS_DRAW_COLORMAP_H_
#define ATLAS_DRAW_COLORMAP_H_

#include <array>
#include <span>
#include <string_view>
#include <vector>

#include "draw/image.h"
#include "figure_spec/colormaps.h"

namespace atlas {

struct Rgb {
  float r = 0, g = 0, b = 0;  // sRGB-encoded, in [0, 1]
};

// Rounds each channel to the nearest of 0…255.
Rgba8 ToRgba8(const Rgb& colour, float alpha = 1.0f);

class Colormap {
 public:
  Colormap(std::string_view name, std::string_view citation,
           std::span<const std::array<float, 3>> table, Rgb failed_colour);

  std::string_view name() const { return name_; }
  std::string_view citation() const { return citation_; }
  std::size_t size() const { return table_.size(); }
  Rgb Entry(std::size_t k) const;
  // Linear interpolation in the table at t ∈ [0, 1] (clamped).
  Rgb Map(double t) const;
  // The colour of cells whose value could not be computed.
  Rgb failed_colour() const { return failed_colour_; }

 private:
  std::string_view name_, citation_;
  std::span<const std::array<float, 3>> table_;
  Rgb failed_colour_;
};

const Colormap& Viridis();
const Colormap& CoolWarm();

// The map of each entry of kColormaps (figure_spec/colormaps.h), which names them.
const Colormap& ColormapOf(ColormapId id);
// Every colour map, in the order of kColormaps, and the one named, or null.
std::vector<const Colormap*> Colormaps();
const Colormap* FindColormap(std::string_view name);

}  // namespace atlas

#endif  // ATLAS_DRAW_COLORMAP_H_
