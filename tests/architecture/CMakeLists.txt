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
