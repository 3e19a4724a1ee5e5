// The vehicle: plans at every tick of the run with the SEAL planner, pairing its own camera
// frame with the newest suitable infrastructure data received over DDS (staleness policy, see
// infra_inbox.hpp), validates and publishes each trajectory, and measures it (L2, collision,
// bps, latency, freshness; docs/design.md's metric section) per frame and per weather.
//
// Never fatal per frame: a corrupt / truncated / oversized / unknown-encoding sample is counted
// and skipped, a failed or invalid plan goes through the fallback policy. results.json and
// frames.csv are written atomically every 10 ticks, at the end, and when `stop` becomes true.
//
// VehicleAgent is the agent as steps (set-up, start barrier, one tick, results) so that a
// driver other than run_vehicle (a test, a world process stepping the run) can run it tick by
// tick; run_vehicle is the loop seal-vehicle runs.
#pragma once

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "seal/agents/run.hpp"
#include "seal/agents/tick_record.hpp"

namespace seal::agents {

struct VehicleOptions {
  std::filesystem::path run_dir;    // results.json, frames.csv
  double barrier_timeout_s = -1.0;  // [s] wait for START, then start alone; < 0: the scenario's
  std::size_t max_sample_bytes = 64u << 20;  // larger infrastructure samples are skipped
  std::vector<std::string> peers;
  std::vector<std::string> interfaces;
};

class VehicleAgent {
 public:
  // Set-up: the run's samples, the planner (loaded and warmed up), the participant with its
  // readers and writers. Throws when the model cannot be loaded or DDS refuses an entity.
  // `clock` and `stop` must outlive the agent.
  VehicleAgent(const ScenarioConfig& config, const VehicleOptions& options, const Clock& clock,
               const std::atomic<bool>& stop);
  ~VehicleAgent();
  VehicleAgent(const VehicleAgent&) = delete;
  VehicleAgent& operator=(const VehicleAgent&) = delete;

  // Ticks of the run (one per selected sample).
  [[nodiscard]] std::size_t tick_count() const;
  [[nodiscard]] const Timeline& timeline() const;

  // Start barrier: sends READY, waits for the RSU's START (its stamp is t0; without an RSU, or
  // when none comes within the barrier timeout, t0 is 200 ms from now), sleeps until scenario
  // time 0 and opens the measurement window.
  void wait_for_start();

  // Tick k (0 <= k < tick_count(), in order): sleeps until its scenario time, chooses the
  // infrastructure data, plans, applies the fallback policy, publishes the trajectory and adds
  // the tick to the metrics and frames.csv (results rewritten every 10 ticks).
  TickRecord tick(std::size_t k);

  // Writes results.json and frames.csv with what was measured so far; `final_write` marks the
  // run complete when every tick was planned.
  void write_results(bool final_write);

  // Closes the measurement window, writes the final results and waits up to 1 s for the last
  // trajectory to be acknowledged.
  void finish();

  [[nodiscard]] std::size_t ticks_done() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Exit codes: 0 done, 1 error (model cannot be loaded, ...), 130 stopped by signal (results
// written with what was measured).
int run_vehicle(const ScenarioConfig& config, const VehicleOptions& options, const Clock& clock,
                const std::atomic<bool>& stop);

}  // namespace seal::agents
