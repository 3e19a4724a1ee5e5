// The vehicle's scene description in closed loop (describe.hpp).
#include "seal/closedloop/describe.hpp"

#include <cmath>
#include <random>

#include "seal/scenarios/scene_facts.hpp"

namespace seal::closedloop {

std::string describe_vehicle_camera(const seal::scenarios::World& world, const Sightings& seen,
                                    std::uint64_t seed) {
  const seal::scenarios::WorldSnapshot snap = world.snapshot();
  seal::scenarios::SceneFacts facts =
      seal::scenarios::scene_facts(world.map(), world.config(), snap);
  const auto& ego = snap.agents[0];
  for (std::size_t a = 1; a < snap.agents.size(); ++a) {
    if (snap.agents[a].active && a < seen.vehicle.size() && seen.vehicle[a])
      seal::scenarios::add_vehicle_seen(facts, snap.agents[a], ego, world.map());
  }
  std::mt19937_64 rng(seed ^ static_cast<std::uint64_t>(std::llround(world.time() * 10.0)) *
                                 0x9E3779B97F4A7C15ull);
  return seal::scenarios::describe_vehicle_view(facts, rng);
}

}  // namespace seal::closedloop
