// The roadside unit: publishes, per planning tick, the infrastructure camera frame of the tick's
// sample (stored JPEG bytes, re-encoded JPEG / PNG / raw, or frozen-encoder visual tokens) and
// a SceneDescriptor, each stamped with its capture time on the scenario clock.
//
// Start barrier: waits for the vehicle's READY (RunControl), then publishes START whose stamp
// is the wall time t0 of scenario time 0; at the end publishes FINISHED. Stops early when
// `stop` becomes true (SIGINT / SIGTERM). Writes channel-rsu.json (shim counters) to the run
// folder.
//
// RsuAgent is the agent as steps (set-up, barrier, one tick, finish) for drivers other than
// run_rsu; run_rsu is the loop seal-rsu runs.
#pragma once

#include <atomic>
#include <filesystem>
#include <memory>

#include "seal/agents/run.hpp"
#include "seal/idl/topics.hpp"
#include "seal/scenarios/image_io.hpp"

namespace seal::agents {

struct RsuOptions {
  std::filesystem::path run_dir;        // where channel-rsu.json goes
  double barrier_timeout_s = 60.0;      // [s] wait for the vehicle's READY
  std::vector<std::string> peers;       // unicast initial peers (multi-host)
  std::vector<std::string> interfaces;  // interface whitelist (multi-host)
};

class RsuAgent {
 public:
  // Set-up: the run's samples, the token encoder (token encodings only: the vehicle's
  // checkpoint), the participant with its writers and the RunControl reader. `clock` and
  // `stop` must outlive the agent.
  RsuAgent(const ScenarioConfig& config, const RsuOptions& options, const Clock& clock,
           const std::atomic<bool>& stop);
  ~RsuAgent();
  RsuAgent(const RsuAgent&) = delete;
  RsuAgent& operator=(const RsuAgent&) = delete;

  [[nodiscard]] std::size_t tick_count() const;

  // Waits for the vehicle's READY, then publishes START with t0 one second ahead; or, when the
  // vehicle says RUNNING (this RSU started late or was restarted), joins its t0 from
  // first_tick() on. Returns 0 when the run can start, 6 when neither came within the barrier
  // timeout, 130 when stopped (the channel counters are written in both cases).
  int wait_for_vehicle();

  // The first tick to publish: 0, or after a join the first still ahead of the clock.
  [[nodiscard]] std::size_t first_tick() const;

  // Tick k (in order): encodes its infrastructure sample ahead of time, sleeps until its capture
  // time, then publishes the descriptor and the frame / tokens. Returns false when stopped
  // before publishing.
  bool tick(std::size_t k);

  // Publishes FINISHED, lets the last samples leave the shim and writes channel-rsu.json.
  void finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Exit codes: 0 done, 1 error, 6 no vehicle at the barrier, 130 stopped by signal.
int run_rsu(const ScenarioConfig& config, const RsuOptions& options, const Clock& clock,
            const std::atomic<bool>& stop);

// `image` as the scenario's RSU sends it (rsu.encoding jpeg / png / raw at rsu.scale and
// rsu.quality): encoding, size, scale, quality and data of `frame`; other encodings send raw.
void encode_camera_image(const ScenarioConfig& config, const seal::scenarios::RgbImage& image,
                         idl::CameraFrame& frame);

}  // namespace seal::agents
