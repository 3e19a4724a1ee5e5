// Synthetic cooperative dataset generation (seal-gen): world -> dual-view renders -> SPD folder
// with sidecar. Every recorded vehicle frame yields a sample: the world is simulated 2.5 s
// before the first recorded frame (history) and 5 s beyond the last one (future), and the ego
// future / future obstacles of every frame are stored in seal/frames/<id>.json. Sequences whose
// expert ego collides at any step are re-drawn (counted in GenStats::rejected_sequences).
// Deterministic for a given (seed, sequences, frames, resolution), whatever the thread count.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "seal/scenarios/renderer.hpp"

namespace seal::scenarios {

struct GenOptions {
  std::filesystem::path out;
  int sequences = 10;
  int frames_per_sequence = 50;
  std::uint64_t seed = 1;
  int width = 1920, height = 1080;
  int jpeg_quality = 90;
  bool maps = true;   // write seal/depth and seal/semantic PNGs
  int threads = 2;    // worker threads (sequences in parallel)
  bool write = true;  // false: render and encode only (benchmark of the pipeline without disk)
  double hidden_hazard_rate = 0.0;  // share of four-way worlds with a hidden hazard (WorldConfig)
  // Project addition for training data: sequences come in pairs (2j, 2j+1); when 2j's world has
  // a hidden hazard, 2j+1 is its twin with the hazard's presence inverted
  // (WorldConfig::hazard_twin; same world, description wording and image noise, source_sequence =
  // 2j), so the vehicle view cannot tell the two outcomes apart and only the RSU image can.
  // Otherwise 2j+1 is a world of its own. Off: every world as without hidden hazards.
  bool hazard_twins = false;
  // With hazard_twins: keep only twin pairs in which the hazard decides the ego's future after
  // the recorded frames. The ego moves identically in both over the frames and their 2 s history
  // (so neither its state nor its history gives the hazard away) and the first frame's 4.5 s
  // waypoint differs by more than 1 m; other pairs are re-drawn (GenStats::indecisive_pairs).
  // In the default worlds the hazard often passes before the ego gets there, or the ego reacts
  // before the first frame.
  bool decisive_hazards = false;
  RoadUserStyle road_users = RoadUserStyle::kBoxes;  // how road users are drawn (renderer.hpp)
};

struct SizeStats {
  std::size_t count = 0;
  double min = 0, max = 0, mean = 0, p5 = 0, p50 = 0, p95 = 0;  // [bytes]
};

struct GenStats {
  int sequences = 0, frames = 0, rejected_sequences = 0;
  double seconds = 0;
  SizeStats vehicle_jpeg, infra_jpeg;
  // Occlusion statistics over all frames (relevant agents: moving vehicles, cyclists and
  // pedestrians within 60 m of the ego).
  std::size_t relevant_agents = 0, seen_vehicle = 0, seen_infra = 0, seen_infra_only = 0,
              seen_vehicle_only = 0;
  std::size_t frames_with_infra_only = 0;
  // Ego behaviour over the 5 s futures.
  std::size_t behaviour_stop = 0, behaviour_slow = 0, behaviour_go = 0;
  std::size_t intention_left = 0, intention_straight = 0, intention_right = 0;
  std::size_t layout_4way = 0, layout_t = 0, layout_straight = 0;
  double cv_l2_at_3s_mean = 0;    // constant-velocity extrapolation error at 3.0 s [m]
  std::size_t cv_l2_over_2m = 0;  // frames where it exceeds 2 m
  std::size_t yield_frames = 0;   // frames where the expert is yielding (vehicle/ped/signal)
  // Frames whose 5 s future has the expert yield to a road user (not the signal) that the
  // vehicle camera does not see in the frame itself; of those, the ones the RSU camera sees:
  // the frames where only the infrastructure view can tell the planner the ego will slow down.
  std::size_t future_yield_hidden = 0, future_yield_hidden_infra_seen = 0;
  int hazard_twin_pairs = 0;  // GenOptions::hazard_twins: pairs written
  int indecisive_pairs = 0;   // GenOptions::decisive_hazards: twin pairs re-drawn
};

// Generates a dataset into options.out (created; must not exist or be empty when write).
// progress(done_frames, total_frames) is called from worker threads (serialised).
[[nodiscard]] GenStats generate_dataset(const GenOptions& options,
                                        const std::function<void(int, int)>& progress = {});

// Human-readable multi-line summary of the stats.
[[nodiscard]] std::string format_stats(const GenStats& s);

}  // namespace seal::scenarios
