# seal::model — SEAL planner in LibTorch. LibTorch and OpenSSL (checkpoint digests) are its only
# dependencies; any LibTorch works (Debian's CPU build, or a CUDA build given by
# -DTorch_DIR=.../share/cmake/Torch).
# Public headers are plain C++; torch is linked PRIVATE (link-only for consumers).
find_package(Torch REQUIRED)
find_package(OpenSSL REQUIRED)  # SHA-256 digest of checkpoints

seal_add_library(model
  SOURCES src/config.cpp src/text_tokenizer.cpp src/trajectory.cpp src/modules.cpp src/losses.cpp
          src/checkpoint.cpp src/trainer.cpp src/planner.cpp src/image_network.cpp
  PRIVATE ${TORCH_LIBRARIES} OpenSSL::Crypto)
target_include_directories(seal_model PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(seal_model PUBLIC cxx_std_20)
# torch/torch.h costs ~25 s per translation unit; one precompiled header serves all of them.
target_precompile_headers(seal_model PRIVATE <torch/torch.h> <torch/script.h>)

# For unit tests and benches that drive the LibTorch modules directly (private headers).
add_library(seal_model_internal INTERFACE)
add_library(seal::model_internal ALIAS seal_model_internal)
target_include_directories(seal_model_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(seal_model_internal INTERFACE seal_model ${TORCH_LIBRARIES})
