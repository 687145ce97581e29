# atlas_sweep_evaluation: one cell's ensemble of orbits and its summary with
# intervals, one body over a range of energies, a Poincaré section, an
# orbit's time series. Each is a pure function of its config and cell, on
# the calling thread: no OpenMP, no MPI.
add_library(atlas_sweep_evaluation STATIC cell.cc section.cc orbit_series.cc intervals.cc
  onset.cc profile.cc)
set_target_properties(atlas_sweep_evaluation PROPERTIES POSITION_INDEPENDENT_CODE ON)
atlas_include_root(atlas_sweep_evaluation sweep/evaluation)
target_link_libraries(atlas_sweep_evaluation
  PUBLIC atlas_sweep_results atlas_core
  PRIVATE atlas_files nlohmann_json::nlohmann_json PkgConfig::NETCDF)
# Section and orbit files record how the binary was built.
target_compile_definitions(atlas_sweep_evaluation PRIVATE ${ATLAS_BUILD_DEFINITIONS})
