// atlas_core knows nothing of the sweep: neither its include root nor those of what
// it links hold "sweep/config/config.h", so this fails to compile.
#include "sweep/config/config.h"
