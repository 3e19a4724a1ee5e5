// seal-rsu: the roadside-unit agent (see seal/agents/rsu_agent.hpp). Normally started by
// seal-launch; run by hand on a roadside host with the run's resolved.yaml.
#include <cmath>
#include <cstdio>

#include "agent_main.hpp"
#include "seal/agents/closed_loop.hpp"
#include "seal/agents/rsu_agent.hpp"

int main(int argc, char** argv) {
  return seal::tools::agent_main(
      argc, argv, "seal-rsu",
      "seal-rsu: publish the infrastructure camera frames, descriptors or visual tokens of a "
      "scenario over DDS, one per planning tick, after the vehicle's start barrier (closed loop: "
      "encode the RSU camera the world process renders and send it to the vehicle).",
      60.0, [](const seal::agents::ScenarioConfig& c, const seal::tools::AgentArgs& a) {
        const auto o = seal::tools::agent_options<seal::agents::RsuOptions>(a);
        if (c.closed_loop) return seal::agents::run_closed_loop_rsu(c, o, seal::tools::g_stop);
        const double offset_s = c.faults.rsu_clock_offset_s;
        if (offset_s != 0.0)
          std::fprintf(stderr, "seal-rsu: fault: this RSU's clock is off by %+.3f s\n", offset_s);
        seal::agents::WallClock clock(std::llround(offset_s * 1e9));
        return seal::agents::run_rsu(c, o, clock, seal::tools::g_stop);
      });
}
