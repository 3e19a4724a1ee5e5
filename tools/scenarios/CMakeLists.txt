# scenarios tools: seal-gen (issue 4); seal-weather comes from weather.cmake (issue 5).
add_executable(seal-gen seal_gen.cpp)
find_package(JPEG REQUIRED)  # --bench's bare libjpeg-turbo decode baseline
target_link_libraries(seal-gen PRIVATE seal::scenarios CLI11::CLI11 JPEG::JPEG)
seal_set_warnings(seal-gen)
include(${CMAKE_CURRENT_SOURCE_DIR}/weather.cmake OPTIONAL)
