// Cooperative driving world: road layouts (4-way / T intersections, straight roads with a
// mid-block crosswalk), lanes, crosswalks, optional signals, parked large vehicles that occlude,
// traffic driven by IDM car-following and first-come gap acceptance, pedestrians and cyclists,
// and an expert ego planner that yields to conflicting traffic and pedestrians using ground truth
// (so the right plan often depends on agents only the infrastructure camera sees).
//
// Frames: the world is simulated in a local frame (intersection centre at the origin, z up,
// metres); WorldMap::local_to_world places it in the SPD world frame. Vehicles move with a
// kinematic bicycle model tracking their lane path (pure pursuit), 10 Hz (two 0.05 s substeps).
// Agent 0 is the ego; its pose is the rear-axle reference point (seal::geometry convention); other
// agents' poses are box centres. Deterministic for a given (config, seed). Not thread-safe.
// Closed loop (docs/closed-loop.md): World::step(EgoMotion) moves the ego where an external
// controller puts it; a World is copyable, so a planner may simulate a copy ahead.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "seal/geometry/box.hpp"
#include "seal/scenarios/spd.hpp"

namespace seal::scenarios {

enum class Layout { kFourWay, kTJunction, kStraight };
enum class Intention { kLeft, kStraight, kRight };
[[nodiscard]] const char* layout_name(Layout l);
[[nodiscard]] const char* intention_name(Intention i);

struct Vec2 {
  double x = 0, y = 0;
};

// A lane-level path with arc length; points every ~0.5 m.
struct Path {
  std::vector<Vec2> pts;
  std::vector<double> s;          // cumulative arc length [m]
  std::vector<double> heading;    // [rad]
  std::vector<double> curvature;  // [1/m]
  int arm_in = -1, arm_out = -1;  // arm indices (-1 for pedestrian paths)
  int lane = 0;                   // inbound lane index, 0 = next to the centre line
  Intention turn = Intention::kStraight;
  double stop_s = -1;       // arc length of the stop line (vehicles at intersections), else -1
  double box_enter_s = -1;  // arc length where the path enters the junction box
  double box_exit_s = -1;
  bool pedestrian = false;
  [[nodiscard]] double length() const { return s.empty() ? 0.0 : s.back(); }
  [[nodiscard]] Vec2 at(double arc) const;
  [[nodiscard]] double heading_at(double arc) const;
  [[nodiscard]] double curvature_at(double arc) const;
  // Index of the segment [s[i], s[i+1]) that holds arc length a (a within [0, length()]).
  [[nodiscard]] std::size_t segment_at(double a) const;
  // Arc length of the point nearest to p, searched in [lo, hi]; lateral offset (left +) out.
  [[nodiscard]] double project(Vec2 p, double lo, double hi, double* lateral = nullptr) const;
};

// Static scene elements, for the renderer and descriptions.
struct GroundPolygon {
  std::vector<Vec2> pts;  // convex, counter-clockwise
  SemanticClass cls = SemanticClass::kRoad;
  std::array<std::uint8_t, 3> rgb{90, 90, 90};
  double z = 0.0;  // [m] height of the surface (sidewalks 0.15)
};
struct StaticBox {  // buildings, poles, signal heads
  Vec2 centre;
  double length = 1, width = 1, height = 1, yaw = 0, z0 = 0;
  SemanticClass cls = SemanticClass::kBuilding;
  std::array<std::uint8_t, 3> rgb{150, 140, 130};
  int signal_arm = -1;  // signal heads: the arm whose light it shows
  bool windows = false;
};

struct Crosswalk {
  int arm = -1;        // -1: mid-block
  Vec2 a, b;           // end points on the two sidewalks (centre line of the crosswalk)
  double width = 3.0;  // [m]
};

struct WorldMap {
  Layout layout = Layout::kFourWay;
  std::vector<double> arm_angles;  // outward direction of each arm [rad]
  int lanes_per_direction = 1;
  double lane_width = 3.5;    // [m]
  double shoulder = 2.5;      // [m] parking strip each side
  double box_half = 10.0;     // [m] junction box half size
  double arm_length = 160.0;  // [m]
  bool signalised = false;
  std::vector<Path> paths;  // vehicle and pedestrian paths
  std::vector<Crosswalk> crosswalks;
  std::vector<GroundPolygon> ground;  // road, shoulders, sidewalks, markings (draw in order)
  std::vector<StaticBox> boxes;       // buildings, poles, signal heads
  RigidTransform local_to_world;
  std::string intersection_loc;
  // Infrastructure camera pose in the local frame: position (z up) and yaw / pitch [rad].
  std::array<double, 3> infra_position{0, 0, 6.5};
  double infra_yaw = 0.0;
  double infra_pitch = 0.3;  // down-tilt
  // Focal-length factor of the infrastructure camera over the shared intrinsic (1: the 47.5 deg
  // lens of both cameras; hidden-hazard worlds: a longer lens up the occluded arm).
  double infra_zoom = 1.0;
};

struct Agent {
  int id = 0;
  seal::geometry::ObstacleClass cls = seal::geometry::ObstacleClass::kCar;
  double length = 4.5, width = 1.85, height = 1.5;  // [m]
  double x = 0, y = 0, yaw = 0;                     // local frame
  double v = 0, a = 0;                              // [m/s], [m/s^2]
  double yaw_rate = 0;                              // [rad/s]
  int path = -1;                                    // -1: parked
  double s = 0;                                     // arc length on the path
  double v_desired = 10;                            // [m/s]
  bool active = true;                               // false: not yet spawned or left the map
  bool parked = false;
  double start_time = 0;  // [s] pedestrians/late vehicles appear at this time
  double trigger_time =
      -1;  // [s] pedestrians: wait until the ego is this close (in time) to the crossing
  std::array<std::uint8_t, 3> rgb{180, 30, 30};
  // Planner state (read by others one step later).
  bool yielding = false;
  int yield_to = -1;         // agent id yielded to this step
  std::string yield_reason;  // "", "pedestrian", "vehicle", "signal", "leader"
};

// Per-sequence configuration drawn by random_world_config.
struct WorldConfig {
  Layout layout = Layout::kFourWay;
  Intention intention = Intention::kStraight;
  int lanes_per_direction = 1;
  bool signalised = false;
  int vehicles = 8;  // moving NPC vehicles (cars, trucks, buses, vans)
  int cyclists = 1;
  int pedestrians = 4;             // on crosswalks
  int occluders = 1;               // parked trucks/buses near the ego's approach / corners
  bool jaywalker = false;          // a pedestrian steps out from behind the parked vehicle ahead
  double ego_speed = 10;           // [m/s] desired
  double ego_start_distance = 40;  // [m] to the stop line / crosswalk
  double ego_start_speed = 8;      // [m/s]
  double signal_offset = 0;        // [s] phase offset
  // Hidden hazard (four-way junctions only): in half of these worlds a vehicle from the arm on the
  // ego's right (in the other half none, nor the ordinary critical crossing vehicle), timed to
  // reach the ego's path first so that the expert must yield, behind a parked truck / bus at the
  // ego's right kerb; the RSU pole stands at the near-left corner looking up that arm. The
  // vehicle camera (47 deg wide, looking down its lane) cannot see the hazard until the ego is at
  // the junction; the RSU camera can. Unsignalised. The expert keeps its speed towards such a
  // conflict until it needs 2.2 m/s^2 to stop, so its own deceleration does not give the hazard
  // away before then.
  bool hidden_hazard = false;
  // Hazard twins (GenOptions::hazard_twins; only matters with hidden_hazard): 0 off; 1 the world
  // as drawn; 2 its twin, the same world with the hidden hazard's presence inverted. In 1 and 2
  // the hazard vehicle's draws come from a random stream of their own, so both members share
  // every other draw: the same map, occluder, ego and background traffic (up to interactions
  // with the hazard vehicle), i.e. the same vehicle view until the hazard shows in it.
  int hazard_twin = 0;
  // false: the hidden hazard vehicle does not yield to the ego at the junction (a driver who
  // does not see it and keeps its priority); it still brakes for the ego in its lane ahead, as
  // for any leader. true (seal-gen's worlds): it yields to the ego as every other vehicle does.
  bool hazard_reacts = true;
};

// Draws a diverse configuration (layout, intention, densities, speeds) from rng. With
// hidden_hazard_rate > 0, that share of the four-way worlds gets a hidden hazard (and an ego
// starting 40-70 m before its stop line, so the hazard falls into the recorded futures); with
// 0 (the default) the draws and worlds are exactly those without the option.
[[nodiscard]] WorldConfig random_world_config(std::mt19937_64& rng,
                                              double hidden_hazard_rate = 0.0);

// Snapshot of all agents at one instant (interpolated between steps when needed).
struct AgentState {
  int id;
  seal::geometry::ObstacleClass cls;
  double length, width, height;
  double x, y, yaw, v, a, yaw_rate;
  bool active, parked;
  std::array<std::uint8_t, 3> rgb;
};
struct WorldSnapshot {
  double t = 0;
  std::vector<AgentState> agents;  // index 0 = ego
  std::vector<int> signal_state;   // per arm: 0 red, 1 yellow, 2 green (empty if unsignalised)
  // Ego planner flags at this step.
  bool ego_yielding = false;
  std::string ego_yield_reason;
  int ego_yield_to = -1;
};

struct WorldConflicts;  // precomputed path conflict tables (world_map.cpp)

// The ego's state at the end of a step as an external controller integrated it (closed loop):
// rear-axle reference pose in the local frame, speed, acceleration and yaw rate over the step.
struct EgoMotion {
  double x = 0, y = 0, yaw = 0;
  double v = 0, a = 0, yaw_rate = 0;
};

class World {
 public:
  static constexpr double kDt = 0.1;  // [s]

  World(const WorldConfig& config, std::uint64_t seed);

  // One step with the ego driven by the expert (the recorded worlds of seal-gen).
  void step();
  // One step with the ego moved to `ego_next` (closed loop). Everything else is as in step():
  // every vehicle plans from the state at the start of the step, the ego included, so the others
  // read the ego's yielding flags and see it where it is, on its route's path (its arc length
  // is the projection of its position), as they see each other; then they move and the ego is
  // placed. The ego leaves the map (inactive) at its route's end as the expert does.
  void step(const EgoMotion& ego_next);
  [[nodiscard]] double time() const { return t_; }
  [[nodiscard]] const WorldMap& map() const { return map_; }
  [[nodiscard]] const WorldConfig& config() const { return cfg_; }
  [[nodiscard]] const std::vector<Agent>& agents() const { return agents_; }
  [[nodiscard]] WorldSnapshot snapshot() const;
  // Signal state of an arm now: 0 red, 1 yellow, 2 green; 2 when unsignalised.
  [[nodiscard]] int signal_state(int arm) const;
  // True when the ego box overlaps a vehicle/cyclist box or a pedestrian box now.
  [[nodiscard]] bool ego_in_collision() const;
  // Ids of the active road users (parked ones included) whose boxes overlap the ego box now
  // (seal::geometry::ego_box against each agent's box).
  [[nodiscard]] std::vector<int> ego_collisions() const;
  // The ego's route (its path): arc length driven since the start [m], the length it can drive
  // before it leaves the map [m], its lateral offset from the path now (left +) [m], and whether
  // it has reached the end (the ego is then inactive).
  [[nodiscard]] double ego_route_progress() const;
  [[nodiscard]] double ego_route_length() const;
  [[nodiscard]] double ego_route_offset() const;
  [[nodiscard]] bool ego_route_done() const { return !agents_[0].active; }
  // Id of the hidden hazard vehicle (WorldConfig::hidden_hazard), -1 when the world has none.
  [[nodiscard]] int hidden_hazard_id() const { return hidden_hazard_id_; }

 private:
  void build_map(std::mt19937_64& rng);
  void spawn_agents(std::mt19937_64& rng);
  void plan_vehicle(Agent& a);
  void move_vehicle(Agent& a, double accel);
  void move_pedestrian(Agent& p);
  void advance(const EgoMotion* ego_next);
  void place_ego(const EgoMotion& m);

  WorldConfig cfg_;
  WorldMap map_;
  std::vector<Agent> agents_;
  std::vector<double> accel_cmd_;
  double t_ = 0;
  std::mt19937_64 rng_;
  int ego_path_ = -1;
  int hidden_hazard_id_ = -1;
  double ego_start_s_ = 0;  // [m] the ego's arc length on its path at t = 0
  std::shared_ptr<const WorldConflicts> conflicts_;
};

// Linear interpolation of two snapshots (yaw by shortest angle); w in [0, 1].
[[nodiscard]] WorldSnapshot interpolate(const WorldSnapshot& a, const WorldSnapshot& b, double w);

}  // namespace seal::scenarios
