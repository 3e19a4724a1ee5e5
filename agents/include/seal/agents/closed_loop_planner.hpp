// The planning of one closed-loop observation, without DDS: the vehicle's own camera and ego
// state from the world's VehicleObservation, the RSU frame and object list chosen for the tick,
// the SEAL planner, the safety layer (vehicle.safety) and the fallback policy. The closed-loop
// vehicle process and seal-replan run this same code, so re-planning a recorded closed-loop run
// goes through exactly what the run did.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "seal/agents/scenario.hpp"
#include "seal/idl/topics.hpp"
#include "seal/model/trajectory.hpp"

namespace seal::agents {

// One tick as plans.csv records it.
struct ClosedLoopRecord {
  std::uint32_t tick = 0, episode = 0, episode_tick = 0;
  std::string status = "planned", reason;
  bool infra_used = false;
  double infra_age_ms = -1, inference_ms = 0, total_ms = 0;
  // The safety layer: whether it braked, for which object, and whether only the RSU reported it;
  // the age of the RSU object list it read [ms of scenario time] (-1: none).
  bool safety = false, safety_from_rsu = false;
  int safety_object = -1;
  double cpm_age_ms = -1;
};

class ClosedLoopPlanner {
 public:
  // Loads the scenario's vehicle model (or `model_override`) and warms it up; throws
  // seal::model::CheckpointError when it cannot be loaded.
  explicit ClosedLoopPlanner(const ScenarioConfig& config,
                             const std::optional<std::string>& model_override = std::nullopt);
  ~ClosedLoopPlanner();
  ClosedLoopPlanner(const ClosedLoopPlanner&) = delete;
  ClosedLoopPlanner& operator=(const ClosedLoopPlanner&) = delete;

  // Plans `obs` with the RSU frame `infra` and the RSU object list `cpm` chosen for its tick
  // (null: none; the caller applies the staleness rules) and returns the trajectory to publish;
  // rec gets status, reason, infra use and age, inference time and the safety layer's decision.
  seal::model::Trajectory plan(const idl::VehicleObservation& obs, const idl::CameraFrame* infra,
                               const idl::CooperativePerception* cpm, ClosedLoopRecord& rec);

  [[nodiscard]] std::string model_id() const;  // the checkpoint's file name
  [[nodiscard]] int interventions() const;     // safety interventions so far

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seal::agents
