// Pieces the agents (seal-rsu, seal-vehicle) share: which samples a run plays, the
// participant each agent uses, and the run's clock and timeline.
//
// Timeline: planning tick k happens at scenario time k / rate_hz. The RSU publishes the
// infrastructure frame matched to tick k's sample at its capture time (tick time plus the
// dataset's capture skew between the two cameras); the vehicle plans at the tick time.
// Scenario time maps to wall time through t0 (agreed at the start barrier) and time_scale.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "seal/agents/deployment.hpp"
#include "seal/agents/participant.hpp"
#include "seal/agents/run_files.hpp"
#include "seal/agents/scenario.hpp"
#include "seal/channel/shim_transport.hpp"
#include "seal/idl/topics.hpp"
#include "seal/scenarios/sample.hpp"

namespace seal::agents {

// Clock of the agents' logic (injected so tests can drive time).
class Clock {
 public:
  virtual ~Clock() = default;
  [[nodiscard]] virtual std::int64_t now_ns() const = 0;  // wall clock, ns since epoch
  virtual void sleep_until_ns(std::int64_t wall_ns) const = 0;
};

// CLOCK_REALTIME: shared by processes on one host (and by hosts that run NTP/PTP). `offset_ns`
// is added to every reading: a host whose clock is off by that much (faults.rsu_clock_offset_s).
class WallClock final : public Clock {
 public:
  explicit WallClock(std::int64_t offset_ns = 0) : offset_ns_(offset_ns) {}
  [[nodiscard]] std::int64_t now_ns() const override;
  void sleep_until_ns(std::int64_t wall_ns) const override;

 private:
  std::int64_t offset_ns_ = 0;
};

struct Timeline {
  std::int64_t t0_wall_ns = 0;
  double rate_hz = 2.0;
  double time_scale = 1.0;
  // Scenario time of tick k [ns].
  [[nodiscard]] std::int64_t tick_ns(std::size_t k) const {
    return static_cast<std::int64_t>(static_cast<double>(k) * 1e9 / rate_hz);
  }
  // Wall time at which scenario time `scenario_ns` happens.
  [[nodiscard]] std::int64_t wall_ns(std::int64_t scenario_ns) const {
    return t0_wall_ns + static_cast<std::int64_t>(static_cast<double>(scenario_ns) / time_scale);
  }
  // Scenario time at wall time `wall` [ns].
  [[nodiscard]] std::int64_t scenario_ns(std::int64_t wall) const {
    return static_cast<std::int64_t>(static_cast<double>(wall - t0_wall_ns) * time_scale);
  }
};

// The samples a run plays, in tick order: every sample of the dataset whose weather is listed
// in dataset.weathers, or `frames` of them spread evenly when frames > 0. Both agents call this
// on the same dataset and configuration, so tick k means the same sample everywhere.
[[nodiscard]] std::vector<seal::scenarios::Sample> select_samples(const ScenarioConfig& config);

// Capture skew of the infrastructure frame relative to the vehicle frame [ns] (0 if unmatched).
[[nodiscard]] std::int64_t infra_skew_ns(const seal::scenarios::Sample& s);

struct AgentParticipant {
  std::shared_ptr<seal::channel::ShimHandle> shim;  // null unless transport is shim
  std::unique_ptr<Participant> participant;
};

// The ParticipantOptions of one agent (without the shim descriptor): domain, name, XML profile
// (dds.*), discovery (discovery.*: initial peers = `peers` + discovery.peers + in mode peers the
// other agent's address; mode server: the discovery server), UDP interfaces (`interfaces`, else
// this agent's address) and, with security.enabled, the files of its identity in security.pki.
[[nodiscard]] ParticipantOptions agent_participant_options(
    const ScenarioConfig& config, Role role, const std::vector<std::string>& peers = {},
    const std::vector<std::string>& interfaces = {});

// The participant of one agent: agent_participant_options() plus the transport: the shim
// (egress = this agent's outgoing link profile, ingress ideal), plain UDP / SHM, or the XML
// profile's. Peers / interfaces from `peers` / `interfaces` (multi-host runs, --peer /
// --interface).
[[nodiscard]] AgentParticipant make_agent_participant(
    const ScenarioConfig& config, Role role, const std::vector<std::string>& peers = {},
    const std::vector<std::string>& interfaces = {});

// The start-barrier message `agent` ("rsu" / "vehicle") sends about run `run_id`: `command` at
// `stamp_ns` (wall clock; for START the agreed scenario start) with the frames it expects or sent.
[[nodiscard]] idl::RunControl run_control(std::int64_t stamp_ns, const std::string& run_id,
                                          const std::string& agent, idl::RunCommand command,
                                          std::size_t frames);

// The Fast DDS version for results.json ("fastdds").
[[nodiscard]] std::string fastdds_version();

}  // namespace seal::agents
