// The vehicle process of a closed-loop run (closed_loop.hpp): plans each observation the world
// sends with the SEAL planner and the RSU frame of its tick when one arrives in time.
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <fstream>
#include <map>
#include <mutex>
#include <string>

#include "listener.hpp"
#include "recorder.hpp"
#include "seal/agents/closed_loop.hpp"
#include "seal/agents/closed_loop_planner.hpp"
#include "seal/agents/cpm_check.hpp"
#include "seal/agents/infra_inbox.hpp"
#include "seal/agents/plan_fallback.hpp"
#include "seal/agents/tick_planner.hpp"
#include "seal/idl/integrity.hpp"
#include "seal/idl/qos.hpp"
#include "seal/idl/time.hpp"
#include "seal/idl/topics.hpp"

namespace seal::agents {
namespace dds = eprosima::fastdds::dds;

namespace {

// The RSU's object lists by run tick, as the listener receives them.
class CpmInbox {
 public:
  // A list whose checksum does not match, or whose content the vehicle refuses (cpm_problem),
  // is counted and dropped; the first few refusals are logged.
  void add(idl::CooperativePerception&& m) {
    const bool damaged = !idl::intact(m);
    const std::string problem = damaged ? "" : cpm_problem(m);
    {
      std::lock_guard lock(mutex_);
      if (damaged) {
        ++corrupt_;
        return;
      }
      if (!problem.empty()) {
        if (++refused_ <= 3)
          std::fprintf(stderr, "seal-vehicle: RSU object list of tick %u dropped: %s\n",
                       m.frame_index(), problem.c_str());
        return;
      }
      lists_[m.frame_index()] = std::move(m);
      while (lists_.size() > 16) lists_.erase(lists_.begin());
    }
    cv_.notify_all();
  }
  // The list of tick g (waiting until `until` for it when given), else the newest older one.
  std::optional<idl::CooperativePerception> choose(
      std::uint32_t g, std::optional<std::chrono::steady_clock::time_point> until,
      const std::atomic<bool>& stop) {
    std::unique_lock lock(mutex_);
    while (until && !lists_.count(g) && !stop && std::chrono::steady_clock::now() < *until)
      cv_.wait_for(lock, std::chrono::milliseconds(10));
    auto it = lists_.upper_bound(g);
    if (it == lists_.begin()) return std::nullopt;
    return std::prev(it)->second;
  }
  [[nodiscard]] std::uint64_t corrupt() {
    std::lock_guard lock(mutex_);
    return corrupt_;
  }
  [[nodiscard]] std::uint64_t refused() {
    std::lock_guard lock(mutex_);
    return refused_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::uint32_t, idl::CooperativePerception> lists_;
  std::uint64_t corrupt_ = 0, refused_ = 0;
};

class Vehicle {
 public:
  Vehicle(const ScenarioConfig& c, const VehicleOptions& o, const std::atomic<bool>& stop)
      : c_(c), o_(o), stop_(stop), rule_(InfraRule::from(c)), planner_(c) {
    rule_.descriptors = false;  // closed loop sends frames only
    open_recorder();
    const auto sensor = idl::default_preset(idl::TopicKind::kSensor);
    const auto reliable = idl::QosPreset{idl::TopicKind::kReliable, 8};
    const bool cpm = c.vehicle.safety == SafetySetting::kCooperative;
    if (rule_.use_infra || cpm) {
      v2x_ = make_agent_participant(c, Role::kVehicle, o.peers, o.interfaces);
      if (rule_.use_infra)
        v2x_.participant->make_reader(idl::topics::kInfraCamera,
                                      dds::TypeSupport(new idl::CameraFramePubSubType()), sensor,
                                      &frame_listener_);
      if (cpm)
        v2x_.participant->make_reader(idl::topics::kInfraPerception,
                                      dds::TypeSupport(new idl::CooperativePerceptionPubSubType()),
                                      sensor, &cpm_listener_);
    }
    onboard_ =
        make_onboard_participant(c, Role::kVehicle, "seal-vehicle-onboard", o.peers, o.interfaces);
    traj_w_ =
        onboard_->make_writer(idl::topics::kTrajectory,
                              dds::TypeSupport(new idl::PlannedTrajectoryPubSubType()), reliable);
    control_r_ = onboard_->make_reader(
        idl::topics::kWorldControl, dds::TypeSupport(new idl::RunControlPubSubType()),
        idl::default_preset(idl::TopicKind::kControl), &control_listener_);
    obs_r_ = onboard_->make_reader(idl::topics::kVehicleObservation,
                                   dds::TypeSupport(new idl::VehicleObservationPubSubType()),
                                   reliable, &obs_listener_);
    std::fprintf(stderr, "seal-vehicle: closed loop, model %s, %s\n",
                 c.vehicle.model.filename().c_str(),
                 rule_.use_infra ? "with the RSU view" : "vehicle only");
  }

  int run() {
    std::ofstream csv(o_.run_dir / "plans.csv");
    csv << "tick,episode,episode_tick,status,reason,infra_used,infra_age_ms,inference_ms,"
           "total_ms,safety,safety_object,safety_from_rsu,cpm_age_ms\n";
    bool world_seen = false;
    int planned = 0;
    while (!stop_) {
      std::optional<idl::VehicleObservation> obs = queue_.take();
      if (obs) {
        const ClosedLoopRecord r = plan(*obs);
        ++planned;
        csv << r.tick << ',' << r.episode << ',' << r.episode_tick << ',' << r.status << ','
            << r.reason << ',' << (r.infra_used ? 1 : 0) << ',' << r.infra_age_ms << ','
            << r.inference_ms << ',' << r.total_ms << ',' << (r.safety ? 1 : 0) << ','
            << r.safety_object << ',' << (r.safety_from_rsu ? 1 : 0) << ',' << r.cpm_age_ms << '\n';
        continue;
      }
      const bool writer = has_writer(obs_r_);
      world_seen = world_seen || writer;
      if (finished_ || (world_seen && !writer)) break;
    }
    csv.flush();
    close_recorder();
    std::fprintf(stderr,
                 "seal-vehicle: %d plans, %d observations skipped, %d safety interventions, "
                 "%llu damaged RSU samples dropped, %llu RSU object lists refused; %s\n",
                 planned, queue_.skipped(), planner_.interventions(),
                 static_cast<unsigned long long>(inbox_.corrupt() + cpm_inbox_.corrupt()),
                 static_cast<unsigned long long>(cpm_inbox_.refused() + cpm_future_),
                 stop_       ? "stopped"
                 : finished_ ? "the world finished"
                             : "the world went away");
    return stop_ ? 130 : 0;
  }

 private:
  // The RSU frame of this tick (policy wait: up to wait_ms for it; else the newest fresh one).
  std::optional<idl::CameraFrame> choose_frame(const idl::VehicleObservation& obs,
                                               std::int64_t tick_ns) {
    if (!rule_.use_infra) return std::nullopt;
    std::optional<std::int64_t> until;
    if (c_.vehicle.policy == StalenessPolicy::kWait)
      until = clock_.now_ns() + static_cast<std::int64_t>(c_.vehicle.wait_ms * 1e6);
    InfraChoice choice = inbox_.choose(obs.tick(), tick_ns, rule_, until, clock_, stop_);
    if (!choice.frame) return std::nullopt;
    return std::move(choice.frame->sample);
  }

  // Cooperative safety: the RSU's object list of this tick (policy wait: until `deadline`, the
  // same one as the frame's, so that which list a tick gets does not depend on whether it
  // arrived before or after the frame), else its newest list within staleness_ms.
  std::optional<idl::CooperativePerception> choose_cpm(
      const idl::VehicleObservation& obs, std::int64_t tick_ns,
      std::chrono::steady_clock::time_point deadline) {
    if (c_.vehicle.safety != SafetySetting::kCooperative) return std::nullopt;
    std::optional<std::chrono::steady_clock::time_point> until;
    if (c_.vehicle.policy == StalenessPolicy::kWait) until = deadline;
    auto m = cpm_inbox_.choose(obs.tick(), until, stop_);
    if (!m) return std::nullopt;
    const std::int64_t measured_ns = cpm_latest_measurement_ns(*m);
    if (measured_ns > tick_ns + kCpmFutureToleranceNs) {
      if (++cpm_future_ <= 3)
        std::fprintf(stderr,
                     "seal-vehicle: RSU object list of tick %u dropped: measured %.3f s after "
                     "planning tick %u\n",
                     m->frame_index(), static_cast<double>(measured_ns - tick_ns) * 1e-9,
                     obs.tick());
      return std::nullopt;
    }
    const double age_ms = static_cast<double>(tick_ns - idl::to_ns(m->header().stamp())) * 1e-6;
    if (age_ms > c_.vehicle.staleness_ms) return std::nullopt;
    return m;
  }

  ClosedLoopRecord plan(const idl::VehicleObservation& obs) {
    const std::int64_t t0 = clock_.now_ns();
    const std::int64_t tick_ns = idl::to_ns(obs.header().stamp());
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::microseconds(static_cast<long>(c_.vehicle.wait_ms * 1000));
    const std::optional<idl::CameraFrame> frame = choose_frame(obs, tick_ns);
    const std::optional<idl::CooperativePerception> cpm = choose_cpm(obs, tick_ns, deadline);
    if (recorder_) decisions_ += decision_json(closed_loop_decision(obs, tick_ns, frame, cpm));
    ClosedLoopRecord rec;
    const seal::model::Trajectory traj =
        planner_.plan(obs, frame ? &*frame : nullptr, cpm ? &*cpm : nullptr, rec);
    rec.total_ms = static_cast<double>(clock_.now_ns() - t0) * 1e-6;
    publish(obs, traj, rec);
    return rec;
  }

  TickDecision closed_loop_decision(const idl::VehicleObservation& obs, std::int64_t tick_ns,
                                    const std::optional<idl::CameraFrame>& frame,
                                    const std::optional<idl::CooperativePerception>& cpm) const {
    TickDecision d;
    d.tick = obs.tick();
    d.tick_ns = tick_ns;
    d.decision_wall_ns = clock_.now_ns();
    if (frame)
      d.sample = ChosenSample{ros_topic_name(idl::topics::kInfraCamera), frame->frame_index(),
                              idl::to_ns(frame->header().stamp())};
    if (cpm)
      d.cpm = ChosenSample{ros_topic_name(idl::topics::kInfraPerception), cpm->frame_index(),
                           idl::to_ns(cpm->header().stamp())};
    return d;
  }

  // With record.enabled: RUN/bag-vehicle gets what the listeners take (RSU frames and object
  // lists through the link, the world's observations and control on board) and the plans.
  void open_recorder() {
    if (!c_.record.enabled || o_.run_dir.empty()) return;
    recorder_ = std::make_unique<Recorder>(o_.run_dir / "bag-vehicle", c_.record.topics);
    recorder_->attach("scenario.yaml", c_.resolved_yaml);
    frame_listener_.set_tap([this](const idl::CameraFrame& f, const dds::SampleInfo& i) {
      received<idl::CameraFramePubSubType>(idl::topics::kInfraCamera, f, i);
    });
    cpm_listener_.set_tap([this](const idl::CooperativePerception& m, const dds::SampleInfo& i) {
      received<idl::CooperativePerceptionPubSubType>(idl::topics::kInfraPerception, m, i);
    });
    obs_listener_.set_tap([this](const idl::VehicleObservation& o, const dds::SampleInfo& i) {
      received<idl::VehicleObservationPubSubType>(idl::topics::kVehicleObservation, o, i);
    });
    control_listener_.set_tap([this](const idl::RunControl& m, const dds::SampleInfo& i) {
      received<idl::RunControlPubSubType>(idl::topics::kWorldControl, m, i);
    });
  }

  template <class PubSubType, class T>
  void received(std::string_view topic, const T& sample, const dds::SampleInfo& info) {
    recorder_->record<PubSubType>(topic, sample, info.source_timestamp.to_ns(), clock_.now_ns());
  }

  void close_recorder() {
    if (!recorder_) return;
    recorder_->attach("ticks.jsonl", decisions_);
    recorder_->close();
  }

  void publish(const idl::VehicleObservation& obs, const seal::model::Trajectory& traj,
               const ClosedLoopRecord& rec) {
    idl::PlannedTrajectory t = trajectory_message(traj, rec.status, planner_.model_id());
    t.header().stamp(obs.header().stamp());
    t.header().frame_id("vehicle0/ego");
    t.sequence_id("episode-" + std::to_string(obs.episode()));
    t.frame_index(obs.tick());
    t.used_infrastructure(rec.infra_used);
    t.infra_age_ms(static_cast<float>(rec.infra_age_ms));
    t.inference_ms(static_cast<float>(rec.inference_ms));
    t.total_ms(static_cast<float>(rec.total_ms));
    const std::int64_t sent_ns = host_now_ns();
    if (traj_w_->write(&t) && recorder_)
      recorder_->record<idl::PlannedTrajectoryPubSubType>(idl::topics::kTrajectory, t, sent_ns);
  }

  const ScenarioConfig& c_;
  const VehicleOptions& o_;
  const std::atomic<bool>& stop_;
  InfraRule rule_;
  ClosedLoopPlanner planner_;
  WallClock clock_;
  std::unique_ptr<Recorder> recorder_;  // before the listeners that use it: destroyed after them
  std::string decisions_;               // ticks.jsonl
  InfraInbox inbox_;
  Latest<idl::VehicleObservation> queue_;
  std::atomic<bool> finished_{false};
  CpmInbox cpm_inbox_;
  std::uint64_t cpm_future_ = 0;  // lists chosen for a tick but measured after it
  Listener<idl::CooperativePerception> cpm_listener_{
      [this](idl::CooperativePerception&& m) { cpm_inbox_.add(std::move(m)); }};
  Listener<idl::CameraFrame> frame_listener_{
      [this](idl::CameraFrame&& f) { inbox_.add_frame(std::move(f), clock_.now_ns()); }};
  Listener<idl::VehicleObservation> obs_listener_{
      [this](idl::VehicleObservation&& o) { queue_.push(std::move(o)); }};
  Listener<idl::RunControl> control_listener_{[this](idl::RunControl&& m) {
    if (m.command() == static_cast<unsigned char>(idl::RunCommand::kFinished)) finished_ = true;
  }};
  // Declared after the listeners: destroyed (readers first) before them.
  AgentParticipant v2x_;
  std::unique_ptr<Participant> onboard_;
  dds::DataWriter* traj_w_ = nullptr;
  dds::DataReader* control_r_ = nullptr;
  dds::DataReader* obs_r_ = nullptr;
};

}  // namespace

int run_closed_loop_vehicle(const ScenarioConfig& config, const VehicleOptions& options,
                            const std::atomic<bool>& stop) {
  Vehicle v(config, options, stop);
  return v.run();
}

}  // namespace seal::agents
