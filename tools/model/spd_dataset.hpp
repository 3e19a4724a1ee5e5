// Loading SPD folders into model training / evaluation samples, through the project's one
// decode + resize path (seal::scenarios::decode_rgb_file), so seal-train, seal-eval and the
// vehicle agent see the same pixels. Helper of the model tools (not a component library).
#pragma once

#include <string>
#include <vector>

#include "seal/model/trainer.hpp"
#include "seal/scenarios/sample.hpp"

namespace seal::model::tools {

struct LoadedSet {
  std::vector<TrainSample> samples;            // images at the model input size
  std::vector<seal::scenarios::Sample> meta;   // same order: obstacles, labels, paths
  std::size_t decode_errors = 0;               // frames dropped because an image failed
};

// Reads every sample of the SPD `roots` (all sequences, normal / snow / fog), decodes both
// views to view_width x view_height with `threads` workers. `max_samples` > 0 keeps every
// k-th sample so that at most that many remain (deterministic). Throws SpdError (bad folder).
// A frame whose image fails to decode is dropped and counted.
LoadedSet load_spd(const std::vector<std::string>& roots, int view_height, int view_width, int threads,
                   std::size_t max_samples = 0, bool progress = true);

// Waypoints of a scenarios sample in the model's type.
Trajectory to_trajectory(const seal::scenarios::Sample& s);

}  // namespace seal::model::tools
