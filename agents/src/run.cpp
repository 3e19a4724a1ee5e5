#include "seal/agents/run.hpp"

#include <fastrtps/config.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <thread>

#include "seal/idl/time.hpp"
#include "seal/scenarios/spd.hpp"

namespace seal::agents {

std::int64_t WallClock::now_ns() const { return wall_clock_ns() + offset_ns_; }

void WallClock::sleep_until_ns(std::int64_t wall_ns) const {
  const std::int64_t delta = wall_ns - now_ns();
  if (delta > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(delta));
}

std::vector<seal::scenarios::Sample> select_samples(const ScenarioConfig& config) {
  seal::scenarios::ReaderOptions options;
  if (!config.dataset.split_file.empty()) {
    options.sequences =
        seal::scenarios::read_split(config.dataset.split_file, config.dataset.split_name);
  }
  std::vector<seal::scenarios::Sample> all =
      seal::scenarios::load_samples(config.dataset.path, options);
  std::vector<seal::scenarios::Sample> kept;
  for (auto& s : all) {
    for (Weather w : config.dataset.weathers) {
      if (static_cast<int>(w) == s.scenario_label) {
        kept.push_back(std::move(s));
        break;
      }
    }
  }
  if (config.frames <= 0 || static_cast<std::size_t>(config.frames) >= kept.size()) return kept;
  std::vector<seal::scenarios::Sample> spread;
  const double step = static_cast<double>(kept.size()) / static_cast<double>(config.frames);
  for (int i = 0; i < config.frames; ++i) {
    spread.push_back(kept[static_cast<std::size_t>(std::floor(i * step))]);
  }
  return spread;
}

std::int64_t infra_skew_ns(const seal::scenarios::Sample& s) {
  if (s.infra_frame_id.empty()) return 0;
  return (s.infra_timestamp_us - s.vehicle_timestamp_us) * 1000;
}

ParticipantOptions agent_participant_options(const ScenarioConfig& config, Role role,
                                             const std::vector<std::string>& peers,
                                             const std::vector<std::string>& interfaces) {
  ParticipantOptions o;
  o.domain_id = config.domain_id < 0 ? 0 : config.domain_id;
  o.name = role == Role::kRsu ? "seal-rsu" : "seal-vehicle";
  const AgentPlacement& self = role == Role::kRsu ? config.rsu.placement : config.vehicle.placement;
  const AgentPlacement& other =
      role == Role::kRsu ? config.vehicle.placement : config.rsu.placement;
  o.initial_peers = peers;
  auto add_peer = [&](const std::string& peer) {
    if (std::find(o.initial_peers.begin(), o.initial_peers.end(), peer) == o.initial_peers.end()) {
      o.initial_peers.push_back(peer);
    }
  };
  for (const auto& peer : config.discovery.peers) add_peer(peer);
  if (config.discovery.mode == DiscoverySetting::kPeers && !other.address.empty())
    add_peer(other.address);
  o.interface_whitelist = interfaces;
  if (o.interface_whitelist.empty() && !self.address.empty())
    o.interface_whitelist.push_back(self.address);
  o.profiles_file = config.dds.profiles_file;
  o.profile = config.dds.profile;
  switch (config.discovery.mode) {
    case DiscoverySetting::kAuto: o.discovery = DiscoveryMode::kAuto; break;
    case DiscoverySetting::kPeers: o.discovery = DiscoveryMode::kPeers; break;
    case DiscoverySetting::kServer:
      o.discovery = DiscoveryMode::kServer;
      o.discovery_servers.push_back({config.discovery.server_address,
                                     static_cast<std::uint16_t>(config.discovery.server_port),
                                     config.discovery.server_id});
      break;
  }
  if (config.security.enabled) {
    o.security = security_files_in(config.security.pki, agent_identity(config, role));
  }
  return o;
}

AgentParticipant make_agent_participant(const ScenarioConfig& config, Role role,
                                        const std::vector<std::string>& peers,
                                        const std::vector<std::string>& interfaces) {
  AgentParticipant out;
  ParticipantOptions o = agent_participant_options(config, role, peers, interfaces);
  switch (config.transport) {
    case TransportSetting::kUdp: o.transport = TransportKind::kUdp; break;
    case TransportSetting::kShm: o.transport = TransportKind::kShm; break;
    case TransportSetting::kProfile: o.transport = TransportKind::kProfile; break;
    case TransportSetting::kShim: {
      seal::channel::ShimConfig shim;
      shim.name = role == Role::kRsu ? "rsu" : "vehicle";
      shim.egress =
          role == Role::kRsu ? config.rsu_to_vehicle.profile : config.vehicle_to_rsu.profile;
      shim.seed = config.seed * 2 + (role == Role::kRsu ? 0 : 1);
      shim.udp.interface_whitelist = o.interface_whitelist;
      seal::channel::disable_intraprocess_delivery();
      auto parts = seal::channel::make_shim_transport(shim);
      out.shim = parts.handle;
      o.transport = TransportKind::kCustom;
      o.custom_transports.push_back(parts.descriptor);
      break;
    }
  }
  out.participant = std::make_unique<Participant>(o);
  return out;
}

std::string fastdds_version() { return FASTRTPS_VERSION_STR; }

idl::RunControl run_control(std::int64_t stamp_ns, const std::string& run_id,
                            const std::string& agent, idl::RunCommand command, std::size_t frames) {
  idl::RunControl m;
  m.header().stamp(idl::to_time(stamp_ns));
  m.run_id(run_id);
  m.agent_id(agent);
  m.command(static_cast<unsigned char>(command));
  m.expected_frames(static_cast<std::uint32_t>(frames));
  return m;
}

}  // namespace seal::agents
