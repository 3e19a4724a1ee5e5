# seal-sweep (issue 8): sweep files, the point runner over seal-launch, analysis and reports.
# seal::sweep is the tool's own library (so tests/sweep can link it); seal-sweep is the thin main.
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
add_library(seal_sweep STATIC
  src/sweep_spec.cpp
  src/analysis.cpp
  src/results.cpp
  src/report.cpp
  src/runner.cpp)
add_library(seal::sweep ALIAS seal_sweep)
target_include_directories(seal_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seal_sweep
  PUBLIC seal::agents seal::channel nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp)
seal_set_warnings(seal_sweep)

add_executable(seal-sweep seal_sweep.cpp)
target_link_libraries(seal-sweep PRIVATE seal::sweep CLI11::CLI11)
seal_set_warnings(seal-sweep)
