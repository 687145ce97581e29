// The wrong-way tests' control: atlas_sweep_evaluation includes a header of
// every layer it links, directly or through the libraries it links PUBLIC,
// and this compiles (tests/architecture/CMakeLists.txt).
#include "core/model.h"
#include "files/digest.h"
#include "sweep/config/config.h"
#include "sweep/evaluation/cell.h"
#include "sweep/results/result.h"
