# seal::perception: the RSU's pretrained COCO CenterNet (a TFJS graph model, installed by
# `make deps` into models/detector/) compiled to LibTorch, and its decoding into boxes.
# Public headers are plain C++; LibTorch, OpenSSL (model digests) and nlohmann-json are PRIVATE.
find_package(Torch REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(nlohmann_json REQUIRED)

seal_add_library(perception
  SOURCES src/tfjs_model.cpp src/network.cpp src/detector.cpp src/decode.cpp src/tracking.cpp
          src/evaluation.cpp src/objects.cpp
  PRIVATE ${TORCH_LIBRARIES} OpenSSL::Crypto nlohmann_json::nlohmann_json)
target_include_directories(seal_perception PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(seal_perception PUBLIC cxx_std_20)
# Only network.cpp and detector.cpp need torch; the header is precompiled once for both.
set_source_files_properties(src/tfjs_model.cpp src/decode.cpp src/tracking.cpp
                            src/evaluation.cpp src/objects.cpp
                            PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
target_precompile_headers(seal_perception PRIVATE <torch/torch.h>)

# For tests that read the TFJS model's parts directly (private, plain-C++ headers).
add_library(seal_perception_internal INTERFACE)
add_library(seal::perception_internal ALIAS seal_perception_internal)
target_include_directories(seal_perception_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(seal_perception_internal INTERFACE seal_perception nlohmann_json::nlohmann_json)
