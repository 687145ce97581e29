# atlas_core: the model, its invariants and curvature, the integrators, the
# indicators and the balanced families. Depends on no other folder. Exported
# as CurvatureAtlas::core (cmake/package.cmake); position-independent so that
# shared objects (the Python module, a consumer's plugin) can link it.
file(GLOB core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
file(GLOB core_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(atlas_core STATIC ${core_sources})
add_library(CurvatureAtlas::core ALIAS atlas_core)
target_sources(atlas_core PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}
  FILES ${core_headers})
set_target_properties(atlas_core PROPERTIES EXPORT_NAME core
  OUTPUT_NAME curvature_atlas_core POSITION_INDEPENDENT_CODE ON)
target_link_libraries(atlas_core
  PUBLIC Eigen3::Eigen
  PRIVATE Boost::headers Ceres::ceres nlohmann_json::nlohmann_json)
