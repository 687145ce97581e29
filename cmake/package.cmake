# `cmake --install build [--prefix DIR]` puts the atlas binary, the core
# library, its headers and a CMake package config in place, so that another
# project can say find_package(CurvatureAtlas) and link CurvatureAtlas::core
# (examples/consumer/ is such a project; tests/package builds it in CI).
include(CMakePackageConfigHelpers)

set(ATLAS_CMAKE_PACKAGE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/CurvatureAtlas)

install(TARGETS atlas_core EXPORT CurvatureAtlasTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
# core's headers go flat to include/curvature_atlas/core, from their source
# folders, under the names they are included by ("core/model.h"): every *.h
# of core's include roots (cmake/include_roots.cmake).
get_target_property(core_headers atlas_core ATLAS_SOURCE_HEADERS)
install(FILES ${core_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/curvature_atlas/core)
target_include_directories(atlas_core
  INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/curvature_atlas>)
install(TARGETS atlas RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT CurvatureAtlasTargets
  NAMESPACE CurvatureAtlas::
  DESTINATION ${ATLAS_CMAKE_PACKAGE_DIR})

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/CurvatureAtlasConfig.cmake.in
  ${CMAKE_BINARY_DIR}/CurvatureAtlasConfig.cmake
  INSTALL_DESTINATION ${ATLAS_CMAKE_PACKAGE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/CurvatureAtlasConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/CurvatureAtlasConfig.cmake
  ${CMAKE_BINARY_DIR}/CurvatureAtlasConfigVersion.cmake
  DESTINATION ${ATLAS_CMAKE_PACKAGE_DIR})
