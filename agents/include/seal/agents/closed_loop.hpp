// Closed loop over DDS: three processes, as seal-launch starts them for a scenario with a
// closed_loop block (docs/closed-loop.md, "Over DDS").
//
//   seal-world    owns the world and plays the episodes (seal::closedloop::run_episode). At each
//                 planning tick it renders both cameras and publishes, on board (plain UDP /
//                 SHM, never the impaired link), the VehicleObservation (vehicle camera, ego
//                 state, the vehicle's scene description) and the RSU camera (raw) to the RSU
//                 process; then it waits (lockstep) up to closed_loop.plan_timeout_s for the
//                 vehicle's PlannedTrajectory of that tick and steps the world 1 / plan_hz s.
//   seal-rsu      encodes each RSU camera image (rsu.encoding: jpeg / png / raw) and sends it
//                 to the vehicle through the channel shim (rsu_to_vehicle), as in replays.
//   seal-vehicle  plans each observation with the SEAL planner and the RSU frame of the same
//                 tick when it arrives within vehicle.wait_ms (policy wait; newest fresh one
//                 otherwise, vehicle.staleness_ms on the run's scenario clock), and answers with
//                 the trajectory on board.
//
// Start: the vehicle loads its model, opens its shim reader, then its on-board readers; the RSU
// opens its on-board reader once its shim writer has met the vehicle's reader; the world starts
// when both on-board readers are there (the RSU after at most 10 s; without it, the vehicle plans
// alone). End: the world publishes FINISHED on rt/seal/world/control and the agents exit; a
// world that disappears ends them too (its writers unmatch). Tick numbers count planning ticks
// over the whole run; the scenario clock of the run stamps tick g at g / plan_hz seconds.
#pragma once

#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

#include "seal/agents/rsu_agent.hpp"
#include "seal/agents/scenario.hpp"
#include "seal/agents/vehicle_agent.hpp"

namespace seal::agents {

struct WorldOptions {
  std::filesystem::path run_dir;    // results.json, episodes.csv
  double barrier_timeout_s = 60.0;  // [s] wait for the vehicle's readers
  std::vector<std::string> peers;
  std::vector<std::string> interfaces;
};

// The on-board participant of a closed-loop process: the scenario's domain, discovery and
// interfaces, plain UDP (SHM with transport shm) and never the shim. `name` labels it.
[[nodiscard]] std::unique_ptr<Participant> make_onboard_participant(
    const ScenarioConfig& config, Role role, const std::string& name,
    const std::vector<std::string>& peers, const std::vector<std::string>& interfaces);

// Exit codes: 0 done, 1 error, 6 no vehicle at the barrier, 130 stopped by signal (results
// written with the episodes done).
int run_world(const ScenarioConfig& config, const WorldOptions& options,
              const std::atomic<bool>& stop);
// Exit codes: 0 done (FINISHED, or the world went away), 1 error, 130 stopped by signal.
int run_closed_loop_vehicle(const ScenarioConfig& config, const VehicleOptions& options,
                            const std::atomic<bool>& stop);
int run_closed_loop_rsu(const ScenarioConfig& config, const RsuOptions& options,
                        const std::atomic<bool>& stop);

}  // namespace seal::agents
