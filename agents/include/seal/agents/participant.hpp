// DDS participant setup shared by every SEAL-V2X process (agents, seal-ping, tests).
//
// A Participant owns one Fast DDS DomainParticipant with one publisher and one subscriber and
// deletes everything it created on destruction. Transports are explicit: builtin transports are
// always disabled so that traffic takes exactly the configured path (UDPv4 with large socket
// buffers, shared memory, or caller-supplied descriptors such as the channel shim).
// Thread-safety: create/destroy from one thread; DataWriter/DataReader calls follow Fast DDS rules.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/TransportDescriptorInterface.h>

#include "seal/idl/qos.hpp"

namespace seal::agents {

// Which datagram path a participant uses.
enum class TransportKind {
  kUdp,     // UDPv4 only
  kShm,     // shared memory only (same host)
  kCustom,  // only ParticipantOptions::custom_transports (e.g. the channel shim)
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
  std::uint32_t socket_buffer_bytes = 4u << 20;    // UDP send/receive buffers [B]
  std::uint32_t shm_segment_bytes = 64u << 20;     // shared-memory segment [B]
  // Unicast peers ("10.0.0.2" or "10.0.0.2:7412"); when non-empty multicast discovery is off.
  std::vector<std::string> initial_peers;
  // Restrict UDP to these interface addresses (empty = all).
  std::vector<std::string> interface_whitelist;
  // Used when transport == kCustom (and appended otherwise).
  std::vector<std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface>>
      custom_transports;
};

class Participant {
 public:
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // Creates a writer on `topic` for `type` (registered on first use) with the preset's QoS.
  // Throws DdsError on failure. The writer lives until the Participant is destroyed.
  eprosima::fastdds::dds::DataWriter* make_writer(std::string_view topic,
                                                  eprosima::fastdds::dds::TypeSupport type,
                                                  const idl::QosPreset& preset);
  // Same for readers; `listener` (optional) must outlive the Participant.
  eprosima::fastdds::dds::DataReader* make_reader(
      std::string_view topic, eprosima::fastdds::dds::TypeSupport type,
      const idl::QosPreset& preset, eprosima::fastdds::dds::DataReaderListener* listener = nullptr);

  [[nodiscard]] eprosima::fastdds::dds::DomainParticipant* raw() const { return participant_; }
  [[nodiscard]] int domain_id() const { return domain_id_; }

 private:
  eprosima::fastdds::dds::Topic* topic_for(std::string_view topic,
                                           eprosima::fastdds::dds::TypeSupport& type);

  int domain_id_ = 0;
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

// Wall-clock nanoseconds (CLOCK_REALTIME): the stamp shared by processes on one host.
[[nodiscard]] std::int64_t wall_clock_ns();

}  // namespace seal::agents
