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

# TorchScript image networks (ImageNetwork) and seal-weather's --lpips-model / --fid-model /
# --seg-model run end to end on TorchScript files the test writes.
find_package(nlohmann_json REQUIRED)
seal_add_test(NAME model_image_network_test
  SOURCES image_network_test.cpp
  LIBS seal::model_internal seal::common nlohmann_json::nlohmann_json
  LABELS unit TIMEOUT 240)
add_dependencies(model_image_network_test seal-gen seal-weather)

# Semantic pre-training targets from SPD folders (tools/model/spd_dataset); needs seal-gen.
if(TARGET seal_model_tools)
  seal_add_test(NAME model_dataset_test
    SOURCES dataset_test.cpp
    LIBS seal_model_tools seal::common
    LABELS unit TIMEOUT 120)
  add_dependencies(model_dataset_test seal-gen)
  # seal-train end to end on a YAML config (stage keys reach the model; bad values rejected).
  seal_add_test(NAME model_train_cli_test
    SOURCES train_cli_test.cpp
    LIBS seal::model seal::common nlohmann_json::nlohmann_json
    LABELS unit TIMEOUT 240)
  add_dependencies(model_train_cli_test seal-gen seal-train seal-eval seal-probe seal-weather)
  # seal-compare on seal-eval-format CSVs over a real seal-gen + seal-weather folder.
  seal_add_test(NAME model_compare_cli_test
    SOURCES compare_cli_test.cpp
    LIBS seal::scenarios seal::common nlohmann_json::nlohmann_json
    LABELS unit TIMEOUT 120)
  add_dependencies(model_compare_cli_test seal-gen seal-weather seal-compare)
endif()
