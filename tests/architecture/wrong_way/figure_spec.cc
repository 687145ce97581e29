// atlas_figure_spec holds names only, below the config and the drawing: its
// include root holds no "sweep/config/config.h", so this fails to compile.
#include "sweep/config/config.h"
