#include "seal/agents/bag_replay.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <queue>
#include <set>
#include <thread>

#include "recorder.hpp"
#include "seal/agents/closed_loop.hpp"
#include "seal/agents/participant.hpp"
#include "seal/bag/reader.hpp"
#include "seal/idl/integrity.hpp"
#include "seal/idl/time.hpp"
#include "seal/idl/topics.hpp"

namespace seal::agents {

namespace dds = eprosima::fastdds::dds;

namespace {

// Recorded wall time -> replay wall time.
struct TimeMap {
  std::int64_t recorded_first_ns = 0, replay_first_ns = 0;
  double rate = 1.0;
  [[nodiscard]] std::int64_t operator()(std::int64_t recorded_ns) const {
    return replay_first_ns +
           static_cast<std::int64_t>(static_cast<double>(recorded_ns - recorded_first_ns) / rate);
  }
};

// One topic the player writes: deserializes a recorded message and writes it.
class TopicPlayer {
 public:
  virtual ~TopicPlayer() = default;
  // false: the CDR did not deserialize; `written` says whether write() took it.
  virtual bool play(const seal::bag::Message& m, const TimeMap& map, bool& written) = 0;
};

template <class PubSubType>
class TypedPlayer final : public TopicPlayer {
 public:
  explicit TypedPlayer(dds::DataWriter* w) : writer_(w) {}
  bool play(const seal::bag::Message& m, const TimeMap& map, bool& written) override {
    typename PubSubType::type sample;
    if (!deserialize_sample(type_, m.data, &sample)) return false;
    if constexpr (std::is_same_v<typename PubSubType::type, idl::RunControl>) {
      // START / FINISHED stamps are wall times: onto the replay's timeline, resealed.
      const bool was_intact = idl::intact(sample);
      sample.header().stamp(idl::to_time(map(idl::to_ns(sample.header().stamp()))));
      if (was_intact) idl::seal(sample);
    }
    written = writer_->write(&sample);
    return true;
  }

 private:
  dds::DataWriter* writer_;
  PubSubType type_;
};

// The RSU participant with a writer per topic the bag holds, and a RunControl reader; for a
// closed-loop bag also an on-board participant standing in for the world (observations,
// world control) that reads the vehicle's plans: in lockstep it waits for the plan of each
// observation before the next, as seal-world does, so a slow vehicle skips none.
struct Player {
  AgentParticipant ap;
  std::unique_ptr<Participant> onboard;
  dds::DataReader* control_r = nullptr;
  dds::DataReader* plans_r = nullptr;
  bool lockstep = false;
  double plan_timeout_s = 30.0;
  std::size_t plans = 0;                                       // the vehicle's plans taken so far
  std::map<std::string, std::unique_ptr<TopicPlayer>> topics;  // by ROS name
  std::vector<dds::DataWriter*> reliable;
  std::vector<dds::DataWriter*> writers;  // closed loop: each must meet the vehicle's reader
};

template <class PubSubType>
void add_topic(Player& p, Participant& on, std::string_view dds_topic, idl::QosPreset qos,
               const std::set<std::string>& in_bag) {
  if (in_bag.count(ros_topic_name(dds_topic)) == 0) return;
  dds::DataWriter* w = on.make_writer(dds_topic, dds::TypeSupport(new PubSubType()), qos);
  if (qos.kind != idl::TopicKind::kSensor) p.reliable.push_back(w);
  p.writers.push_back(w);
  p.topics[ros_topic_name(dds_topic)] = std::make_unique<TypedPlayer<PubSubType>>(w);
}

Player open_player(const ScenarioConfig& c, const ReplayOptions& o,
                   const std::set<std::string>& in_bag) {
  Player p;
  p.ap = make_agent_participant(c, Role::kRsu, o.peers, o.interfaces);
  Participant& v2x = *p.ap.participant;
  const auto sensor = idl::default_preset(idl::TopicKind::kSensor);
  const auto control = idl::default_preset(idl::TopicKind::kControl);
  add_topic<idl::CameraFramePubSubType>(p, v2x, idl::topics::kInfraCamera, sensor, in_bag);
  add_topic<idl::SceneDescriptorPubSubType>(p, v2x, idl::topics::kInfraDescriptor, sensor, in_bag);
  add_topic<idl::VisualTokensPubSubType>(p, v2x, idl::topics::kInfraTokens, sensor, in_bag);
  add_topic<idl::CooperativePerceptionPubSubType>(p, v2x, idl::topics::kInfraPerception, sensor,
                                                  in_bag);
  if (c.closed_loop) {  // the world's on-board topics, as seal-world writes them
    p.onboard =
        make_onboard_participant(c, Role::kVehicle, "seal-replay-world", o.peers, o.interfaces);
    add_topic<idl::VehicleObservationPubSubType>(p, *p.onboard, idl::topics::kVehicleObservation,
                                                 idl::QosPreset{idl::TopicKind::kReliable, 8},
                                                 in_bag);
    add_topic<idl::RunControlPubSubType>(p, *p.onboard, idl::topics::kWorldControl, control,
                                         in_bag);
    p.plans_r = p.onboard->make_reader(idl::topics::kTrajectory,
                                       dds::TypeSupport(new idl::PlannedTrajectoryPubSubType()),
                                       idl::QosPreset{idl::TopicKind::kReliable, 64});
    p.lockstep = c.closed_loop->clock == "lockstep";
    p.plan_timeout_s = c.closed_loop->plan_timeout_s;
    return p;
  }
  add_topic<idl::RunControlPubSubType>(p, v2x, idl::topics::kRunControl, control, in_bag);
  p.control_r = v2x.make_reader(idl::topics::kRunControl,
                                dds::TypeSupport(new idl::RunControlPubSubType()), control);
  return p;
}

// Closed loop: the vehicle has no READY; it is there when every writer met its reader.
bool wait_for_vehicle_readers(Player& p, double timeout_s, const std::atomic<bool>& stop) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long>(timeout_s * 1000));
  for (dds::DataWriter* w : p.writers) {
    while (!wait_for_readers(w, 1, std::chrono::milliseconds(100))) {
      if (stop || std::chrono::steady_clock::now() >= deadline) return false;
    }
  }
  if (!p.plans_r) return true;
  dds::SubscriptionMatchedStatus matched;
  for (p.plans_r->get_subscription_matched_status(matched); matched.current_count == 0;
       p.plans_r->get_subscription_matched_status(matched)) {
    if (stop || std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

// Lockstep closed loop: waits until the vehicle has sent `n` plans (or plan_timeout_s passes, as
// the world would give up on the tick).
void wait_for_plans(Player& p, std::size_t n, const std::atomic<bool>& stop) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long>(p.plan_timeout_s * 1000));
  idl::PlannedTrajectory t;
  dds::SampleInfo info;
  while (!stop && p.plans < n && std::chrono::steady_clock::now() < deadline) {
    while (p.plans_r->take_next_sample(&t, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) ++p.plans;
    if (p.plans < n)
      p.plans_r->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 10'000'000));
  }
}

// Waits for the vehicle's READY (or RUNNING: a vehicle already under way).
bool wait_for_ready(Player& p, double timeout_s, const std::atomic<bool>& stop) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long>(timeout_s * 1000));
  idl::RunControl msg;
  dds::SampleInfo info;
  while (!stop && std::chrono::steady_clock::now() < deadline) {
    while (p.control_r->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data && idl::intact(msg) && msg.agent_id() == "vehicle" &&
          (msg.command() == static_cast<unsigned char>(idl::RunCommand::kReady) ||
           msg.command() == static_cast<unsigned char>(idl::RunCommand::kRunning)))
        return true;
    }
    p.control_r->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 100'000'000));
  }
  return false;
}

bool received_infra(const seal::bag::Reader& r) {
  for (const auto& [id, st] : r.stats()) {
    const std::string& name = r.topics().at(id).name;
    if (name.rfind("/seal/infra/", 0) == 0 && st.latency_count > 0) return true;
  }
  return false;
}

// The bag's messages in play order. Publication times: the reader's order. Reception times: a
// reorder heap; a message is released once the next publication time passes its reception time
// (no later message can then be received before it, reception >= publication on one host).
class PlayOrder {
 public:
  PlayOrder(const seal::bag::Reader& r, bool reception)
      : cursor_(r.messages()), reception_(reception) {}
  // The next message to play and its recorded play time; false at the end.
  bool next(seal::bag::Message& out, std::int64_t& at_ns) {
    if (!reception_) {
      if (!cursor_.next(out)) return false;
      at_ns = out.publication_ns;
      return true;
    }
    while (!done_ && (heap_.empty() || heap_.top().at >= horizon_)) {
      seal::bag::Message m;
      if (!cursor_.next(m)) {
        done_ = true;
        break;
      }
      horizon_ = m.publication_ns;
      if (!m.reception_ns) continue;  // the recording host's own message: not received
      const std::int64_t at = *m.reception_ns;
      heap_.push({at, seq_++, std::make_shared<seal::bag::Message>(std::move(m))});
    }
    if (heap_.empty()) return false;
    out = std::move(*heap_.top().m);
    at_ns = heap_.top().at;
    heap_.pop();
    return true;
  }

 private:
  struct Entry {
    std::int64_t at;
    std::uint64_t seq;
    std::shared_ptr<seal::bag::Message> m;
    bool operator<(const Entry& o) const { return at != o.at ? at > o.at : seq > o.seq; }
  };
  seal::bag::MessageCursor cursor_;
  bool reception_;
  bool done_ = false;
  std::int64_t horizon_ = INT64_MIN;
  std::uint64_t seq_ = 0;
  std::priority_queue<Entry> heap_;
};

std::int64_t wall_now_ns() { return host_now_ns(); }

void sleep_until_wall(std::int64_t wall_ns, const std::atomic<bool>& stop) {
  while (!stop) {
    const std::int64_t left = wall_ns - wall_now_ns();
    if (left <= 0) return;
    std::this_thread::sleep_for(std::chrono::nanoseconds(std::min<std::int64_t>(left, 50'000'000)));
  }
}

void play_all(const seal::bag::Reader& bag, bool reception, double rate, Player& p,
              const ReplayOptions& o, const std::atomic<bool>& stop, ReplayStats& st) {
  PlayOrder order(bag, reception);
  std::uint64_t total = 0;
  for (const auto& [id, s] : bag.stats()) total += reception ? s.latency_count : s.count;
  TimeMap map;
  map.rate = rate;
  std::size_t played = 0;
  const std::string observations = ros_topic_name(idl::topics::kVehicleObservation);
  const auto t0 = std::chrono::steady_clock::now();
  std::int64_t at = 0;
  for (seal::bag::Message m; !stop && order.next(m, at);) {
    if (played++ == 0) {
      map.recorded_first_ns = at;
      map.replay_first_ns = wall_now_ns() + 100'000'000;
    }
    const auto it = p.topics.find(m.topic);
    if (it == p.topics.end()) {
      ++st.skipped_topics;
      continue;
    }
    if (p.lockstep && m.topic == observations && st.written[observations] > 0) {
      wait_for_plans(p, st.written[observations], stop);
      const std::int64_t late = wall_now_ns() - map(at);  // the vehicle took longer than recorded
      if (late > 0) map.replay_first_ns += late;
    }
    const std::int64_t target = map(at);
    sleep_until_wall(target, stop);
    if (stop) break;
    st.max_late_ms = std::max(st.max_late_ms, static_cast<double>(wall_now_ns() - target) * 1e-6);
    bool written = false;
    if (!it->second->play(m, map, written))
      ++st.undecodable;
    else if (written)
      ++st.written[m.topic];
    else
      ++st.not_written;
    if (o.progress) o.progress(played, total);
  }
  st.duration_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

ReplayStats replay_bag(const ScenarioConfig& config, const ReplayOptions& o,
                       const std::atomic<bool>& stop) {
  if (!(o.rate > 0)) throw ReplayError("rate must be > 0, got " + std::to_string(o.rate));
  std::optional<seal::bag::Reader> bag;
  try {
    bag.emplace(o.bag);
  } catch (const seal::bag::BagError& e) {
    throw ReplayError(e.what());
  }
  const bool reception =
      o.times == ReplayTimes::kReception || (o.times == ReplayTimes::kAuto && received_infra(*bag));
  if (reception && !bag->has_reception_time())
    throw ReplayError(o.bag.string() + ": has no reception times to play by (not a SEAL bag)");
  std::set<std::string> in_bag;
  for (const auto& [id, t] : bag->topics()) in_bag.insert(t.name);
  ReplayStats st;
  st.times = reception ? "reception" : "publication";
  Player p = open_player(config, o, in_bag);
  if (p.topics.empty())
    throw ReplayError(o.bag.string() +
                      ": no topic seal-replay plays (/seal/infra/camera, /seal/infra/descriptor, "
                      "/seal/infra/visual_tokens, /seal/infra/cpm, /seal/run_control; closed loop "
                      "also /seal/world/vehicle_observation, /seal/world/control)");
  if (config.closed_loop && in_bag.count(ros_topic_name(idl::topics::kVehicleObservation)) == 0)
    throw ReplayError(o.bag.string() +
                      ": a closed-loop vehicle plans the world's observations, which this bag "
                      "does not hold; play the run's bag-vehicle");
  st.closed_loop = config.closed_loop.has_value();
  st.vehicle_ready = o.ready_timeout_s <= 0 ||
                     (config.closed_loop ? wait_for_vehicle_readers(p, o.ready_timeout_s, stop)
                                         : wait_for_ready(p, o.ready_timeout_s, stop));
  if (!st.vehicle_ready || stop) return st;
  play_all(*bag, reception, o.rate, p, o, stop, st);
  for (dds::DataWriter* w : p.reliable) w->wait_for_acknowledgments({2, 0});
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the shim's queue drains
  return st;
}

std::string replay_json(const ReplayStats& s) {
  const nlohmann::json j = {{"times", s.times},
                            {"closed_loop", s.closed_loop},
                            {"vehicle_ready", s.vehicle_ready},
                            {"written", s.written},
                            {"skipped_topics", s.skipped_topics},
                            {"undecodable", s.undecodable},
                            {"not_written", s.not_written},
                            {"max_late_ms", s.max_late_ms},
                            {"duration_s", s.duration_s}};
  return j.dump(2) + "\n";
}

}  // namespace seal::agents
