// atlas_sweep_results is below the evaluation: neither its include root nor those of what
// it links hold "sweep/evaluation/cell.h", so this fails to compile.
#include "sweep/evaluation/cell.h"
