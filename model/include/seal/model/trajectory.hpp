// Trajectories and their tokenisation. Plain C++.
//
// A plan is kNumWaypoints waypoints every kWaypointDt seconds (t = 0.5 ... 5.0 s) in the ego
// frame at planning time: x forward [m], y left [m], yaw [rad] counter-clockwise from +x
// (same convention as seal::geometry::Pose2, copied here so model/ links nothing else).
//
// Token sequence: x_1, y_1, x_2, y_2, ..., x_10, y_10 (K = 20 tokens). Vocabulary:
// 0 [BOS] (decoder start, never emitted), 1 .. x_bins the x bins, then y_bins y bins.
// Token k of a sequence is valid only if it is of the coordinate type of position k; the
// decoder's constrained decoding masks every other token. Bin i of a coordinate with range
// [lo, hi) and n bins covers [lo + i*s, lo + (i+1)*s), s = (hi - lo) / n, and decodes to its
// centre, so a value inside the range round-trips within s/2; values outside are clamped.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "seal/model/config.hpp"

namespace seal::model {

struct Waypoint {
  double x = 0.0;    // [m]
  double y = 0.0;    // [m]
  double yaw = 0.0;  // [rad]
};
using Trajectory = std::array<Waypoint, kNumWaypoints>;

inline constexpr int kTrajectoryTokens = 2 * kNumWaypoints;

class TrajectoryTokenizer {
 public:
  static constexpr std::int64_t kBos = 0;

  // Throws ConfigError when a range is empty or a bin count < 2.
  explicit TrajectoryTokenizer(const TrajectoryQuantisation& q);

  [[nodiscard]] std::int64_t vocab_size() const;
  // Token ids [first, last] (inclusive) valid at sequence position k (0 .. K-1).
  [[nodiscard]] std::int64_t first_valid(int k) const;
  [[nodiscard]] std::int64_t last_valid(int k) const;

  // Tokens of a trajectory for an ego speed [m/s] (the anchor when relative_to_cv).
  [[nodiscard]] std::array<std::int64_t, kTrajectoryTokens> encode(const Trajectory& t,
                                                                   double ego_speed) const;
  // Positions of K tokens; yaw from the direction of travel (heading_from_motion).
  // Throws std::invalid_argument on a token that is invalid at its position.
  [[nodiscard]] Trajectory decode(const std::array<std::int64_t, kTrajectoryTokens>& tokens,
                                  double ego_speed) const;

  // Largest round-trip error of one coordinate inside the range (half a bin) [m].
  [[nodiscard]] double max_error_x() const;
  [[nodiscard]] double max_error_y() const;
  [[nodiscard]] const TrajectoryQuantisation& quantisation() const { return q_; }

 private:
  TrajectoryQuantisation q_;
};

// Sets each waypoint's yaw to the direction of travel (atan2 of the step from the previous
// waypoint, the first from the origin); a step shorter than 1 cm keeps the previous heading
// (0 at the start). Same rule as seal::metrics::with_headings_from_motion.
void heading_from_motion(Trajectory& t);

// Constant-velocity kinematic baseline: straight ahead at `ego_speed` [m/s] (x = v t, y = 0,
// yaw = 0). Negative speeds are treated as 0.
[[nodiscard]] Trajectory constant_velocity(double ego_speed);

}  // namespace seal::model
