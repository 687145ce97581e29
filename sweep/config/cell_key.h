// The name of one cell of a sweep: its μ panel and its place on the grid of
// inertia ratios (i along x = I₂/I₁, j along y = I₃/I₁). Every signature that
// names a cell takes a CellKey, so that a new axis of the sweep is one more
// field here and not another integer threaded through every layer.
//
// The random numbers of a cell's samples are keyed by (seed, i, j, sample)
// alone (core/counter_rng.h): every panel, and every value of any later axis,
// draws the same initial conditions (common random numbers), so differences
// between panels are the physics and not the draw.
//
//   const atlas::CellKey cell{.panel = 0, .i = 3, .j = 5};
//   std::string where = atlas::CellName(cell);  // "(panel 0, i 3, j 5)"
#ifndef ATLAS_SWEEP_CONFIG_CELL_KEY_H_
#define ATLAS_SWEEP_CONFIG_CELL_KEY_H_

#include <string>

namespace atlas {

struct CellKey {
  int panel = 0;  // index into body.mu
  int i = 0;      // grid index along x, in [0, grid.nx)
  int j = 0;      // grid index along y, in [0, grid.ny)

  constexpr bool operator==(const CellKey&) const = default;
};

// "(panel P, i I, j J)", for messages.
inline std::string CellName(const CellKey& cell) {
  std::string name = "(panel ";
  name += std::to_string(cell.panel);
  name += ", i ";
  name += std::to_string(cell.i);
  name += ", j ";
  name += std::to_string(cell.j);
  name += ")";
  return name;
}

}  // namespace atlas

#endif  // ATLAS_SWEEP_CONFIG_CELL_KEY_H_
