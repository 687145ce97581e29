# One GoogleTest executable per library folder, mirroring the source layout.
find_package(GTest REQUIRED)
include(GoogleTest)

function(atlas_test_suite name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*_test.cc)
  if(NOT sources)
    return()
  endif()
  add_executable(${name}_tests ${sources})
  target_link_libraries(${name}_tests PRIVATE ${ARGN} GTest::gtest_main)
  target_include_directories(${name}_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name}_tests PRIVATE
    ATLAS_BINARY="$<TARGET_FILE:atlas>" ATLAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name}_tests atlas)  # the command-line tests run the binary
  gtest_discover_tests(${name}_tests DISCOVERY_TIMEOUT 60)
endfunction()

atlas_test_suite(core atlas_core Ceres::ceres Boost::headers)
atlas_test_suite(sweep atlas_sweep)
atlas_test_suite(render atlas_render)
atlas_test_suite(atlas nlohmann_json::nlohmann_json)
