# atlas_sweep_engine: a sweep run: tiles scheduled over OpenMP threads and
# MPI ranks, checkpoints, resume, progress and stop signals, the manifest.
# Only the command line (and the tests and benchmarks of a run) link it.
add_library(atlas_sweep_engine STATIC sweep.cc mpi_world.cc progress.cc stop_signal.cc)
atlas_include_root(atlas_sweep_engine sweep/engine)
# Ceres: the manifest records its version (<ceres/version.h>).
target_link_libraries(atlas_sweep_engine
  PUBLIC atlas_sweep_evaluation
  PRIVATE atlas_core atlas_files tomlplusplus::tomlplusplus OpenMP::OpenMP_CXX Boost::headers
          Ceres::ceres)
# The manifest records how the binary was built.
target_compile_definitions(atlas_sweep_engine PRIVATE ${ATLAS_BUILD_DEFINITIONS})
if(ATLAS_MPI)
  target_link_libraries(atlas_sweep_engine PRIVATE MPI::MPI_CXX)
  target_compile_definitions(atlas_sweep_engine PRIVATE ATLAS_WITH_MPI=1)
endif()
