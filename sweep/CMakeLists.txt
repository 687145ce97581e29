# The sweep, as four libraries, each depending only on those listed before it:
#   config      SweepConfig, its TOML keys and validation, the render settings,
#               the grid, a cell in core's terms, the result schema;
#   results     the tile and cell codecs, atlas.csv and atlas.nc written and
#               read, the result directory, LoadResult and VerifyResult;
#   evaluation  a cell's ensemble, a Poincaré section, an orbit's series:
#               no threads, no ranks, no scheduling;
#   engine      tiles scheduled over OpenMP threads and MPI ranks, progress,
#               stop signals, resume. Only the command line links it.
# The figures and the Python module link results and evaluation.

# atlas.nc is written with the netCDF C library (Debian libnetcdf-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(NETCDF REQUIRED IMPORTED_TARGET GLOBAL netcdf)

# The git commit of the source and how the binary was built, recorded in
# every result and orbit file (at configure time: `cmake -S . -B build`
# again after committing updates the commit).
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} rev-parse HEAD
  OUTPUT_VARIABLE ATLAS_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT ATLAS_GIT_COMMIT)
  set(ATLAS_GIT_COMMIT "unknown")
endif()
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
set(ATLAS_BUILD_DEFINITIONS
  ATLAS_COMPILER_ID="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  ATLAS_COMPILER_FLAGS="${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}} -Wall -Wextra -ffp-contract=off"
  ATLAS_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  ATLAS_GIT_COMMIT="${ATLAS_GIT_COMMIT}")

add_subdirectory(config)
add_subdirectory(results)
add_subdirectory(evaluation)
add_subdirectory(engine)
