# atlas_sweep_config: SweepConfig, its TOML keys and their validation, the
# render settings, the grid and a cell in core's terms (cell_setup.h), and
# the result schema, which is here because the keys name its columns
# (layers.*, render.layers) and are checked against it as they are read.

# The default config is data/default.toml, compiled in as a string so that
# `atlas run` with no file is the documented default atlas.
set(default_config ${PROJECT_SOURCE_DIR}/data/default.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${default_config})
file(READ ${default_config} ATLAS_DEFAULT_CONFIG)
configure_file(default_config.cc.in ${CMAKE_CURRENT_BINARY_DIR}/default_config.cc @ONLY)

add_library(atlas_sweep_config STATIC config.cc grid.cc energy_axis.cc cell_setup.cc
  result_schema.cc
  ${CMAKE_CURRENT_BINARY_DIR}/default_config.cc)
# Position-independent, as atlas_core: the Python module links it.
set_target_properties(atlas_sweep_config PROPERTIES POSITION_INDEPENDENT_CODE ON)
atlas_include_root(atlas_sweep_config sweep/config)
target_link_libraries(atlas_sweep_config
  PUBLIC atlas_core atlas_figure_spec
  PRIVATE atlas_files tomlplusplus::tomlplusplus)
