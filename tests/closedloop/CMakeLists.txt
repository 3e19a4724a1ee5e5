# Closed-loop tests: the world with an externally driven ego (seal::scenarios), lockstep
# episodes, the metrics, the evaluation files and the HTML replay (seal::closedloop) and
# seal-closedloop.
find_package(nlohmann_json REQUIRED)
seal_add_test(NAME closedloop_world_test SOURCES world_test.cpp LIBS seal::closedloop LABELS unit TIMEOUT 120)
seal_add_test(NAME closedloop_episode_test SOURCES episode_test.cpp LIBS seal::closedloop LABELS unit TIMEOUT 300)
seal_add_test(NAME closedloop_sightings_test SOURCES sightings_test.cpp LIBS seal::closedloop LABELS unit TIMEOUT 120)
seal_add_test(NAME closedloop_evaluation_test SOURCES evaluation_test.cpp LIBS seal::closedloop LABELS unit TIMEOUT 60)
seal_add_test(NAME closedloop_replay_test SOURCES replay_test.cpp
  LIBS seal::closedloop seal::common LABELS unit TIMEOUT 120)
seal_add_test(NAME closedloop_config_test SOURCES config_test.cpp LIBS seal::closedloop seal::common LABELS unit TIMEOUT 60)
seal_add_test(NAME closedloop_tool_test SOURCES tool_test.cpp
  LIBS seal::common nlohmann_json::nlohmann_json LABELS unit TIMEOUT 300)
add_dependencies(closedloop_tool_test seal-closedloop)
seal_add_test(NAME closedloop_safety_test SOURCES safety_test.cpp LIBS seal::closedloop LABELS unit TIMEOUT 60)
