// The raw colour-map tables (see colormap_tables.cc for their sources).
#ifndef ATLAS_DRAW_COLORMAP_TABLES_H_
#define ATLAS_DRAW_COLORMAP_TABLES_H_

#include <array>

namespace atlas::internal {

extern const std::array<std::array<float, 3>, 256> kViridisTable;
extern const std::array<std::array<float, 3>, 33> kCoolWarmTable;

}  // namespace atlas::internal

#endif  // ATLAS_DRAW_COLORMAP_TABLES_H_
