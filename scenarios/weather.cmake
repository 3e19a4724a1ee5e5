# Weather synthesis and image-quality metrics (issue 5), added to seal_scenarios.
# Included at the end of scenarios/CMakeLists.txt.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs quality ml)
target_sources(seal_scenarios PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/weather/weather.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/weather/weather_internal.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/weather/weather_preset.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/weather/weather_depth.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/weather/fog.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/weather/snow.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/weather/fade.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/weather/brisque.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/weather/composite.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/weather/quality.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/weather/weather_report.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/weather/weather_run.cpp)
target_link_libraries(seal_scenarios PUBLIC opencv_core opencv_imgproc opencv_imgcodecs
  PRIVATE opencv_quality opencv_ml)
# Data shipped with the source tree: presets and metric model files.
target_compile_definitions(seal_scenarios PRIVATE
  SEAL_WEATHER_PRESET_DIR="${CMAKE_CURRENT_SOURCE_DIR}/presets/weather"
  SEAL_WEATHER_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
