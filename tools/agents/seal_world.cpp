// seal-world: the world process of a closed-loop run (see seal/agents/closed_loop.hpp). Normally
// started by seal-launch beside seal-rsu and seal-vehicle, with the run's resolved.yaml.
#include "agent_main.hpp"
#include "seal/agents/closed_loop.hpp"

int main(int argc, char** argv) {
  return seal::tools::agent_main(
      argc, argv, "seal-world",
      "seal-world: play a scenario's closed_loop episodes: step the world at 10 Hz, render the "
      "vehicle and RSU cameras at each planning tick, send them on board, drive the ego along the "
      "vehicle's plans; writes results.json and episodes.csv.",
      60.0, [](const seal::agents::ScenarioConfig& c, const seal::tools::AgentArgs& a) {
        seal::agents::WorldOptions o;
        o.run_dir = a.run_dir;
        o.barrier_timeout_s = a.barrier_timeout_s;
        o.peers = a.peers;
        o.interfaces = a.interfaces;
        return seal::agents::run_world(c, o, seal::tools::g_stop);
      });
}
