# The layering, as the build states it: each library's link closure (what a
# program linking it also links, LINK_ONLY dependencies of static libraries
# included) is written at configure time, and a test per rule reads it. So a
# figure layer that starts linking OpenMP, or a config that links the result
# layer, fails a test instead of going unnoticed.

# The targets `target` links, directly or through others, into `out_var`.
function(atlas_link_closure target out_var)
  set(seen)
  set(queue ${target})
  while(queue)
    list(POP_FRONT queue current)
    if(NOT TARGET ${current})
      continue()
    endif()
    get_target_property(aliased ${current} ALIASED_TARGET)
    if(aliased)
      set(current ${aliased})
    endif()
    set(links)
    get_target_property(imported ${current} IMPORTED)
    if(NOT imported)
      get_target_property(direct ${current} LINK_LIBRARIES)
      if(direct)
        list(APPEND links ${direct})
      endif()
    endif()
    get_target_property(interface ${current} INTERFACE_LINK_LIBRARIES)
    if(interface)
      list(APPEND links ${interface})
    endif()
    foreach(link ${links})
      # A static library's private dependencies reach its users as
      # $<LINK_ONLY:name>; other generator expressions are not used here.
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" link "${link}")
      if(TARGET ${link} AND NOT link IN_LIST seen)
        list(APPEND seen ${link})
        list(APPEND queue ${link})
      endif()
    endforeach()
  endwhile()
  set(${out_var} ${seen} PARENT_SCOPE)
endfunction()

set(layered atlas_files atlas_figure_spec atlas_core atlas_sweep_config atlas_sweep_results atlas_sweep_evaluation
  atlas_sweep_engine)
if(TARGET atlas_figures)
  list(APPEND layered atlas_draw atlas_figures)
endif()
if(TARGET atlas_python)
  list(APPEND layered atlas_python)
endif()
set(closures ${CMAKE_CURRENT_BINARY_DIR}/link_closures.txt)
set(text "")
foreach(target ${layered})
  atlas_link_closure(${target} closure)
  list(JOIN closure " " closure)
  string(APPEND text "${target}: ${closure}\n")
endforeach()
file(WRITE ${closures} "${text}")

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Architecture.EachLibraryLinksOnlyTheLayersBelowIt
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/link_closure_test.py ${closures})
set_tests_properties(Architecture.EachLibraryLinksOnlyTheLayersBelowIt PROPERTIES LABELS architecture)
add_test(NAME Architecture.ThePageNamesOnlyPathsThatExist
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/docs_paths_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(Architecture.ThePageNamesOnlyPathsThatExist PROPERTIES LABELS architecture)

# The layering, as the compiler states it: each library has its own include
# root (cmake/include_roots.cmake), so one include up the layering fails to
# compile. Per library, wrong_way/<library>.cc includes one header of a
# layer above it, built (never by `all`) as an object library that links only
# that library; the test builds it and passes only on the compiler's "no
# such file" for that very header (GCC's or clang's words), so a failure for
# any other reason fails the test. right_way.cc, built the same way, is the
# control: the right-way includes compile, so the harness itself works.
set(wrong_way
  files atlas_files core/model.h
  figure_spec atlas_figure_spec sweep/config/config.h
  core atlas_core sweep/config/config.h
  sweep_config atlas_sweep_config sweep/results/result.h
  sweep_results atlas_sweep_results sweep/evaluation/cell.h
  sweep_evaluation atlas_sweep_evaluation sweep/engine/sweep.h
  sweep_engine atlas_sweep_engine atlas/command.h)
if(TARGET atlas_figures)
  list(APPEND wrong_way
    draw atlas_draw figures/panel.h
    figures atlas_figures sweep/engine/sweep.h)
endif()
while(wrong_way)
  list(POP_FRONT wrong_way name library header)
  add_library(wrong_way_${name} OBJECT EXCLUDE_FROM_ALL wrong_way/${name}.cc)
  target_link_libraries(wrong_way_${name} PRIVATE ${library})
  string(REPLACE "." "\\." quoted ${header})
  add_test(NAME Architecture.WrongWayIncludeDoesNotCompile.${name}
    COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target wrong_way_${name})
  set_tests_properties(Architecture.WrongWayIncludeDoesNotCompile.${name} PROPERTIES
    LABELS architecture RESOURCE_LOCK build_tree
    PASS_REGULAR_EXPRESSION "${quoted}: No such file or directory|'${quoted}' file not found")
endwhile()
add_library(right_way OBJECT EXCLUDE_FROM_ALL right_way.cc)
target_link_libraries(right_way PRIVATE atlas_sweep_evaluation)
add_test(NAME Architecture.RightWayIncludesCompile
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target right_way)
set_tests_properties(Architecture.RightWayIncludesCompile PROPERTIES
  LABELS architecture RESOURCE_LOCK build_tree)
