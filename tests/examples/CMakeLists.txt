# Every header compiled on its own, then its usage examples
# (tools/header-examples): compiled, never run, so that an example naming a
# renamed symbol, or one its header does not provide, breaks the build. The
# names examples use without declaring them come from <folder>_givens.h.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# ROOT/FOLDER/*.h are the headers, included as "FOLDER/name.h".
function(atlas_header_examples root folder)  # ARGN: what the folder's headers need
  file(GLOB headers CONFIGURE_DEPENDS ${root}/${folder}/*.h)
  string(REPLACE "/" "_" target ${folder})
  string(REGEX REPLACE "/.*" "" top ${folder})  # sweep/config's givens are sweep's
  set(sources)
  foreach(header ${headers})
    get_filename_component(name ${header} NAME_WE)
    set(out ${CMAKE_CURRENT_BINARY_DIR}/${folder}/${name}.cc)
    add_custom_command(OUTPUT ${out}
      COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/header-examples ${out}
        tests/examples/${top}_givens.h ${root} ${header}
      DEPENDS ${header} ${PROJECT_SOURCE_DIR}/tools/header-examples VERBATIM)
    list(APPEND sources ${out})
  endforeach()
  add_library(${target}_header_examples OBJECT ${sources})
  target_link_libraries(${target}_header_examples PRIVATE ${ARGN})
  target_include_directories(${target}_header_examples PRIVATE ${PROJECT_SOURCE_DIR})
  # Examples show a result by naming it (`double mle = …;`) and fill only the
  # fields they are about; parsing is the point, not code generation.
  target_compile_options(${target}_header_examples PRIVATE -O0 -Wno-unused-variable
    -Wno-unused-but-set-variable -Wno-missing-field-initializers)
endfunction()

atlas_header_examples(${PROJECT_SOURCE_DIR} core atlas_core)
atlas_header_examples(${PROJECT_SOURCE_DIR} files atlas_files)
atlas_header_examples(${PROJECT_SOURCE_DIR} sweep/config atlas_sweep_config)
atlas_header_examples(${PROJECT_SOURCE_DIR} sweep/results atlas_sweep_results)
atlas_header_examples(${PROJECT_SOURCE_DIR} sweep/evaluation atlas_sweep_evaluation)
atlas_header_examples(${PROJECT_SOURCE_DIR} sweep/engine atlas_sweep_engine)
atlas_header_examples(${PROJECT_SOURCE_DIR} atlas atlas_sweep_engine CLI11::CLI11 nlohmann_json::nlohmann_json)
if(ATLAS_RENDER)
  atlas_header_examples(${PROJECT_SOURCE_DIR}/render draw atlas_draw)
  atlas_header_examples(${PROJECT_SOURCE_DIR}/render figures atlas_figures)
endif()
