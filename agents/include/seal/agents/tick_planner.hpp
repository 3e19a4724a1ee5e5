// The planning half of a replay-run vehicle tick, without DDS: decode the vehicle's own camera
// and the infrastructure data chosen for the tick, plan with the SEAL planner, apply the
// fallback policy (TickPlanner); measure the published plan and keep frames.csv and the
// summaries (TickMetrics). The live vehicle agent and seal-replan run this same code, so that a
// re-planned recording goes through exactly what the run did.
//
// TickDecision is what a tick chose from its inbox (which sample of which topic), as the
// vehicle records it in its bag (attachment ticks.jsonl) for re-planning.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "seal/agents/infra_inbox.hpp"
#include "seal/agents/run.hpp"
#include "seal/agents/tick_record.hpp"
#include "seal/model/trajectory.hpp"

namespace seal::agents {

// Fills rec's infrastructure fields (age, network latency, index; reason no_fresh_infra when
// the tick has an RSU frame but nothing fresh was chosen) from the choice for tick `tick_scn`.
void note_infra_choice(const InfraChoice& infra, const InfraRule& rule, const Timeline& tl,
                       std::int64_t tick_scn, bool tick_has_infra, TickRecord& rec);

class TickPlanner {
 public:
  // Loads the scenario's vehicle model (or `model_override`) and warms it up; throws
  // seal::model::CheckpointError when it cannot be loaded.
  explicit TickPlanner(const ScenarioConfig& config,
                       const std::optional<std::string>& model_override = std::nullopt);
  ~TickPlanner();
  TickPlanner(const TickPlanner&) = delete;
  TickPlanner& operator=(const TickPlanner&) = delete;

  // Plans sample `s` with `infra` and resolves the fallback policy: sets rec's status, reason,
  // labels, infra_used and latency stages; returns the trajectory to publish.
  seal::model::Trajectory plan(const seal::scenarios::Sample& s, const InfraChoice& infra,
                               TickRecord& rec);

  [[nodiscard]] std::string preset() const;
  [[nodiscard]] std::string device() const;
  [[nodiscard]] std::string model_id() const;  // the checkpoint's file name

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The metrics of published plans: frames.csv rows, the plan's and the constant-velocity
// baseline's summaries, and the counts of statuses and reasons.
class TickMetrics {
 public:
  explicit TickMetrics(double staleness_ms) : staleness_ms_(staleness_ms) {}
  // Scores `traj` (the published plan of rec.tick, sample rec.sample) against the sample's
  // future and adds the tick.
  void record(const seal::model::Trajectory& traj, TickRecord& rec);

  [[nodiscard]] static const char* csv_header();
  [[nodiscard]] const std::string& csv() const { return csv_; }
  seal::metrics::Summary summary, cv_summary;
  std::map<std::string, std::size_t> reasons, statuses;

 private:
  double staleness_ms_;
  std::string csv_ = csv_header();
};

// What tick k chose from the inbox: the counted sample (frame or tokens, else a descriptor of a
// descriptor-only RSU) and the descriptor, each by ROS topic, frame index and capture time;
// `decision_wall_ns` is when the choice was made (vehicle wall clock).
struct ChosenSample {
  std::string topic;  // ROS name, e.g. /seal/infra/camera
  std::uint32_t frame_index = 0;
  std::int64_t capture_ns = 0;
};
struct TickDecision {
  std::size_t tick = 0;
  std::int64_t tick_ns = 0;  // scenario time
  std::int64_t decision_wall_ns = 0;
  std::optional<ChosenSample> sample;      // frame or tokens
  std::optional<ChosenSample> descriptor;  // the descriptor used
  std::optional<ChosenSample> cpm;         // closed loop: the RSU object list the safety layer read
};
[[nodiscard]] TickDecision decision_of(std::size_t k, std::int64_t tick_ns,
                                       std::int64_t decision_wall_ns, const InfraChoice& infra);
// One JSON object per line (ticks.jsonl); parse_decision throws std::runtime_error naming the
// missing or mistyped field.
[[nodiscard]] std::string decision_json(const TickDecision& d);
[[nodiscard]] TickDecision parse_decision(const std::string& line);

}  // namespace seal::agents
