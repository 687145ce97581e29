# Google Benchmark executables; each compares against a baseline measured in
# the same binary.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
if(bench_sources)
  add_executable(atlas_bench ${bench_sources})
  target_link_libraries(atlas_bench PRIVATE atlas_core atlas_sweep_engine Boost::headers benchmark::benchmark_main)
  target_compile_definitions(atlas_bench PRIVATE ATLAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The RQA benchmark's baseline is the tests' oracle, tests/core/rqa_oracle.h
  # (a header: built here without GTest).
  target_include_directories(atlas_bench PRIVATE ${PROJECT_SOURCE_DIR})
endif()

# The RQA study (docs/rqa-study.md): labels orbits of the atlas by long MLE /
# MEGNO runs and scores every candidate recurrence measure against them.
add_executable(rqa_study rqa_study.cc)
target_link_libraries(rqa_study PRIVATE atlas_core atlas_sweep_evaluation CLI11::CLI11 OpenMP::OpenMP_CXX)

# The integrator study (docs/integrator-study.md): energy and Casimir errors
# of every method against cost, and the sweep's labels at each candidate
# against a fine reference (McNemar's test against the config's current one).
add_executable(integrator_study integrator_study.cc)
target_link_libraries(integrator_study PRIVATE atlas_core atlas_sweep_evaluation CLI11::CLI11 OpenMP::OpenMP_CXX)
