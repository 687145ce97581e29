# Each library's own include root, so that a library sees only its own
# headers and those of what it links, and a wrong-way include (core naming a
# sweep header, the drawing layer naming a figure) fails to compile.
#
# A header's include name is its library and its name ("core/model.h",
# "sweep/config/config.h", "draw/canvas.h"); its folder under the library only
# groups it by concept (core/model/model.h). The root is staged at configure
# time in the build tree, one symbolic link per header:
#
#   build/include/<target>/<name>/<header>.h          -> the source file (PUBLIC)
#   build/include-private/<target>/<name>/<header>.h  -> the source file (PRIVATE)
#
# and refreshed whenever the CONFIGURE_DEPENDS glob sees a header come, go
# or move. The private root holds the headers listed after PRIVATE and every
# *.inc: only the library's own sources reach them.
#
#   atlas_include_root(<target> <name> [PRIVATE <header file name>...])
#
# globs the headers under the calling folder (its subfolders included) and
# records them on the target: ATLAS_PUBLIC_ROOT and ATLAS_PRIVATE_ROOT (the
# two folders), ATLAS_PUBLIC_HEADERS (the staged links of the public headers,
# which tests/examples compiles one by one) and
# ATLAS_SOURCE_HEADERS (every *.h's source path, which cmake/package.cmake
# installs).
function(atlas_include_root target name)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "PRIVATE")
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h
    ${CMAKE_CURRENT_SOURCE_DIR}/*.inc)
  set(public_root ${CMAKE_BINARY_DIR}/include/${target})
  set(private_root ${CMAKE_BINARY_DIR}/include-private/${target})
  file(REMOVE_RECURSE ${public_root} ${private_root})
  set(staged_public)
  set(source_headers)
  set(has_private OFF)
  set(seen)
  foreach(source ${sources})
    get_filename_component(file_name ${source} NAME)
    if(file_name IN_LIST seen)
      message(FATAL_ERROR "${target}: two headers are named ${name}/${file_name}; "
                          "an include name must name one file")
    endif()
    list(APPEND seen ${file_name})
    if(file_name IN_LIST arg_PRIVATE OR file_name MATCHES "\\.inc$")
      set(root ${private_root})
      set(has_private ON)
    else()
      set(root ${public_root})
      list(APPEND staged_public ${root}/${name}/${file_name})
    endif()
    if(file_name MATCHES "\\.h$")
      list(APPEND source_headers ${source})
    endif()
    file(MAKE_DIRECTORY ${root}/${name})
    file(CREATE_LINK ${source} ${root}/${name}/${file_name} SYMBOLIC)
  endforeach()
  foreach(file_name ${arg_PRIVATE})
    if(NOT file_name IN_LIST seen)
      message(FATAL_ERROR "${target}: no header ${file_name} to keep private")
    endif()
  endforeach()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")  # headers only: its users' root alone
    target_include_directories(${target} INTERFACE $<BUILD_INTERFACE:${public_root}>)
  else()
    target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${public_root}>)
  endif()
  if(has_private)
    target_include_directories(${target} PRIVATE ${private_root})
  endif()
  set_target_properties(${target} PROPERTIES ATLAS_PUBLIC_ROOT ${public_root}
    ATLAS_PRIVATE_ROOT ${private_root} ATLAS_PUBLIC_HEADERS "${staged_public}"
    ATLAS_SOURCE_HEADERS "${source_headers}")
endfunction()
