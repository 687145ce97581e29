// The names the usage examples of sweep/'s headers use without declaring
// them (tools/header-examples): those of core/'s, and a config with the
// text it was read from, a result's cells, and `atlas run`'s --force.
#ifndef ATLAS_TESTS_EXAMPLES_SWEEP_GIVENS_H_
#define ATLAS_TESTS_EXAMPLES_SWEEP_GIVENS_H_

#include <string>
#include <vector>

#include "core/orbit_analysis.h"  // AnalyseOrbit, of sweep/evaluation/orbit_series.h's example
#include "sweep/config/config.h"
#include "sweep/config/result_schema.h"
#include "sweep/results/cell_codec.h"  // FormatCsvRow, of sweep/evaluation/cell.h's example
#include "tests/examples/core_givens.h"

namespace atlas_examples {

inline const std::string text = "[grid]\nny = 0\n";
inline const atlas::SweepConfig config;
inline const std::vector<atlas::CellResult> cells;
inline const bool force = false;

}  // namespace atlas_examples

#endif  // ATLAS_TESTS_EXAMPLES_SWEEP_GIVENS_H_
