// atlas_sweep_engine is below the command line: neither its include root nor those of what
// it links hold "atlas/command.h", so this fails to compile.
#include "atlas/command.h"
