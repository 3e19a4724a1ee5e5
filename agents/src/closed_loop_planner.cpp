#include "seal/agents/closed_loop_planner.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <vector>

#include "seal/agents/infra_inbox.hpp"
#include "seal/agents/plan_fallback.hpp"
#include "seal/closedloop/safety.hpp"
#include "seal/idl/time.hpp"
#include "seal/model/planner.hpp"

namespace seal::agents {

namespace {

// A CPM's objects as the safety layer reads them (world frame, scenario seconds).
std::vector<seal::closedloop::PerceivedObject> objects_of(const idl::CooperativePerception& m,
                                                          bool from_rsu) {
  std::vector<seal::closedloop::PerceivedObject> out;
  const double ref_t = static_cast<double>(idl::to_ns(m.header().stamp())) * 1e-9;
  for (const idl::PerceivedObject& o : m.objects()) {
    out.push_back({static_cast<int>(o.object_id()),
                   static_cast<seal::geometry::ObstacleClass>(o.object_class()),
                   m.reference_x() + o.x(), m.reference_y() + o.y(), o.heading(),
                   std::hypot(o.vx(), o.vy()), o.length(), o.width(),
                   ref_t + o.time_offset_ms() * 1e-3, from_rsu});
  }
  return out;
}

}  // namespace

struct ClosedLoopPlanner::Impl {
  Impl(const ScenarioConfig& config, const std::optional<std::string>& model)
      : c(config),
        model_path(model ? *model : config.vehicle.model.string()),
        fallback(config.vehicle.fallback),
        planner({.model_path = model_path,
                 .device = seal::model::parse_device(config.vehicle.device),
                 .threads = config.vehicle.threads}) {
    planner.warm_up();
  }
  std::optional<seal::scenarios::RgbImage> infra_view(const idl::VehicleObservation& obs,
                                                      const idl::CameraFrame* infra,
                                                      ClosedLoopRecord& rec) const;
  seal::model::Trajectory safe(const idl::VehicleObservation& obs,
                               const seal::model::Trajectory& traj,
                               const idl::CooperativePerception* cpm, ClosedLoopRecord& rec);

  const ScenarioConfig c;
  const std::string model_path;
  PlanFallback fallback;
  seal::model::Planner planner;
  int interventions = 0;
};

// The chosen RSU frame decoded to the view size (its age noted), or none.
std::optional<seal::scenarios::RgbImage> ClosedLoopPlanner::Impl::infra_view(
    const idl::VehicleObservation& obs, const idl::CameraFrame* infra,
    ClosedLoopRecord& rec) const {
  if (!infra) {
    if (InfraRule::from(c).use_infra) rec.reason = "no_fresh_infra";
    return std::nullopt;
  }
  seal::scenarios::RgbImage img;
  const std::string err =
      decode_infra_frame(*infra, planner.view_width(), planner.view_height(), img);
  if (!err.empty()) {
    rec.reason = err;
    return std::nullopt;
  }
  const std::int64_t tick_ns = idl::to_ns(obs.header().stamp());
  rec.infra_age_ms = static_cast<double>(tick_ns - idl::to_ns(infra->header().stamp())) * 1e-6;
  return img;
}

// The safety layer on `traj`: the objects the vehicle's camera reports and, cooperative, the
// RSU's object list chosen for this tick.
seal::model::Trajectory ClosedLoopPlanner::Impl::safe(const idl::VehicleObservation& obs,
                                                      const seal::model::Trajectory& traj,
                                                      const idl::CooperativePerception* cpm,
                                                      ClosedLoopRecord& rec) {
  std::vector<seal::closedloop::PerceivedObject> objects = objects_of(obs.perception(), false);
  const std::int64_t tick_ns = idl::to_ns(obs.header().stamp());
  if (cpm && c.vehicle.safety == SafetySetting::kCooperative)
    seal::closedloop::add_rsu_objects(objects, objects_of(*cpm, true));
  seal::closedloop::Plan plan;
  for (const auto& wp : traj) plan.waypoints.push_back({wp.x, wp.y, wp.yaw});
  const seal::closedloop::SafetyDecision d =
      seal::closedloop::safety_check(plan, {obs.x(), obs.y(), obs.yaw()}, obs.speed(),
                                     static_cast<double>(tick_ns) * 1e-9, objects);
  if (!d.intervened) return traj;
  rec.safety = true;
  rec.safety_object = d.object_id;
  rec.safety_from_rsu = d.object_from_rsu;
  ++interventions;
  seal::model::Trajectory out{};
  for (std::size_t k = 0; k < out.size() && k < d.plan.waypoints.size(); ++k)
    out[k] = {d.plan.waypoints[k].x, d.plan.waypoints[k].y, d.plan.waypoints[k].yaw};
  return out;
}

ClosedLoopPlanner::ClosedLoopPlanner(const ScenarioConfig& config,
                                     const std::optional<std::string>& model_override)
    : impl_(std::make_unique<Impl>(config, model_override)) {}
ClosedLoopPlanner::~ClosedLoopPlanner() = default;

seal::model::Trajectory ClosedLoopPlanner::plan(const idl::VehicleObservation& obs,
                                                const idl::CameraFrame* infra_frame,
                                                const idl::CooperativePerception* cpm,
                                                ClosedLoopRecord& rec) {
  Impl& m = *impl_;
  rec.tick = obs.tick();
  rec.episode = obs.episode();
  rec.episode_tick = obs.episode_tick();
  if (cpm)
    rec.cpm_age_ms =
        static_cast<double>(idl::to_ns(obs.header().stamp()) - idl::to_ns(cpm->header().stamp())) *
        1e-6;
  const std::optional<seal::scenarios::RgbImage> infra = m.infra_view(obs, infra_frame, rec);
  seal::model::Trajectory traj{};
  bool valid = false;
  seal::scenarios::RgbImage own;
  const std::string own_err =
      decode_infra_frame(obs.camera(), m.planner.view_width(), m.planner.view_height(), own);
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
    const seal::model::PlanResult r = m.planner.plan(in);
    if (r.ok()) {
      traj = r.plan->waypoints;
      rec.inference_ms = r.plan->timing.inference_ms;
      rec.infra_used = r.plan->infra_used;
      valid = trajectory_valid(traj, m.c.vehicle.max_waypoint_m);
      if (!valid) rec.reason = "invalid_trajectory";
    } else {
      rec.reason = r.error;
    }
  } else {
    rec.reason = "vehicle_image_error";
  }
  if (valid && m.c.vehicle.safety != SafetySetting::kNone) traj = m.safe(obs, traj, cpm, rec);
  const PlanFallback::Outcome out = m.fallback.resolve(traj, valid);
  rec.status = valid ? "planned" : out.status;
  return out.trajectory;
}

std::string ClosedLoopPlanner::model_id() const {
  return std::filesystem::path(impl_->model_path).filename().string();
}
int ClosedLoopPlanner::interventions() const { return impl_->interventions; }

}  // namespace seal::agents
