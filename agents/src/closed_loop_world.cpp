// The world process of a closed-loop run (closed_loop.hpp).
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>

#include "seal/agents/closed_loop.hpp"
#include "seal/closedloop/describe.hpp"
#include "seal/closedloop/evaluation.hpp"
#include "seal/closedloop/planners.hpp"
#include "seal/closedloop/worlds.hpp"
#include "seal/common/files.hpp"
#include "seal/idl/qos.hpp"
#include "seal/idl/time.hpp"
#include "seal/idl/topics.hpp"
#include "seal/scenarios/renderer.hpp"

namespace seal::agents {
namespace dds = eprosima::fastdds::dds;
namespace cl = seal::closedloop;

std::unique_ptr<Participant> make_onboard_participant(const ScenarioConfig& config, Role role,
                                                      const std::string& name,
                                                      const std::vector<std::string>& peers,
                                                      const std::vector<std::string>& interfaces) {
  ParticipantOptions o = agent_participant_options(config, role, peers, interfaces);
  o.name = name;
  o.transport = config.transport == TransportSetting::kShm       ? TransportKind::kShm
                : config.transport == TransportSetting::kProfile ? TransportKind::kProfile
                                                                 : TransportKind::kUdp;
  return std::make_unique<Participant>(o);
}

namespace {

// The vehicle's trajectories by run tick, as the listener receives them.
class TrajectoryInbox : public dds::DataReaderListener {
 public:
  void on_data_available(dds::DataReader* reader) override {
    idl::PlannedTrajectory t;
    dds::SampleInfo info;
    while (reader->take_next_sample(&t, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard lock(mutex_);
      plans_[t.frame_index()] = t;
    }
    cv_.notify_all();
  }
  // The trajectory of run tick `g`, waiting up to `timeout_s` (or until `stop`).
  std::optional<idl::PlannedTrajectory> wait(std::uint32_t g, double timeout_s,
                                             const std::atomic<bool>& stop) {
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(timeout_s));
    std::unique_lock lock(mutex_);
    // Wakes every 50 ms to see `stop`.
    while (!plans_.count(g) && !stop && std::chrono::steady_clock::now() < until)
      cv_.wait_for(lock, std::chrono::milliseconds(50));
    auto it = plans_.find(g);
    if (it == plans_.end()) return std::nullopt;
    idl::PlannedTrajectory t = std::move(it->second);
    plans_.erase(plans_.begin(), std::next(it));
    return t;
  }
  // Realtime: the newest trajectory of a tick >= `first` that has arrived, if any; older ones
  // (superseded, or of an earlier episode) are dropped and counted in `dropped`.
  std::optional<idl::PlannedTrajectory> newest(std::uint32_t first, int& dropped) {
    std::lock_guard lock(mutex_);
    std::optional<idl::PlannedTrajectory> out;
    for (auto it = plans_.begin(); it != plans_.end(); it = plans_.erase(it)) {
      if (it->first < first) continue;
      if (out) ++dropped;
      out = std::move(it->second);
    }
    return out;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::uint32_t, idl::PlannedTrajectory> plans_;
};

idl::CameraFrame raw_frame(const seal::scenarios::RgbImage& img, const std::string& frame_id,
                           std::int64_t stamp_ns, const std::string& episode, std::uint32_t g) {
  idl::CameraFrame f;
  f.header().stamp(idl::to_time(stamp_ns));
  f.header().frame_id(frame_id);
  f.sequence_id(episode);
  f.frame_index(g);
  f.encoding("raw");
  f.width(static_cast<std::uint32_t>(img.width));
  f.height(static_cast<std::uint32_t>(img.height));
  f.scale(1.0f);
  f.quality(0);
  f.data(img.data);
  return f;
}

// What one camera shows as a CPM (oracle perception: the true state of the road users the
// camera's visibility rule says it shows), relative to the station's reference position.
struct Station {
  std::uint32_t id = 0;
  double x = 0, y = 0;
  float yaw = 0, fov = 0, range = 0;
};
idl::CooperativePerception perception(const seal::scenarios::World& w,
                                      const std::vector<bool>& seen, const Station& st,
                                      std::int64_t stamp, const std::string& episode,
                                      std::uint32_t g) {
  idl::CooperativePerception m;
  m.header().stamp(idl::to_time(stamp));
  m.header().frame_id(st.id == 0 ? "vehicle/perception" : "rsu/perception");
  m.sequence_id(episode);
  m.frame_index(g);
  m.station_id(st.id);
  m.reference_x(st.x);
  m.reference_y(st.y);
  m.sensor_yaw(st.yaw);
  m.sensor_fov(st.fov);
  m.sensor_range(st.range);
  const auto& agents = w.agents();
  for (std::size_t i = 1; i < agents.size() && i < seen.size(); ++i) {
    const auto& a = agents[i];
    if (!a.active || !seen[i]) continue;
    idl::PerceivedObject o;
    o.object_id(static_cast<std::uint32_t>(a.id));
    o.time_offset_ms(0.0f);
    o.x(static_cast<float>(a.x - st.x));
    o.y(static_cast<float>(a.y - st.y));
    o.vx(static_cast<float>(a.v * std::cos(a.yaw)));
    o.vy(static_cast<float>(a.v * std::sin(a.yaw)));
    o.heading(static_cast<float>(a.yaw));
    o.length(static_cast<float>(a.length));
    o.width(static_cast<float>(a.width));
    o.object_class(static_cast<std::uint8_t>(a.cls));
    o.class_confidence(100);
    o.existence_confidence(100);
    m.objects().push_back(o);
  }
  return m;
}

// Horizontal field of view of a camera whose focal length is `zoom` times the reference one.
float camera_fov(double zoom) {
  return static_cast<float>(
      2.0 * std::atan(seal::scenarios::kRefWidth / 2.0 / (seal::scenarios::kRefFocal * zoom)));
}

// Wire figures of one episode.
struct WireCounts {
  int plans = 0, timeouts = 0, fallbacks = 0, infra_used = 0;
  double infra_age_ms = 0;  // sum over the ticks that used an RSU frame
  double vehicle_ms = 0;    // the vehicle's own time per plan (PlannedTrajectory::total_ms), summed
  // Realtime: plans applied, superseded before they were applied, and their delay [s of
  // scenario time] from their tick to the step they were applied at, summed.
  int applied = 0, superseded = 0;
  double plan_delay_s = 0;
};

// Wall time of the run's loop [ms]: rendering, waiting for plans (the vehicle's time inside), the
// controller and world steps; and the scenario time driven [s].
struct LoopTiming {
  double wall_ms = 0, render_ms = 0, plan_ms = 0, vehicle_ms = 0, step_ms = 0, driven_s = 0;
};

class World {
 public:
  World(const ScenarioConfig& c, const WorldOptions& o, const std::atomic<bool>& stop)
      : c_(c), cl_(*c.closed_loop), o_(o), stop_(stop) {
    arm_ = !c.rsu.enabled || c.vehicle.policy == StalenessPolicy::kVehicleOnly ||
                   c.rsu.encoding == RsuEncoding::kNone
               ? "vehicle-only"
               : "planner";
    if (c.vehicle.safety == SafetySetting::kVehicle) arm_ += "+safety";
    if (c.vehicle.safety == SafetySetting::kCooperative) arm_ += "+cooperative-safety";
    eo_ = cl::episode_options(cl_);
    eo_.record_ticks = false;
    realtime_ = cl_.clock == "realtime";
    wo_ = cl::world_set_options(cl_);
    p_ = make_onboard_participant(c, Role::kVehicle, "seal-world", o.peers, o.interfaces);
    const auto reliable = idl::QosPreset{idl::TopicKind::kReliable, 8};
    obs_w_ = p_->make_writer(idl::topics::kVehicleObservation,
                             dds::TypeSupport(new idl::VehicleObservationPubSubType()), reliable);
    rsu_w_ = p_->make_writer(idl::topics::kRsuCameraRaw,
                             dds::TypeSupport(new idl::CameraFramePubSubType()), reliable);
    if (c.rsu.enabled && c.rsu.objects)
      rsu_cpm_w_ =
          p_->make_writer(idl::topics::kRsuPerception,
                          dds::TypeSupport(new idl::CooperativePerceptionPubSubType()), reliable);
    control_w_ = p_->make_writer(idl::topics::kWorldControl,
                                 dds::TypeSupport(new idl::RunControlPubSubType()),
                                 idl::default_preset(idl::TopicKind::kControl));
    traj_r_ = p_->make_reader(idl::topics::kTrajectory,
                              dds::TypeSupport(new idl::PlannedTrajectoryPubSubType()), reliable,
                              &inbox_);
  }

  int run() {
    if (const int rc = wait_for_agents(); rc != 0) return rc;
    open_outputs();
    const auto t0 = std::chrono::steady_clock::now();
    int done = 0;
    for (int i = 0; i < cl_.episodes && !stop_; ++i) {
      if (!play(i)) break;
      done = i + 1;
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      int hits = 0;
      for (const auto& m : metrics_) hits += m.collided;
      std::fprintf(stderr, "seal-world: episode %d/%d done, %.0f s, collisions %d\n", done,
                   cl_.episodes, s, hits);
    }
    write_results(done);
    idl::RunControl fin = run_control(wall_clock_ns(), c_.name, "world", idl::RunCommand::kFinished,
                                      static_cast<std::size_t>(tick_));
    control_w_->write(&fin);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let FINISHED leave
    return stop_ && done < cl_.episodes ? 130 : 0;
  }

 private:
  // The vehicle's observation reader and trajectory writer, then (up to 10 s) the RSU's reader.
  int wait_for_agents() {
    const auto barrier = std::chrono::milliseconds(static_cast<int>(o_.barrier_timeout_s * 1000));
    if (!wait_for_readers(obs_w_, 1, barrier) || !wait_for_writers(traj_r_, 1, barrier)) {
      std::fprintf(stderr, "seal-world: no vehicle within %.0f s\n", o_.barrier_timeout_s);
      return stop_ ? 130 : 6;
    }
    // The RSU matters when the vehicle reads its frames or its object list.
    const bool rsu_used = c_.rsu.enabled && (arm_.rfind("vehicle-only", 0) != 0 ||
                                             c_.vehicle.safety == SafetySetting::kCooperative);
    if (rsu_used && !wait_for_readers(rsu_w_, 1, std::chrono::seconds(10)))
      std::fprintf(stderr, "seal-world: no RSU within 10 s; the vehicle plans without it\n");
    return 0;
  }

  // episodes.csv in the run folder, its header written (rows follow episode by episode).
  void open_outputs() {
    std::filesystem::create_directories(o_.run_dir);
    csv_.open(o_.run_dir / "episodes.csv");
    csv_ << cl::episode_csv_header();
  }

  // Publishes run tick g's observation and RSU image, on board.
  void publish(const cl::PlannerInput& in, int episode, std::uint32_t g) {
    const std::int64_t stamp = static_cast<std::int64_t>(g * 1e9 / cl_.plan_hz);
    const std::string ep = "episode-" + std::to_string(episode);
    idl::VehicleObservation obs;
    obs.header().stamp(idl::to_time(stamp));
    obs.header().frame_id("vehicle/camera");
    obs.episode(static_cast<std::uint32_t>(episode));
    obs.episode_tick(g - episode_first_tick_);
    obs.tick(g);
    obs.x(in.ego_pose.x);
    obs.y(in.ego_pose.y);
    obs.yaw(static_cast<float>(in.ego_pose.yaw));
    obs.speed(static_cast<float>(in.speed));
    obs.acceleration(static_cast<float>(in.accel));
    obs.yaw_rate(static_cast<float>(in.yaw_rate));
    obs.intention(in.intention);
    obs.scenario_label(0);
    if (in.capture) {
      obs.description(cl::describe_vehicle_camera(in.world, in.capture->seen, 1));
      obs.camera(raw_frame(in.capture->vehicle, "vehicle/camera", stamp, ep, g));
      idl::CameraFrame rsu = raw_frame(in.capture->rsu, "rsu/camera", stamp, ep, g);
      rsu_w_->write(&rsu);
    }
    if (in.capture) {
      obs.perception(
          perception(in.world, in.capture->seen.vehicle,
                     {0, in.ego_pose.x, in.ego_pose.y, static_cast<float>(in.ego_pose.yaw),
                      camera_fov(1.0), static_cast<float>(cl::kVehicleLabelRange)},
                     stamp, ep, g));
      if (rsu_cpm_w_) {
        const auto& map = in.world.map();
        idl::CooperativePerception cpm = perception(
            in.world, in.capture->seen.rsu,
            {1, map.infra_position[0], map.infra_position[1], static_cast<float>(map.infra_yaw),
             camera_fov(map.infra_zoom), static_cast<float>(cl::kRsuLabelRange)},
            stamp, ep, g);
        rsu_cpm_w_->write(&cpm);
      }
    }
    obs_w_->write(&obs);
  }

  // The planner of an episode: the vehicle process, over the wire. Lockstep: waits for the
  // trajectory of this tick. Realtime: only publishes; plans come in through arrival().
  cl::Planner remote(int episode, WireCounts& wc) {
    return [this, episode, &wc](const cl::PlannerInput& in) -> std::optional<cl::Plan> {
      const std::uint32_t g = tick_++;
      publish(in, episode, g);
      ++wc.plans;
      if (realtime_) {
        made_[g] = {in.ego_pose, in.t};
        return std::nullopt;
      }
      const auto t = inbox_.wait(g, cl_.plan_timeout_s, stop_);
      if (!t) {
        ++wc.timeouts;
        return std::nullopt;
      }
      count(*t, wc);
      return to_plan(*t, wc);
    };
  }

  static void count(const idl::PlannedTrajectory& t, WireCounts& wc) {
    wc.vehicle_ms += t.total_ms();
    if (t.used_infrastructure()) {
      ++wc.infra_used;
      wc.infra_age_ms += t.infra_age_ms();
    }
  }

  // The plan a trajectory carries; nullopt for the vehicle's fallback "last valid" (the ego keeps
  // tracking the plan it has).
  static std::optional<cl::Plan> to_plan(const idl::PlannedTrajectory& t, WireCounts& wc) {
    if (t.status() == static_cast<unsigned char>(idl::PlanStatus::kFallbackLastValid)) {
      ++wc.fallbacks;
      return std::nullopt;
    }
    cl::Plan plan;
    plan.dt = t.dt();
    for (std::size_t k = 0; k < t.x().size() && k < t.y().size(); ++k)
      plan.waypoints.push_back({t.x()[k], t.y()[k], k < t.yaw().size() ? t.yaw()[k] : 0.0});
    return plan;
  }

  // Realtime: paces the world (scenario time t at wall0 + (t - t_first) / time_scale) and hands
  // over the newest trajectory that has arrived, tracked from the pose and time of its tick.
  std::optional<cl::Plan> arrival(double t, WireCounts& wc) {
    if (!pace_) {
      pace_ = {t, std::chrono::steady_clock::now()};
    }
    const auto due =
        pace_->second + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>((t - pace_->first) / c_.time_scale));
    std::this_thread::sleep_until(due);
    const auto traj = inbox_.newest(episode_first_tick_, wc.superseded);
    if (!traj) return std::nullopt;
    const auto made = made_.find(traj->frame_index());
    if (made == made_.end()) return std::nullopt;
    count(*traj, wc);
    std::optional<cl::Plan> plan = to_plan(*traj, wc);
    if (!plan) return std::nullopt;
    plan->origin = made->second.first;
    plan->t0 = made->second.second;
    ++wc.applied;
    wc.plan_delay_s += t - made->second.second;
    return plan;
  }

  // Episode i; false when stopped during it (the episode is not recorded).
  bool play(int i) {
    const cl::EpisodeWorld ew = cl::episode_world(wo_, i);
    const seal::scenarios::World world(ew.config, ew.world_seed);
    cl::EpisodeOptions ref = eo_;
    ref.visibility = false;
    const cl::EpisodeResult expert = cl::run_episode(world, cl::expert_planner(), ref);
    WireCounts wc;
    episode_first_tick_ = tick_;
    made_.clear();
    pace_.reset();
    cl::EpisodeOptions eo = eo_;
    if (realtime_) eo.arrivals = [this, &wc](double t) { return arrival(t, wc); };
    const auto t0 = std::chrono::steady_clock::now();
    const cl::EpisodeResult r = cl::run_episode(world, remote(i, wc), eo);
    timing_.wall_ms +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    timing_.render_ms += r.render_ms;
    timing_.plan_ms += r.plan_ms;
    timing_.vehicle_ms += wc.vehicle_ms;
    timing_.step_ms += r.step_ms;
    timing_.driven_s += r.driven_time;
    if (stop_) return false;
    metrics_.push_back(cl::episode_metrics(i, arm_, ew.config, r, expert));
    expert_.push_back(cl::episode_metrics(i, "expert", ew.config, expert, expert));
    wire_.push_back(wc);
    csv_ << cl::episode_csv_row(metrics_.back());
    csv_.flush();
    return true;
  }

  // Wall time of the loop and its shares (realtime: the world does not wait for plans, so the
  // wire has no share of its loop).
  nlohmann::json timing_json() const {
    const double wall = std::max(timing_.wall_ms, 1e-9);
    return {
        {"wall_s", timing_.wall_ms / 1000},
        {"driven_s", timing_.driven_s},
        {"real_time_factor", timing_.driven_s / (wall / 1000)},
        {"render_share", timing_.render_ms / wall},
        {"vehicle_share", timing_.vehicle_ms / wall},
        {"wire_share", realtime_ ? nlohmann::json(nullptr)
                                 : nlohmann::json((timing_.plan_ms - timing_.vehicle_ms) / wall)},
        {"controller_world_share", timing_.step_ms / wall}};
  }

  void write_results(int done) {
    nlohmann::json arms = nlohmann::json::array(), diffs = nlohmann::json::array(),
                   episodes = nlohmann::json::array(), wire = nlohmann::json::array();
    if (done > 0) {
      arms.push_back(cl::to_json(cl::summarise(metrics_, cl_.bootstrap, cl_.world_seed)));
      arms.push_back(cl::to_json(cl::summarise(expert_, cl_.bootstrap, cl_.world_seed)));
      diffs.push_back(
          cl::to_json(cl::paired_difference(expert_, metrics_, cl_.bootstrap, cl_.world_seed)));
      for (std::size_t k = 0; k < metrics_.size(); ++k) {
        episodes.push_back(cl::to_json(metrics_[k]));
        const WireCounts& w = wire_[k];
        wire.push_back(
            {{"episode", metrics_[k].episode},
             {"plans", w.plans},
             {"timeouts", w.timeouts},
             {"fallbacks", w.fallbacks},
             {"infra_used", w.infra_used},
             {"applied", w.applied},
             {"superseded", w.superseded},
             {"plan_delay_s_mean",
              w.applied > 0 ? nlohmann::json(w.plan_delay_s / w.applied) : nlohmann::json(nullptr)},
             {"infra_age_ms_mean", w.infra_used > 0 ? nlohmann::json(w.infra_age_ms / w.infra_used)
                                                    : nlohmann::json(nullptr)}});
      }
    }
    nlohmann::json block = cl::run_json(cl_, done);
    block["over_dds"] = true;
    block["arm"] = arm_;
    block["arms"] = arms;
    block["differences"] = diffs;
    block["wire"] = wire;
    block["timing"] = timing_json();
    block["episodes"] = episodes;
    const nlohmann::json j = {{"closed_loop", block}};
    seal::common::write_file_atomic(o_.run_dir / "results.json", j.dump(2) + "\n");
  }

  const ScenarioConfig& c_;
  const seal::closedloop::ClosedLoopConfig& cl_;
  const WorldOptions& o_;
  const std::atomic<bool>& stop_;
  std::string arm_;
  cl::EpisodeOptions eo_;
  cl::WorldSetOptions wo_;
  std::unique_ptr<Participant> p_;
  dds::DataWriter* obs_w_ = nullptr;
  dds::DataWriter* rsu_w_ = nullptr;
  dds::DataWriter* rsu_cpm_w_ = nullptr;
  dds::DataWriter* control_w_ = nullptr;
  dds::DataReader* traj_r_ = nullptr;
  TrajectoryInbox inbox_;
  std::uint32_t tick_ = 0;
  std::uint32_t episode_first_tick_ = 0;
  bool realtime_ = false;
  // Realtime: the ego pose and scenario time of each tick of the episode, and the pacing origin.
  std::map<std::uint32_t, std::pair<seal::geometry::Pose2, double>> made_;
  std::optional<std::pair<double, std::chrono::steady_clock::time_point>> pace_;
  std::ofstream csv_;
  std::vector<cl::EpisodeMetrics> metrics_, expert_;
  std::vector<WireCounts> wire_;
  LoopTiming timing_;
};

}  // namespace

int run_world(const ScenarioConfig& config, const WorldOptions& options,
              const std::atomic<bool>& stop) {
  if (!config.closed_loop) {
    std::fprintf(stderr, "seal-world: the scenario has no closed_loop block\n");
    return 2;
  }
  World w(config, options, stop);
  return w.run();
}

}  // namespace seal::agents
