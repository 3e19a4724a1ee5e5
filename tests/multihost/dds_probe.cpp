// seal-dds-probe: a test participant for the multi-host and DDS Security tests. It joins a
// domain (optionally with a DDS Security identity from a make-pki.sh folder), publishes and/or
// subscribes SEAL topics for a while, and prints on stdout one JSON object saying what it could
// create, how many remote endpoints matched (its own reader/writer pair on a topic is not
// counted) and which samples it received from whom (by header.frame_id, which every probe sets
// to its --name; its own samples are counted apart as "received_self").
//
// Exit codes: 0 ran (whatever was refused is in the JSON), 2 bad command line,
// 3 the participant itself was refused (JSON says why).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fastdds/dds/log/Log.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "seal/agents/participant.hpp"
#include "seal/common/cli.hpp"
#include "seal/idl/qos.hpp"
#include "seal/idl/topics.hpp"

namespace fdds = eprosima::fastdds::dds;
using nlohmann::json;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

struct TopicInfo {
  std::string_view name;
  seal::idl::TopicKind kind;
};

// Probe topic names -> DDS topic + QoS kind.
const std::map<std::string, TopicInfo>& topic_table() {
  static const std::map<std::string, TopicInfo> table = {
      {"camera", {seal::idl::topics::kInfraCamera, seal::idl::TopicKind::kSensor}},
      {"trajectory", {seal::idl::topics::kTrajectory, seal::idl::TopicKind::kReliable}},
      {"control", {seal::idl::topics::kRunControl, seal::idl::TopicKind::kControl}},
  };
  return table;
}

fdds::TypeSupport type_of(const std::string& topic) {
  if (topic == "camera") return fdds::TypeSupport(new seal::idl::CameraFramePubSubType());
  if (topic == "trajectory") return fdds::TypeSupport(new seal::idl::PlannedTrajectoryPubSubType());
  return fdds::TypeSupport(new seal::idl::RunControlPubSubType());
}

bool write_one(const std::string& topic, fdds::DataWriter* w, const std::string& name,
               std::uint32_t i) {
  if (topic == "camera") {
    seal::idl::CameraFrame f;
    f.header().frame_id(name);
    f.frame_index(i);
    f.encoding("raw");
    f.width(16);
    f.height(16);
    f.data(std::vector<std::uint8_t>(16 * 16 * 3, static_cast<std::uint8_t>(i)));
    return w->write(&f);
  }
  if (topic == "trajectory") {
    seal::idl::PlannedTrajectory t;
    t.header().frame_id(name);
    return w->write(&t);
  }
  seal::idl::RunControl c;
  c.header().frame_id(name);
  c.agent_id(name);
  c.command(static_cast<unsigned char>(seal::idl::RunCommand::kStop));
  return w->write(&c);
}

// Takes every available sample; counts them per header.frame_id.
void take_all(const std::string& topic, fdds::DataReader* r, const std::string& self,
              std::map<std::string, int>& from, int& from_self) {
  fdds::SampleInfo info;
  auto count = [&](const std::string& id) {
    if (id == self)
      ++from_self;
    else
      ++from[id.empty() ? "?" : id];
  };
  if (topic == "camera") {
    seal::idl::CameraFrame s;
    while (r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) count(s.header().frame_id());
    }
  } else if (topic == "trajectory") {
    seal::idl::PlannedTrajectory s;
    while (r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) count(s.header().frame_id());
    }
  } else {
    seal::idl::RunControl s;
    while (r->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) count(s.header().frame_id());
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  seal::agents::ParticipantOptions o;
  o.transport = seal::agents::TransportKind::kUdp;
  std::string pki, identity, name = "probe";
  std::vector<std::string> publish, subscribe;
  double seconds = 5.0, rate_hz = 10.0;
  CLI::App app{
      "seal-dds-probe: join a DDS domain, publish / subscribe SEAL test topics, print JSON of what "
      "happened"};
  app.add_option("--domain", o.domain_id, "DDS domain id 0..232")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--peer", o.initial_peers,
                 "unicast initial peer IPv4[:port] (repeatable; multicast off)");
  app.add_option("--interface", o.interface_whitelist,
                 "only use this local IPv4 interface (repeatable)");
  app.add_option("--pki", pki, "make-pki.sh folder: enable DDS Security with identity --identity");
  app.add_option("--identity", identity, "identity folder name inside --pki (e.g. rsu, vehicle)");
  app.add_option("--partition", o.partitions,
                 "DDS partition of its publisher and subscriber (repeatable; default: none)");
  app.add_option("--name", name, "header.frame_id written into every sample (who sent it)")
      ->capture_default_str();
  app.add_option("--publish", publish,
                 "topic to publish: camera | trajectory | control (repeatable)")
      ->check(CLI::IsMember({"camera", "trajectory", "control"}));
  app.add_option("--subscribe", subscribe,
                 "topic to subscribe: camera | trajectory | control (repeatable)")
      ->check(CLI::IsMember({"camera", "trajectory", "control"}));
  app.add_option("--seconds", seconds, "[s] how long to run")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--rate", rate_hz, "[Hz] samples per second per published topic")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  if (const auto rc = seal::common::parse_cli(app, argc, argv, "seal-dds-probe")) return *rc;
  if (!pki.empty() != !identity.empty()) {
    std::fprintf(stderr, "seal-dds-probe: --pki and --identity go together (see --help)\n");
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  o.name = "seal-dds-probe-" + name;
  if (!pki.empty()) o.security = seal::agents::security_files_in(pki, identity);

  json out;
  out["name"] = name;
  out["secure"] = o.security.has_value();
  std::unique_ptr<seal::agents::Participant> p;
  try {
    p = std::make_unique<seal::agents::Participant>(o);
  } catch (const std::exception& e) {
    fdds::Log::Flush();  // Fast DDS's reason first, in the order it was logged
    out["participant"] = "refused";
    out["error"] = e.what();
    std::printf("%s\n", out.dump().c_str());
    return 3;
  }
  out["participant"] = "created";

  std::map<std::string, fdds::DataWriter*> writers;
  std::map<std::string, fdds::DataReader*> readers;
  for (const auto& t : publish) {
    const auto& info = topic_table().at(t);
    try {
      writers[t] = p->make_writer(info.name, type_of(t), seal::idl::default_preset(info.kind));
      out["writers"][t] = {{"created", true}, {"written", 0}, {"matched_max", 0}};
    } catch (const seal::agents::DdsError& e) {
      out["writers"][t] = {{"created", false}, {"error", e.what()}};
    }
  }
  for (const auto& t : subscribe) {
    const auto& info = topic_table().at(t);
    try {
      readers[t] = p->make_reader(info.name, type_of(t), seal::idl::default_preset(info.kind));
      out["readers"][t] = {{"created", true}, {"matched_max", 0}, {"received", json::object()}};
    } catch (const seal::agents::DdsError& e) {
      out["readers"][t] = {{"created", false}, {"error", e.what()}};
    }
  }

  std::map<std::string, std::map<std::string, int>> received;
  std::map<std::string, int> received_self;
  // Own endpoints of the other kind on the same topic match locally; they are not remote.
  auto self_matches = [&](const std::string& t,
                          const std::map<std::string, fdds::DataReader*>& other) {
    return other.count(t) ? 1 : 0;
  };
  auto self_matches_w = [&](const std::string& t) { return writers.count(t) ? 1 : 0; };
  const auto t0 = std::chrono::steady_clock::now();
  const auto period = std::chrono::duration<double>(1.0 / rate_hz);
  auto next = t0;
  std::uint32_t i = 0;
  while (!g_stop &&
         std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(seconds)) {
    for (auto& [t, w] : writers) {
      if (write_one(t, w, name, i))
        out["writers"][t]["written"] = out["writers"][t]["written"].get<int>() + 1;
      fdds::PublicationMatchedStatus st;
      w->get_publication_matched_status(st);
      out["writers"][t]["matched_max"] = std::max(out["writers"][t]["matched_max"].get<int>(),
                                                  st.current_count - self_matches(t, readers));
    }
    for (auto& [t, r] : readers) {
      take_all(t, r, name, received[t], received_self[t]);
      fdds::SubscriptionMatchedStatus st;
      r->get_subscription_matched_status(st);
      out["readers"][t]["matched_max"] = std::max(out["readers"][t]["matched_max"].get<int>(),
                                                  st.current_count - self_matches_w(t));
    }
    ++i;
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  for (auto& [t, r] : readers) {
    take_all(t, r, name, received[t], received_self[t]);
    out["readers"][t]["received"] = received[t];
    out["readers"][t]["received_self"] = received_self[t];
  }
  fdds::Log::Flush();
  std::printf("%s\n", out.dump().c_str());
  return 0;
}
