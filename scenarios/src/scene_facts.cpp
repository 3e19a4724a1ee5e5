// Scene facts of a world instant (scene_facts.hpp).
#include "seal/scenarios/scene_facts.hpp"

#include <cmath>

namespace seal::scenarios {
using seal::geometry::Pose2;

SceneFacts scene_facts(const WorldMap& map, const WorldConfig& config,
                       const WorldSnapshot& snapshot) {
  SceneFacts f;
  f.layout = layout_name(map.layout);
  f.intention = intention_name(config.intention);
  f.lanes_per_direction = map.lanes_per_direction;
  f.signalised = map.signalised;
  f.signal_state = snapshot.signal_state.empty() ? 2 : snapshot.signal_state[0];
  const AgentState& ego = snapshot.agents[0];
  f.ego_speed = ego.v;
  // Arm 0 runs along +x direction of angle 0; the ego approaches from +x towards the origin.
  const double stop = map.layout == Layout::kStraight ? 3.0 : map.box_half + 4.0;
  const double along = ego.x * std::cos(map.arm_angles[0]) + ego.y * std::sin(map.arm_angles[0]);
  f.distance_to_junction =
      along - seal::geometry::kEgoCentreOffset - seal::geometry::kEgoLength / 2 - stop;
  return f;
}

SeenAgent seen_agent(const AgentState& a, const AgentState& ego, const WorldMap& map) {
  const Pose2 p = seal::geometry::relative_pose({ego.x, ego.y, ego.yaw}, {a.x, a.y, a.yaw});
  SeenAgent s;
  s.cls = a.cls;
  s.x = p.x;
  s.y = p.y;
  s.heading = p.yaw;
  s.speed = a.v;
  s.parked = a.parked;
  if (a.cls == seal::geometry::ObstacleClass::kPedestrian) {
    const double wr = map.lanes_per_direction * map.lane_width + map.shoulder;
    for (const auto& cw : map.crosswalks) {
      const double dx = cw.b.x - cw.a.x, dy = cw.b.y - cw.a.y, len = std::hypot(dx, dy);
      const double t = ((a.x - cw.a.x) * dx + (a.y - cw.a.y) * dy) / (len * len);
      const double lat = std::abs((a.x - cw.a.x) * dy - (a.y - cw.a.y) * dx) / len;
      const double along = t * len - len / 2;
      if (lat < cw.width && std::abs(along) < wr) s.on_crosswalk = true;
    }
  }
  return s;
}

void add_vehicle_seen(SceneFacts& facts, const AgentState& a, const AgentState& ego,
                      const WorldMap& map) {
  const SeenAgent s = seen_agent(a, ego, map);
  if (a.parked && s.x > 0 && s.x < 40 && s.y < -1.0) facts.occluder_right = true;
  facts.agents.push_back(s);
}

}  // namespace seal::scenarios
