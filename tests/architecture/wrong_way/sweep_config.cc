// atlas_sweep_config is below the results: neither its include root nor those of what
// it links hold "sweep/results/result.h", so this fails to compile.
#include "sweep/results/result.h"
