# libFuzzer targets (SEAL_FUZZ builds only, see cmake/SealFuzz.cmake): one per input the project
# parses from outside. tools/fuzz.sh runs them on the seeds in corpus/<target>/ (dict/<target>.dict
# where there is one).
find_package(nlohmann_json REQUIRED)
set(SEAL_FUZZ_TARGETS)

# seal_add_fuzzer(<name> <source> <libs...>): the executable fuzz_<name> in bin/.
function(seal_add_fuzzer name source)
  add_executable(fuzz_${name} ${source})
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,${SEAL_SANITIZERS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,${SEAL_SANITIZERS})
  target_compile_definitions(fuzz_${name} PRIVATE SEAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  seal_set_warnings(fuzz_${name})
  set(SEAL_FUZZ_TARGETS ${SEAL_FUZZ_TARGETS} fuzz_${name} PARENT_SCOPE)
endfunction()

seal_add_fuzzer(scenario scenario_fuzz.cpp seal::agents_config)
seal_add_fuzzer(sweep sweep_fuzz.cpp seal::sweep)
seal_add_fuzzer(link_profile link_profile_fuzz.cpp seal::channel)
seal_add_fuzzer(weather_preset weather_preset_fuzz.cpp seal::weather)
seal_add_fuzzer(closed_loop_config closed_loop_config_fuzz.cpp seal::closedloop_config)
seal_add_fuzzer(spd_json spd_json_fuzz.cpp seal::scenarios nlohmann_json::nlohmann_json)
seal_add_fuzzer(image image_fuzz.cpp seal::scenarios)
seal_add_fuzzer(wire wire_fuzz.cpp seal::agents_inbox)
seal_add_fuzzer(sweep_results sweep_results_fuzz.cpp seal::sweep)

# `cmake --build build-fuzz --target fuzz_all`: every fuzz target and only what they link.
add_custom_target(fuzz_all DEPENDS ${SEAL_FUZZ_TARGETS})

# The image and wire seeds (not a fuzz target: a plain main).
add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE seal::idl seal::scenarios)
seal_set_warnings(fuzz_make_seeds)
