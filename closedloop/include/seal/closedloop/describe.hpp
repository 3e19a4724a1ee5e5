// The vehicle's own scene description at a closed-loop planning tick, by seal-gen's rules
// (scene_facts.hpp, description.hpp): layout, intention, the signal, and the road users the
// vehicle camera sees. Phrasing is seeded by `seed` and the scenario time.
#pragma once

#include <cstdint>
#include <string>

#include "seal/closedloop/sightings.hpp"
#include "seal/scenarios/world.hpp"

namespace seal::closedloop {

[[nodiscard]] std::string describe_vehicle_camera(const seal::scenarios::World& world,
                                                  const Sightings& seen, std::uint64_t seed);

}  // namespace seal::closedloop
