#include "seal/agents/vehicle_agent.hpp"

#include <cmath>
#include <condition_variable>
#include <functional>
#include <cstdio>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "seal/idl/time.hpp"
#include "seal/idl/topics.hpp"
#include "seal/metrics/summary.hpp"
#include "seal/model/planner.hpp"
#include "seal/model/trajectory.hpp"
#include "seal/scenarios/image_io.hpp"

namespace seal::agents {

namespace dds = eprosima::fastdds::dds;
using seal::metrics::Pose2;

namespace {

// What arrived from the RSU, by tick index. Written on DDS threads, read by the planner loop.
struct Received {
  std::int64_t capture_ns = 0;   // scenario time of capture
  std::int64_t receive_wall_ns = 0;
  std::size_t serialized_bytes = 0;
};
struct ReceivedFrame : Received {
  idl::CameraFrame frame;
};
struct ReceivedTokens : Received {
  idl::VisualTokens tokens;
};
struct ReceivedDescriptor : Received {
  idl::SceneDescriptor descriptor;
};

// Each map keeps the newest 64 entries (memory stays bounded).
class Inbox {
 public:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::uint32_t, ReceivedFrame> frames;
  std::map<std::uint32_t, ReceivedTokens> tokens;
  std::map<std::uint32_t, ReceivedDescriptor> descriptors;
  std::uint64_t payload_bytes_in_window = 0;  // serialized infra samples received after t0
  std::uint64_t oversized = 0;
  bool counting = false;
  bool rsu_finished = false;
  std::optional<std::int64_t> start_t0;
};

template <class T>
class Listener : public dds::DataReaderListener {
 public:
  using Handler = std::function<void(T&&, const dds::SampleInfo&)>;
  explicit Listener(Handler h) : handler_(std::move(h)) {}
  void on_data_available(dds::DataReader* reader) override {
    T sample;
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) handler_(std::move(sample), info);
    }
  }

 private:
  Handler handler_;
};

struct TickRecord {
  std::size_t tick = 0;
  const seal::scenarios::Sample* sample = nullptr;
  std::string status = "planned";  // planned | fallback_last_valid | fallback_stop | published_invalid
  std::string reason;              // why the plan was not used as-is / infra not used
  bool infra_used = false;
  long infra_index = -1;
  double infra_age_ms = -1;
  bool fresh = false;
  int used_label = -1;
  int predicted_label = -1;
  seal::metrics::Latency latency;
  seal::metrics::FrameMetrics m;
  seal::metrics::FrameMetrics cv;
};

std::string csv_row(const TickRecord& r) {
  std::ostringstream os;
  const auto& s = *r.sample;
  os << r.tick << ',' << s.sequence_id << ',' << s.vehicle_frame_id << ','
     << seal::scenarios::scenario_label_name(s.scenario_label) << ',' << r.status << ','
     << (r.reason.empty() ? "" : r.reason) << ',' << (r.infra_used ? 1 : 0) << ',' << r.infra_index << ','
     << r.infra_age_ms << ',' << (r.fresh ? 1 : 0) << ',' << r.used_label << ',' << r.predicted_label << ','
     << r.latency.network_ms << ',' << r.latency.preprocess_ms << ',' << r.latency.inference_ms << ','
     << r.latency.postprocess_ms << ',' << r.latency.residual_ms << ',' << r.latency.total_ms;
  for (int h = 0; h < 3; ++h) os << ',' << r.m.l2_at[h];
  for (int h = 0; h < 3; ++h) os << ',' << r.m.l2_avg[h];
  for (int h = 0; h < 3; ++h) os << ',' << (r.m.col_any[h] ? 1 : 0);
  os << ',' << (r.m.excluded_from_collision ? 1 : 0);
  for (int h = 0; h < 3; ++h) os << ',' << r.cv.l2_at[h];
  os << '\n';
  return os.str();
}

const char* kCsvHeader =
    "tick,sequence_id,vehicle_frame_id,weather,status,reason,infra_used,infra_tick,infra_age_ms,"
    "infra_fresh,used_label,predicted_label,network_ms,preprocess_ms,inference_ms,postprocess_ms,"
    "residual_ms,total_ms,l2_at_2.5,l2_at_3.5,l2_at_4.5,l2_avg_2.5,l2_avg_3.5,l2_avg_4.5,"
    "col_any_2.5,col_any_3.5,col_any_4.5,gt_collides,cv_l2_at_2.5,cv_l2_at_3.5,cv_l2_at_4.5\n";

bool trajectory_valid(const seal::model::Trajectory& t, double max_m) {
  for (const auto& p : t) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw)) return false;
    if (std::hypot(p.x, p.y) > max_m) return false;
  }
  return true;
}

std::vector<Pose2> to_poses(const seal::model::Trajectory& t) {
  std::vector<Pose2> out;
  for (const auto& p : t) out.push_back({p.x, p.y, p.yaw});
  return out;
}

// Decodes an infrastructure CameraFrame to the model's view size (same path as seal-eval for
// jpeg / png). Returns an error string on failure.
std::string decode_infra(const idl::CameraFrame& f, int w, int h, seal::scenarios::RgbImage& out) {
  const std::string& enc = f.encoding();
  if (enc == "jpeg" || enc == "png") {
    auto r = seal::scenarios::decode_rgb(f.data(), w, h);
    if (!r.ok()) return "infra_decode_error";
    out = std::move(r.image);
    return {};
  }
  if (enc == "raw") {
    if (f.width() == 0 || f.height() == 0 ||
        f.data().size() != static_cast<std::size_t>(f.width()) * f.height() * 3) {
      return "infra_raw_size_mismatch";
    }
    cv::Mat src(static_cast<int>(f.height()), static_cast<int>(f.width()), CV_8UC3,
                const_cast<std::uint8_t*>(f.data().data()));
    out.width = w;
    out.height = h;
    out.data.resize(static_cast<std::size_t>(w) * h * 3);
    cv::Mat dst(h, w, CV_8UC3, out.data.data());
    cv::resize(src, dst, dst.size(), 0, 0, cv::INTER_AREA);
    return {};
  }
  return "infra_unknown_encoding";
}

double ms_between(std::int64_t a_ns, std::int64_t b_ns) { return static_cast<double>(b_ns - a_ns) * 1e-6; }

}  // namespace

int run_vehicle(const ScenarioConfig& c, const VehicleOptions& options, const Clock& clock,
                const std::atomic<bool>& stop) {
  const std::vector<seal::scenarios::Sample> samples = select_samples(c);
  seal::model::PlannerOptions po;
  po.model_path = c.vehicle.model.string();
  po.device = seal::model::parse_device(c.vehicle.device);
  po.threads = c.vehicle.threads;
  seal::model::Planner planner(po);
  planner.warm_up();
  const int vw = planner.view_width(), vh = planner.view_height();
  std::fprintf(stderr, "seal-vehicle: model %s (%s, %s), %zu ticks at %.2f Hz, policy %s\n",
               c.vehicle.model.filename().c_str(), planner.info().preset.c_str(), planner.info().device.c_str(),
               samples.size(), c.rate_hz, policy_name(c.vehicle.policy));

  Inbox inbox;
  Timeline tl;
  tl.rate_hz = c.rate_hz;
  tl.time_scale = c.time_scale;

  // Wire bytes: every datagram the shim delivers to this participant inside the window.
  std::atomic<std::uint64_t> wire_bytes{0};
  std::atomic<bool> counting{false};
  auto accept = [&](std::size_t bytes) { return bytes <= options.max_sample_bytes; };
  Listener<idl::CameraFrame> frame_listener([&](idl::CameraFrame&& f, const dds::SampleInfo&) {
    ReceivedFrame r;
    r.receive_wall_ns = clock.now_ns();
    r.capture_ns = idl::to_ns(f.header().stamp());
    r.serialized_bytes = idl::CameraFrame::getCdrSerializedSize(f);
    std::lock_guard lock(inbox.mutex_);
    if (inbox.counting) inbox.payload_bytes_in_window += r.serialized_bytes;
    if (!accept(f.data().size())) {
      ++inbox.oversized;
      return;
    }
    const auto idx = f.frame_index();
    r.frame = std::move(f);
    inbox.frames[idx] = std::move(r);
    while (inbox.frames.size() > 64) inbox.frames.erase(inbox.frames.begin());
    inbox.cv_.notify_all();
  });
  Listener<idl::VisualTokens> tokens_listener([&](idl::VisualTokens&& t, const dds::SampleInfo&) {
    ReceivedTokens r;
    r.receive_wall_ns = clock.now_ns();
    r.capture_ns = idl::to_ns(t.header().stamp());
    r.serialized_bytes = idl::VisualTokens::getCdrSerializedSize(t);
    std::lock_guard lock(inbox.mutex_);
    if (inbox.counting) inbox.payload_bytes_in_window += r.serialized_bytes;
    if (!accept(t.data().size())) {
      ++inbox.oversized;
      return;
    }
    const auto idx = t.frame_index();
    r.tokens = std::move(t);
    inbox.tokens[idx] = std::move(r);
    while (inbox.tokens.size() > 64) inbox.tokens.erase(inbox.tokens.begin());
    inbox.cv_.notify_all();
  });
  Listener<idl::SceneDescriptor> desc_listener([&](idl::SceneDescriptor&& d, const dds::SampleInfo&) {
    ReceivedDescriptor r;
    r.receive_wall_ns = clock.now_ns();
    r.capture_ns = idl::to_ns(d.header().stamp());
    r.serialized_bytes = idl::SceneDescriptor::getCdrSerializedSize(d);
    std::lock_guard lock(inbox.mutex_);
    if (inbox.counting) inbox.payload_bytes_in_window += r.serialized_bytes;
    const auto idx = d.frame_index();
    r.descriptor = std::move(d);
    inbox.descriptors[idx] = std::move(r);
    while (inbox.descriptors.size() > 64) inbox.descriptors.erase(inbox.descriptors.begin());
    inbox.cv_.notify_all();
  });
  Listener<idl::RunControl> control_listener([&](idl::RunControl&& m, const dds::SampleInfo&) {
    std::lock_guard lock(inbox.mutex_);
    if (m.agent_id() != "rsu") return;
    if (m.command() == static_cast<unsigned char>(idl::RunCommand::kStart)) inbox.start_t0 = idl::to_ns(m.header().stamp());
    if (m.command() == static_cast<unsigned char>(idl::RunCommand::kFinished)) inbox.rsu_finished = true;
    inbox.cv_.notify_all();
  });
  // Declared after the listeners so that it is destroyed (readers first) before them.
  AgentParticipant ap = make_agent_participant(c, Role::kVehicle, options.peers, options.interfaces);
  Participant& p = *ap.participant;
  if (ap.shim) {
    ap.shim->set_ingress_tap([&](std::int64_t, const unsigned char*, std::uint32_t bytes) {
      if (counting.load(std::memory_order_relaxed)) wire_bytes.fetch_add(bytes, std::memory_order_relaxed);
    });
  }
  const auto sensor = idl::default_preset(idl::TopicKind::kSensor);
  const auto control = idl::default_preset(idl::TopicKind::kControl);
  p.make_reader(idl::topics::kInfraCamera, dds::TypeSupport(new idl::CameraFramePubSubType()), sensor, &frame_listener);
  p.make_reader(idl::topics::kInfraTokens, dds::TypeSupport(new idl::VisualTokensPubSubType()), sensor, &tokens_listener);
  p.make_reader(idl::topics::kInfraDescriptor, dds::TypeSupport(new idl::SceneDescriptorPubSubType()), sensor, &desc_listener);
  p.make_reader(idl::topics::kRunControl, dds::TypeSupport(new idl::RunControlPubSubType()), control, &control_listener);
  dds::DataWriter* traj_w = p.make_writer(idl::topics::kTrajectory, dds::TypeSupport(new idl::PlannedTrajectoryPubSubType()),
                                          idl::default_preset(idl::TopicKind::kReliable));
  dds::DataWriter* control_w = p.make_writer(idl::topics::kRunControl, dds::TypeSupport(new idl::RunControlPubSubType()), control);

  // Barrier.
  {
    idl::RunControl ready;
    ready.header().stamp(idl::to_time(clock.now_ns()));
    ready.run_id(c.name);
    ready.agent_id("vehicle");
    ready.command(static_cast<unsigned char>(idl::RunCommand::kReady));
    ready.expected_frames(static_cast<std::uint32_t>(samples.size()));
    control_w->write(&ready);
  }
  std::string start_source = "rsu";
  if (c.rsu.enabled) {
    std::unique_lock lock(inbox.mutex_);
    const double barrier_s = options.barrier_timeout_s >= 0 ? options.barrier_timeout_s : c.vehicle.barrier_timeout_s;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(barrier_s);
    while (!inbox.start_t0 && !stop && std::chrono::steady_clock::now() < deadline) {
      inbox.cv_.wait_for(lock, std::chrono::milliseconds(100));
    }
    if (inbox.start_t0) {
      tl.t0_wall_ns = *inbox.start_t0;
    } else {
      start_source = "timeout";
      std::fprintf(stderr, "seal-vehicle: no START from the RSU within %.0f s; planning without it\n", barrier_s);
    }
  } else {
    start_source = "self";
  }
  if (tl.t0_wall_ns == 0) tl.t0_wall_ns = clock.now_ns() + 200'000'000;

  seal::metrics::Summary summary, cv_summary;
  std::string csv = kCsvHeader;
  std::map<std::string, std::size_t> reasons;
  std::map<std::string, std::size_t> statuses;
  std::optional<seal::model::Trajectory> last_valid;
  double busy_ms_sum = 0.0;
  std::size_t ticks_done = 0;

  auto write_results = [&](bool final_write) {
    nlohmann::json j;
    j["scenario"] = c.name;
    j["config_sha256"] = sha256_hex(c.resolved_yaml);
    j["versions"] = {{"seal", seal_version()}, {"fastdds", fastdds_version()}};
    const double window_s = static_cast<double>(ticks_done) / c.rate_hz / c.time_scale;
    if (ticks_done > 0) {
      if (busy_ms_sum > 0) summary.set_fps(1000.0 * static_cast<double>(ticks_done) / busy_ms_sum);
      seal::metrics::NetworkFigures net;
      std::uint64_t payload = 0;
      {
        std::lock_guard lock(inbox.mutex_);
        payload = inbox.payload_bytes_in_window;
      }
      net.bps_payload = window_s > 0 ? 8.0 * static_cast<double>(payload) / window_s : 0.0;
      net.bps_wire = window_s > 0 ? 8.0 * static_cast<double>(wire_bytes.load()) / window_s : 0.0;
      // The paper's comm. cost: s^2 W H C f bytes/s of the raw infrastructure image.
      if (!samples.empty() && c.rsu.enabled && c.rsu.encoding != RsuEncoding::kNone) {
        const double s = c.rsu.encoding == RsuEncoding::kJpegStored ? 1.0 : c.rsu.scale;
        net.bps_paper = s * s * c.dataset.width * c.dataset.height * 3.0 * c.rate_hz;
      }
      summary.set_network(net);
    }
    nlohmann::json body = summary.to_json();
    j["overall"] = body["overall"];
    if (ticks_done > 0 && !ap.shim) j["overall"].erase("bps_wire");  // not measurable without the shim
    j["by_weather"] = body["by_weather"];
    j["baselines"]["constant_velocity"] = cv_summary.to_json();
    nlohmann::json run;
    run["ticks_planned"] = ticks_done;
    run["ticks_expected"] = samples.size();
    run["complete"] = final_write && ticks_done == samples.size();
    run["statuses"] = statuses;
    run["reasons"] = reasons;
    run["start_barrier"] = start_source;
    run["label_source"] = label_source_name(c.vehicle.label_source);
    run["policy"] = policy_name(c.vehicle.policy);
    run["staleness_ms"] = c.vehicle.staleness_ms;
    run["rsu_encoding"] = c.rsu.enabled ? encoding_name(c.rsu.encoding) : "disabled";
    run["model"] = c.vehicle.model.filename().string();
    run["model_preset"] = planner.info().preset;
    run["device"] = planner.info().device;
    {
      std::lock_guard lock(inbox.mutex_);
      run["oversized_samples_skipped"] = inbox.oversized;
      run["rsu_finished"] = inbox.rsu_finished;
    }
    run["window_s"] = window_s;
    if (ap.shim) run["channel"] = nlohmann::json::parse(ap.shim->stats().to_json());
    j["run"] = run;
    write_file_atomic(options.run_dir / "results.json", j.dump(2) + "\n");
    write_file_atomic(options.run_dir / "frames.csv", csv);
  };

  // The measurement window (bps) runs from scenario time 0 to the last tick.
  clock.sleep_until_ns(tl.wall_ns(0));
  {
    std::lock_guard lock(inbox.mutex_);
    inbox.counting = true;
  }
  counting = true;
  const bool wants_tokens = c.rsu.encoding == RsuEncoding::kTokensFp16 || c.rsu.encoding == RsuEncoding::kTokensInt8;
  const bool wants_image = c.rsu.enabled && !wants_tokens && c.rsu.encoding != RsuEncoding::kNone &&
                           c.rsu.encoding != RsuEncoding::kDescriptorOnly;
  const double staleness_ns = c.vehicle.staleness_ms * 1e6;

  for (std::size_t k = 0; k < samples.size() && !stop; ++k) {
    const auto& s = samples[k];
    const std::int64_t tick_scn = tl.tick_ns(k);
    clock.sleep_until_ns(tl.wall_ns(tick_scn));
    const std::int64_t t_start = clock.now_ns();
    TickRecord rec;
    rec.tick = k;
    rec.sample = &s;

    // Pick infrastructure data.
    std::optional<ReceivedFrame> frame;
    std::optional<ReceivedTokens> tokens;
    std::optional<ReceivedDescriptor> desc;
    const bool use_infra = c.rsu.enabled && c.vehicle.policy != StalenessPolicy::kVehicleOnly &&
                           c.rsu.encoding != RsuEncoding::kNone;
    if (use_infra) {
      std::unique_lock lock(inbox.mutex_);
      // This tick's data is complete when its frame (or tokens) and, if the RSU sends them,
      // its descriptor have arrived (they travel as separate samples).
      auto has_this_tick = [&] {
        const auto idx = static_cast<std::uint32_t>(k);
        const bool desc_ok = !c.rsu.descriptor || inbox.descriptors.count(idx) > 0;
        if (wants_image) return desc_ok && inbox.frames.count(idx) > 0;
        if (wants_tokens) return desc_ok && inbox.tokens.count(idx) > 0;
        return inbox.descriptors.count(idx) > 0;
      };
      if (c.vehicle.policy == StalenessPolicy::kWait && !s.infra_frame_id.empty()) {
        const std::int64_t wait_until = t_start + static_cast<std::int64_t>(c.vehicle.wait_ms * 1e6);
        while (!has_this_tick() && !stop && clock.now_ns() < wait_until) {
          inbox.cv_.wait_for(lock, std::chrono::milliseconds(2));
        }
      }
      // Newest entry not newer than this tick and fresh enough.
      auto newest = [&](auto& map) -> decltype(&map.begin()->second) {
        for (auto it = map.rbegin(); it != map.rend(); ++it) {
          if (it->first > k) continue;
          if (static_cast<double>(tick_scn - it->second.capture_ns) > staleness_ns) return nullptr;
          return &it->second;
        }
        return nullptr;
      };
      if (wants_image) {
        if (auto* f = newest(inbox.frames)) frame = *f;
      } else if (wants_tokens) {
        if (auto* t = newest(inbox.tokens)) tokens = *t;
      }
      // The descriptor of the chosen frame, else the newest fresh one.
      const long chosen_index = frame ? static_cast<long>(frame->frame.frame_index())
                                : tokens ? static_cast<long>(tokens->tokens.frame_index())
                                         : -1;
      const auto same = chosen_index >= 0 ? inbox.descriptors.find(static_cast<std::uint32_t>(chosen_index))
                                          : inbox.descriptors.end();
      if (same != inbox.descriptors.end()) desc = same->second;
      else if (auto* d = newest(inbox.descriptors)) desc = *d;
    }
    const Received* chosen = frame ? static_cast<const Received*>(&*frame)
                             : tokens ? static_cast<const Received*>(&*tokens)
                             : (!wants_image && !wants_tokens && desc) ? static_cast<const Received*>(&*desc)
                                                                     : nullptr;
    if (chosen) {
      rec.infra_age_ms = static_cast<double>(tick_scn - chosen->capture_ns) * 1e-6;
      rec.latency.network_ms = ms_between(tl.wall_ns(chosen->capture_ns), chosen->receive_wall_ns);
      rec.infra_index = frame ? static_cast<long>(frame->frame.frame_index())
                        : tokens ? static_cast<long>(tokens->tokens.frame_index())
                                 : static_cast<long>(desc->descriptor.frame_index());
    } else if (use_infra && !s.infra_frame_id.empty()) {
      rec.reason = "no_fresh_infra";
    }

    // Preprocess: own camera + infrastructure view.
    const std::int64_t t_pre0 = clock.now_ns();
    auto own = seal::scenarios::decode_rgb_file(s.vehicle_image, vw, vh);
    if (!own.ok()) {
      // Without its own camera the vehicle cannot plan this tick.
      rec.reason = "vehicle_image_error";
    }
    seal::scenarios::RgbImage infra_img;
    seal::model::VisualTokens infra_tokens;
    bool have_infra_img = false, have_infra_tokens = false;
    if (frame) {
      const std::string err = decode_infra(frame->frame, vw, vh, infra_img);
      if (err.empty()) have_infra_img = true;
      else rec.reason = err;
    } else if (tokens) {
      const auto& t = tokens->tokens;
      infra_tokens.count = static_cast<int>(t.token_count());
      infra_tokens.dim = static_cast<int>(t.dim());
      infra_tokens.dtype = t.dtype() == 1 ? seal::model::TokenDType::kInt8 : seal::model::TokenDType::kFloat16;
      infra_tokens.scale = t.scale();
      infra_tokens.data = t.data();
      have_infra_tokens = true;
    }
    const double decode_ms = ms_between(t_pre0, clock.now_ns());

    // Label and text.
    int label = -1;
    seal::model::LabelSource source = seal::model::LabelSource::kPredicted;
    switch (c.vehicle.label_source) {
      case LabelSourceSetting::kOracle:
        label = s.scenario_label;
        source = seal::model::LabelSource::kOracle;
        break;
      case LabelSourceSetting::kDescriptor:
        if (desc) {
          label = desc->descriptor.scenario_label();
          source = seal::model::LabelSource::kDescriptor;
        }
        break;
      case LabelSourceSetting::kPredicted:
        break;
    }
    // The planner's text is the vehicle's own scene description, as in training and seal-eval;
    // the RSU's descriptor contributes the scenario label (label_source: descriptor).
    const std::string& text = s.description;

    seal::model::Trajectory plan_traj{};
    bool planned = false;
    if (own.ok()) {
      seal::model::PlanInput in;
      in.vehicle = {own.image.data.data(), vh, vw};
      if (have_infra_img) in.infra_image = seal::model::ImageView{infra_img.data.data(), vh, vw};
      if (have_infra_tokens) in.infra_tokens = &infra_tokens;
      in.description = text;
      in.scenario_label = label;
      in.label_source = source;
      in.ego_speed = s.ego_speed;
      in.ego_accel = s.ego_accel;
      in.ego_yaw_rate = s.ego_yaw_rate;
      const auto r = planner.plan(in);
      if (r.ok()) {
        planned = true;
        plan_traj = r.plan->waypoints;
        rec.infra_used = r.plan->infra_used;
        rec.used_label = r.plan->used_label;
        rec.predicted_label = r.plan->predicted_label;
        rec.latency.preprocess_ms = decode_ms + r.plan->timing.preprocess_ms;
        rec.latency.inference_ms = r.plan->timing.inference_ms;
        rec.latency.postprocess_ms = r.plan->timing.postprocess_ms;
      } else {
        rec.reason = "plan_error: " + r.error;
      }
    }
    // Validation and fallback.
    if (planned && !trajectory_valid(plan_traj, c.vehicle.max_waypoint_m)) {
      planned = false;
      rec.reason = "invalid_trajectory";
    }
    if (!planned) {
      switch (c.vehicle.fallback) {
        case FallbackPolicy::kUseLastValid:
          if (last_valid) {
            plan_traj = *last_valid;
            rec.status = "fallback_last_valid";
            break;
          }
          [[fallthrough]];
        case FallbackPolicy::kStop:
          plan_traj = seal::model::Trajectory{};
          rec.status = "fallback_stop";
          break;
        case FallbackPolicy::kPublish:
          rec.status = "published_invalid";
          break;
      }
    } else {
      last_valid = plan_traj;
    }
    if (rec.latency.preprocess_ms < 0) rec.latency.preprocess_ms = decode_ms;

    idl::PlannedTrajectory out;
    out.header().stamp(idl::to_time(tick_scn));
    out.header().frame_id("vehicle0/ego");
    out.sequence_id(s.sequence_id);
    out.frame_index(static_cast<std::uint32_t>(k));
    out.dt(0.5f);
    for (const auto& wp : plan_traj) {
      out.x().push_back(static_cast<float>(wp.x));
      out.y().push_back(static_cast<float>(wp.y));
      out.yaw().push_back(static_cast<float>(wp.yaw));
    }
    out.model_id(c.vehicle.model.filename().string());
    out.status(rec.status == "planned" ? 0 : rec.status == "fallback_last_valid" ? 1 : 2);
    out.used_infrastructure(rec.infra_used);
    out.infra_age_ms(static_cast<float>(rec.infra_age_ms));
    out.network_ms(static_cast<float>(rec.latency.network_ms));
    out.preprocess_ms(static_cast<float>(rec.latency.preprocess_ms));
    out.inference_ms(static_cast<float>(std::max(0.0, rec.latency.inference_ms)));
    out.postprocess_ms(static_cast<float>(std::max(0.0, rec.latency.postprocess_ms)));
    rec.latency.total_ms = ms_between(t_start, clock.now_ns());
    out.total_ms(static_cast<float>(rec.latency.total_ms));
    traj_w->write(&out);
    rec.latency.total_ms = ms_between(t_start, clock.now_ns());
    const double stages = rec.latency.preprocess_ms + std::max(0.0, rec.latency.inference_ms) +
                          std::max(0.0, rec.latency.postprocess_ms);
    rec.latency.residual_ms = std::max(0.0, rec.latency.total_ms - stages);
    busy_ms_sum += stages;

    // Metrics.
    std::vector<Pose2> pred = to_poses(plan_traj);
    bool finite = trajectory_valid(plan_traj, 1e9);
    if (finite) {
      rec.m = seal::metrics::evaluate_frame(pred, s.future, s.future_obstacles);
    }
    const auto cv_traj = seal::model::constant_velocity(s.ego_speed);
    rec.cv = seal::metrics::evaluate_frame(to_poses(cv_traj), s.future, s.future_obstacles);
    // Negative ages happen: the RSU camera may capture slightly after the vehicle's (the dataset's
    // matching tolerance); such a frame is as fresh as it gets.
    rec.fresh = rec.infra_used && rec.infra_age_ms <= c.vehicle.staleness_ms;

    seal::metrics::PlanRecord pr;
    pr.sequence_id = s.sequence_id;
    pr.frame_index = static_cast<std::uint32_t>(k);
    pr.weather = static_cast<seal::metrics::Weather>(s.scenario_label);
    pr.metrics = rec.m;
    pr.latency = rec.latency;
    if (rec.infra_used) pr.infra_age_ms = rec.infra_age_ms;
    pr.infra_fresh = rec.fresh;
    if (finite) summary.add(pr);
    else ++reasons["metrics_skipped_non_finite"];
    seal::metrics::PlanRecord cvr = pr;
    cvr.metrics = rec.cv;
    cvr.latency.reset();
    cvr.infra_age_ms.reset();
    cvr.infra_fresh.reset();
    cv_summary.add(cvr);

    ++statuses[rec.status];
    if (!rec.reason.empty()) ++reasons[rec.reason.substr(0, rec.reason.find(':'))];
    csv += csv_row(rec);
    ++ticks_done;
    if (ticks_done % 10 == 0) write_results(false);
  }
  counting = false;
  {
    std::lock_guard lock(inbox.mutex_);
    inbox.counting = false;
  }
  if (ap.shim) ap.shim->set_ingress_tap({});
  write_results(true);
  traj_w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0));
  std::fprintf(stderr, "seal-vehicle: planned %zu/%zu ticks\n", ticks_done, samples.size());
  return stop ? 130 : 0;
}

}  // namespace seal::agents
