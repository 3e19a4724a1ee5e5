// Re-planning a recorded replay run from its vehicle bag, without DDS (seal-replan).
//
// The vehicle's bag (RUN/bag-vehicle, record.enabled) holds what came through the impaired link
// with reception times, the plans the vehicle published, and two attachments: scenario.yaml
// (the run's resolved scenario) and ticks.jsonl (per tick, which received sample the inbox chose:
// topic, frame index, capture time). Re-planning feeds each tick the very samples it chose
// (deserialized from the bag) and the vehicle's own camera frame from the dataset through the
// same TickPlanner the live vehicle ran, with the run's checkpoint or another one, and scores
// both the recorded and the new plans against the dataset's futures with TickMetrics.
//
// With the run's checkpoint on the run's device and thread count the new plans equal the
// recorded ones bit for bit (float waypoints and status); another checkpoint gives its metrics
// on the identical network trace.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "seal/agents/tick_planner.hpp"

namespace seal::agents {

// A bag or model seal-replan cannot use (what, and which file).
class ReplanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ReplanOptions {
  std::filesystem::path bag;         // a vehicle bag, or a run folder holding bag-vehicle/
  std::optional<std::string> model;  // another checkpoint; default the run's
  std::optional<std::filesystem::path> scenario;  // instead of the bag's scenario.yaml
  std::function<void(std::size_t done, std::size_t total)> progress;  // after each tick
};

struct ReplanTick {
  std::size_t tick = 0;
  bool recorded = false;   // the bag has the plan the vehicle published for this tick
  bool identical = false;  // same status and bit-identical float waypoints (x, y, yaw)
  double max_diff_m = 0;   // largest waypoint distance new - recorded [m]
  std::string recorded_status, status;
  long infra_tick = -1;     // tick index of the infrastructure sample used; -1 none
  std::string sequence_id;  // the world the tick's sample belongs to (bootstrap cluster)
  bool safety = false;      // closed loop: the safety layer braked in the new plan
  bool scored = true;       // false when the ground truth collides (excluded from collisions)
  // L2 [m] and any-collision at 2.5 / 3.5 / 4.5 s of the new and the recorded plan.
  double l2_at[3] = {0, 0, 0}, recorded_l2_at[3] = {0, 0, 0};
  bool col_any[3] = {false, false, false}, recorded_col_any[3] = {false, false, false};
};

struct ReplanResult {
  std::filesystem::path bag;  // the vehicle bag read
  std::string recorded_model, model;
  bool closed_loop = false;      // a closed-loop run: no per-tick ground truth to score against
  std::size_t ticks_in_run = 0;  // the scenario's ticks (closed loop: the ticks planned)
  std::vector<ReplanTick> ticks;
  std::size_t identical = 0, recorded = 0;
  std::size_t samples_missing = 0;  // chosen RSU samples the bag lacks: planned without them
  // Closed loop: planned ticks whose observation the bag lacks or cannot decode (not re-planned).
  std::size_t observations_missing = 0;
  // Replay runs: the scores of both sets of plans (set once the scenario is read).
  std::optional<TickMetrics> recorded_metrics, replanned_metrics;
  std::map<std::string, std::size_t> statuses;  // closed loop: the new plans'
};

// Re-plans the bag. Throws ReplanError naming the bag and what is missing or wrong (unreadable
// or corrupt bag, no scenario.yaml / ticks.jsonl attachment, a bad line of ticks.jsonl, a tick
// outside the scenario, a model that cannot load) and ScenarioError for a bad scenario.
[[nodiscard]] ReplanResult replan(const ReplanOptions& options);

// results.json-like summary of both sets of plans and the per-tick comparison.
[[nodiscard]] std::string replan_json(const ReplanResult& r);
// The comparison table seal-replan prints.
[[nodiscard]] std::string replan_table(const ReplanResult& r);

}  // namespace seal::agents
