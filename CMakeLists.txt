cmake_minimum_required(VERSION 3.25)
project(seal_v2x VERSION 0.1.0 DESCRIPTION "Cooperative VLM driving planner over an impaired DDS link"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(SEAL_WERROR "Treat warnings as errors in project targets" OFF)
option(SEAL_MODEL_ONLY "Build only model/ and its tools (for a CUDA LibTorch given by Torch_DIR)" OFF)
option(SEAL_BUILD_TESTS "Build the test suite" ON)
# libFuzzer targets (tests/fuzz) and only the libraries they link, instrumented; needs clang
# (CC=clang CXX=clang++), no LibTorch. tools/fuzz.sh configures it in build-fuzz.
option(SEAL_FUZZ "Build only the libFuzzer targets of tests/fuzz (clang, ASan + UBSan)" OFF)
# Every target with AddressSanitizer + UBSan (cmake/SealSanitize.cmake); `make asan` configures it
# in build-asan and runs the unit and dds tests there.
option(SEAL_SANITIZE "Build every project target with ASan + UBSan" OFF)
# Every target with ThreadSanitizer instead (`make tsan`, build-tsan: the shim, DDS and agents
# tests).
option(SEAL_TSAN "Build every project target with ThreadSanitizer" OFF)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(SealTargets)
if(SEAL_SANITIZE OR SEAL_TSAN)
  include(SealSanitize)
endif()

if(SEAL_FUZZ)
  include(SealFuzz)
  return()
endif()

if(SEAL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

# LibTorch's imported targets are directory-scoped: find it here so that every directory whose
# targets link seal::model (static, torch link-only) sees them. Only model/ sources include it.
find_package(Torch REQUIRED)

if(SEAL_MODEL_ONLY)
  add_subdirectory(common)
  add_subdirectory(model)
  add_subdirectory(tools)
  if(SEAL_BUILD_TESTS)
    add_subdirectory(tests)
  endif()
  return()
endif()

add_subdirectory(common)
add_subdirectory(idl)
add_subdirectory(bag)
add_subdirectory(channel)
add_subdirectory(model)
add_subdirectory(perception)
add_subdirectory(geometry)
add_subdirectory(control)
add_subdirectory(metrics)
add_subdirectory(scenarios)
add_subdirectory(closedloop)
add_subdirectory(agents)
add_subdirectory(sweep)
add_subdirectory(tools)
if(SEAL_BUILD_TESTS)
  add_subdirectory(tests)
  seal_add_label_target(unit_dds_tests unit dds)
endif()
