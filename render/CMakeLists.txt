# atlas_render: off-screen GL context, text, colour maps, PNG. Knows nothing
# of the sweep.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
file(GLOB render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(render_sources)
  add_library(atlas_render STATIC ${render_sources})
  target_include_directories(atlas_render PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(atlas_render PRIVATE PNG::PNG Freetype::Freetype PkgConfig::OSMESA)
else()
  add_library(atlas_render INTERFACE)
endif()
