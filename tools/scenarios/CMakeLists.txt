# scenarios tools: seal-gen (issue 4); seal-weather comes from weather.cmake (issue 5).
add_executable(seal-gen seal_gen.cpp)
target_link_libraries(seal-gen PRIVATE seal::scenarios CLI11::CLI11)
seal_set_warnings(seal-gen)
include(${CMAKE_CURRENT_SOURCE_DIR}/weather.cmake OPTIONAL)
