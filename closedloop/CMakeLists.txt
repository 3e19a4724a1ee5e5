# seal::closedloop_config — closed-loop evaluation files and scenario blocks (no simulation:
# seal-launch's scenario reader links it).
# seal::closedloop — in-process lockstep closed-loop episodes: the world in the loop with the ego
# driven by seal::control along a planner's plans, camera visibility of road users, the
# vehicle's scene description, reference planners, episode worlds, the closed-loop metrics and
# the HTML replay.
# seal::closedloop_model — the SEAL planner (seal::model, LibTorch) as a closed-loop planner.
seal_add_library(closedloop_config
  SOURCES src/config.cpp
  PUBLIC seal::common)
seal_embed_text(seal_closedloop_config ${PROJECT_SOURCE_DIR}/schemas/closed-loop.schema.json closed_loop_schema)
if(SEAL_FUZZ)
  return()  # the fuzz targets parse configs only
endif()

seal_add_library(closedloop
  SOURCES src/episode.cpp src/planners.cpp src/sightings.cpp src/worlds.cpp src/describe.cpp
          src/evaluation.cpp src/replay.cpp src/safety.cpp
  PUBLIC seal::closedloop_config seal::control seal::scenarios seal::geometry seal::metrics
  PRIVATE seal::weather)

seal_add_library(closedloop_model
  SOURCES src/model_planner.cpp
  PUBLIC seal::closedloop
  PRIVATE seal::model)
