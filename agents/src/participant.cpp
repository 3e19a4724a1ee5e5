#include "seal/agents/participant.hpp"

#include <thread>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

namespace seal::agents {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

TransportKind parse_transport(std::string_view text) {
  if (text == "udp") return TransportKind::kUdp;
  if (text == "shm") return TransportKind::kShm;
  throw std::invalid_argument("unknown transport '" + std::string(text) +
                              "' (expected udp or shm)");
}

const char* transport_name(TransportKind kind) {
  switch (kind) {
    case TransportKind::kUdp:
      return "udp";
    case TransportKind::kShm:
      return "shm";
    case TransportKind::kCustom:
      return "custom";
  }
  return "?";
}

namespace {

std::shared_ptr<rtps::UDPv4TransportDescriptor> udp_descriptor(const ParticipantOptions& o) {
  auto udp = std::make_shared<rtps::UDPv4TransportDescriptor>();
  udp->sendBufferSize = o.socket_buffer_bytes;
  udp->receiveBufferSize = o.socket_buffer_bytes;
  for (const auto& address : o.interface_whitelist) udp->interfaceWhiteList.push_back(address);
  return udp;
}

Locator_t peer_locator(const std::string& peer) {
  Locator_t locator;
  std::string address = peer;
  const auto colon = peer.rfind(':');
  if (colon != std::string::npos) {
    address = peer.substr(0, colon);
    const int port = std::stoi(peer.substr(colon + 1));
    if (port <= 0 || port > 65535) throw std::invalid_argument("bad peer port in '" + peer + "'");
    locator.port = static_cast<std::uint32_t>(port);
  }
  if (!IPLocator::setIPv4(locator, address)) {
    throw std::invalid_argument("bad peer address '" + peer + "' (expected IPv4[:port])");
  }
  locator.kind = LOCATOR_KIND_UDPv4;
  return locator;
}

}  // namespace

Participant::Participant(const ParticipantOptions& options) : domain_id_(options.domain_id) {
  dds::DomainParticipantQos qos = dds::PARTICIPANT_QOS_DEFAULT;
  qos.name(options.name);
  qos.transport().use_builtin_transports = false;
  switch (options.transport) {
    case TransportKind::kUdp:
      qos.transport().user_transports.push_back(udp_descriptor(options));
      break;
    case TransportKind::kShm: {
      auto shm = std::make_shared<rtps::SharedMemTransportDescriptor>();
      shm->segment_size(options.shm_segment_bytes);
      shm->max_message_size(options.shm_segment_bytes / 4);
      qos.transport().user_transports.push_back(shm);
      break;
    }
    case TransportKind::kCustom:
      if (options.custom_transports.empty()) {
        throw std::invalid_argument("transport 'custom' needs at least one transport descriptor");
      }
      break;
  }
  for (const auto& t : options.custom_transports) qos.transport().user_transports.push_back(t);
  if (!options.initial_peers.empty()) {
    auto& builtin = qos.wire_protocol().builtin;
    for (const auto& peer : options.initial_peers) builtin.initialPeersList.push_back(peer_locator(peer));
    // No multicast: discovery only through the listed peers.
    Locator_t any;
    any.kind = LOCATOR_KIND_UDPv4;
    builtin.metatrafficUnicastLocatorList.push_back(any);
    builtin.avoid_builtin_multicast = true;
  }
  participant_ =
      dds::DomainParticipantFactory::get_instance()->create_participant(options.domain_id, qos);
  if (participant_ == nullptr) {
    throw DdsError("cannot create DDS participant '" + options.name + "' on domain " +
                   std::to_string(options.domain_id) + " with transport " +
                   transport_name(options.transport));
  }
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    throw DdsError("cannot create publisher/subscriber for participant '" + options.name + "'");
  }
}

Participant::~Participant() {
  if (participant_ != nullptr) {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

dds::Topic* Participant::topic_for(std::string_view topic, dds::TypeSupport& type) {
  const std::string name(topic);
  if (participant_->find_type(type.get_type_name()).empty()) {
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("cannot register type " + type.get_type_name());
    }
  }
  if (auto* existing = dynamic_cast<dds::Topic*>(participant_->lookup_topicdescription(name))) {
    return existing;
  }
  dds::Topic* t = participant_->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw DdsError("cannot create topic " + name);
  return t;
}

dds::DataWriter* Participant::make_writer(std::string_view topic, dds::TypeSupport type,
                                          const idl::QosPreset& preset) {
  dds::Topic* t = topic_for(topic, type);
  dds::DataWriter* w = publisher_->create_datawriter(t, idl::writer_qos(preset));
  if (w == nullptr) throw DdsError("cannot create writer on " + std::string(topic));
  return w;
}

dds::DataReader* Participant::make_reader(std::string_view topic, dds::TypeSupport type,
                                          const idl::QosPreset& preset,
                                          dds::DataReaderListener* listener) {
  dds::Topic* t = topic_for(topic, type);
  dds::DataReader* r = subscriber_->create_datareader(t, idl::reader_qos(preset), listener);
  if (r == nullptr) throw DdsError("cannot create reader on " + std::string(topic));
  return r;
}

bool wait_for_readers(dds::DataWriter* writer, int count, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    dds::PublicationMatchedStatus status;
    writer->get_publication_matched_status(status);
    if (status.current_count >= count) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

bool wait_for_writers(dds::DataReader* reader, int count, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    dds::SubscriptionMatchedStatus status;
    reader->get_subscription_matched_status(status);
    if (status.current_count >= count) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

std::int64_t wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace seal::agents
