// The roadside unit: publishes, per planning tick, the infrastructure camera frame of the tick's
// sample (stored JPEG bytes, re-encoded JPEG / PNG / raw, or frozen-encoder visual tokens) and
// a SceneDescriptor, each stamped with its capture time on the scenario clock.
//
// Start barrier: waits for the vehicle's READY (RunControl), then publishes START whose stamp
// is the wall time t0 of scenario time 0; at the end publishes FINISHED. Stops early when
// `stop` becomes true (SIGINT / SIGTERM). Writes channel-rsu.json (shim counters) to the run
// folder.
#pragma once

#include <atomic>
#include <filesystem>
#include <memory>

#include "seal/agents/run.hpp"

namespace seal::agents {

struct RsuOptions {
  std::filesystem::path run_dir;           // where channel-rsu.json goes
  double barrier_timeout_s = 60.0;         // [s] wait for the vehicle's READY
  std::vector<std::string> peers;          // unicast initial peers (multi-host)
  std::vector<std::string> interfaces;     // interface whitelist (multi-host)
};

// Exit codes: 0 done, 1 error, 6 no vehicle at the barrier, 130 stopped by signal.
int run_rsu(const ScenarioConfig& config, const RsuOptions& options, const Clock& clock,
            const std::atomic<bool>& stop);

}  // namespace seal::agents
