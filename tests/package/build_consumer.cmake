# The C++ package, end to end: `cmake --install` this build into a scratch
# prefix, configure and build examples/consumer against it with
# find_package(CurvatureAtlas), and run the result (which exits non-zero if
# the Kovalevskaya integrals drift). Run by ctest as
#   cmake -DBUILD_DIR=… -DCONSUMER_SOURCE=… -DWORK_DIR=… -DCXX_COMPILER=… [-DLAUNCHER=…] -P this
foreach(var BUILD_DIR CONSUMER_SOURCE WORK_DIR CXX_COMPILER)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "build_consumer.cmake: -D${var}=… is required")
  endif()
endforeach()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "${command}\nexited with ${status}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()

set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/consumer)
file(REMOVE_RECURSE ${WORK_DIR})
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

# Only the installed prefix may satisfy find_package(CurvatureAtlas): the
# build tree is not registered anywhere (no export(PACKAGE)), and the
# package registry is off.
set(launcher_flag)
if(LAUNCHER)
  set(launcher_flag -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE} -B ${consumer_build} -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} ${launcher_flag} -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
run(${CMAKE_COMMAND} --build ${consumer_build})
run(${consumer_build}/kovalevskaya_drift)
