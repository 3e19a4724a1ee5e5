# model unit tests (label unit). Plain-C++ parts and LibTorch parts are separate executables so
# only the latter pay for the torch headers (precompiled once).
seal_add_test(NAME model_plain_test
  SOURCES config_test.cpp text_tokenizer_test.cpp trajectory_test.cpp
  LIBS seal::model
  LABELS unit TIMEOUT 60)

seal_add_test(NAME model_torch_test
  SOURCES gmsaa_test.cpp losses_test.cpp checkpoint_test.cpp trainer_test.cpp planner_test.cpp
  LIBS seal::model_internal
  LABELS unit TIMEOUT 240)
target_precompile_headers(model_torch_test PRIVATE <torch/torch.h> <torch/script.h>)
