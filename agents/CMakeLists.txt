# seal::agents — DDS participant setup, scenario files, RSU and vehicle agents (issues 2, 7, 9).
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
add_library(seal_agents STATIC
  src/participant.cpp
  src/process.cpp
  src/scenario.cpp
  src/run.cpp
  src/rsu_agent.cpp
  src/vehicle_agent.cpp)
add_library(seal::agents ALIAS seal_agents)
target_include_directories(seal_agents PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seal_agents
  PUBLIC seal::idl seal::channel seal::scenarios seal::metrics fastrtps
  PRIVATE seal::model yaml-cpp OpenSSL::Crypto opencv_core opencv_imgproc nlohmann_json::nlohmann_json)
target_compile_definitions(seal_agents PRIVATE SEAL_VERSION="${PROJECT_VERSION}")
seal_set_warnings(seal_agents)
