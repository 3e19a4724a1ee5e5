// DDS participant setup shared by every SEAL-V2X process (agents, seal-ping, tests).
//
// A Participant owns one Fast DDS DomainParticipant with one publisher and one subscriber and
// deletes everything it created on destruction. Transports are explicit: builtin transports are
// disabled so that traffic takes exactly the configured path (UDPv4 with large socket buffers,
// shared memory, or caller-supplied descriptors such as the channel shim), unless the caller
// asks for the XML profile's transports (TransportKind::kProfile).
//
// How the DomainParticipantQos is built (later steps override earlier ones):
//   1. Base: the participant profile `profile` (from `profiles_file`, or from the file named by
//      FASTRTPS_DEFAULT_PROFILES_FILE, which Fast DDS loads by itself); with no `profile`, the
//      factory's default QoS (the XML profile marked is_default_profile="true" in that file, or
//      the library defaults).
//   2. Name: always `name`.
//   3. Transports: replaced by the code's choice (udp / shm / custom); kept from the profile
//      only with TransportKind::kProfile.
//   4. Discovery: kAuto keeps the profile's discovery (and adds `initial_peers`, multicast off,
//      when any are given); kPeers replaces it by SIMPLE discovery through `initial_peers` only;
//      kServer makes the participant a CLIENT of `discovery_servers`.
//   5. Security: when `security` is set, the PKI-DH / Access-Permissions / AES-GCM-GMAC
//      properties are written into the property policy (replacing same-named profile entries).
// Thread-safety: create/destroy from one thread; DataWriter/DataReader calls follow Fast DDS rules.
#pragma once

#include <fastdds/rtps/transport/TransportDescriptorInterface.h>

#include <chrono>
#include <cstdint>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "seal/agents/deployment.hpp"
#include "seal/idl/qos.hpp"

namespace seal::agents {

// Which datagram path a participant uses.
enum class TransportKind {
  kUdp,      // UDPv4 only
  kShm,      // shared memory only (same host)
  kCustom,   // only ParticipantOptions::custom_transports (e.g. the channel shim)
  kProfile,  // whatever the XML profile (or the Fast DDS default) configures
};

// How participants find each other.
enum class DiscoveryMode {
  kAuto,    // the profile's discovery (SIMPLE multicast by default); initial peers if given
  kPeers,   // SIMPLE discovery through initial_peers only, multicast off
  kServer,  // CLIENT of one or more discovery servers (`fastdds discovery`)
};

// A discovery server to connect to (Fast DDS 2.9 "Discovery Server" protocol).
struct DiscoveryServerAddress {
  std::string address;         // IPv4 the server listens on
  std::uint16_t port = 11811;  // UDP port (fastdds discovery -p)
  int id = 0;                  // server id (fastdds discovery -i) -> GUID prefix 44.53.<id>.5f...
};

// Parses "udp" | "shm"; throws std::invalid_argument naming the value otherwise.
[[nodiscard]] TransportKind parse_transport(std::string_view text);
[[nodiscard]] const char* transport_name(TransportKind kind);

// Thrown when a DDS entity cannot be created (the message says which and why).
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ParticipantOptions {
  int domain_id = 0;
  std::string name = "seal";
  TransportKind transport = TransportKind::kUdp;
  std::uint32_t socket_buffer_bytes = 4u << 20;  // UDP send/receive buffers [B]
  std::uint32_t shm_segment_bytes = 64u << 20;   // shared-memory segment [B]
  // Unicast peers ("10.0.0.2" or "10.0.0.2:7412"); when non-empty multicast discovery is off.
  std::vector<std::string> initial_peers;
  // Restrict UDP to these interface addresses (empty = all).
  std::vector<std::string> interface_whitelist;
  // Used when transport == kCustom (and appended otherwise).
  std::vector<std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface>>
      custom_transports;
  // Fast DDS XML file loaded before the QoS is built (empty = only the environment's file).
  std::filesystem::path profiles_file;
  // Participant profile name in the loaded XML (empty = the factory default QoS).
  std::string profile;
  DiscoveryMode discovery = DiscoveryMode::kAuto;
  std::vector<DiscoveryServerAddress> discovery_servers;  // kServer: at least one
  std::optional<SecurityFiles> security;                  // set = DDS Security on
  // DDS partitions of the publisher and the subscriber (empty = the default partition ""). With
  // security, a permissions file that lists partitions refuses endpoints outside them.
  std::vector<std::string> partitions;
};

class Participant {
 public:
  // Throws std::invalid_argument for bad options (unknown profile, missing security file, bad
  // peer) and DdsError when Fast DDS refuses the participant (e.g. invalid certificates).
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // Creates a writer on `topic` for `type` (registered on first use) with the preset's QoS.
  // Throws DdsError on failure (with security: also when access control denies the topic).
  // The writer lives until the Participant is destroyed.
  eprosima::fastdds::dds::DataWriter* make_writer(std::string_view topic,
                                                  eprosima::fastdds::dds::TypeSupport type,
                                                  const idl::QosPreset& preset);
  // Same for readers; `listener` (optional) must outlive the Participant.
  eprosima::fastdds::dds::DataReader* make_reader(
      std::string_view topic, eprosima::fastdds::dds::TypeSupport type,
      const idl::QosPreset& preset, eprosima::fastdds::dds::DataReaderListener* listener = nullptr);

  [[nodiscard]] eprosima::fastdds::dds::DomainParticipant* raw() const { return participant_; }
  [[nodiscard]] int domain_id() const { return domain_id_; }
  [[nodiscard]] bool secure() const { return secure_; }

 private:
  eprosima::fastdds::dds::Topic* topic_for(std::string_view topic,
                                           eprosima::fastdds::dds::TypeSupport& type);

  int domain_id_ = 0;
  bool secure_ = false;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
};

// Blocks until `writer` has at least `count` matched readers or the timeout passes; returns
// whether the count was reached.
bool wait_for_readers(eprosima::fastdds::dds::DataWriter* writer, int count,
                      std::chrono::milliseconds timeout);
// Blocks until `reader` has at least `count` matched writers or the timeout passes.
bool wait_for_writers(eprosima::fastdds::dds::DataReader* reader, int count,
                      std::chrono::milliseconds timeout);

// Builds the DomainParticipantQos described at the top of this file (exposed for tests and
// tools that print the effective configuration). Throws std::invalid_argument.
[[nodiscard]] eprosima::fastdds::dds::DomainParticipantQos participant_qos(
    const ParticipantOptions& options);

// Wall-clock nanoseconds (CLOCK_REALTIME): the stamp shared by processes on one host.
[[nodiscard]] std::int64_t wall_clock_ns();

}  // namespace seal::agents
