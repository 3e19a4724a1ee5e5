// seal-vehicle: the vehicle agent (see seal/agents/vehicle_agent.hpp). Normally started by
// seal-launch; run by hand on a vehicle host with the run's resolved.yaml.
#include "agent_main.hpp"
#include "seal/agents/closed_loop.hpp"
#include "seal/agents/vehicle_agent.hpp"

int main(int argc, char** argv) {
  return seal::tools::agent_main(
      argc, argv, "seal-vehicle",
      "seal-vehicle: plan every tick of a scenario with the SEAL planner, using infrastructure "
      "data received over DDS, and write results.json / frames.csv (closed loop: plan each "
      "observation of the world process and answer with the trajectory; plans.csv).",
      -1.0, [](const seal::agents::ScenarioConfig& c, const seal::tools::AgentArgs& a) {
        const auto o = seal::tools::agent_options<seal::agents::VehicleOptions>(a);
        if (c.closed_loop) return seal::agents::run_closed_loop_vehicle(c, o, seal::tools::g_stop);
        seal::agents::WallClock clock;
        return seal::agents::run_vehicle(c, o, clock, seal::tools::g_stop);
      });
}
