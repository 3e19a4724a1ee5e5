# seal-bench-detector: latency of the RSU's CenterNet (Google Benchmark).
find_package(benchmark REQUIRED)
add_executable(seal-bench-detector seal_bench_detector.cpp)
target_link_libraries(seal-bench-detector PRIVATE seal::perception benchmark::benchmark)
target_compile_definitions(seal-bench-detector PRIVATE
  SEAL_DETECTOR_DIR="${PROJECT_SOURCE_DIR}/models/detector")
seal_set_warnings(seal-bench-detector)

# seal-perceive: the detector over an SPD folder, scored against its camera labels.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
find_package(nlohmann_json REQUIRED)
add_executable(seal-perceive seal_perceive.cpp hazard_lead.cpp)
target_link_libraries(seal-perceive PRIVATE seal::perception seal::scenarios seal::common
                      CLI11::CLI11 nlohmann_json::nlohmann_json ${OpenCV_LIBS})
target_include_directories(seal-perceive PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(seal-perceive PRIVATE
  SEAL_DETECTOR_DIR="${PROJECT_SOURCE_DIR}/models/detector")
seal_set_warnings(seal-perceive)
