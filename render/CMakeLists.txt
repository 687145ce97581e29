# atlas_render: off-screen GL context, text, colour maps, PNG, the atlas
# panels and the paper's figures. Knows nothing of the sweep: it reads the
# sweep's atlas.csv by its documented columns (SPEC §5). It uses atlas_core
# for the Milnor curvatures of Table A7.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
file(GLOB render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(render_sources)
  add_library(atlas_render STATIC ${render_sources})
  target_include_directories(atlas_render PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(atlas_render
    PUBLIC atlas_core
    PRIVATE PNG::PNG Freetype::Freetype PkgConfig::OSMESA nlohmann_json::nlohmann_json)
else()
  add_library(atlas_render INTERFACE)
endif()
