# atlas_core: the model, its invariants and curvature, the integrators, the
# indicators and the balanced families. Depends on no other folder.
file(GLOB core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(atlas_core STATIC ${core_sources})
target_include_directories(atlas_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(atlas_core
  PUBLIC Eigen3::Eigen
  PRIVATE Boost::headers Ceres::ceres)
