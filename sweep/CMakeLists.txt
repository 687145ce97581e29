# atlas_sweep: config, grid, tiles, scheduling, checkpoints, MPI.
file(GLOB sweep_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(sweep_sources)
  add_library(atlas_sweep STATIC ${sweep_sources})
  target_link_libraries(atlas_sweep
    PUBLIC atlas_core nlohmann_json::nlohmann_json
    PRIVATE tomlplusplus::tomlplusplus OpenMP::OpenMP_CXX)
  if(ATLAS_MPI)
    target_link_libraries(atlas_sweep PRIVATE MPI::MPI_CXX)
    target_compile_definitions(atlas_sweep PRIVATE ATLAS_WITH_MPI=1)
  endif()
else()
  add_library(atlas_sweep INTERFACE)
  target_link_libraries(atlas_sweep INTERFACE atlas_core)
endif()
