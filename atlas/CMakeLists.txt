# The command line: parses, validates, calls the libraries, prints.
file(GLOB atlas_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(atlas ${atlas_sources})
# OpenMP: `atlas run` and `atlas plan` count the CPUs and threads (<omp.h>).
target_link_libraries(atlas PRIVATE atlas_core atlas_files atlas_sweep_engine
  CLI11::CLI11 nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
if(ATLAS_RENDER)
  target_link_libraries(atlas PRIVATE atlas_figures atlas_draw)
  target_compile_definitions(atlas PRIVATE ATLAS_WITH_RENDER=1)
endif()
target_compile_definitions(atlas PRIVATE ATLAS_VERSION="${PROJECT_VERSION}")

# The git commit, read at every build (cmake/GitVersion.cmake rewrites the
# file only when it changes, so an unchanged commit recompiles nothing).
set(git_commit_source ${CMAKE_CURRENT_BINARY_DIR}/git_commit.cc)
add_custom_target(atlas_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${git_commit_source}
          -P ${PROJECT_SOURCE_DIR}/cmake/GitVersion.cmake
  BYPRODUCTS ${git_commit_source}
  VERBATIM)
target_sources(atlas PRIVATE ${git_commit_source})
atlas_include_root(atlas atlas)
add_dependencies(atlas atlas_git_commit)
# Ceres logs through glog; main initialises it (quiet unless --verbose).
target_link_libraries(atlas PRIVATE glog::glog)
