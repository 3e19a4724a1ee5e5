// The worlds closed-loop episodes are played in: drawn like seal-gen's (random_world_config, then
// a World), from a data seed and an episode index, and re-drawn when the recorded expert
// (World::step()) collides within the episode's time, as seal-gen re-draws such sequences, so
// every world is one the expert drives safely in open loop (the world as configured: a hazard
// vehicle that ignores the ego included). Deterministic.
#pragma once

#include <cstdint>

#include "seal/closedloop/config.hpp"
#include "seal/scenarios/world.hpp"

namespace seal::closedloop {

struct WorldSetOptions {
  std::uint64_t data_seed = 1;
  double hidden_hazard_rate = 0.0;  // share of four-way worlds with a hidden hazard
  bool hidden_hazard_only = false;  // re-draw until the world has a hidden hazard
  bool hazard_present = false;      // ... and its hazard vehicle (World::hidden_hazard_id)
  bool hazard_reacts = true;        // WorldConfig::hazard_reacts
  bool jaywalkers = false;          // WorldConfig::jaywalker set in every world
  double seconds = 22.5;            // [s] expert check: warmup + episode duration
};

struct EpisodeWorld {
  seal::scenarios::WorldConfig config;
  std::uint64_t world_seed = 0;
  int redraws = 0;  // draws rejected before this one
};

// The worlds of an evaluation file or scenario block (the expert check over warmup + duration).
[[nodiscard]] WorldSetOptions world_set_options(const ClosedLoopConfig& config);

// World `index` of the set (index >= 0). Throws std::runtime_error after 1000 rejected draws.
[[nodiscard]] EpisodeWorld episode_world(const WorldSetOptions& options, int index);

}  // namespace seal::closedloop
