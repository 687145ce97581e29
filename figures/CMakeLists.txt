# atlas_figures: the atlas's figures — the atlas panels and their grid, the
# paper's Figure 1 and Table A7, the orbit on the Poisson sphere, the control
# chart — composed with atlas_draw from the typed results of atlas_core and
# the verified, typed result and the config of atlas_sweep (sweep/result.h
# LoadResult; the sweep knows nothing of drawing).
file(GLOB figures_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(atlas_figures STATIC ${figures_sources})
target_include_directories(atlas_figures PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(atlas_figures
  PUBLIC atlas_draw atlas_core atlas_sweep
  PRIVATE nlohmann_json::nlohmann_json)
