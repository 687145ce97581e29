// atlas_files is below core: neither its include root nor those of what
// it links hold "core/model.h", so this fails to compile.
#include "core/model.h"
