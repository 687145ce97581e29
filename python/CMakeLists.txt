# The Python package curvature_atlas: the compiled module _core (pybind11,
# python/module.cc) over atlas_core and the sweep's results and evaluation libraries, and the pure-Python
# curvature_atlas/__init__.py. The build tree holds an importable copy,
#
#   PYTHONPATH=build/python /usr/bin/python3 -c "import curvature_atlas"
#
# and `cmake --install` puts the package under the prefix in
# lib/python3.X/dist-packages (for the prefix /usr/local on the path of
# Debian's python3; elsewhere set PYTHONPATH, or ATLAS_PYTHON_INSTALL_DIR).
pybind11_add_module(atlas_python MODULE module.cc)
set_target_properties(atlas_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/curvature_atlas)
target_link_libraries(atlas_python PRIVATE atlas_core atlas_sweep_config atlas_sweep_results
  atlas_sweep_evaluation)
target_compile_definitions(atlas_python PRIVATE ATLAS_VERSION="${PROJECT_VERSION}")

set(package_sources ${CMAKE_CURRENT_SOURCE_DIR}/curvature_atlas/__init__.py)
foreach(source ${package_sources})
  get_filename_component(name ${source} NAME)
  configure_file(${source} ${CMAKE_BINARY_DIR}/python/curvature_atlas/${name} COPYONLY)
endforeach()

if(NOT ATLAS_PYTHON_INSTALL_DIR)
  set(ATLAS_PYTHON_INSTALL_DIR
    lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
endif()
set(ATLAS_PYTHON_INSTALL_DIR ${ATLAS_PYTHON_INSTALL_DIR} CACHE PATH
  "Where cmake --install puts the curvature_atlas package (relative: under the prefix)")
install(TARGETS atlas_python LIBRARY DESTINATION ${ATLAS_PYTHON_INSTALL_DIR}/curvature_atlas)
install(FILES ${package_sources} DESTINATION ${ATLAS_PYTHON_INSTALL_DIR}/curvature_atlas)
