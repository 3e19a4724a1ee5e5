// 2D poses on the ground plane: x forward, y left [m], yaw counter-clockwise from +x [rad].
// Pure functions; thread-safe.
#pragma once

#include <cmath>
#include <numbers>

namespace seal::geometry {

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

// Angle in [-pi, pi], by whole turns (exact for the small multiples of pi that occur here).
[[nodiscard]] inline double wrap_angle(double a) {
  while (a > std::numbers::pi) a -= 2 * std::numbers::pi;
  while (a < -std::numbers::pi) a += 2 * std::numbers::pi;
  return a;
}

// Pose b expressed in the frame of pose a.
[[nodiscard]] inline Pose2 relative_pose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  const double dx = b.x - a.x, dy = b.y - a.y;
  return {c * dx + s * dy, -s * dx + c * dy, wrap_angle(b.yaw - a.yaw)};
}

// Pose b, given in the frame of pose a, in a's parent frame (the inverse of relative_pose).
[[nodiscard]] inline Pose2 compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrap_angle(a.yaw + b.yaw)};
}

}  // namespace seal::geometry
