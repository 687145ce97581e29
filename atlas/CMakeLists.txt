# The command line: parses, validates, calls the libraries, prints.
file(GLOB atlas_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(atlas ${atlas_sources})
target_link_libraries(atlas PRIVATE atlas_core atlas_sweep
  CLI11::CLI11 nlohmann_json::nlohmann_json)
if(ATLAS_RENDER)
  target_link_libraries(atlas PRIVATE atlas_figures)
  target_compile_definitions(atlas PRIVATE ATLAS_WITH_RENDER=1)
endif()
target_compile_definitions(atlas PRIVATE ATLAS_VERSION="${PROJECT_VERSION}")
