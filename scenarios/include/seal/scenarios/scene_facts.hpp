// Scene facts of a world instant, the input of the scene descriptions (description.hpp): what
// seal-gen writes into each frame's sidecar and what closed-loop planners are told, so both
// describe a view by the same rules.
#pragma once

#include "seal/scenarios/description.hpp"
#include "seal/scenarios/world.hpp"

namespace seal::scenarios {

// The facts that do not depend on a camera: layout, intention, lanes, signal state of the ego's
// approach, ego speed and the distance from the ego box's front to the stop line / crosswalk.
[[nodiscard]] SceneFacts scene_facts(const WorldMap& map, const WorldConfig& config,
                                     const WorldSnapshot& snapshot);

// Agent `a` as seen from the ego (ego frame), with whether a pedestrian is on a crosswalk.
[[nodiscard]] SeenAgent seen_agent(const AgentState& a, const AgentState& ego, const WorldMap& map);

// Adds an agent the vehicle camera sees to `facts`; a parked one 0-40 m ahead and more than
// 1 m to the right sets occluder_right.
void add_vehicle_seen(SceneFacts& facts, const AgentState& a, const AgentState& ego,
                      const WorldMap& map);

}  // namespace seal::scenarios
