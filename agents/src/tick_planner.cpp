#include "seal/agents/tick_planner.hpp"

#include <chrono>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "recorder.hpp"
#include "seal/agents/plan_fallback.hpp"
#include "seal/model/planner.hpp"
#include "seal/scenarios/image_io.hpp"

namespace seal::agents {

using seal::geometry::Pose2;

namespace {

std::string csv_row(const TickRecord& r) {
  std::ostringstream os;
  const auto& s = *r.sample;
  os << r.tick << ',' << s.sequence_id << ',' << s.vehicle_frame_id << ','
     << seal::scenarios::scenario_label_name(s.scenario_label) << ',' << r.status << ','
     << (r.reason.empty() ? "" : r.reason) << ',' << (r.infra_used ? 1 : 0) << ',' << r.infra_index
     << ',' << r.infra_age_ms << ',' << (r.fresh ? 1 : 0) << ',' << r.used_label << ','
     << r.predicted_label << ',' << r.latency.network_ms << ',' << r.latency.preprocess_ms << ','
     << r.latency.inference_ms << ',' << r.latency.postprocess_ms << ',' << r.latency.residual_ms
     << ',' << r.latency.total_ms;
  for (int h = 0; h < 3; ++h) os << ',' << r.m.l2_at[h];
  for (int h = 0; h < 3; ++h) os << ',' << r.m.l2_avg[h];
  for (int h = 0; h < 3; ++h) os << ',' << (r.m.col_any[h] ? 1 : 0);
  os << ',' << (r.m.excluded_from_collision ? 1 : 0);
  for (int h = 0; h < 3; ++h) os << ',' << r.cv.l2_at[h];
  os << '\n';
  return os.str();
}

std::vector<Pose2> to_poses(const seal::model::Trajectory& t) {
  std::vector<Pose2> out;
  for (const auto& p : t) out.push_back({p.x, p.y, p.yaw});
  return out;
}

seal::model::VisualTokens to_model_tokens(const idl::VisualTokens& t) {
  seal::model::VisualTokens out;
  out.count = static_cast<int>(t.token_count());
  out.dim = static_cast<int>(t.dim());
  out.dtype = t.dtype() == 1 ? seal::model::TokenDType::kInt8 : seal::model::TokenDType::kFloat16;
  out.scale = t.scale();
  out.data = t.data();
  return out;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

seal::model::PlannerOptions planner_options(const ScenarioConfig& c,
                                            const std::optional<std::string>& model) {
  seal::model::PlannerOptions po;
  po.model_path = model ? *model : c.vehicle.model.string();
  po.device = seal::model::parse_device(c.vehicle.device);
  po.threads = c.vehicle.threads;
  return po;
}

// The decoded inputs of one tick.
struct TickViews {
  seal::scenarios::DecodeResult own;
  seal::scenarios::RgbImage infra_image;
  seal::model::VisualTokens infra_tokens;
  bool have_infra_image = false;
  bool have_infra_tokens = false;
  double decode_ms = 0.0;
};

// The planner's output for one tick before the fallback policy.
struct PlanAttempt {
  seal::model::Trajectory trajectory{};  // all zeros when planning failed
  bool valid = false;
};

nlohmann::json chosen_json(const std::optional<ChosenSample>& c) {
  if (!c) return nullptr;
  return {{"topic", c->topic}, {"frame_index", c->frame_index}, {"capture_ns", c->capture_ns}};
}

template <class T>
T field(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end()) throw std::runtime_error(where + ": field '" + key + "' missing");
  try {
    return it->get<T>();
  } catch (const nlohmann::json::exception&) {
    throw std::runtime_error(where + ": field '" + key + "' has the wrong type (" + it->dump() +
                             ")");
  }
}

std::optional<ChosenSample> parse_chosen(const nlohmann::json& j, const char* key,
                                         const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end()) throw std::runtime_error(where + ": field '" + key + "' missing");
  if (it->is_null()) return std::nullopt;
  if (!it->is_object()) throw std::runtime_error(where + ": field '" + key + "' is not an object");
  const std::string inner = where + " " + key;
  return ChosenSample{field<std::string>(*it, "topic", inner),
                      field<std::uint32_t>(*it, "frame_index", inner),
                      field<std::int64_t>(*it, "capture_ns", inner)};
}

template <class T>
ChosenSample chosen(std::string_view dds_topic, const Received<T>& r) {
  return {ros_topic_name(dds_topic), r.sample.frame_index(), r.capture_ns};
}

}  // namespace

void note_infra_choice(const InfraChoice& infra, const InfraRule& rule, const Timeline& tl,
                       std::int64_t tick_scn, bool tick_has_infra, TickRecord& rec) {
  if (const ReceivedStamp* c = infra.counted(rule)) {
    rec.infra_age_ms = static_cast<double>(tick_scn - c->capture_ns) * 1e-6;
    rec.latency.network_ms =
        static_cast<double>(c->receive_wall_ns - tl.wall_ns(c->capture_ns)) * 1e-6;
    rec.infra_index = infra.index(rule);
  } else if (rule.use_infra && tick_has_infra) {
    rec.reason = "no_fresh_infra";
  }
}

struct TickPlanner::Impl {
  Impl(const ScenarioConfig& config, const std::optional<std::string>& model)
      : c(config),
        model_path(model ? *model : config.vehicle.model.string()),
        planner(planner_options(config, model)),
        fallback(config.vehicle.fallback) {
    planner.warm_up();
  }
  TickViews decode_views(const seal::scenarios::Sample& s, const InfraChoice& infra,
                         TickRecord& rec) const;
  PlanAttempt attempt(const seal::scenarios::Sample& s, const InfraChoice& infra,
                      const TickViews& views, TickRecord& rec);

  const ScenarioConfig c;
  const std::string model_path;
  seal::model::Planner planner;
  PlanFallback fallback;
};

TickViews TickPlanner::Impl::decode_views(const seal::scenarios::Sample& s,
                                          const InfraChoice& infra, TickRecord& rec) const {
  const int vw = planner.view_width(), vh = planner.view_height();
  const auto t0 = std::chrono::steady_clock::now();
  TickViews v;
  v.own = seal::scenarios::decode_rgb_file(s.vehicle_image, vw, vh);
  // Without its own camera the vehicle cannot plan this tick.
  if (!v.own.ok()) rec.reason = "vehicle_image_error";
  if (infra.frame) {
    const std::string err = decode_infra_frame(infra.frame->sample, vw, vh, v.infra_image);
    if (err.empty())
      v.have_infra_image = true;
    else
      rec.reason = err;
  } else if (infra.tokens) {
    v.infra_tokens = to_model_tokens(infra.tokens->sample);
    v.have_infra_tokens = true;
  }
  v.decode_ms = ms_since(t0);
  return v;
}

PlanAttempt TickPlanner::Impl::attempt(const seal::scenarios::Sample& s, const InfraChoice& infra,
                                       const TickViews& views, TickRecord& rec) {
  PlanAttempt out;
  if (!views.own.ok()) return out;
  const int vw = planner.view_width(), vh = planner.view_height();
  seal::model::PlanInput in;
  in.vehicle = {views.own.image.data.data(), vh, vw};
  if (views.have_infra_image)
    in.infra_image = seal::model::ImageView{views.infra_image.data.data(), vh, vw};
  if (views.have_infra_tokens) in.infra_tokens = &views.infra_tokens;
  // The planner's text is the vehicle's own scene description, as in training and seal-eval;
  // the RSU's descriptor contributes the scenario label (label_source: descriptor).
  in.description = s.description;
  in.scenario_label = -1;
  in.label_source = seal::model::LabelSource::kPredicted;
  if (c.vehicle.label_source == LabelSourceSetting::kOracle) {
    in.scenario_label = s.scenario_label;
    in.label_source = seal::model::LabelSource::kOracle;
  } else if (c.vehicle.label_source == LabelSourceSetting::kDescriptor && infra.descriptor) {
    in.scenario_label = infra.descriptor->sample.scenario_label();
    in.label_source = seal::model::LabelSource::kDescriptor;
  }
  in.ego_speed = s.ego_speed;
  in.ego_accel = s.ego_accel;
  in.ego_yaw_rate = s.ego_yaw_rate;
  const auto r = planner.plan(in);
  if (!r.ok()) {
    rec.reason = "plan_error: " + r.error;
    return out;
  }
  out.trajectory = r.plan->waypoints;
  rec.infra_used = r.plan->infra_used;
  rec.used_label = r.plan->used_label;
  rec.predicted_label = r.plan->predicted_label;
  rec.latency.preprocess_ms = views.decode_ms + r.plan->timing.preprocess_ms;
  rec.latency.inference_ms = r.plan->timing.inference_ms;
  rec.latency.postprocess_ms = r.plan->timing.postprocess_ms;
  out.valid = trajectory_valid(out.trajectory, c.vehicle.max_waypoint_m);
  if (!out.valid) rec.reason = "invalid_trajectory";
  return out;
}

TickPlanner::TickPlanner(const ScenarioConfig& config,
                         const std::optional<std::string>& model_override)
    : impl_(std::make_unique<Impl>(config, model_override)) {}
TickPlanner::~TickPlanner() = default;

seal::model::Trajectory TickPlanner::plan(const seal::scenarios::Sample& s,
                                          const InfraChoice& infra, TickRecord& rec) {
  const TickViews views = impl_->decode_views(s, infra, rec);
  const PlanAttempt a = impl_->attempt(s, infra, views, rec);
  PlanFallback::Outcome out = impl_->fallback.resolve(a.trajectory, a.valid);
  rec.status = out.status;
  if (rec.latency.preprocess_ms < 0) rec.latency.preprocess_ms = views.decode_ms;
  return out.trajectory;
}

std::string TickPlanner::preset() const { return impl_->planner.info().preset; }
std::string TickPlanner::device() const { return impl_->planner.info().device; }
std::string TickPlanner::model_id() const {
  return std::filesystem::path(impl_->model_path).filename().string();
}

const char* TickMetrics::csv_header() {
  return "tick,sequence_id,vehicle_frame_id,weather,status,reason,infra_used,infra_tick,"
         "infra_age_ms,infra_fresh,used_label,predicted_label,network_ms,preprocess_ms,"
         "inference_ms,postprocess_ms,residual_ms,total_ms,l2_at_2.5,l2_at_3.5,l2_at_4.5,"
         "l2_avg_2.5,l2_avg_3.5,l2_avg_4.5,col_any_2.5,col_any_3.5,col_any_4.5,gt_collides,"
         "cv_l2_at_2.5,cv_l2_at_3.5,cv_l2_at_4.5\n";
}

void TickMetrics::record(const seal::model::Trajectory& traj, TickRecord& rec) {
  const auto& s = *rec.sample;
  const bool finite = trajectory_valid(traj, 1e9);
  if (finite) rec.m = seal::metrics::evaluate_frame(to_poses(traj), s.future, s.future_obstacles);
  const auto cv_traj = seal::model::constant_velocity(s.ego_speed);
  rec.cv = seal::metrics::evaluate_frame(to_poses(cv_traj), s.future, s.future_obstacles);
  // Negative ages happen: the RSU camera may capture slightly after the vehicle's (the dataset's
  // matching tolerance); such a frame is as fresh as it gets.
  rec.fresh = rec.infra_used && rec.infra_age_ms <= staleness_ms_;

  seal::metrics::PlanRecord pr;
  pr.sequence_id = s.sequence_id;
  pr.frame_index = static_cast<std::uint32_t>(rec.tick);
  pr.weather = static_cast<seal::metrics::Weather>(s.scenario_label);
  pr.metrics = rec.m;
  pr.latency = rec.latency;
  if (rec.infra_used) pr.infra_age_ms = rec.infra_age_ms;
  pr.infra_fresh = rec.fresh;
  if (finite)
    summary.add(pr);
  else
    ++reasons["metrics_skipped_non_finite"];
  seal::metrics::PlanRecord cvr = pr;
  cvr.metrics = rec.cv;
  cvr.latency.reset();
  cvr.infra_age_ms.reset();
  cvr.infra_fresh.reset();
  cv_summary.add(cvr);

  ++statuses[rec.status];
  if (!rec.reason.empty()) ++reasons[rec.reason.substr(0, rec.reason.find(':'))];
  csv_ += csv_row(rec);
}

TickDecision decision_of(std::size_t k, std::int64_t tick_ns, std::int64_t decision_wall_ns,
                         const InfraChoice& infra) {
  TickDecision d{k, tick_ns, decision_wall_ns, std::nullopt, std::nullopt, std::nullopt};
  if (infra.frame)
    d.sample = chosen(idl::topics::kInfraCamera, *infra.frame);
  else if (infra.tokens)
    d.sample = chosen(idl::topics::kInfraTokens, *infra.tokens);
  if (infra.descriptor) d.descriptor = chosen(idl::topics::kInfraDescriptor, *infra.descriptor);
  return d;
}

std::string decision_json(const TickDecision& d) {
  const nlohmann::json j = {{"tick", d.tick},
                            {"tick_ns", d.tick_ns},
                            {"decision_wall_ns", d.decision_wall_ns},
                            {"sample", chosen_json(d.sample)},
                            {"descriptor", chosen_json(d.descriptor)},
                            {"cpm", chosen_json(d.cpm)}};
  return j.dump() + "\n";
}

TickDecision parse_decision(const std::string& line) {
  const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw std::runtime_error("not a JSON object");
  const std::string where = "tick";
  TickDecision d;
  d.tick = field<std::size_t>(j, "tick", where);
  d.tick_ns = field<std::int64_t>(j, "tick_ns", where);
  d.decision_wall_ns = field<std::int64_t>(j, "decision_wall_ns", where);
  const std::string here = "tick " + std::to_string(d.tick);
  d.sample = parse_chosen(j, "sample", here);
  d.descriptor = parse_chosen(j, "descriptor", here);
  d.cpm = parse_chosen(j, "cpm", here);
  return d;
}

}  // namespace seal::agents
