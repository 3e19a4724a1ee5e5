# seal::closedloop — in-process lockstep closed-loop episodes: the world in the loop with the ego
# driven by seal::control along a planner's plans, camera visibility of road users, reference
# planners, episode worlds, evaluation files and the closed-loop metrics.
# seal::closedloop_model — the SEAL planner (seal::model, LibTorch) as a closed-loop planner.
seal_add_library(closedloop
  SOURCES src/episode.cpp src/planners.cpp src/sightings.cpp src/worlds.cpp src/config.cpp
          src/evaluation.cpp src/replay.cpp
  PUBLIC seal::control seal::scenarios seal::geometry seal::metrics
  PRIVATE seal::common)
seal_embed_text(seal_closedloop ${PROJECT_SOURCE_DIR}/schemas/closed-loop.schema.json closed_loop_schema)

seal_add_library(closedloop_model
  SOURCES src/model_planner.cpp
  PUBLIC seal::closedloop
  PRIVATE seal::model)
