// The SEAL planner in closed loop (model_planner.hpp).
#include "seal/closedloop/model_planner.hpp"

#include <chrono>

#include "seal/closedloop/describe.hpp"
#include "seal/model/planner.hpp"
#include "seal/scenarios/image_io.hpp"

namespace seal::closedloop {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

Planner model_planner(seal::model::Planner& model, const ModelPlannerOptions& options,
                      ModelPlannerStats* stats) {
  return [&model, options, stats](const PlannerInput& in) -> std::optional<Plan> {
    ModelPlannerStats local;
    ModelPlannerStats& st = stats ? *stats : local;
    ++st.plans;
    if (!in.capture) {
      ++st.errors;
      st.last_error = "no camera capture (EpisodeOptions::visibility is off)";
      return std::nullopt;
    }
    const auto t0 = Clock::now();
    const int w = model.view_width(), h = model.view_height();
    const seal::scenarios::RgbImage vehicle =
        seal::scenarios::resize_rgb(in.capture->vehicle, w, h);
    seal::scenarios::RgbImage rsu;
    if (options.use_rsu) rsu = seal::scenarios::resize_rgb(in.capture->rsu, w, h);
    const std::string text =
        describe_vehicle_camera(in.world, in.capture->seen, options.description_seed);
    st.prepare_ms += ms_since(t0);

    const auto t1 = Clock::now();
    seal::model::PlanInput pin;
    pin.vehicle = {vehicle.data.data(), h, w};
    if (options.use_rsu) pin.infra_image = seal::model::ImageView{rsu.data.data(), h, w};
    pin.description = text;
    pin.scenario_label = options.scenario_label;
    pin.label_source = seal::model::LabelSource::kOracle;
    pin.ego_speed = in.speed;
    pin.ego_accel = in.accel;
    pin.ego_yaw_rate = in.yaw_rate;
    const seal::model::PlanResult r = model.plan(pin);
    st.model_ms += ms_since(t1);
    if (!r.ok()) {
      ++st.errors;
      st.last_error = r.error;
      return std::nullopt;
    }
    Plan plan;
    plan.dt = seal::model::kWaypointDt;
    for (const seal::model::Waypoint& wp : r.plan->waypoints)
      plan.waypoints.push_back({wp.x, wp.y, wp.yaw});
    return plan;
  };
}

}  // namespace seal::closedloop
