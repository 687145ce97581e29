// atlas_draw knows no physics: neither its include root nor those of what
// it links hold "figures/panel.h", so this fails to compile.
#include "figures/panel.h"
