// The vehicle: plans at every tick of the run with the SEAL planner, pairing its own camera
// frame with the newest suitable infrastructure data received over DDS (staleness policy),
// validates and publishes each trajectory, and measures everything in DESIGN.md's metric
// section (L2, collision, BPS, latency, freshness) per frame and per weather.
//
// Never fatal per frame: a corrupt / truncated / oversized / unknown-encoding sample is counted
// and skipped, a failed or invalid plan goes through the fallback policy. results.json and
// frames.csv are written atomically every few ticks, at the end, and when `stop` becomes true.
#pragma once

#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

#include "seal/agents/run.hpp"

namespace seal::agents {

struct VehicleOptions {
  std::filesystem::path run_dir;       // results.json, frames.csv
  double barrier_timeout_s = -1.0;     // [s] wait for START, then start alone; < 0: the scenario's
  std::size_t max_sample_bytes = 64u << 20;  // larger infrastructure samples are skipped
  std::vector<std::string> peers;
  std::vector<std::string> interfaces;
};

// Exit codes: 0 done, 1 error (model cannot be loaded, ...), 130 stopped by signal (results
// written with what was measured).
int run_vehicle(const ScenarioConfig& config, const VehicleOptions& options, const Clock& clock,
                const std::atomic<bool>& stop);

}  // namespace seal::agents
