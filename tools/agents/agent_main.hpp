// Shared main() of seal-rsu and seal-vehicle: CLI, resolved scenario, signals, exit code.
#pragma once

#include <atomic>
#include <csignal>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "seal/agents/run.hpp"
#include "seal/agents/scenario.hpp"
#include "seal/common/cli.hpp"

namespace seal::tools {

inline std::atomic<bool> g_stop{false};
inline void on_signal(int) { g_stop = true; }

struct AgentArgs {
  std::string config;
  std::string run_dir = ".";
  int domain = -1;
  std::vector<std::string> peers;
  std::vector<std::string> interfaces;
  std::vector<std::string> sets;
  double barrier_timeout_s = 0;
};

// The agent options every agent shares, from the command line.
template <class Options>
Options agent_options(const AgentArgs& a) {
  Options o;
  o.run_dir = a.run_dir;
  o.barrier_timeout_s = a.barrier_timeout_s;
  o.peers = a.peers;
  o.interfaces = a.interfaces;
  return o;
}

// Parses the common options (and the tool's, from `add_options`), loads the scenario and calls
// `run`. Exit codes: 2 bad command line or scenario, otherwise what `run` returns (1 for
// exceptions).
inline int agent_main(
    int argc, char** argv, const char* name, const char* about, double default_barrier_s,
    const std::function<int(const seal::agents::ScenarioConfig&, const AgentArgs&)>& run,
    const std::function<void(CLI::App&)>& add_options = {}) {
  AgentArgs a;
  a.barrier_timeout_s = default_barrier_s;
  CLI::App app{about};
  app.add_option("--config", a.config, "scenario YAML (normally the run folder's resolved.yaml)")
      ->required();
  app.add_option("--run-dir", a.run_dir, "folder for this agent's outputs")->capture_default_str();
  app.add_option("--domain", a.domain, "DDS domain id (overrides the scenario's), 0..232")
      ->check(CLI::Range(0, 232));
  app.add_option("--peer", a.peers,
                 "unicast initial peer IPv4[:port] (repeatable; disables multicast discovery)");
  app.add_option("--interface", a.interfaces,
                 "only use this local IPv4 interface address (repeatable)");
  app.add_option("--set", a.sets, "override a scenario field: key.path=value (repeatable)");
  app.add_option("--barrier-timeout", a.barrier_timeout_s,
                 default_barrier_s < 0 ? "[s] how long to wait at the start barrier (default: the "
                                         "scenario's vehicle.barrier_timeout_s)"
                                       : "[s] how long to wait at the start barrier")
      ->check(CLI::PositiveNumber);
  if (add_options) add_options(app);  // the tool's own options
  if (const auto rc = seal::common::parse_cli(app, argc, argv, name)) return *rc;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  seal::agents::ScenarioConfig config;
  try {
    config = seal::agents::load_scenario(a.config, a.sets);
    if (a.domain >= 0) config.domain_id = a.domain;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 2;
  }
  try {
    return run(config, a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 1;
  }
}

}  // namespace seal::tools
