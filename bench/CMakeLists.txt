# Google Benchmark executables; each compares against a baseline measured in
# the same binary.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
if(bench_sources)
  add_executable(atlas_bench ${bench_sources})
  target_link_libraries(atlas_bench PRIVATE atlas_core atlas_sweep Boost::headers benchmark::benchmark_main)
endif()
