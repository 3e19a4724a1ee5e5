# seal-bench-detector: latency of the RSU's CenterNet (Google Benchmark).
find_package(benchmark REQUIRED)
add_executable(seal-bench-detector seal_bench_detector.cpp)
target_link_libraries(seal-bench-detector PRIVATE seal::perception benchmark::benchmark)
target_compile_definitions(seal-bench-detector PRIVATE
  SEAL_DETECTOR_DIR="${PROJECT_SOURCE_DIR}/models/detector")
seal_set_warnings(seal-bench-detector)
