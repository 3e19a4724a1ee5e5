# The agent tools: seal-rsu, seal-vehicle and seal-world (the agents and the closed-loop world,
# over DDS), seal-replay (plays a bag as the RSU), seal-replan (re-plans a vehicle bag) and seal-launch, which only
# orchestrates: it links the light seal::agents_config, and --as-needed keeps the shared
# libraries that static archive pulls in transitively (Fast DDS) off its load list.
foreach(tool rsu vehicle world replay)
  add_executable(seal-${tool} seal_${tool}.cpp)
  target_link_libraries(seal-${tool} PRIVATE seal::agents CLI11::CLI11 nlohmann_json::nlohmann_json)
  seal_set_warnings(seal-${tool})
endforeach()
add_executable(seal-replan seal_replan.cpp)
target_link_libraries(seal-replan PRIVATE seal::agents seal::model CLI11::CLI11)
seal_set_warnings(seal-replan)
add_executable(seal-launch seal_launch.cpp)
target_link_libraries(seal-launch PRIVATE seal::agents_config CLI11::CLI11 nlohmann_json::nlohmann_json)
target_link_options(seal-launch PRIVATE LINKER:--as-needed)
seal_set_warnings(seal-launch)
