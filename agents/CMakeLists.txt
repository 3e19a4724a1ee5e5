# seal::agents_config — what a launcher needs without DDS, LibTorch or OpenCV: scenario files,
# deployment checks (addresses, DDS Security files), dataset preparation and run records.
# seal-launch links only this.
# seal::agents — the DDS participant setup and the RSU and vehicle agents on top of it, and the
# closed-loop world, RSU and vehicle processes, and the recorder of their bags (seal::bag).
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenSSL REQUIRED)

seal_add_library(agents_config
  SOURCES src/scenario.cpp src/deployment.cpp src/security_check.cpp src/dataset_prep.cpp
          src/run_files.cpp
  PUBLIC seal::common seal::channel seal::closedloop_config
  PRIVATE yaml-cpp OpenSSL::Crypto)
target_compile_definitions(seal_agents_config PRIVATE SEAL_VERSION="${PROJECT_VERSION}")
seal_embed_text(seal_agents_config ${PROJECT_SOURCE_DIR}/schemas/scenario.schema.json scenario_schema)

if(SEAL_FUZZ)
  # The vehicle's frame decoding (decode_infra_frame) without the agents' DDS and LibTorch parts.
  seal_add_library(agents_inbox SOURCES src/infra_inbox.cpp src/cpm_check.cpp
    PUBLIC seal::agents_config seal::idl seal::scenarios)
  return()
endif()

seal_add_library(agents
  SOURCES src/participant.cpp src/run.cpp src/infra_inbox.cpp src/rsu_agent.cpp src/vehicle_agent.cpp src/tick_planner.cpp
          src/replan.cpp src/bag_replay.cpp
          src/closed_loop_world.cpp src/closed_loop_vehicle.cpp src/closed_loop_planner.cpp
          src/closed_loop_rsu.cpp src/cpm_check.cpp
          src/recorder.cpp
  PUBLIC seal::agents_config seal::idl seal::channel seal::scenarios seal::metrics seal::closedloop
         fastrtps
  PRIVATE seal::model seal::bag nlohmann_json::nlohmann_json)
