# scenarios tests (issue 4); weather tests come from weather.cmake (issue 5).
seal_add_test(NAME image_io_test SOURCES image_io_test.cpp LIBS seal::scenarios LABELS unit TIMEOUT 120)
seal_add_test(NAME spd_test SOURCES spd_test.cpp LIBS seal::scenarios LABELS unit TIMEOUT 120)
seal_add_test(NAME world_test SOURCES world_test.cpp LIBS seal::scenarios LABELS unit TIMEOUT 120)
seal_add_test(NAME renderer_test SOURCES renderer_test.cpp LIBS seal::scenarios LABELS unit TIMEOUT 120)
seal_add_test(NAME generator_test SOURCES generator_test.cpp LIBS seal::scenarios LABELS unit TIMEOUT 400)
include(${CMAKE_CURRENT_SOURCE_DIR}/weather.cmake OPTIONAL)
