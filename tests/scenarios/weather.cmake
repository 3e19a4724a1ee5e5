# Weather synthesis and quality-metric tests (issue 5). Included from tests/scenarios/CMakeLists.txt.
foreach(_t weather_fog_test weather_snow_test weather_preset_test weather_depth_test)
  seal_add_test(NAME ${_t} SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${_t}.cpp
    LIBS seal::scenarios LABELS unit TIMEOUT 120)
endforeach()
