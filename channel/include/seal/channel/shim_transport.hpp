// The channel shim: a Fast DDS transport that applies LinkProfiles to every RTPS datagram.
//
// make_shim_transport() returns a transport descriptor (a ChainingTransport over UDPv4) and a
// ShimHandle. Every datagram a participant sends goes through an egress Link (the first
// EgressRoute matching its destination locator, else the default egress profile); every
// datagram it receives goes through the ingress Link. Drops happen on the caller's thread;
// delayed datagrams are copied and handed on by one worker thread per transport at their
// delivery time (steady clock). Destroying the participant drops whatever is still scheduled
// (counted as DropCause::kShutdown) and joins the worker; nothing outlives the transport.
//
// Use (agents):
//   seal::channel::ShimConfig cfg;
//   cfg.egress = seal::channel::load_profile("dsrc-6mbps");
//   cfg.seed = scenario_seed;
//   auto handle = seal::channel::install_shim(participant_qos, cfg);  // before create_participant
//   ...; handle->set_distance_m(d);  // from the scenario, any thread, any time
//   results["channel"] = nlohmann::json::parse(handle->stats().to_json());
//
// install_shim disables Fast DDS's builtin transports (otherwise same-host traffic would bypass
// the shim through shared memory), sets the UDP socket buffers from ShimConfig::udp, and turns
// off Fast DDS's intra-process delivery for the whole process (otherwise two participants in
// one process exchange samples without any transport at all).
#pragma once

#include <fastdds/rtps/transport/TransportDescriptorInterface.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "seal/channel/channel_stats.hpp"
#include "seal/channel/link_profile.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipantQos;
}  // namespace eprosima::fastdds::dds

namespace seal::channel {

// Settings of the inner UDPv4 transport.
struct UdpSettings {
  // [B] socket buffers. Best-effort 1 MiB samples need > 1 MiB (Linux default 208 KiB loses
  // fragments); the kernel caps them at net.core.{w,r}mem_max.
  std::uint32_t send_buffer_bytes = 4u << 20;
  std::uint32_t receive_buffer_bytes = 4u << 20;
  // [B] largest RTPS datagram; larger samples are fragmented by Fast DDS to fit.
  std::uint32_t max_message_bytes = 65500;
  std::vector<std::string> interface_whitelist;  // IPv4 addresses; empty = all interfaces
  bool non_blocking_send = false;
};

// Egress profile for datagrams to one destination (IPv4 address, optional port).
struct EgressRoute {
  std::string address;     // dotted IPv4, or "*" for any address
  std::uint32_t port = 0;  // 0 = any port
  LinkProfile profile;
};

struct ShimConfig {
  std::string name = "shim";               // prefix of the link names in ChannelStats
  LinkProfile egress;                      // default egress (ideal unless set)
  std::vector<EgressRoute> egress_routes;  // first match wins, else `egress`
  LinkProfile ingress;                     // ideal unless set
  std::uint64_t seed = 1;                  // per-link streams are derived from it
  UdpSettings udp;
  double distance_m = 0.0;  // initial sender-receiver distance for PRR curves
  double speed_mps = -1.0;  // initial node speed for the delay speed penalty (< 0: unknown)
};

struct Position2d {
  double x = 0.0;  // [m]
  double y = 0.0;  // [m]
};

// Shared by the descriptor and every transport created from it. Thread-safe.
class ShimHandle {
 public:
  // Called for each datagram handed to DDS on the ingress side, with the steady-clock time
  // [ns] and the datagram (the RTPS message; bytes 8..19 are the sender's GUID prefix).
  using DatagramTap =
      std::function<void(std::int64_t steady_ns, const std::uint8_t* data, std::uint32_t bytes)>;

  virtual ~ShimHandle() = default;
  // Snapshot of every link's counters ("<name> egress default", "<name> egress <addr>:<port>",
  // "<name> ingress").
  [[nodiscard]] virtual ChannelStats stats() const = 0;
  // Distance [m] used by PRR curves from now on.
  virtual void set_distance_m(double distance_m) = 0;
  // Convenience: distance = |self - peer|.
  virtual void set_positions(Position2d self, Position2d peer) = 0;
  // Node speed [m/s] for the delay speed penalty; < 0 = unknown.
  virtual void set_speed_mps(double speed_mps) = 0;
  // The run's scenario clock, for link outages: scenario time = (CLOCK_REALTIME - t0_wall_ns)
  // x time_scale. Until it is set, outages do not apply.
  virtual void set_scenario_clock(std::int64_t t0_wall_ns, double time_scale) = 0;
  [[nodiscard]] virtual double distance_m() const = 0;
  // Installs (or clears with {}) the ingress tap; it runs on the receive or worker thread and
  // must be cheap.
  virtual void set_ingress_tap(DatagramTap tap) = 0;
  // Datagrams scheduled and not yet delivered or dropped.
  [[nodiscard]] virtual std::uint64_t pending() const = 0;
  // Number of transports (participants) currently using this shim.
  [[nodiscard]] virtual int active_transports() const = 0;
};

struct ShimTransportParts {
  std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> descriptor;
  std::shared_ptr<ShimHandle> handle;
};

// Validates the profiles (ProfileError on bad values) and builds the descriptor + handle.
[[nodiscard]] ShimTransportParts make_shim_transport(const ShimConfig& config);

// make_shim_transport + qos.transport(): builtin transports off, the shim as the only user
// transport; also calls disable_intraprocess_delivery(). Returns the handle.
std::shared_ptr<ShimHandle> install_shim(eprosima::fastdds::dds::DomainParticipantQos& qos,
                                         const ShimConfig& config);

// Process-wide: Fast DDS library setting intraprocess_delivery = OFF, so endpoints in the same
// process talk through their transports. Call before creating participants.
void disable_intraprocess_delivery();

// The bare UDPv4 descriptor with the same settings (for the overhead comparison).
[[nodiscard]] std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface>
make_udp_descriptor(const UdpSettings& udp);

}  // namespace seal::channel
