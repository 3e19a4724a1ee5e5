# SEAL_FUZZ build: the libraries the fuzz targets of tests/fuzz parse with, instrumented for
# libFuzzer's coverage (-fsanitize=fuzzer-no-link) plus ASan and UBSan, and the targets linked
# with libFuzzer's main (-fsanitize=fuzzer). No LibTorch: component CMakeLists skip their
# model-dependent libraries when SEAL_FUZZ is on. UBSan reports abort, so libFuzzer sees them.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SEAL_FUZZ needs clang (configure with CC=clang CXX=clang++)")
endif()

# -O1 -g with assertions on: fast enough to fuzz, readable stacks.
set(CMAKE_C_FLAGS_RELEASE "-O1 -g")
set(CMAKE_CXX_FLAGS_RELEASE "-O1 -g")
set(SEAL_SANITIZERS address,undefined)
add_compile_options(-fsanitize=fuzzer-no-link,${SEAL_SANITIZERS} -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer)
add_link_options(-fsanitize=${SEAL_SANITIZERS})

add_subdirectory(common)
add_subdirectory(idl)
add_subdirectory(channel)
add_subdirectory(geometry)
add_subdirectory(metrics)
add_subdirectory(scenarios)
add_subdirectory(closedloop)
add_subdirectory(agents)
add_subdirectory(sweep)
add_subdirectory(tests/fuzz)
