# Weather synthesis and quality-metric tests (issue 5). Included from tests/scenarios/CMakeLists.txt.
foreach(_t weather_fog_test weather_snow_test weather_preset_test weather_depth_test weather_run_test
        quality_fade_test quality_brisque_test quality_composite_test quality_standins_test)
  seal_add_test(NAME ${_t} SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${_t}.cpp
    LIBS seal::scenarios LABELS unit TIMEOUT 120)
endforeach()
find_package(nlohmann_json REQUIRED)
seal_add_test(NAME quality_networks_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/quality_networks_test.cpp
  LIBS seal::scenarios nlohmann_json::nlohmann_json LABELS unit TIMEOUT 120)
