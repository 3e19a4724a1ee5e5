# perception tests (label unit). The model and TensorFlow.js come from `make deps`
# (deploy/fetch-detector.sh); no test reaches the network.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)

# Plain C++: float16 and base64 decoding, letterboxing, peak decoding on synthetic maps.
seal_add_test(NAME perception_decode_test
  SOURCES decode_test.cpp
  LIBS seal::perception_internal
  LABELS unit TIMEOUT 60)

# Ground projection and the tracker (hand-computed Kalman gain, sequences).
seal_add_test(NAME perception_tracking_test
  SOURCES tracking_test.cpp
  LIBS seal::perception
  LABELS unit TIMEOUT 60)

# Missing, truncated and corrupt model files (real copies of the installed ones, broken).
seal_add_test(NAME perception_model_files_test
  SOURCES model_files_test.cpp
  LIBS seal::perception seal::common
  LABELS unit TIMEOUT 120)

# Ours against TensorFlow.js (node tests/perception/tfjs/reference.js) on the same input.
seal_add_test(NAME perception_reference_test
  SOURCES reference_test.cpp
  LIBS seal::perception seal::common ${OpenCV_LIBS}
  LABELS unit TIMEOUT 300)
target_include_directories(perception_reference_test PRIVATE ${OpenCV_INCLUDE_DIRS})

# Scoring detections against labels (hand-computed IoU, matching order, Wilson intervals).
seal_add_test(NAME perception_evaluation_test
  SOURCES evaluation_test.cpp
  LIBS seal::perception
  LABELS unit TIMEOUT 60)

# seal-perceive on seal-gen worlds drawn as boxes and as detailed road users, tracks, generated
# hidden-hazard worlds; bad input.
find_package(nlohmann_json REQUIRED)
seal_add_test(NAME perception_perceive_tool_test
  SOURCES perceive_tool_test.cpp
  LIBS seal::common nlohmann_json::nlohmann_json
  LABELS unit TIMEOUT 180)
add_dependencies(perception_perceive_tool_test seal-gen seal-perceive)

# Detections to ground measurements; tracks scored against truth (hand-computed cases).
seal_add_test(NAME perception_objects_test
  SOURCES objects_test.cpp
  LIBS seal::perception
  LABELS unit TIMEOUT 60)
