// The wrong-way tests' control: a user of atlas_sweep_evaluation includes a
// header of each layer it links PUBLIC, directly or through the results and
// the config, and this compiles (tests/architecture/CMakeLists.txt). files/
// is not among them: the sweep links it PRIVATE, as no header of its exposes it.
#include "core/model.h"
#include "sweep/config/config.h"
#include "sweep/evaluation/cell.h"
#include "sweep/results/result.h"
