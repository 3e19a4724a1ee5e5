# seal-weather (issue 5): snow / fog sequences for an SPD dataset, with quality scoring.
# Included from tools/scenarios/CMakeLists.txt.
add_executable(seal-weather ${CMAKE_CURRENT_SOURCE_DIR}/seal_weather.cpp)
target_link_libraries(seal-weather PRIVATE seal::scenarios CLI11::CLI11)
seal_set_warnings(seal-weather)
