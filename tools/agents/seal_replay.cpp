// seal-replay: plays a recorded bag onto DDS in place of the RSU, so that a live vehicle agent
// plans on the recorded stream (seal/agents/bag_replay.hpp, docs/bag.md).
//
// Exit codes: 0 done, 2 bad command line, scenario or bag, 6 no vehicle came to the barrier,
// 130 stopped by signal, 1 any other error.
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "agent_main.hpp"
#include "seal/agents/bag_replay.hpp"
#include "seal/common/files.hpp"

int main(int argc, char** argv) {
  std::string bag;
  double rate = 1.0;
  std::string times = "auto";
  bool quiet = false;
  const auto add_options = [&](CLI::App& app) {
    app.add_option("bag", bag,
                   "bag folder to play: a run's bag-rsu (what the RSU sent, at publication times) "
                   "or bag-vehicle (what the vehicle received, at reception times)")
        ->required();
    app.add_option("--rate", rate,
                   "play speed; 2 = twice as fast (run the vehicle with its time_scale times the "
                   "same factor)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    app.add_option("--times", times,
                   "which recorded times to play by: auto (reception times when the bag holds "
                   "received /seal/infra/* messages, else publication times), publication, "
                   "reception")
        ->check(CLI::IsMember({"auto", "publication", "reception"}))
        ->capture_default_str();
    app.add_flag("-q,--quiet", quiet, "no progress on stderr");
  };
  return seal::tools::agent_main(
      argc, argv, "seal-replay",
      "seal-replay: play a recorded bag onto DDS as the scenario's RSU (same domain, discovery, "
      "security and channel shim), after the vehicle's READY, at the recorded times shifted to "
      "now; START's t0 is shifted the same way. Give the run's resolved.yaml as --config; the "
      "summary goes to stdout and RUN_DIR/replay.json.",
      60.0,
      [&](const seal::agents::ScenarioConfig& c, const seal::tools::AgentArgs& a) {
        seal::agents::ReplayOptions o;
        o.bag = bag;
        o.rate = rate;
        o.times = times == "publication" ? seal::agents::ReplayTimes::kPublication
                  : times == "reception" ? seal::agents::ReplayTimes::kReception
                                         : seal::agents::ReplayTimes::kAuto;
        o.ready_timeout_s = a.barrier_timeout_s;
        o.peers = a.peers;
        o.interfaces = a.interfaces;
        if (!quiet) {
          o.progress = [](std::size_t done, std::size_t total) {
            if (done % 50 == 0 || done == total)
              std::fprintf(stderr, "seal-replay: %zu/%zu messages\n", done, total);
          };
        }
        seal::agents::ReplayStats s;
        try {
          s = seal::agents::replay_bag(c, o, seal::tools::g_stop);
        } catch (const seal::agents::ReplayError& e) {
          std::fprintf(stderr, "seal-replay: %s\n", e.what());
          return 2;
        }
        const std::string summary = seal::agents::replay_json(s);
        std::fputs(summary.c_str(), stdout);
        seal::common::write_file_atomic(std::filesystem::path(a.run_dir) / "replay.json", summary);
        if (seal::tools::g_stop) return 130;
        if (!s.vehicle_ready) {
          std::fprintf(stderr, "seal-replay: no READY from the vehicle within %.0f s\n",
                       a.barrier_timeout_s);
          return 6;
        }
        return 0;
      },
      add_options);
}
