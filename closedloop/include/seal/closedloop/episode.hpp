// In-process lockstep closed-loop episodes: the world steps at 10 Hz with the ego driven by the
// trajectory tracker (seal::control) along the latest valid plan of a planner callback, called
// every `plan_every` steps; the episode ends at a fixed scenario time, when the ego collides, or
// when it reaches its route's end. The result holds what the closed-loop metrics need: the
// collision (with whom, and whether each camera saw that road user in time), route progress,
// minimum time-to-collision, braking and comfort figures, and a per-tick record.
// Deterministic for a given (world, planner, options). See docs/closed-loop.md.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "seal/closedloop/config.hpp"
#include "seal/closedloop/sightings.hpp"
#include "seal/control/tracker.hpp"
#include "seal/geometry/pose.hpp"
#include "seal/scenarios/world.hpp"

namespace seal::closedloop {

// What a planner is given at a planning tick. Ego-frame quantities are relative to the ego's
// rear-axle pose now. `world` is the ground truth: only the privileged expert reads it.
// `capture`: both cameras' images of this instant and what they show (EpisodeOptions::
// visibility; nullptr without), what a vehicle's and an RSU's cameras deliver.
struct PlannerInput {
  const seal::scenarios::World& world;
  const Capture* capture = nullptr;
  double t = 0;                    // [s] scenario time
  seal::geometry::Pose2 ego_pose;  // rear axle, world (local) frame
  double speed = 0, accel = 0, yaw_rate = 0;
  // Ego poses 2.0, 1.5, 1.0 and 0.5 s ago in the ego frame, oldest first (the sidecar's history;
  // before the world's start, its first pose).
  std::vector<seal::geometry::Pose2> history;
  std::string intention;  // "left", "straight", "right"
};

// A plan: waypoints[i] is the wanted rear-axle pose at t + (i + 1) * dt in the ego frame at
// planning time (the planner's usual 10 waypoints every 0.5 s; any count works).
// `origin` / `t0`: where and when the plan was made, when that was earlier than the tick it is
// handed over at (a plan that arrived late, EpisodeOptions::arrivals); unset: now.
struct Plan {
  std::vector<seal::geometry::Pose2> waypoints;
  double dt = 0.5;
  std::optional<seal::geometry::Pose2> origin;
  double t0 = -1;  // [s] scenario time; < 0: now
};

// nullopt (or a plan that control::plan_error rejects): no valid plan this tick; the ego keeps
// tracking the last valid one.
using Planner = std::function<std::optional<Plan>(const PlannerInput&)>;

struct EpisodeOptions {
  double warmup = 2.5;     // [s] the expert drives first (history; seal-gen's first frame)
  double duration = 20.0;  // [s] of closed-loop driving after the warmup
  int plan_every = 5;      // world steps per planning tick (5: 2 Hz, seal-launch's rate)
  bool visibility = true;  // render both cameras at each planning tick (Sightings)
  int camera_width = 320, camera_height = 180;
  std::uint64_t camera_seed = 1;
  std::string weather = "clear";  // Cameras: a weather preset on both images, or clear
  seal::control::VehicleLimits limits;
  double hard_brake = 4.0;   // [m/s^2] a hard-braking event: deceleration beyond this
  double ttc_horizon = 5.0;  // [s] constant-velocity look-ahead of the time-to-collision
  bool record_ticks = true;  // fill EpisodeResult::ticks
  // Also keep every road user's state, the sightings and the plan in each TickRecord (replays).
  bool record_scene = false;
  // Plans that arrive between planning ticks (a realtime clock): called before every closed-loop
  // world step with the scenario time; a plan it returns (stamped with its origin and t0)
  // replaces the tracked one when valid, as a planning tick's plan does.
  std::function<std::optional<Plan>(double t)> arrivals;
};

// One world step of an episode (after the step).
struct TickRecord {
  double t = 0;  // [s]
  seal::control::VehicleState ego;
  bool planned = false;                                  // a planning tick
  bool plan_valid = false;                               // ... whose plan was valid
  double ttc = std::numeric_limits<double>::infinity();  // [s] at this step
  double route_progress = 0;                             // [m]
  bool red_light = false;  // the ego's box front crossed its stop line on red in this step
  // EpisodeOptions::record_scene: the road users after the step (index 0 the ego), and on
  // planning ticks what each camera saw and the new valid plan's waypoints in the world frame.
  std::vector<seal::scenarios::AgentState> agents;
  Sightings seen;
  std::vector<seal::geometry::Pose2> plan;
};

struct EpisodeResult {
  bool collided = false;
  int other_id = -1;        // the road user hit (the lowest id when several)
  std::string other_class;  // its DAIR type name ("Car", "Pedestrian", ...)
  bool other_parked = false;
  bool other_hazard = false;   // the hidden hazard vehicle (World::hidden_hazard_id)
  double collision_time = -1;  // [s] scenario time
  // The last planning tick from which full braking (max_decel) would have stopped the ego
  // before the point where it collided, and whether each camera saw the other party then;
  // when no tick was early enough, the first one. -1 / false without visibility.
  double last_avoidable_time = -1;
  bool seen_by_vehicle = false, seen_by_rsu = false;
  // First planning tick at which each camera saw the other party (-1: never before the crash).
  double first_seen_vehicle = -1, first_seen_rsu = -1;
  bool route_done = false;      // reached the route's end
  double completion_time = -1;  // [s] closed-loop time to the route's end (-1: not reached)
  double progress = 0;          // [m] along the route during the episode
  double route_length = 0;      // [m] left at the episode's start
  double driven_time = 0;       // [s] closed-loop time simulated
  double distance = 0;          // [m] driven (path length of the ego's rear axle)
  double min_ttc = std::numeric_limits<double>::infinity();  // [s]
  int red_lights = 0;            // stop lines crossed on red (TickRecord::red_light)
  int hard_brakes = 0;           // onsets of deceleration beyond hard_brake
  double max_decel = 0;          // [m/s^2] largest deceleration command
  double max_accel = 0;          // [m/s^2] largest acceleration command
  double max_abs_jerk = 0;       // [m/s^3] of the acceleration command's 0.5 s moving average
  double max_lateral_accel = 0;  // [m/s^2] v * yaw rate
  double max_route_offset = 0;   // [m] largest |lateral offset| from the route's path
  // Planning ticks; of those without a valid plan (with EpisodeOptions::arrivals: planning
  // periods in which no valid plan arrived).
  int plans = 0, invalid_plans = 0;
  // Wall time [ms] spent rendering the cameras, in the planner callback, and in the controller
  // and world steps with the per-step metrics (time-to-collision, collision test).
  double render_ms = 0, plan_ms = 0, step_ms = 0;
  std::vector<TickRecord> ticks;
};

// The episode an evaluation file or scenario block describes: warmup, duration, planning rate
// and cameras (the rest at their defaults).
[[nodiscard]] EpisodeOptions episode_options(const ClosedLoopConfig& config);

// Runs one episode on `world` (taken by value: the caller's world is left as it was).
[[nodiscard]] EpisodeResult run_episode(seal::scenarios::World world, const Planner& planner,
                                        const EpisodeOptions& options = {});

// Time to collision [s] of the ego now: the first time within `horizon` (0.1 s steps) at which
// the ego box, moving on at its speed and heading, overlaps the box of a road user moving on at
// its own; infinity when none does, when the ego stands still (< 0.1 m/s) or for road users
// behind the ego's rear axle. 0 when they overlap now.
[[nodiscard]] double time_to_collision(const seal::scenarios::World& world, double horizon);

}  // namespace seal::closedloop
