# seal::sweep: sweep files, the point runner over seal-launch, analysis and reports (no DDS or
# LibTorch: the runner starts seal-launch as a child process). The thin seal-sweep main lives
# in tools/sweep; tests/sweep links this library directly.
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
seal_add_library(sweep
  SOURCES src/sweep_spec.cpp src/analysis.cpp src/results.cpp src/report.cpp src/runner.cpp
  PUBLIC seal::agents_config seal::channel seal::common nlohmann_json::nlohmann_json
  PRIVATE seal::metrics yaml-cpp)
seal_embed_text(seal_sweep ${PROJECT_SOURCE_DIR}/schemas/sweep.schema.json sweep_schema)
