# Every header compiled on its own, then its usage examples
# (tools/header-examples): compiled, never run, so that an example naming a
# renamed symbol, or one its header does not provide, breaks the build. The
# names examples use without declaring them come from <folder>_givens.h.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# TARGET's public headers (ATLAS_PUBLIC_HEADERS: the links of its include
# root, cmake/include_roots.cmake), each included by its name ("core/model.h"),
# with tests/examples/GIVENS_givens.h.
function(atlas_header_examples target givens)  # ARGN: what the headers need
  get_target_property(headers ${target} ATLAS_PUBLIC_HEADERS)
  get_target_property(root ${target} ATLAS_PUBLIC_ROOT)
  set(sources)
  foreach(header ${headers})
    file(RELATIVE_PATH name ${root} ${header})
    string(REGEX REPLACE "\\.h$" ".cc" out ${CMAKE_CURRENT_BINARY_DIR}/${target}/${name})
    add_custom_command(OUTPUT ${out}
      COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/header-examples ${out}
        tests/examples/${givens}_givens.h ${root} ${header}
      DEPENDS ${header} ${PROJECT_SOURCE_DIR}/tools/header-examples VERBATIM)
    list(APPEND sources ${out})
  endforeach()
  add_library(${target}_header_examples OBJECT ${sources})
  target_link_libraries(${target}_header_examples PRIVATE ${ARGN})
  # The root's own headers (for the command line's, which no library exports),
  # and the source tree for the givens.
  target_include_directories(${target}_header_examples PRIVATE ${root} ${PROJECT_SOURCE_DIR})
  # Examples show a result by naming it (`double mle = …;`) and fill only the
  # fields they are about; parsing is the point, not code generation.
  target_compile_options(${target}_header_examples PRIVATE -O0 -Wno-unused-variable
    -Wno-unused-but-set-variable -Wno-missing-field-initializers)
endfunction()

atlas_header_examples(atlas_core core atlas_core)
atlas_header_examples(atlas_files files atlas_files)
atlas_header_examples(atlas_figure_spec figure_spec atlas_figure_spec)
atlas_header_examples(atlas_sweep_config sweep atlas_sweep_config)
atlas_header_examples(atlas_sweep_results sweep atlas_sweep_results)
atlas_header_examples(atlas_sweep_evaluation sweep atlas_sweep_evaluation)
atlas_header_examples(atlas_sweep_engine sweep atlas_sweep_engine)
atlas_header_examples(atlas atlas atlas_sweep_engine CLI11::CLI11 nlohmann_json::nlohmann_json)
if(ATLAS_RENDER)
  atlas_header_examples(atlas_draw draw atlas_draw)
  atlas_header_examples(atlas_figures figures atlas_figures)
endif()
