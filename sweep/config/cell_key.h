// The name of one cell of a sweep: its μ panel, its slice of the energy axis
// and its place on the grid of inertia ratios (i along x = I₂/I₁, j along
// y = I₃/I₁). Every signature that names a cell takes a CellKey, so that a
// new axis of the sweep is one more field here and not another integer
// threaded through every layer.
//
// The random numbers of a cell's samples are keyed by (seed, i, j, sample)
// alone (core/counter_rng.h): every panel and every energy slice draws the
// same uniforms (common random numbers; the sampler maps them onto each
// slice's surface), so differences between panels and slices are the
// physics and not the draw.
//
//   const atlas::CellKey cell{.panel = 0, .i = 3, .j = 5};
//   std::string where = atlas::CellName(cell);  // "(panel 0, i 3, j 5)"
//   std::string other = atlas::CellName({.panel = 1, .energy = 2, .i = 0, .j = 0});
//   // "(panel 1, energy 2, i 0, j 0)"
#ifndef ATLAS_SWEEP_CONFIG_CELL_KEY_H_
#define ATLAS_SWEEP_CONFIG_CELL_KEY_H_

#include <string>

namespace atlas {

struct CellKey {
  int panel = 0;   // index into body.mu
  int energy = 0;  // index into ensemble.energy, the slice
  int i = 0;       // grid index along x, in [0, grid.nx)
  int j = 0;       // grid index along y, in [0, grid.ny)

  constexpr bool operator==(const CellKey&) const = default;
};

// "(panel P, i I, j J)", for messages; "(panel P, energy E, i I, j J)"
// beyond the first slice.
inline std::string CellName(const CellKey& cell) {
  std::string name = "(panel ";
  name += std::to_string(cell.panel);
  if (cell.energy != 0) {
    name += ", energy ";
    name += std::to_string(cell.energy);
  }
  name += ", i ";
  name += std::to_string(cell.i);
  name += ", j ";
  name += std::to_string(cell.j);
  name += ")";
  return name;
}

}  // namespace atlas

#endif  // ATLAS_SWEEP_CONFIG_CELL_KEY_H_
