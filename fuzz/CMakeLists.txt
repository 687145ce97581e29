# libFuzzer harnesses of the readers that take files users and disks hand
# us: the config reader and the tile reader. Built only in the sanitizer
# build by clang (`make fuzz`); each runs from the seeds in corpus/.
foreach(name config tile)
  add_executable(${name}_fuzzer ${name}_fuzzer.cc)
  target_link_libraries(${name}_fuzzer PRIVATE atlas_sweep)
  target_include_directories(${name}_fuzzer PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
endforeach()
