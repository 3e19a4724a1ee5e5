// A safety layer on a planner's trajectory: perceived objects (what a camera or an RSU's object
// list reports: pose, speed, size, measurement time) are propagated to the planning time and
// predicted at constant velocity over the plan's horizon; when the ego box along the plan (its
// own timing) overlaps an object's inflated box, the plan is replaced by braking along the same
// path to stop `stop_gap` before the first conflict (earlier when the braking plan itself would
// stand in a crossing road user's way); a standing ego whose plan conflicts stays where it is.
// Otherwise the plan is kept. Pure functions, but for RsuObjectChannel's link state.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "seal/closedloop/episode.hpp"
#include "seal/geometry/box.hpp"

namespace seal::closedloop {

// One object as a perception source reports it (world frame).
struct PerceivedObject {
  int id = -1;
  seal::geometry::ObstacleClass cls = seal::geometry::ObstacleClass::kCar;
  double x = 0, y = 0, yaw = 0;  // [m], [rad] box centre and heading
  double speed = 0;              // [m/s] along yaw
  double length = 0, width = 0;  // [m]
  double stamp = 0;              // [s] scenario time of the measurement
  bool from_rsu = false;         // reported by the RSU (not seen by the vehicle's camera)
};

struct SafetyOptions {
  double margin = 0.4;     // [m] added on every side of an object's box
  double stop_gap = 2.0;   // [m] rear-axle distance kept before the first conflicting pose
  double step = 0.1;       // [s] conflict check resolution
  double min_decel = 1.0;  // [m/s^2] the gentlest braking plan
  double max_decel = 8.0;  // [m/s^2] full braking (seal::control's limit)
  double min_speed = 0.3;  // [m/s] below this the ego counts as standing (held on a conflict)
};

struct SafetyDecision {
  bool intervened = false;
  int object_id = -1;
  bool object_from_rsu = false;
  double conflict_time = -1;  // [s] after planning time, along the planner's plan
  double decel = 0;           // [m/s^2] of the braking plan
  Plan plan;                  // the plan to follow (the input when not intervening)
};

// Latency compensation: where object `o` is at scenario time t (world frame), moved on from its
// measurement time at its speed along its heading.
[[nodiscard]] seal::geometry::Pose2 propagated_pose(const PerceivedObject& o, double t);

// `plan` in the ego frame of `ego` (world frame) at scenario time `t`, the ego moving at `speed`.
// Objects behind the ego's rear axle at planning time are left out (a follower is its own
// business). A standing ego (speed < min_speed) with a conflicting plan gets a plan that stays
// at its pose (decel 0).
[[nodiscard]] SafetyDecision safety_check(const Plan& plan, const seal::geometry::Pose2& ego,
                                          double speed, double t,
                                          const std::vector<PerceivedObject>& objects,
                                          const SafetyOptions& options = {});

// Counted over an episode by with_safety.
struct SafetyStats {
  int checks = 0, interventions = 0, rsu_interventions = 0;  // rsu: the object came from the RSU
  // RsuObjectLink: lists lost, and ticks with no arrived list within the staleness.
  int rsu_lists_lost = 0, rsu_ticks_without_list = 0;
};

// What the safety layer perceives: the road users each camera sees (oracle perception: their
// true state when the visibility rule says the camera shows them; the perception issue replaces
// it by a detector), from the vehicle's camera and/or the RSU's.
struct SafetyPerception {
  bool vehicle = true;
  bool rsu = false;
};

// The RSU's object lists as an impaired link delivers them to an in-process arm (over DDS the
// shim and the vehicle's staleness_ms do this): the list measured at each planning tick arrives
// `delay` later unless it is lost (independently, with probability `loss`); a tick uses the
// newest list that has arrived by then and is at most `staleness` old, its objects stamped with
// their measurement time (safety_check moves them on to the planning time). The defaults
// deliver every list at once.
struct RsuObjectLink {
  double delay = 0;        // [s]
  double loss = 0;         // probability per list
  double staleness = 0.5;  // [s] (seal-vehicle's staleness_ms default)
  std::uint64_t seed = 1;  // loss draws
};

// The objects `perception` gives at this planning tick (needs PlannerInput::capture).
[[nodiscard]] std::vector<PerceivedObject> perceived_objects(const PlannerInput& in,
                                                             const SafetyPerception& perception);

// Adds the RSU's objects to `objects` (the vehicle's own first) but those whose id is already
// there: what the vehicle sees now wins over the RSU's report of the same road user.
void add_rsu_objects(std::vector<PerceivedObject>& objects,
                     const std::vector<PerceivedObject>& rsu);

// The RSU's lists of past planning ticks as an RsuObjectLink delivers them.
class RsuObjectChannel {
 public:
  explicit RsuObjectChannel(const RsuObjectLink& link) : link_(link), rng_(link.seed) {}
  // Sends the list measured at scenario time t (lost with probability link.loss) and returns the
  // newest list that has arrived by t and is at most link.staleness old (empty when none; then
  // stats->rsu_ticks_without_list is counted, and each lost list in stats->rsu_lists_lost).
  [[nodiscard]] std::vector<PerceivedObject> deliver(double t,
                                                     std::vector<PerceivedObject> measured,
                                                     SafetyStats* stats = nullptr);

 private:
  RsuObjectLink link_;
  std::mt19937_64 rng_;
  std::deque<std::pair<double, std::vector<PerceivedObject>>> sent_;
};

// `inner` with the safety layer on its plans; with perception.rsu the RSU's lists come through
// `link` (one link state per returned planner: make one per episode).
[[nodiscard]] Planner with_safety(Planner inner, SafetyPerception perception,
                                  SafetyOptions options = {}, SafetyStats* stats = nullptr,
                                  RsuObjectLink link = {});

}  // namespace seal::closedloop
