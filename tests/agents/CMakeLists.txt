find_package(nlohmann_json REQUIRED)
# Agents tests: scenario files, dataset preparation and the vehicle's policies (unit); the vehicle
# agent driven tick by tick and end-to-end runs through seal-launch (e2e).
seal_add_test(NAME agents_scenario_test SOURCES scenario_test.cpp LIBS seal::agents LABELS unit)
seal_add_test(NAME agents_cpm_check_test SOURCES cpm_check_test.cpp LIBS seal::agents LABELS unit)
target_compile_definitions(agents_scenario_test PRIVATE SEAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
seal_add_test(NAME agents_vehicle_policy_test SOURCES vehicle_policy_test.cpp LIBS seal::agents seal::model LABELS unit)
seal_add_test(NAME agents_recorder_test SOURCES recorder_test.cpp LIBS seal::agents seal::bag yaml-cpp LABELS unit)
seal_add_test(NAME agents_dataset_prep_test SOURCES dataset_prep_test.cpp LIBS seal::agents_config LABELS unit)
seal_add_test(NAME agents_vehicle_agent_test SOURCES vehicle_agent_test.cpp LIBS seal::agents seal::common LABELS e2e TIMEOUT 300)
target_compile_definitions(agents_vehicle_agent_test PRIVATE SEAL_BIN_DIR="${CMAKE_BINARY_DIR}/bin" SEAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(agents_vehicle_agent_test seal-gen)
seal_add_test(NAME agents_e2e_test SOURCES e2e_test.cpp LIBS seal::common seal::bag seal::idl nlohmann_json::nlohmann_json LABELS e2e TIMEOUT 600)
target_compile_definitions(agents_e2e_test PRIVATE SEAL_BIN_DIR="${CMAKE_BINARY_DIR}/bin" SEAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(agents_e2e_test seal-launch seal-rsu seal-vehicle seal-gen seal-weather seal-eval
  seal-replan seal-replay seal-train)
seal_add_test(NAME agents_closed_loop_e2e_test SOURCES closed_loop_e2e_test.cpp LIBS seal::common seal::bag seal::idl nlohmann_json::nlohmann_json LABELS e2e TIMEOUT 600)
target_compile_definitions(agents_closed_loop_e2e_test PRIVATE SEAL_BIN_DIR="${CMAKE_BINARY_DIR}/bin" SEAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(agents_closed_loop_e2e_test seal-launch seal-rsu seal-vehicle seal-world seal-replan
  seal-replay)
