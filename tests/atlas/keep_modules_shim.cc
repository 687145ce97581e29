// Keeps every dlopen'd library loaded, for LeakSanitizer's sake: loaded with
// LD_PRELOAD by `make test-sanitize`, it turns dlclose into a no-op.
//
// Open MPI loads its components (mca_*.so) with dlopen and unloads them in
// MPI_Finalize; what a component allocated and never freed is then reported
// at exit with frames in an "<unknown module>", which no suppression can
// name. With the components still mapped, the frames name them, and
// tools/lsan.supp suppresses Open MPI's own allocations as it does those of
// libmpi; a leak with a frame in the project's code is still reported.
//
// Built without sanitizers: ctest and the shells between it and atlas load it
// too.
#include <dlfcn.h>

extern "C" int dlclose(void* /*handle*/) { return 0; }
