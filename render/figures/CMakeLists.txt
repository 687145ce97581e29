# atlas_figures: the atlas's figures — the atlas panels and their grid, the
# paper's Figure 1 and Table A7, the orbit on the Poisson sphere, the control
# chart — composed with atlas_draw from the typed results of atlas_core, the
# verified, typed result and its config (atlas_sweep_results: LoadResult in
# sweep/results/result.h) and a section's result (atlas_sweep_evaluation).
# It runs nothing: the command line runs a sweep and hands over the result,
# so the figures link neither OpenMP nor MPI (tests/architecture checks it).
# The sweep knows nothing of drawing.
file(GLOB figures_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(atlas_figures STATIC ${figures_sources})
atlas_include_root(atlas_figures figures)
target_link_libraries(atlas_figures
  PUBLIC atlas_draw atlas_core atlas_sweep_results atlas_sweep_evaluation
  PRIVATE atlas_files nlohmann_json::nlohmann_json)
