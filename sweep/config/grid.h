// The atlas's grid: n cell centres that span a range [lo, hi], the first on
// lo and the last on hi,
//
//   c_k = lo + k·(hi − lo)/(n − 1) = ((n − 1 − k)·lo + k·hi)/(n − 1),
//
// and c_0 = (lo + hi)/2 for a single cell. The centres are computed exactly
// and rounded once, from the decimals the range was written in (the shortest
// decimal that reads back as each end): wherever a centre is a decimal
// number it is the double that decimal reads as, so [0.1, 3.0] in 30 cells
// puts the Lagrange line on exactly 1.0 and xarray's ds.sel(x=1.0) finds it.
// Where the centre has no finite decimal form (a third, say) it is the double
// nearest to it. The naive lo + k·(hi − lo)/(n − 1) rounds three times and
// misses 6 of the 30 decimal centres of that example (0.99999999999999989
// for 1, among others).
//
//   double x9 = atlas::GridCentre({0.1, 3.0}, 30, 9);  // == 1.0
#ifndef ATLAS_SWEEP_CONFIG_GRID_H_
#define ATLAS_SWEEP_CONFIG_GRID_H_

#include <array>

namespace atlas {

// Centre k ∈ [0, n) of n ≥ 1 cells spanning range = {lo, hi}.
double GridCentre(const std::array<double, 2>& range, int n, int k);

}  // namespace atlas

#endif  // ATLAS_SWEEP_CONFIG_GRID_H_
