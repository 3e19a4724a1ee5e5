// The SEAL planner (seal::model) as a closed-loop planner: at each planning tick it reads the
// episode's capture (both cameras, rendered at EpisodeOptions::camera_width x camera_height),
// resizes each view to the model's input size (INTER_AREA, as decode_rgb does for stored
// frames), describes the vehicle camera's view by seal-gen's rules (scene_facts.hpp) and plans.
// The vehicle-only arm (use_rsu false) gives the model no infrastructure view: it plans with its
// learned "missing" embedding, as the vehicle agent does when no RSU frame has arrived.
// Needs EpisodeOptions::visibility (the capture); without it every tick counts as invalid.
#pragma once

#include <cstdint>
#include <string>

#include "seal/closedloop/episode.hpp"

namespace seal::model {
class Planner;
}

namespace seal::closedloop {

struct ModelPlannerOptions {
  bool use_rsu = true;
  int scenario_label = 0;  // the worlds' weather as the model's label (closed-loop worlds: clear)
  std::uint64_t description_seed = 1;  // phrasing of the descriptions (seeded per tick)
};

// Per-arm figures, summed over the ticks the planner ran.
struct ModelPlannerStats {
  int plans = 0, errors = 0;
  std::string last_error;
  double prepare_ms = 0;  // resizing the views and describing the vehicle view
  double model_ms = 0;    // seal::model::Planner::plan (preprocess, inference, postprocess)
};

// `model` and `stats` must outlive the returned planner; one model per thread.
[[nodiscard]] Planner model_planner(seal::model::Planner& model, const ModelPlannerOptions& options,
                                    ModelPlannerStats* stats = nullptr);

}  // namespace seal::closedloop
