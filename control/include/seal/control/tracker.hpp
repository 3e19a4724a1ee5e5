// Trajectory tracking for the ego in closed loop: a plan (waypoints in the ego frame at the time
// it was made) is tracked by pure pursuit for steering and a speed controller for acceleration,
// within the limits of a passenger car, on a kinematic bicycle model (rear-axle reference, the
// seal::geometry pose convention). One call advances the ego by one world step (0.1 s).
// Pure functions; thread-safe.
//
// Limits (VehicleLimits defaults) and why:
//   wheelbase 2.7 m        a mid-size car (and the wheelbase the world's ego has always used).
//   max_accel 3.0 m/s^2    full throttle at urban speeds: 0-100 km/h in about 9 s averages
//                          3.1 m/s^2; everyday driving stays under 2.
//   max_decel 8.0 m/s^2    full ABS braking on dry asphalt (tyre friction 0.8-0.9 g gives
//                          7.8-8.8 m/s^2; UN R13-H requires at least 6.43 m/s^2).
//   max_jerk 15 m/s^3      rate of change of the acceleration command: full braking is reached
//                          in about 0.55 s, the build-up time of a hydraulic brake (0.2-0.6 s);
//                          it also keeps the speed loop from chattering between ticks.
//   max_steer 0.6 rad      road-wheel angle: with 2.7 m a rear-axle turning radius of 3.95 m, a
//                          kerb-to-kerb turning circle of about 11 m (compact and mid-size cars:
//                          10-11.5 m); the same clamp the world's vehicles use.
//   max_steer_rate 0.5 rad/s  road wheels; about 430 deg/s at the steering wheel with a 15:1
//                          ratio, a brisk manual turn and a usual rate limit of electric power
//                          steering in automated driving.
//   max_lat_accel 6.0 m/s^2  the steering angle is capped so that v^2 tan(delta) / L stays under
//                          0.6 g, short of tyre saturation (0.8-0.9 g on dry asphalt).
//   max_speed 40 m/s       never reached in the urban worlds; bounds a runaway plan.
//
// Speed control: the plan is a path (the origin, then the waypoints) timed every dt. Its speed
// reference is the segment-average speed placed at each segment's midpoint and interpolated
// linearly; the command is a = (v_ref(tau + preview) + k_s (s_ref(tau) - s) - v) / T_v, where
// tau is the time since the plan was made, s the ego's arc length on the plan's path and s_ref
// the plan's arc length at tau; a target under 0.1 m/s halts the ego. When stopping at the
// point where the plan comes to rest would already take more than kStopCapDecel, the command is
// at most the deceleration that stops there. Past the plan's horizon (a stale plan) the ego brakes
// to a stop at comfort_decel. The command is then jerk-limited, clamped to [-max_decel, max_accel],
// and the ego never reverses. Steering: pure pursuit at a lookahead of max(3, 0.9 v + 2) m along
// the plan's path (past its last waypoint, along that waypoint's heading), then the
// lateral-acceleration cap, the steering rate and angle limits. Integration: 10 sub-steps of 0.01 s
// with the commands held over the world step (a 10 Hz controller), speed by the midpoint rule.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "seal/geometry/pose.hpp"

namespace seal::control {

struct VehicleLimits {
  double wheelbase = 2.7;       // [m]
  double max_accel = 3.0;       // [m/s^2]
  double max_decel = 8.0;       // [m/s^2] magnitude
  double comfort_decel = 2.0;   // [m/s^2] braking past a stale plan's horizon
  double max_jerk = 15.0;       // [m/s^3] of the acceleration command
  double max_steer = 0.6;       // [rad] road-wheel angle
  double max_steer_rate = 0.5;  // [rad/s]
  double max_lat_accel = 6.0;   // [m/s^2]
  double max_speed = 40.0;      // [m/s]
};

// Controller gains (defaults: see the header comment).
struct TrackerGains {
  double preview = 0.3;        // [s] speed reference taken this far ahead (actuator lag)
  double speed_time = 0.5;     // [s] T_v: time constant of the speed loop
  double position_gain = 0.4;  // [1/s] k_s: along-track position error to a speed correction
};

// Above this deceleration to the plan's rest point the command stops lagging the reference.
inline constexpr double kStopCapDecel = 2.5;  // [m/s^2]

// The ego's state: pose of the rear-axle reference point in the world (local) frame, speed, the
// acceleration and steering commands in force over the last step, and the yaw rate it gave.
struct VehicleState {
  seal::geometry::Pose2 pose;
  double v = 0.0;         // [m/s], >= 0
  double a = 0.0;         // [m/s^2] acceleration command of the last step
  double steer = 0.0;     // [rad] road-wheel angle
  double yaw_rate = 0.0;  // [rad/s] over the last step
};

// A plan with where and when it was made: waypoints[i] is where the planner wants the rear-axle
// reference at t0 + (i + 1) * dt, in the ego frame of `origin` (x forward, y left, yaw).
struct TrackedPlan {
  std::vector<seal::geometry::Pose2> waypoints;
  double dt = 0.5;               // [s]
  seal::geometry::Pose2 origin;  // ego pose (world frame) when the plan was made
  double t0 = 0.0;               // [s] scenario time when the plan was made
};

// Why a plan cannot be tracked, or nullopt: no waypoints, dt not in (0, 5] s, a non-finite
// value, or a waypoint further from the previous one (the origin first) than max_speed * dt.
[[nodiscard]] std::optional<std::string> plan_error(const TrackedPlan& plan,
                                                    const VehicleLimits& limits = {});

// The ego state one step of `step` seconds after `state` at scenario time t, tracking `plan`.
// Throws std::invalid_argument when plan_error finds the plan invalid or step is not in
// (0, 1] s.
[[nodiscard]] VehicleState track(const VehicleState& state, const TrackedPlan& plan, double t,
                                 double step = 0.1, const VehicleLimits& limits = {},
                                 const TrackerGains& gains = {});

// The ego state one step later without a plan: straight ahead, braking to a stop at
// comfort_decel (the same limits apply).
[[nodiscard]] VehicleState brake_to_stop(const VehicleState& state, double step = 0.1,
                                         const VehicleLimits& limits = {});

}  // namespace seal::control
