cmake_minimum_required(VERSION 3.25)
project(curvature_atlas VERSION 0.1.0 LANGUAGES CXX)

# The folder layout is the architecture: core (model, integrators, indicators,
# balance) knows nothing of the sweep; the sweep knows nothing of GL;
# render/draw is a drawing layer that knows nothing of the atlas (canvas, text,
# colour maps, PNG/PDF/SVG backends); render/figures composes the atlas's
# figures from the typed results with it; atlas/ is the command line only.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(ATLAS_WERROR "Treat compiler warnings as errors (CI)" OFF)
# Tests and benchmarks need packages the program does not (GTest, Google
# Benchmark): AUTO builds them when their package is installed, ON requires
# it (`make test`, `make bench`), OFF never builds them.
set(ATLAS_TESTS AUTO CACHE STRING "Build the GoogleTest suites: AUTO, ON or OFF")
set(ATLAS_BENCHMARKS AUTO CACHE STRING "Build the Google Benchmark executables: AUTO, ON or OFF")
set_property(CACHE ATLAS_TESTS PROPERTY STRINGS AUTO ON OFF)
set_property(CACHE ATLAS_BENCHMARKS PROPERTY STRINGS AUTO ON OFF)
# Off: core, sweep, the CLI and their tests build without any GL, cairo,
# FreeType or libpng package; the commands that draw say so and fail.
option(ATLAS_RENDER "Draw the figures (render/)" ON)

# AddressSanitizer and UndefinedBehaviorSanitizer over everything built
# (`make test-sanitize`: a Debug build by clang in build-sanitize/). With
# clang the same build carries the libFuzzer harnesses of fuzz/.
option(ATLAS_SANITIZE "Build with AddressSanitizer and UBSan (and, with clang, the fuzzers)" OFF)

# Results must be bitwise reproducible across thread counts, ranks and
# resumes: no contraction into FMA, no fast-math, baseline ISA.
add_compile_options(-Wall -Wextra -ffp-contract=off)
if(ATLAS_WERROR)
  add_compile_options(-Werror)
endif()
if(ATLAS_SANITIZE)
  # -O1: ASan's advice, several times faster than -O0 with exact stacks;
  # line tables are all a report needs and compile a fifth faster than -g.
  # Eigen's own coefficient asserts off (ASan checks every access): with
  # them the numerical suites run a hundred times slower than Release.
  # Every UB finding is an error (no recover), so the test that meets it
  # fails; tools/ubsan-ignore.txt exempts checks inside third-party headers.
  set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all
                 -fno-omit-frame-pointer)
  add_compile_options(${sanitizers} -O1 -gline-tables-only
                      -fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/tools/ubsan-ignore.txt)
  add_compile_definitions(EIGEN_NO_DEBUG)
  add_link_options(${sanitizers})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(tomlplusplus 3.3 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(Threads REQUIRED)

find_package(MPI COMPONENTS CXX)
include(CMakeDependentOption)
cmake_dependent_option(ATLAS_MPI "Spread sweep tiles over MPI ranks" ON "MPI_CXX_FOUND" OFF)

# The Python module (python/): on when pybind11 and a Python with its headers
# are found. Debian's /usr/bin/python3 is the one with python3-numpy (a
# python3 earlier on PATH, e.g. pyenv's, may have no NumPy).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.10 CONFIG QUIET)
endif()
cmake_dependent_option(ATLAS_PYTHON_MODULE "Build the Python module curvature_atlas" ON
  "Python3_FOUND;pybind11_FOUND" OFF)

include(cmake/include_roots.cmake)  # atlas_include_root: each library's own include root
add_subdirectory(files)
add_subdirectory(render/figure_spec)  # names only: built without rendering too
add_subdirectory(core)
add_subdirectory(sweep)
if(ATLAS_RENDER)
  add_subdirectory(render)
endif()
add_subdirectory(atlas)
if(ATLAS_PYTHON_MODULE)
  add_subdirectory(python)
endif()
include(cmake/package.cmake)  # cmake --install: CurvatureAtlas::core and its config

# AUTO, ON or OFF (see above) → whether `package` is found and used.
function(atlas_optional_package switch package result)
  if(${switch} STREQUAL "OFF")
    set(found OFF)
  elseif(${switch} STREQUAL "ON")
    find_package(${package} REQUIRED)
    set(found ON)
  else()
    find_package(${package} QUIET)
    set(found ${${package}_FOUND})
    if(NOT found)
      message(STATUS "${package} not found: ${switch} is off (install it, or -D${switch}=ON)")
    endif()
  endif()
  set(${result} ${found} PARENT_SCOPE)
  # Recorded for the Makefile, which reconfigures `make test` only when needed.
  set(${switch}_ENABLED ${found} CACHE INTERNAL "")
endfunction()

atlas_optional_package(ATLAS_TESTS GTest tests_enabled)
if(tests_enabled)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ATLAS_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_subdirectory(fuzz)
endif()
atlas_optional_package(ATLAS_BENCHMARKS benchmark benchmarks_enabled)
if(benchmarks_enabled)
  add_subdirectory(bench)
endif()
