# libFuzzer harnesses of the readers that take files users and disks hand
# us: the config reader and the tile reader. Built only in the sanitizer
# build by clang (`make fuzz`); each runs from the seeds in corpus/. The
# readers live in the sweep's config and results libraries, so those are
# instrumented for the fuzzers' coverage; core (the numerics, which would
# run slower) is not.
target_compile_options(atlas_sweep_config PRIVATE -fsanitize=fuzzer-no-link)
target_compile_options(atlas_sweep_results PRIVATE -fsanitize=fuzzer-no-link)
foreach(name config tile)
  add_executable(${name}_fuzzer ${name}_fuzzer.cc)
  target_link_libraries(${name}_fuzzer PRIVATE atlas_sweep_results atlas_files)
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
endforeach()
