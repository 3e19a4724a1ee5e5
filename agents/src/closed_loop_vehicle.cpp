// The vehicle process of a closed-loop run (closed_loop.hpp): plans each observation the world
// sends with the SEAL planner and the RSU frame of its tick when one arrives in time.
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <fstream>
#include <map>
#include <mutex>

#include "listener.hpp"
#include "seal/agents/closed_loop.hpp"
#include "seal/agents/infra_inbox.hpp"
#include "seal/agents/plan_fallback.hpp"
#include "seal/closedloop/safety.hpp"
#include "seal/idl/integrity.hpp"
#include "seal/idl/qos.hpp"
#include "seal/idl/time.hpp"
#include "seal/idl/topics.hpp"
#include "seal/model/planner.hpp"

namespace seal::agents {
namespace dds = eprosima::fastdds::dds;

namespace {

// One tick as plans.csv records it.
struct PlanRecord {
  std::uint32_t tick = 0, episode = 0, episode_tick = 0;
  std::string status = "planned", reason;
  bool infra_used = false;
  double infra_age_ms = -1, inference_ms = 0, total_ms = 0;
  // The safety layer: whether it braked, for which object, and whether only the RSU reported it;
  // the age of the RSU object list it read [ms of scenario time] (-1: none).
  bool safety = false, safety_from_rsu = false;
  int safety_object = -1;
  double cpm_age_ms = -1;
};

// The RSU's object lists by run tick, as the listener receives them.
class CpmInbox {
 public:
  // A list whose checksum does not match is counted and dropped.
  void add(idl::CooperativePerception&& m) {
    const bool damaged = !idl::intact(m);
    {
      std::lock_guard lock(mutex_);
      if (damaged) {
        ++corrupt_;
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

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::uint32_t, idl::CooperativePerception> lists_;
  std::uint64_t corrupt_ = 0;
};

// A CPM's objects as the safety layer reads them (world frame, scenario seconds).
void add_objects(const idl::CooperativePerception& m, bool from_rsu,
                 std::vector<seal::closedloop::PerceivedObject>& out) {
  const double ref_t = static_cast<double>(idl::to_ns(m.header().stamp())) * 1e-9;
  for (const idl::PerceivedObject& o : m.objects()) {
    if (from_rsu) {  // the vehicle's own report of the same road user wins
      bool known = false;
      for (const auto& k : out) known = known || k.id == static_cast<int>(o.object_id());
      if (known) continue;
    }
    out.push_back({static_cast<int>(o.object_id()),
                   static_cast<seal::geometry::ObstacleClass>(o.object_class()),
                   m.reference_x() + o.x(), m.reference_y() + o.y(), o.heading(),
                   std::hypot(o.vx(), o.vy()), o.length(), o.width(),
                   ref_t + o.time_offset_ms() * 1e-3, from_rsu});
  }
}

class Vehicle {
 public:
  Vehicle(const ScenarioConfig& c, const VehicleOptions& o, const std::atomic<bool>& stop)
      : c_(c),
        o_(o),
        stop_(stop),
        rule_(InfraRule::from(c)),
        fallback_(c.vehicle.fallback),
        planner_({.model_path = c.vehicle.model.string(),
                  .device = seal::model::parse_device(c.vehicle.device),
                  .threads = c.vehicle.threads}) {
    rule_.descriptors = false;  // closed loop sends frames only
    planner_.warm_up();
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
        const PlanRecord r = plan(*obs);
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
    std::fprintf(stderr,
                 "seal-vehicle: %d plans, %d observations skipped, %d safety interventions, "
                 "%llu damaged RSU samples dropped; %s\n",
                 planned, queue_.skipped(), interventions_,
                 static_cast<unsigned long long>(inbox_.corrupt() + cpm_inbox_.corrupt()),
                 stop_       ? "stopped"
                 : finished_ ? "the world finished"
                             : "the world went away");
    return stop_ ? 130 : 0;
  }

 private:
  // The RSU frame of this tick (policy wait: up to wait_ms for it), decoded to the view size.
  std::optional<seal::scenarios::RgbImage> infra_view(const idl::VehicleObservation& obs,
                                                      std::int64_t tick_ns, PlanRecord& rec) {
    if (!rule_.use_infra) return std::nullopt;
    std::optional<std::int64_t> until;
    if (c_.vehicle.policy == StalenessPolicy::kWait)
      until = clock_.now_ns() + static_cast<std::int64_t>(c_.vehicle.wait_ms * 1e6);
    const InfraChoice choice = inbox_.choose(obs.tick(), tick_ns, rule_, until, clock_, stop_);
    if (!choice.frame) {
      rec.reason = "no_fresh_infra";
      return std::nullopt;
    }
    seal::scenarios::RgbImage img;
    const std::string err = decode_infra_frame(choice.frame->sample, planner_.view_width(),
                                               planner_.view_height(), img);
    if (!err.empty()) {
      rec.reason = err;
      return std::nullopt;
    }
    rec.infra_age_ms = static_cast<double>(tick_ns - choice.frame->capture_ns) * 1e-6;
    return img;
  }

  PlanRecord plan(const idl::VehicleObservation& obs) {
    const std::int64_t t0 = clock_.now_ns();
    PlanRecord rec;
    rec.tick = obs.tick();
    rec.episode = obs.episode();
    rec.episode_tick = obs.episode_tick();
    const std::int64_t tick_ns = idl::to_ns(obs.header().stamp());
    const std::optional<seal::scenarios::RgbImage> infra = infra_view(obs, tick_ns, rec);
    seal::model::Trajectory traj{};
    bool valid = false;
    seal::scenarios::RgbImage own;
    const std::string own_err =
        decode_infra_frame(obs.camera(), planner_.view_width(), planner_.view_height(), own);
    if (own_err.empty()) {
      seal::model::PlanInput in;
      in.vehicle = {own.data.data(), own.height, own.width};
      if (infra)
        in.infra_image = seal::model::ImageView{infra->data.data(), infra->height, infra->width};
      in.description = obs.description();
      in.scenario_label = obs.scenario_label();
      in.label_source = seal::model::LabelSource::kOracle;
      in.ego_speed = obs.speed();
      in.ego_accel = obs.acceleration();
      in.ego_yaw_rate = obs.yaw_rate();
      const seal::model::PlanResult r = planner_.plan(in);
      if (r.ok()) {
        traj = r.plan->waypoints;
        rec.inference_ms = r.plan->timing.inference_ms;
        rec.infra_used = r.plan->infra_used;
        valid = trajectory_valid(traj, c_.vehicle.max_waypoint_m);
        if (!valid) rec.reason = "invalid_trajectory";
      } else {
        rec.reason = r.error;
      }
    } else {
      rec.reason = "vehicle_image_error";
    }
    if (valid && c_.vehicle.safety != SafetySetting::kNone) traj = safe(obs, traj, rec);
    const PlanFallback::Outcome out = fallback_.resolve(traj, valid);
    rec.status = valid ? "planned" : out.status;
    rec.total_ms = static_cast<double>(clock_.now_ns() - t0) * 1e-6;
    publish(obs, out.trajectory, rec);
    return rec;
  }

  // The safety layer on `traj`: the objects the vehicle's camera reports and, cooperative, the
  // RSU's object list of this tick (waiting up to wait_ms for it when the RSU sends no image to
  // wait for), else its newest list within staleness_ms.
  seal::model::Trajectory safe(const idl::VehicleObservation& obs,
                               const seal::model::Trajectory& traj, PlanRecord& rec) {
    std::vector<seal::closedloop::PerceivedObject> objects;
    add_objects(obs.perception(), false, objects);
    const std::int64_t tick_ns = idl::to_ns(obs.header().stamp());
    if (c_.vehicle.safety == SafetySetting::kCooperative) {
      std::optional<std::chrono::steady_clock::time_point> until;
      if (!rule_.wants_image && c_.vehicle.policy == StalenessPolicy::kWait)
        until = std::chrono::steady_clock::now() +
                std::chrono::microseconds(static_cast<long>(c_.vehicle.wait_ms * 1000));
      if (const auto m = cpm_inbox_.choose(obs.tick(), until, stop_)) {
        const double age_ms = static_cast<double>(tick_ns - idl::to_ns(m->header().stamp())) * 1e-6;
        if (age_ms <= c_.vehicle.staleness_ms) {
          rec.cpm_age_ms = age_ms;
          add_objects(*m, true, objects);
        }
      }
    }
    seal::closedloop::Plan plan;
    for (const auto& wp : traj) plan.waypoints.push_back({wp.x, wp.y, wp.yaw});
    const seal::closedloop::SafetyDecision d =
        seal::closedloop::safety_check(plan, {obs.x(), obs.y(), obs.yaw()}, obs.speed(),
                                       static_cast<double>(tick_ns) * 1e-9, objects);
    if (!d.intervened) return traj;
    rec.safety = true;
    rec.safety_object = d.object_id;
    rec.safety_from_rsu = d.object_from_rsu;
    ++interventions_;
    seal::model::Trajectory out{};
    for (std::size_t k = 0; k < out.size() && k < d.plan.waypoints.size(); ++k)
      out[k] = {d.plan.waypoints[k].x, d.plan.waypoints[k].y, d.plan.waypoints[k].yaw};
    return out;
  }

  void publish(const idl::VehicleObservation& obs, const seal::model::Trajectory& traj,
               const PlanRecord& rec) {
    idl::PlannedTrajectory t =
        trajectory_message(traj, rec.status, c_.vehicle.model.filename().string());
    t.header().stamp(obs.header().stamp());
    t.header().frame_id("vehicle0/ego");
    t.sequence_id("episode-" + std::to_string(obs.episode()));
    t.frame_index(obs.tick());
    t.used_infrastructure(rec.infra_used);
    t.infra_age_ms(static_cast<float>(rec.infra_age_ms));
    t.inference_ms(static_cast<float>(rec.inference_ms));
    t.total_ms(static_cast<float>(rec.total_ms));
    traj_w_->write(&t);
  }

  const ScenarioConfig& c_;
  const VehicleOptions& o_;
  const std::atomic<bool>& stop_;
  InfraRule rule_;
  PlanFallback fallback_;
  seal::model::Planner planner_;
  WallClock clock_;
  InfraInbox inbox_;
  Latest<idl::VehicleObservation> queue_;
  std::atomic<bool> finished_{false};
  CpmInbox cpm_inbox_;
  int interventions_ = 0;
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
