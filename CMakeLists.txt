cmake_minimum_required(VERSION 3.25)
project(rigcook VERSION 0.1.0 LANGUAGES C CXX)

# rigcook: clones a reference character's rig onto static meshes at import time
# and cooks Draco-compressed skinned glTF. Build order: runtime -> importer ->
# plugins -> sample_project -> tests.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RIGCOOK_BUILD_TESTS "Build the GoogleTest suites" ON)
option(RIGCOOK_BUILD_BENCHMARKS "Build the benchmarks in bench/" ON)
option(RIGCOOK_BUILD_SAMPLE "Build the sample project" ON)
set(RIGCOOK_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
option(RIGCOOK_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; see scripts/fuzz.sh)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Everything that runs lands in one folder so the CLI finds its plugins beside itself.
set(RIGCOOK_OUTPUT_DIR "${CMAKE_BINARY_DIR}/bin")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${RIGCOOK_OUTPUT_DIR}")
set(RIGCOOK_PLUGIN_OUTPUT_DIR "${RIGCOOK_OUTPUT_DIR}/plugins")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(RigcookWarnings)
include(RigcookPlugin)
include(RigcookRuntimeLinks)
include(RigcookCook)

find_package(TinyGLTF REQUIRED)
find_package(draco REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(assimp 5 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(CLI11 REQUIRED)
find_package(embree 3 REQUIRED)
find_package(nanoflann REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED)

add_subdirectory(runtime)
add_subdirectory(importer)
add_subdirectory(plugins)

# The sample's procedural characters also feed the tests and benchmarks, and
# the tests run its crowd, so it comes before them.
if(RIGCOOK_BUILD_SAMPLE OR RIGCOOK_BUILD_TESTS OR RIGCOOK_BUILD_BENCHMARKS)
  add_subdirectory(sample_project)
endif()
if(RIGCOOK_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RIGCOOK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(RIGCOOK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RIGCOOK_FUZZ needs clang (libFuzzer): configure with CXX=clang++ CC=clang")
  endif()
  add_subdirectory(tests/fuzz)
endif()

# Cook time and run time stay apart: nothing that plays cooked files may link
# the importer, the plugins, Eigen or OpenMesh.
rigcook_check_runtime_links(rigcook_runtime)
if(TARGET rigcook-crowd)
  rigcook_check_runtime_links(rigcook-crowd)
endif()
