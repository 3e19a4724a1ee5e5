// Plan validation and the fallback policy of the vehicle agent: what it publishes for a tick
// whose plan failed or is invalid (FallbackPolicy, scenario field vehicle.fallback).
#pragma once

#include <optional>
#include <string>

#include "seal/agents/scenario.hpp"
#include "seal/idl/topics.hpp"
#include "seal/model/trajectory.hpp"

namespace seal::agents {

// A plan is valid when every waypoint is finite and within `max_m` of the ego.
[[nodiscard]] bool trajectory_valid(const seal::model::Trajectory& t, double max_m);

// The fallback policy: what the vehicle publishes for a tick, given the planner's output.
class PlanFallback {
 public:
  struct Outcome {
    seal::model::Trajectory trajectory{};
    std::string status;  // TickRecord::status
  };
  explicit PlanFallback(FallbackPolicy policy) : policy_(policy) {}
  // `candidate`: the planner's trajectory (all zeros when planning failed); `valid`: it passed
  // trajectory_valid. A valid plan is published as is and remembered; otherwise use_last_valid
  // publishes the last valid plan (stop when there is none), stop publishes the all-zero
  // trajectory (standing still), publish sends the candidate.
  [[nodiscard]] Outcome resolve(const seal::model::Trajectory& candidate, bool valid);

 private:
  FallbackPolicy policy_;
  std::optional<seal::model::Trajectory> last_valid_;
};

// The trajectory message the vehicle publishes (waypoints every 0.5 s, yaw included), with the
// status code of a TickRecord::status ("planned" 0, "fallback_last_valid" 1, otherwise 2) and
// the model's name; the caller fills header, sequence, frame index and timings.
[[nodiscard]] idl::PlannedTrajectory trajectory_message(const seal::model::Trajectory& t,
                                                        const std::string& status,
                                                        const std::string& model_id);

}  // namespace seal::agents
