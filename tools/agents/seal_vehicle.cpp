// seal-vehicle: the vehicle agent (see seal/agents/vehicle_agent.hpp). Normally started by
// seal-launch; run by hand on a vehicle host with the run's resolved.yaml.
#include "agent_main.hpp"
#include "seal/agents/vehicle_agent.hpp"

int main(int argc, char** argv) {
  return seal::tools::agent_main(
      argc, argv, "seal-vehicle",
      "seal-vehicle: plan every tick of a scenario with the SEAL planner, using infrastructure "
      "data received over DDS, and write results.json / frames.csv.",
      -1.0, [](const seal::agents::ScenarioConfig& c, const seal::tools::AgentArgs& a) {
        seal::agents::VehicleOptions o;
        o.run_dir = a.run_dir;
        o.barrier_timeout_s = a.barrier_timeout_s;
        o.peers = a.peers;
        o.interfaces = a.interfaces;
        seal::agents::WallClock clock;
        return seal::agents::run_vehicle(c, o, clock, seal::tools::g_stop);
      });
}
