// Planning metrics of DESIGN.md: L2 error and collision rate at 2.5 / 3.5 / 4.5 s.
//
// Conventions (part of the results contract):
// - Trajectories are 10 waypoints every 0.5 s (t = 0.5 ... 5.0 s) in the ego frame at planning
//   time: x forward [m], y left [m], yaw [rad] (counter-clockwise from +x).
// - l2_at[h]  = Euclidean error at the waypoint of horizon h (UniAD / UniV2X convention).
// - l2_avg[h] = mean error over all waypoints up to and including horizon h (ST-P3 / VAD).
// - Collision: the ego footprint (kEgoLength x kEgoWidth, centre kEgoCentreOffset ahead of the
//   rear-axle reference point the waypoints describe, heading = waypoint yaw) as an oriented box,
//   tested against the ground-truth obstacle boxes at the same future step. Vehicles and cyclists
//   count; pedestrians are reported separately. col_at[h]: collision at that step; col_any[h]:
//   any step up to it. A frame whose ground-truth trajectory itself collides is excluded from
//   the collision rate (but not from L2).
// Pure functions; thread-safe.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <vector>

namespace seal::metrics {

inline constexpr std::size_t kNumWaypoints = 10;
inline constexpr double kWaypointDt = 0.5;  // [s]
inline constexpr std::array<double, 3> kHorizons = {2.5, 3.5, 4.5};  // [s]
inline constexpr double kEgoLength = 4.084;        // [m]
inline constexpr double kEgoWidth = 1.85;          // [m]
inline constexpr double kEgoCentreOffset = 0.5;    // [m] box centre ahead of the reference point

// A waypoint: position [m] and heading [rad] in the ego frame at planning time.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

// Obstacle classes, same codes as seal_msgs DetectedObject_::object_class.
enum class ObstacleClass : int { kCar = 0, kTruck = 1, kBus = 2, kVan = 3, kCyclist = 4, kPedestrian = 5 };

// An oriented obstacle footprint in the ego frame at planning time.
struct Box2 {
  double x = 0.0;       // [m] centre
  double y = 0.0;       // [m]
  double length = 0.0;  // [m] along yaw
  double width = 0.0;   // [m]
  double yaw = 0.0;     // [rad]
  ObstacleClass cls = ObstacleClass::kCar;
};

// Obstacles at each of the kNumWaypoints future steps.
using FutureObstacles = std::array<std::vector<Box2>, kNumWaypoints>;

// Per-frame result; index i of each array is kHorizons[i].
struct FrameMetrics {
  std::array<double, 3> l2_at{};
  std::array<double, 3> l2_avg{};
  std::array<bool, 3> col_at{};       // vehicles + cyclists
  std::array<bool, 3> col_any{};
  std::array<bool, 3> ped_col_any{};  // pedestrians, reported separately
  bool excluded_from_collision = false;  // ground truth itself collides
};

// Waypoint index (0-based) of a horizon in seconds; throws std::invalid_argument when the
// horizon is not a positive multiple of kWaypointDt within the trajectory.
[[nodiscard]] std::size_t horizon_index(double horizon_s);

// True when two oriented rectangles overlap (separating-axis test; touching counts).
[[nodiscard]] bool boxes_overlap(const Box2& a, const Box2& b);

// The ego footprint at a waypoint.
[[nodiscard]] Box2 ego_box(const Pose2& waypoint);

// Evaluates one plan. `predicted` and `truth` must hold kNumWaypoints poses (throws
// std::invalid_argument otherwise, or when a value is not finite).
[[nodiscard]] FrameMetrics evaluate_frame(std::span<const Pose2> predicted,
                                          std::span<const Pose2> truth,
                                          const FutureObstacles& obstacles);

// Heading of each waypoint from the direction of travel (atan2 of successive differences,
// starting from the origin); a waypoint that does not move keeps the previous heading (0 at
// start). For planners that predict positions only.
[[nodiscard]] std::vector<Pose2> with_headings_from_motion(std::span<const Pose2> xy);

}  // namespace seal::metrics
