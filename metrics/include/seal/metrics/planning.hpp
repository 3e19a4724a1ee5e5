// Planning metrics of DESIGN.md: L2 error and collision rate at 2.5 / 3.5 / 4.5 s.
//
// Conventions (part of the results contract):
// - Trajectories are 10 waypoints every 0.5 s (t = 0.5 ... 5.0 s) in the ego frame at planning
//   time: x forward [m], y left [m], yaw [rad] (counter-clockwise from +x).
// - l2_at[h]  = Euclidean error at the waypoint of horizon h (UniAD / UniV2X convention).
// - l2_avg[h] = mean error over all waypoints up to and including horizon h (ST-P3 / VAD).
// - Collision: the ego footprint (seal::geometry::ego_box: kEgoLength x kEgoWidth, centre
//   kEgoCentreOffset ahead of the rear-axle reference point the waypoints describe, heading =
//   waypoint yaw) as an oriented box, tested against the ground-truth obstacle boxes at the same
//   future step. Vehicles and cyclists count; pedestrians are reported separately. col_at[h]:
//   collision at that step; col_any[h]: any step up to it. A frame whose ground-truth trajectory
//   itself collides is excluded from the collision rate (but not from L2).
// Pure functions; thread-safe.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "seal/geometry/trajectory.hpp"

namespace seal::metrics {

inline constexpr std::array<double, 3> kHorizons = {2.5, 3.5, 4.5};  // [s]

// The metrics take trajectories as geometry poses (ego frame, x forward, y left).
using Pose2 = seal::geometry::Pose2;

// Per-frame result; index i of each array is kHorizons[i].
struct FrameMetrics {
  std::array<double, 3> l2_at{};
  std::array<double, 3> l2_avg{};
  std::array<bool, 3> col_at{};  // vehicles + cyclists
  std::array<bool, 3> col_any{};
  std::array<bool, 3> ped_col_any{};     // pedestrians, reported separately
  bool excluded_from_collision = false;  // ground truth itself collides
};

// Waypoint index (0-based) of a horizon in seconds; throws std::invalid_argument when the
// horizon is not a positive multiple of the waypoint step within the trajectory.
[[nodiscard]] std::size_t horizon_index(double horizon_s);

// Evaluates one plan. `predicted` and `truth` must hold geometry::kNumWaypoints poses (throws
// std::invalid_argument otherwise, or when a value is not finite).
[[nodiscard]] FrameMetrics evaluate_frame(std::span<const Pose2> predicted,
                                          std::span<const Pose2> truth,
                                          const seal::geometry::FutureObstacles& obstacles);

// Heading of each waypoint from the direction of travel (atan2 of successive differences,
// starting from the origin); a waypoint that does not move keeps the previous heading (0 at
// start). For planners that predict positions only.
[[nodiscard]] std::vector<Pose2> with_headings_from_motion(std::span<const Pose2> xy);

}  // namespace seal::metrics
