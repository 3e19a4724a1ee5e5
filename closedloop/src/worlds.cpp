// Closed-loop episode worlds (worlds.hpp).
#include "seal/closedloop/worlds.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace seal::closedloop {
using seal::scenarios::World;

namespace {

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

bool expert_collides(World w, double seconds) {
  const int steps = static_cast<int>(std::lround(seconds / World::kDt));
  for (int k = 0; k < steps && !w.ego_route_done(); ++k) {
    w.step();
    if (w.ego_in_collision()) return true;
  }
  return false;
}

}  // namespace

WorldSetOptions world_set_options(const ClosedLoopConfig& c) {
  return {.data_seed = c.world_seed,
          .hidden_hazard_rate = c.hidden_hazards,
          .hidden_hazard_only = c.hidden_only || c.hazard_present,
          .hazard_present = c.hazard_present,
          .hazard_reacts = c.hazard_reacts,
          .jaywalkers = c.jaywalkers,
          .seconds = c.warmup_s + c.duration_s};
}

EpisodeWorld episode_world(const WorldSetOptions& o, int index) {
  constexpr int kMaxDraws = 1000;
  EpisodeWorld out;
  for (int attempt = 0; attempt < kMaxDraws; ++attempt) {
    const std::uint64_t seed =
        splitmix(o.data_seed * 1000003ull + static_cast<std::uint64_t>(index) * 7919ull +
                 static_cast<std::uint64_t>(attempt) * 104729ull);
    std::mt19937_64 rng(seed);
    out.config = seal::scenarios::random_world_config(rng, o.hidden_hazard_rate);
    out.world_seed = splitmix(seed ^ 0xABCDEFull);
    out.redraws = attempt;
    if (o.hidden_hazard_only && !out.config.hidden_hazard) continue;
    out.config.hazard_reacts = o.hazard_reacts;
    out.config.jaywalker = out.config.jaywalker || o.jaywalkers;
    World w(out.config, out.world_seed);
    if (o.hazard_present && w.hidden_hazard_id() < 0) continue;
    if (!expert_collides(std::move(w), o.seconds)) return out;
  }
  throw std::runtime_error("closed-loop world " + std::to_string(index) + ": no usable world in " +
                           std::to_string(kMaxDraws) + " draws");
}

}  // namespace seal::closedloop
