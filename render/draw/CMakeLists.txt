# atlas_draw: a drawing layer that knows nothing of the atlas — a figure
# description (Drawing: primitives and text in points), text (FreeType),
# colour maps, and its backends: the GL raster for PNG (libpng) and cairo for
# PDF and SVG. The off-screen OpenGL context is one interface with two
# implementations, each chosen at build time here and at run time by
# GlBackend / ATLAS_GL_BACKEND:
#   OSMesa (libosmesa6-dev; Mesa removed it in 25.1) and
#   EGL surfaceless (EGL_MESA_platform_surfaceless; libegl-dev).
find_package(PkgConfig REQUIRED)
find_package(PNG 1.6 REQUIRED)
find_package(Freetype REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-pdf cairo-svg cairo-ft)
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
pkg_check_modules(EGL IMPORTED_TARGET egl)
option(ATLAS_GL_OSMESA "Build the OSMesa GL backend" ${OSMESA_FOUND})
option(ATLAS_GL_EGL "Build the EGL surfaceless GL backend" ${EGL_FOUND})
if(NOT ATLAS_GL_OSMESA AND NOT ATLAS_GL_EGL)
  message(FATAL_ERROR "ATLAS_RENDER needs a GL backend: install libegl-dev (EGL surfaceless) "
                      "or libosmesa6-dev (OSMesa), or configure with -DATLAS_RENDER=OFF")
endif()

file(GLOB draw_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER draw_sources EXCLUDE REGEX "/(osmesa|egl)_context\\.cc$")
add_library(atlas_draw STATIC ${draw_sources})
atlas_include_root(atlas_draw draw)
target_link_libraries(atlas_draw PUBLIC atlas_figure_spec
  PRIVATE atlas_files PNG::PNG Freetype::Freetype PkgConfig::CAIRO)
if(ATLAS_GL_OSMESA)
  if(NOT OSMESA_FOUND)
    message(FATAL_ERROR "ATLAS_GL_OSMESA=ON but pkg-config finds no osmesa (libosmesa6-dev)")
  endif()
  target_sources(atlas_draw PRIVATE osmesa_context.cc)
  target_link_libraries(atlas_draw PRIVATE PkgConfig::OSMESA)
  target_compile_definitions(atlas_draw PUBLIC ATLAS_WITH_OSMESA=1)
endif()
if(ATLAS_GL_EGL)
  if(NOT EGL_FOUND)
    message(FATAL_ERROR "ATLAS_GL_EGL=ON but pkg-config finds no egl (libegl-dev)")
  endif()
  target_sources(atlas_draw PRIVATE egl_context.cc)
  target_link_libraries(atlas_draw PRIVATE PkgConfig::EGL)
  target_compile_definitions(atlas_draw PUBLIC ATLAS_WITH_EGL=1)
endif()
