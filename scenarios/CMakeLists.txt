# seal::scenarios — world simulation, renderer, weather, SPD IO (issues 4, 5).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

add_library(seal_scenarios STATIC
  src/image_io.cpp
  src/sample.cpp
  src/spd.cpp
  src/spd_json.cpp
  src/spd_writer.cpp
  src/world.cpp
  src/renderer.cpp
  src/description.cpp
  src/generator.cpp)
add_library(seal::scenarios ALIAS seal_scenarios)
target_include_directories(seal_scenarios PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seal_scenarios
  PUBLIC seal::metrics ${OpenCV_LIBS}
  PRIVATE Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
seal_set_warnings(seal_scenarios)
# Weather synthesis and quality metrics (issue 5) add their sources here.
include(${CMAKE_CURRENT_SOURCE_DIR}/weather.cmake OPTIONAL)
