// atlas_sweep_evaluation runs no sweep: neither its include root nor those of what
// it links hold "sweep/engine/sweep.h", so this fails to compile.
#include "sweep/engine/sweep.h"
