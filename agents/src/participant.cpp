#include "seal/agents/participant.hpp"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <algorithm>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <thread>

namespace seal::agents {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

TransportKind parse_transport(std::string_view text) {
  if (text == "udp") return TransportKind::kUdp;
  if (text == "shm") return TransportKind::kShm;
  if (text == "profile") return TransportKind::kProfile;
  throw std::invalid_argument("unknown transport '" + std::string(text) +
                              "' (expected udp, shm or profile)");
}

const char* transport_name(TransportKind kind) {
  switch (kind) {
    case TransportKind::kUdp: return "udp";
    case TransportKind::kShm: return "shm";
    case TransportKind::kCustom: return "custom";
    case TransportKind::kProfile: return "profile";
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

Locator_t udp_locator(const Ipv4Endpoint& e) {
  Locator_t locator;
  IPLocator::setIPv4(locator, e.address);
  locator.kind = LOCATOR_KIND_UDPv4;
  locator.port = e.port;
  return locator;
}

void set_property(dds::DomainParticipantQos& qos, const std::string& name,
                  const std::string& value) {
  auto& props = qos.properties().properties();
  for (auto& p : props) {
    if (p.name() == name) {
      p.value() = value;
      return;
    }
  }
  props.emplace_back(name, value);
}

}  // namespace

dds::DomainParticipantQos participant_qos(const ParticipantOptions& options) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  if (!options.profiles_file.empty()) {
    if (!std::filesystem::is_regular_file(options.profiles_file)) {
      throw std::invalid_argument("profiles file '" + options.profiles_file.string() +
                                  "' does not exist");
    }
    if (factory->load_XML_profiles_file(options.profiles_file.string()) !=
        ReturnCode_t::RETCODE_OK) {
      throw std::invalid_argument("cannot load Fast DDS XML profiles from '" +
                                  options.profiles_file.string() + "' (Fast DDS logged why)");
    }
  }
  dds::DomainParticipantQos qos;
  if (!options.profile.empty()) {
    if (factory->get_participant_qos_from_profile(options.profile, qos) !=
        ReturnCode_t::RETCODE_OK) {
      throw std::invalid_argument("no participant profile '" + options.profile + "' in " +
                                  (options.profiles_file.empty()
                                       ? std::string("the loaded XML files")
                                       : options.profiles_file.string()));
    }
  } else {
    factory->get_default_participant_qos(qos);
    // Announce every second (Fast DDS: 3 s) and forget a silent participant after 10 s (20 s):
    // an RSU that restarts or starts late is matched, and joins the run, about a second after
    // it is up instead of up to 3 s; a killed one is dropped sooner. An XML profile decides for
    // itself.
    auto& dc = qos.wire_protocol().builtin.discovery_config;
    dc.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(1, 0);
    dc.leaseDuration = eprosima::fastrtps::Duration_t(10, 0);
  }
  qos.name(options.name);
  if (options.transport != TransportKind::kProfile) {
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.clear();
  }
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
    case TransportKind::kProfile: break;
  }
  for (const auto& t : options.custom_transports) qos.transport().user_transports.push_back(t);

  auto& builtin = qos.wire_protocol().builtin;
  auto use_peers = [&] {
    builtin.discovery_config.discoveryProtocol =
        eprosima::fastrtps::rtps::DiscoveryProtocol_t::SIMPLE;
    builtin.initialPeersList.clear();
    for (const auto& peer : options.initial_peers)
      builtin.initialPeersList.push_back(udp_locator(parse_ipv4_endpoint(peer)));
    // No multicast: discovery only through the listed peers.
    builtin.metatrafficMulticastLocatorList.clear();
    if (builtin.metatrafficUnicastLocatorList.empty()) {
      Locator_t any;
      any.kind = LOCATOR_KIND_UDPv4;
      builtin.metatrafficUnicastLocatorList.push_back(any);
    }
    builtin.avoid_builtin_multicast = true;
  };
  switch (options.discovery) {
    case DiscoveryMode::kAuto:
      if (!options.initial_peers.empty()) use_peers();
      break;
    case DiscoveryMode::kPeers:
      if (options.initial_peers.empty())
        throw std::invalid_argument("discovery 'peers' needs at least one initial peer");
      use_peers();
      break;
    case DiscoveryMode::kServer: {
      if (options.discovery_servers.empty()) {
        throw std::invalid_argument(
            "discovery 'server' needs at least one discovery server address");
      }
      auto& dc = builtin.discovery_config;
      dc.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
      dc.m_DiscoveryServers.clear();
      for (const auto& server : options.discovery_servers) {
        rtps::RemoteServerAttributes remote;
        if (!rtps::get_server_client_default_guidPrefix(server.id, remote.guidPrefix)) {
          throw std::invalid_argument("discovery server id " + std::to_string(server.id) +
                                      " out of range (0..255)");
        }
        Ipv4Endpoint e = parse_ipv4_endpoint(server.address);
        if (e.port == 0) e.port = server.port;
        remote.metatrafficUnicastLocatorList.push_back(udp_locator(e));
        dc.m_DiscoveryServers.push_back(remote);
      }
      builtin.initialPeersList.clear();
      for (const auto& peer : options.initial_peers)
        builtin.initialPeersList.push_back(udp_locator(parse_ipv4_endpoint(peer)));
      builtin.avoid_builtin_multicast = true;
      break;
    }
  }
  if (options.security) {
    for (const auto& [name, value] : security_properties(*options.security))
      set_property(qos, name, value);
  }
  return qos;
}

Participant::Participant(const ParticipantOptions& options)
    : domain_id_(options.domain_id), secure_(options.security.has_value()) {
  const dds::DomainParticipantQos qos = participant_qos(options);
  participant_ =
      dds::DomainParticipantFactory::get_instance()->create_participant(options.domain_id, qos);
  if (participant_ == nullptr) {
    std::string why;
    if (secure_) {
      for (const auto& problem : security_problems(*options.security)) why += "; " + problem;
      if (why.empty())
        why = "; check the permissions grant (subject, validity, domains); Fast DDS logged why";
    }
    throw DdsError("cannot create DDS participant '" + options.name + "' on domain " +
                   std::to_string(options.domain_id) + " with transport " +
                   transport_name(options.transport) +
                   (secure_ ? " (DDS Security refused it" + why + ")" : ""));
  }
  dds::PublisherQos pub_qos = dds::PUBLISHER_QOS_DEFAULT;
  dds::SubscriberQos sub_qos = dds::SUBSCRIBER_QOS_DEFAULT;
  for (const auto& name : options.partitions) {
    pub_qos.partition().push_back(name.c_str());
    sub_qos.partition().push_back(name.c_str());
  }
  publisher_ = participant_->create_publisher(pub_qos);
  subscriber_ = participant_->create_subscriber(sub_qos);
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

namespace {

// Polls `current()` every 10 ms until it reaches `count`; false when `timeout` passes first.
template <class Current>
bool wait_for_count(int count, std::chrono::milliseconds timeout, Current current) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (current() >= count) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

}  // namespace

bool wait_for_readers(dds::DataWriter* writer, int count, std::chrono::milliseconds timeout) {
  return wait_for_count(count, timeout, [writer] {
    dds::PublicationMatchedStatus status;
    writer->get_publication_matched_status(status);
    return status.current_count;
  });
}

bool wait_for_writers(dds::DataReader* reader, int count, std::chrono::milliseconds timeout) {
  return wait_for_count(count, timeout, [reader] {
    dds::SubscriptionMatchedStatus status;
    reader->get_subscription_matched_status(status);
    return status.current_count;
  });
}

std::int64_t wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace seal::agents
