# seal-weather (issue 5): snow / fog sequences for an SPD dataset, with quality scoring.
# Included from tools/scenarios/CMakeLists.txt. seal::model supplies the TorchScript runner for
# --lpips-model / --fid-model / --seg-model (network_metrics.cpp itself includes no torch header).
add_executable(seal-weather ${CMAKE_CURRENT_SOURCE_DIR}/seal_weather.cpp ${CMAKE_CURRENT_SOURCE_DIR}/network_metrics.cpp)
target_link_libraries(seal-weather PRIVATE seal::scenarios seal::model CLI11::CLI11)
seal_set_warnings(seal-weather)
