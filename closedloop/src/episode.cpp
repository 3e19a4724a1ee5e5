// Lockstep closed-loop episodes (episode.hpp).
#include "seal/closedloop/episode.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "seal/closedloop/sightings.hpp"
#include "seal/geometry/box.hpp"
#include "seal/scenarios/spd.hpp"

namespace seal::closedloop {
// The loop's parts: the tracker, the geometry types and the world.
using namespace seal::control;
using namespace seal::geometry;
using namespace seal::scenarios;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTtcStep = 0.1;  // [s]

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// A planning tick as the collision analysis needs it.
struct PlanTick {
  double t = 0;       // [s]
  double driven = 0;  // [m] distance driven by then
  double v = 0;       // [m/s]
  Sightings seen;
};

Box2 agent_box(const Agent& a) { return {a.x, a.y, a.length, a.width, a.yaw, a.cls}; }

void check_options(const EpisodeOptions& o) {
  if (!(o.warmup >= 0.0) || !(o.duration > 0.0))
    throw std::invalid_argument("episode: warmup >= 0 and duration > 0 needed");
  if (o.plan_every < 1) throw std::invalid_argument("episode: plan_every must be >= 1");
  if (!(o.ttc_horizon > 0.0)) throw std::invalid_argument("episode: ttc_horizon must be > 0");
}

// The state of one episode while it runs.
class EpisodeRun {
 public:
  EpisodeRun(World& world, const Planner& planner, const EpisodeOptions& options,
             EpisodeResult& result)
      : w_(world), planner_(planner), o_(options), r_(result) {
    if (o_.visibility)
      cameras_.emplace(o_.camera_width, o_.camera_height, o_.camera_seed, o_.weather);
  }

  // The expert drives the warmup; false when the episode is over before it starts.
  bool warmup() {
    record_pose();
    const int steps = static_cast<int>(std::lround(o_.warmup / World::kDt));
    for (int k = 0; k < steps; ++k) {
      w_.step();
      record_pose();
      if (collided() || w_.ego_route_done()) return false;
    }
    const Agent& e = w_.agents()[0];
    ego_.pose = {e.x, e.y, e.yaw};
    ego_.v = e.v;
    ego_.a = e.a;
    ego_.yaw_rate = e.yaw_rate;
    const double L = o_.limits.wheelbase;
    ego_.steer = e.v > 0.1 ? std::clamp(std::atan(e.yaw_rate * L / e.v), -o_.limits.max_steer,
                                        o_.limits.max_steer)
                           : 0.0;
    progress0_ = w_.ego_route_progress();
    r_.route_length = w_.ego_route_length() - progress0_;
    return true;
  }

  // Drives the episode tick by tick until it ends.
  void drive() {
    const int steps = static_cast<int>(std::lround(o_.duration / World::kDt));
    for (int k = 0; k < steps; ++k) {
      if (!tick(k)) break;
    }
    r_.progress = w_.ego_route_progress() - progress0_;
    r_.min_ttc = min_ttc_;
  }

 private:
  void record_pose() {
    const Agent& e = w_.agents()[0];
    poses_.push_back({e.x, e.y, e.yaw});
  }

  // Ego poses 2.0 ... 0.5 s ago in the ego frame (before the world's start: its first pose).
  std::vector<Pose2> history() const {
    std::vector<Pose2> h;
    const Pose2& now = poses_.back();
    const auto k = static_cast<std::ptrdiff_t>(poses_.size()) - 1;
    for (int back = 4; back >= 1; --back) {
      const std::ptrdiff_t i = std::max<std::ptrdiff_t>(0, k - 5 * back);
      h.push_back(seal::geometry::relative_pose(now, poses_[static_cast<std::size_t>(i)]));
    }
    return h;
  }

  // Renders both cameras (EpisodeOptions::visibility), calls the planner; a valid plan replaces
  // the tracked one.
  bool plan(double t, TickRecord& rec) {
    ++r_.plans;
    std::optional<Capture> capture;
    const auto t_render = Clock::now();
    if (cameras_) capture = cameras_->capture(w_, static_cast<std::uint64_t>(r_.plans));
    r_.render_ms += ms_since(t_render);
    const Agent& e = w_.agents()[0];
    const PlannerInput in{.world = w_,
                          .capture = capture ? &*capture : nullptr,
                          .t = t,
                          .ego_pose = ego_.pose,
                          .speed = ego_.v,
                          .accel = e.a,
                          .yaw_rate = ego_.yaw_rate,
                          .history = history(),
                          .intention = seal::scenarios::intention_name(w_.config().intention)};
    const auto t_plan = Clock::now();
    const std::optional<Plan> p = planner_(in);
    r_.plan_ms += ms_since(t_plan);
    // With arrivals, a planning period counts as valid when a plan arrived during it.
    const bool valid = (p && accept(*p, t, rec)) || (o_.arrivals && arrived_);
    arrived_ = false;
    if (!valid) ++r_.invalid_plans;
    PlanTick pt{t, driven_, ego_.v, {}};
    if (capture) pt.seen = std::move(capture->seen);
    if (o_.record_scene) rec.seen = pt.seen;
    ticks_.push_back(std::move(pt));
    return valid;
  }

  // A valid plan replaces the tracked one; false when control::plan_error rejects it.
  bool accept(const Plan& p, double t, TickRecord& rec) {
    TrackedPlan tp{p.waypoints, p.dt, p.origin.value_or(ego_.pose), p.t0 >= 0 ? p.t0 : t};
    if (seal::control::plan_error(tp, o_.limits)) return false;
    if (o_.record_scene) {
      rec.plan.clear();
      for (const Pose2& wp : tp.waypoints) rec.plan.push_back(compose(tp.origin, wp));
    }
    plan_ = std::move(tp);
    return true;
  }

  // Arc length of the ego box's front on its path; its stop line (-1: none) and signal now.
  struct StopLine {
    double front = 0, stop = -1;
    int signal = 2;
  };
  StopLine stop_line() const {
    const Agent& e = w_.agents()[0];
    if (e.path < 0) return {};
    const Path& p = w_.map().paths[static_cast<std::size_t>(e.path)];
    return {e.s + kEgoCentreOffset + kEgoLength / 2, p.stop_s, w_.signal_state(p.arm_in)};
  }

  // One world step; false when the episode ends with it.
  bool tick(int k) {
    const double t = w_.time();
    TickRecord rec;
    rec.planned = k % o_.plan_every == 0;
    if (o_.arrivals) {
      if (const std::optional<Plan> late = o_.arrivals(t))
        arrived_ = accept(*late, t, rec) || arrived_;
    }
    if (rec.planned) rec.plan_valid = plan(t, rec);
    const auto t_step = Clock::now();
    const VehicleState next = plan_ ? seal::control::track(ego_, *plan_, t, World::kDt, o_.limits)
                                    : seal::control::brake_to_stop(ego_, World::kDt, o_.limits);
    comfort(next);
    const StopLine before = stop_line();
    w_.step(seal::scenarios::EgoMotion{next.pose.x, next.pose.y, next.pose.yaw, next.v,
                                       (next.v - ego_.v) / World::kDt, next.yaw_rate});
    const double front = stop_line().front;
    // The expert counts a front within 0.5 m past the line as stopped at it.
    rec.red_light = before.stop > 0 && before.signal == 0 && before.front <= before.stop + 0.5 &&
                    front > before.stop + 0.5 && !w_.ego_route_done();
    r_.red_lights += rec.red_light;
    driven_ += std::hypot(next.pose.x - ego_.pose.x, next.pose.y - ego_.pose.y);
    ego_ = next;
    record_pose();
    r_.driven_time += World::kDt;
    r_.distance = driven_;
    r_.max_route_offset = std::max(r_.max_route_offset, std::abs(w_.ego_route_offset()));
    const bool hit = collided();
    rec.ttc = hit ? 0.0 : time_to_collision(w_, o_.ttc_horizon);
    min_ttc_ = std::min(min_ttc_, rec.ttc);
    rec.t = w_.time();
    rec.ego = ego_;
    rec.route_progress = w_.ego_route_progress() - progress0_;
    if (o_.record_scene) rec.agents = w_.snapshot().agents;
    r_.step_ms += ms_since(t_step);
    if (o_.record_ticks) r_.ticks.push_back(std::move(rec));
    if (w_.ego_route_done()) {
      r_.route_done = true;
      r_.completion_time = r_.driven_time;
    }
    return !hit && !r_.route_done;
  }

  void comfort(const VehicleState& next) {
    const double decel = -next.a;
    r_.max_decel = std::max(r_.max_decel, decel);
    r_.max_accel = std::max(r_.max_accel, next.a);
    // Jerk of the 0.5 s moving average of the command (a raw 10 Hz difference mostly measures
    // the controller's own jerk limit at each braking onset).
    accels_.push_back(next.a);
    constexpr std::size_t kWindow = 5;
    if (accels_.size() > kWindow) {
      const std::size_t n = accels_.size();
      const double jerk = (accels_[n - 1] - accels_[n - 1 - kWindow]) / (kWindow * World::kDt);
      r_.max_abs_jerk = std::max(r_.max_abs_jerk, std::abs(jerk));
    }
    r_.max_lateral_accel = std::max(r_.max_lateral_accel, std::abs(next.v * next.yaw_rate));
    const bool hard = decel > o_.hard_brake;
    if (hard && !hard_) ++r_.hard_brakes;
    hard_ = hard;
  }

  // Records a collision of the ego now (the lowest id when several); true when there is one.
  bool collided() {
    const std::vector<int> ids = w_.ego_collisions();
    if (ids.empty()) return false;
    const auto& agents = w_.agents();
    std::size_t idx = 0;
    for (std::size_t i = 1; i < agents.size(); ++i)
      if (agents[i].id == ids.front()) idx = i;
    r_.collided = true;
    r_.other_id = ids.front();
    r_.other_class = seal::scenarios::dair_type_name(agents[idx].cls);
    r_.other_parked = agents[idx].parked;
    r_.other_hazard = r_.other_id == w_.hidden_hazard_id();
    r_.collision_time = w_.time();
    who_saw(idx);
    return true;
  }

  // Whether each camera saw agent idx at the last planning tick from which full braking would
  // have stopped the ego short of the collision point, and when each first saw it.
  void who_saw(std::size_t idx) {
    if (ticks_.empty() || !cameras_) return;
    std::size_t last = 0;
    for (std::size_t i = 0; i < ticks_.size(); ++i) {
      const double stop = ticks_[i].v * ticks_[i].v / (2.0 * o_.limits.max_decel);
      if (driven_ - ticks_[i].driven >= stop) last = i;
    }
    r_.last_avoidable_time = ticks_[last].t;
    r_.seen_by_vehicle = ticks_[last].seen.vehicle[idx];
    r_.seen_by_rsu = ticks_[last].seen.rsu[idx];
    for (const PlanTick& pt : ticks_) {
      if (r_.first_seen_vehicle < 0 && pt.seen.vehicle[idx]) r_.first_seen_vehicle = pt.t;
      if (r_.first_seen_rsu < 0 && pt.seen.rsu[idx]) r_.first_seen_rsu = pt.t;
    }
  }

  World& w_;
  const Planner& planner_;
  const EpisodeOptions& o_;
  EpisodeResult& r_;
  std::optional<Cameras> cameras_;
  VehicleState ego_;
  std::optional<TrackedPlan> plan_;
  std::vector<Pose2> poses_;     // ego pose after every world step since t = 0
  std::vector<PlanTick> ticks_;  // planning ticks
  std::vector<double> accels_;   // acceleration command of every closed-loop step
  double driven_ = 0;            // [m] since the warmup
  double progress0_ = 0;         // [m] route progress at the warmup's end
  double min_ttc_ = kInf;
  bool hard_ = false;     // braking hard in the last step
  bool arrived_ = false;  // a valid plan arrived (EpisodeOptions::arrivals) since the last tick
};

}  // namespace

double time_to_collision(const World& world, double horizon) {
  const auto& agents = world.agents();
  const Agent& e = agents[0];
  if (e.v < 0.1) return kInf;
  const Pose2 ego{e.x, e.y, e.yaw};
  const Box2 eb0 = seal::geometry::ego_box(ego);
  const int n = static_cast<int>(std::lround(horizon / kTtcStep));
  double best = kInf;
  for (std::size_t i = 1; i < agents.size(); ++i) {
    const Agent& b = agents[i];
    if (!b.active) continue;
    if (seal::geometry::relative_pose(ego, {b.x, b.y, b.yaw}).x < 0.0) continue;
    const Box2 bb0 = agent_box(b);
    if (seal::geometry::boxes_overlap(eb0, bb0)) return 0.0;
    const double reach = (e.v + std::abs(b.v)) * horizon + 0.5 * (eb0.length + bb0.length) + 5.0;
    if (std::hypot(b.x - e.x, b.y - e.y) > reach) continue;
    for (int k = 1; k <= n && k * kTtcStep < best; ++k) {
      const double t = k * kTtcStep;
      Box2 eb = eb0, bb = bb0;
      eb.x += e.v * std::cos(e.yaw) * t;
      eb.y += e.v * std::sin(e.yaw) * t;
      bb.x += b.v * std::cos(b.yaw) * t;
      bb.y += b.v * std::sin(b.yaw) * t;
      if (seal::geometry::boxes_overlap(eb, bb)) {
        best = t;
        break;
      }
    }
  }
  return best;
}

EpisodeOptions episode_options(const ClosedLoopConfig& c) {
  EpisodeOptions o;
  o.warmup = c.warmup_s;
  o.duration = c.duration_s;
  o.plan_every = 10 / c.plan_hz;
  o.camera_width = c.camera_width;
  o.camera_height = c.camera_height;
  o.camera_seed = c.camera_seed;
  o.weather = c.weather;
  return o;
}

EpisodeResult run_episode(World world, const Planner& planner, const EpisodeOptions& options) {
  check_options(options);
  EpisodeResult result;
  EpisodeRun run(world, planner, options, result);
  if (run.warmup()) run.drive();
  return result;
}

}  // namespace seal::closedloop
