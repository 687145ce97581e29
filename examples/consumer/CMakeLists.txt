# A project outside Curvature Atlas that uses its installed core library:
#
#   cmake --install build --prefix /tmp/atlas-prefix
#   cmake -S examples/consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=/tmp/atlas-prefix
#   cmake --build /tmp/consumer && /tmp/consumer/kovalevskaya_drift
#
# CI builds and runs it against a temporary install (tests/package).
cmake_minimum_required(VERSION 3.25)
project(atlas_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(CurvatureAtlas 0.1 REQUIRED)

add_executable(kovalevskaya_drift kovalevskaya_drift.cc)
target_link_libraries(kovalevskaya_drift PRIVATE CurvatureAtlas::core)
