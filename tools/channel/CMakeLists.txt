# seal-bandwidth (analytic model CLI) and seal-channel-bench (two-process DDS measurement).
find_package(nlohmann_json REQUIRED)

add_executable(seal-bandwidth seal_bandwidth.cpp)
target_link_libraries(seal-bandwidth PRIVATE seal::channel CLI11::CLI11 nlohmann_json::nlohmann_json)
seal_set_warnings(seal-bandwidth)

add_executable(seal-channel-bench seal_channel_bench.cpp)
target_link_libraries(seal-channel-bench PRIVATE seal::channel seal::idl CLI11::CLI11
  nlohmann_json::nlohmann_json)
seal_set_warnings(seal-channel-bench)
