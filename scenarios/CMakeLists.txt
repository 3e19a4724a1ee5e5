# seal::scenarios — world simulation, renderer, dataset generation and the SPD reader / writer.
# seal::weather — snow / fog synthesis for SPD datasets and the image-quality metrics that score
# it (sources in src/weather/, headers beside the others under include/seal/scenarios/).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs quality ml)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

seal_add_library(scenarios
  SOURCES
  src/image_io.cpp
  src/sample.cpp
  src/spd.cpp
  src/spd_json.cpp
  src/spd_writer.cpp
  src/world.cpp
  src/world_map.cpp
  src/world_spawn.cpp
  src/road_user_models.cpp
  src/expert_planner.cpp
  src/renderer.cpp
  src/description.cpp
  src/scene_facts.cpp
  src/generator.cpp
  PUBLIC seal::geometry opencv_core opencv_imgproc opencv_imgcodecs
  PRIVATE seal::common Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)

seal_add_library(weather
  SOURCES
  src/weather/weather.cpp
  src/weather/weather_internal.cpp
  src/weather/weather_preset.cpp
  src/weather/weather_depth.cpp
  src/weather/fog.cpp
  src/weather/snow.cpp
  src/weather/fade.cpp
  src/weather/brisque.cpp
  src/weather/composite.cpp
  src/weather/quality.cpp
  src/weather/weather_report.cpp
  src/weather/weather_run.cpp
  PUBLIC seal::scenarios seal::common opencv_core opencv_imgproc opencv_imgcodecs
  PRIVATE opencv_quality opencv_ml Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json)
# Data shipped with the source tree: presets and metric model files.
target_compile_definitions(seal_weather PRIVATE
  SEAL_WEATHER_PRESET_DIR="${CMAKE_CURRENT_SOURCE_DIR}/presets/weather"
  SEAL_WEATHER_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
seal_embed_text(seal_weather ${PROJECT_SOURCE_DIR}/schemas/weather-preset.schema.json weather_preset_schema)
