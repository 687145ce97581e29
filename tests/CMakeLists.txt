# One GoogleTest executable per library folder, mirroring the source layout.
# Only the command-line suite (tests/atlas) runs the atlas binary and depends
# on it; the library suites build and run without it.
include(GoogleTest)

function(atlas_test_suite name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*_test.cc)
  if(NOT sources)
    return()
  endif()
  add_executable(${name}_tests ${sources})
  target_link_libraries(${name}_tests PRIVATE ${ARGN} GTest::gtest_main)
  target_include_directories(${name}_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name}_tests PRIVATE ATLAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Labelled by suite, so that `make test-sanitize` runs only the suites it builds.
  # The timeout is only a backstop: a test that blocks (a FIFO opened without
  # O_NONBLOCK) fails after 15 minutes instead of holding CI for ever; the
  # longest (the fault tests under a loaded 2-core CI) take about a minute.
  # The BoundedWork tests are discovered on their own, with their own.
  gtest_discover_tests(${name}_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-BoundedWork.*"
    PROPERTIES LABELS ${name} TIMEOUT 900)
  # Refusals that must come before any step: a few seconds in all. Their
  # TIMEOUT is only a backstop; each case asserts its own promptness.
  gtest_discover_tests(${name}_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "BoundedWork.*"
    PROPERTIES LABELS ${name} TIMEOUT 30)
endfunction()

atlas_test_suite(core atlas_core Ceres::ceres Boost::headers)
# The lanes' white-box test reads the batch's internals (core/batch_internal.h),
# which core keeps in its private include root.
target_include_directories(core_tests PRIVATE $<TARGET_PROPERTY:atlas_core,ATLAS_PRIVATE_ROOT>)
atlas_test_suite(figure_spec atlas_figure_spec)
atlas_test_suite(sweep atlas_sweep_engine atlas_files PkgConfig::NETCDF)
if(ATLAS_RENDER)
  atlas_test_suite(draw atlas_draw atlas_files)
  atlas_test_suite(figures atlas_figures atlas_sweep_engine)
endif()
atlas_test_suite(atlas nlohmann_json::nlohmann_json atlas_sweep_engine atlas_files)
add_subdirectory(examples)
add_subdirectory(architecture)
# The fault suite's full disk where no tmpfs can be mounted (LD_PRELOAD).
add_library(full_disk_shim MODULE atlas/full_disk_shim.cc)
target_link_libraries(full_disk_shim PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(atlas_tests PRIVATE ATLAS_BINARY="$<TARGET_FILE:atlas>"
  ATLAS_WITH_RENDER=$<BOOL:${ATLAS_RENDER}>
  ATLAS_FULL_DISK_SHIM="$<TARGET_FILE:full_disk_shim>")
add_dependencies(atlas_tests atlas full_disk_shim)
if(ATLAS_SANITIZE)
  add_library(keep_modules_shim MODULE atlas/keep_modules_shim.cc)
  set_property(TARGET keep_modules_shim PROPERTY COMPILE_OPTIONS -O1)
  set_property(TARGET keep_modules_shim PROPERTY LINK_OPTIONS "")
endif()

# The C++ package: install into a scratch prefix, build examples/consumer
# against it and run it (tests/package/build_consumer.cmake).
add_test(NAME Package.ConsumerBuildsAgainstInstall
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
    -DCONSUMER_SOURCE=${PROJECT_SOURCE_DIR}/examples/consumer
    -DWORK_DIR=${CMAKE_BINARY_DIR}/package-test -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/package/build_consumer.cmake)

# atlas.nc read as a user reads it: xarray (Debian python3-xarray and
# python3-netcdf4, for /usr/bin/python3) against atlas.csv, on a small sweep.
set(ATLAS_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with xarray, netCDF4 and PyYAML (Debian's)")
add_test(NAME AtlasNc.XarrayReadsTheValuesOfTheCsv
  COMMAND ${CMAKE_COMMAND} -E env ATLAS=$<TARGET_FILE:atlas> PYTHON=${ATLAS_PYTHON}
    bash ${PROJECT_SOURCE_DIR}/tests/atlas/check_atlas_nc.sh ${CMAKE_CURRENT_BINARY_DIR}/atlas-nc-check)

# atlas orbit --output read as a user reads it: xarray against the CSV and
# against the JSON of the same run (tools/check_orbit_output.py).
add_test(NAME AtlasOrbit.OutputReadByXarrayMatchesCsvAndJson
  COMMAND ${ATLAS_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_orbit_output.py $<TARGET_FILE:atlas>
    ${CMAKE_CURRENT_BINARY_DIR}/orbit-output-check)

# atlas section --output read by xarray: against the CSV and atlas orbit.
add_test(NAME AtlasSection.OutputReadByXarrayMatchesCsvAndAtlasOrbit
  COMMAND ${ATLAS_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_section_output.py
    $<TARGET_FILE:atlas> ${CMAKE_CURRENT_BINARY_DIR}/section-output-check)

# atlas profile of a cell against the atlas.csv rows of an energy run, and
# its --output read by xarray against its JSON.
add_test(NAME AtlasProfile.IsTheRunsCellAndItsNetcdfIsTheJson
  COMMAND ${ATLAS_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_profile_output.py
    $<TARGET_FILE:atlas> ${CMAKE_CURRENT_BINARY_DIR}/profile-output-check)

# The Python module against the commands (tests/python): the same bits as
# atlas orbit, atlas section, atlas balance and atlas run, from the build tree.
if(ATLAS_PYTHON_MODULE)
  add_test(NAME Python.ModuleReproducesTheCommands
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python
      ATLAS=$<TARGET_FILE:atlas> ${Python3_EXECUTABLE} -m unittest discover -v
      -s ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.ModuleReproducesTheCommands PROPERTIES TIMEOUT 300)
  # Installed into a scratch prefix and imported from there; the example
  # and the README's session run against that copy.
  add_test(NAME Python.InstalledPackageRunsTheExampleAndTheReadmeSession
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/installed_package.sh ${CMAKE_BINARY_DIR}
      ${CMAKE_BINARY_DIR}/python-install-test ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR})
  # Both install this build: one at a time (install_manifest.txt is shared).
  set_tests_properties(Python.InstalledPackageRunsTheExampleAndTheReadmeSession
    Package.ConsumerBuildsAgainstInstall PROPERTIES RESOURCE_LOCK cmake_install)
endif()

# The build's own scripts and the files a user cites.
add_test(NAME Tools.GitVersionDegradesWithoutGit
  COMMAND ${CMAKE_COMMAND} -DSCRIPT=${PROJECT_SOURCE_DIR}/cmake/GitVersion.cmake
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/git_version_test
          -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/git_version_test.cmake)
# CITATION.cff: every key against its CFF 1.2.0 type, this version, the paper.
add_test(NAME Tools.CitationIsCff120AndCitesThisVersionAndThePaper
  COMMAND ${ATLAS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/citation_test.py
          ${PROJECT_SOURCE_DIR}/CITATION.cff ${PROJECT_VERSION})
# tools/header-examples, which tests/examples/ compiles every header's examples with.
add_test(NAME Tools.HeaderExamplesAreTheBlocksThatNameAtlas
  COMMAND ${ATLAS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/header_examples_test.py
          ${PROJECT_SOURCE_DIR}/tools/header-examples)
# The Slurm job-array example, run with SLURM_* set and srun/scontrol stubbed.
add_test(NAME Cluster.SlurmArrayScriptShardsRequeuesAndResumes
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/atlas_array_test.sh $<TARGET_FILE:atlas>
          ${PROJECT_SOURCE_DIR})
