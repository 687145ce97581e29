// The colour maps a figure can be drawn with, by name: one table, which the
// config checks render.colormaps against (sweep/config/config.h) and whose
// every entry draw/colormap.h gives its colours. A new map is a row here and
// its table in draw/ (draw's ColormapOf switches over every id, so the
// compiler warns, and CI's -Werror fails, until draw has it).
//
//   std::optional<atlas::ColormapId> id = atlas::ParseColormapName("cool-warm");
//   std::string_view name = atlas::ColormapName(atlas::ColormapId::kViridis);  // "viridis"
#ifndef ATLAS_FIGURE_SPEC_COLORMAPS_H_
#define ATLAS_FIGURE_SPEC_COLORMAPS_H_

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "figure_spec/named_table.h"

namespace atlas {

enum class ColormapId { kViridis, kCoolWarm };

using ColormapEntry = NamedEntry<ColormapId>;  // the name as a config spells it

// Every colour map, in the order the config's messages list them.
inline constexpr std::array<ColormapEntry, 2> kColormaps{{
    {ColormapId::kViridis, "viridis"},     // sequential, for magnitudes
    {ColormapId::kCoolWarm, "cool-warm"},  // diverging, for signed quantities
}};

constexpr std::string_view ColormapName(ColormapId id) { return NameIn(kColormaps, id); }
constexpr std::optional<ColormapId> ParseColormapName(std::string_view name) {
  return IdIn(kColormaps, name);
}
inline std::vector<std::string> ColormapNames() { return NamesIn(kColormaps); }

}  // namespace atlas

#endif  // ATLAS_FIGURE_SPEC_COLORMAPS_H_
