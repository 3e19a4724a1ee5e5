#include "seal/agents/vehicle_agent.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string_view>

#include "listener.hpp"
#include "recorder.hpp"
#include "seal/agents/infra_inbox.hpp"
#include "seal/agents/plan_fallback.hpp"
#include "seal/agents/tick_planner.hpp"
#include "seal/common/files.hpp"
#include "seal/idl/integrity.hpp"
#include "seal/idl/time.hpp"
#include "seal/idl/topics.hpp"

namespace seal::agents {

namespace dds = eprosima::fastdds::dds;

namespace {

double ms_between(std::int64_t a_ns, std::int64_t b_ns) {
  return static_cast<double>(b_ns - a_ns) * 1e-6;
}

}  // namespace

bool trajectory_valid(const seal::model::Trajectory& t, double max_m) {
  for (const auto& p : t) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw)) return false;
    if (std::hypot(p.x, p.y) > max_m) return false;
  }
  return true;
}

idl::PlannedTrajectory trajectory_message(const seal::model::Trajectory& t,
                                          const std::string& status, const std::string& model_id) {
  idl::PlannedTrajectory out;
  out.dt(static_cast<float>(seal::model::kWaypointDt));
  for (const auto& wp : t) {
    out.x().push_back(static_cast<float>(wp.x));
    out.y().push_back(static_cast<float>(wp.y));
    out.yaw().push_back(static_cast<float>(wp.yaw));
  }
  out.model_id(model_id);
  out.status(status == "planned" ? 0 : status == "fallback_last_valid" ? 1 : 2);
  return out;
}

PlanFallback::Outcome PlanFallback::resolve(const seal::model::Trajectory& candidate, bool valid) {
  if (valid) {
    last_valid_ = candidate;
    return {candidate, "planned"};
  }
  switch (policy_) {
    case FallbackPolicy::kUseLastValid:
      if (last_valid_) return {*last_valid_, "fallback_last_valid"};
      [[fallthrough]];
    case FallbackPolicy::kStop: return {seal::model::Trajectory{}, "fallback_stop"};
    case FallbackPolicy::kPublish: break;
  }
  return {candidate, "published_invalid"};
}

struct VehicleAgent::Impl {
  Impl(const ScenarioConfig& config, const VehicleOptions& opts, const Clock& clk,
       const std::atomic<bool>& stop_flag);

  void wait_for_start();
  void announce_running();
  TickRecord tick(std::size_t k);
  void write_results(bool final_write);
  void finish();

  void open_participant();
  void open_recorder();
  template <class PubSubType, class T>
  void on_received(std::string_view topic, const T& sample, const dds::SampleInfo& info);
  template <class PubSubType, class T>
  void record_sent(std::string_view topic, const T& sample, std::int64_t publication_ns);
  InfraChoice choose_infra(std::size_t k, std::int64_t tick_scn, std::int64_t t_start,
                           TickRecord& rec);
  void publish(std::size_t k, std::int64_t tick_scn, std::int64_t t_start,
               const seal::model::Trajectory& traj, TickRecord& rec);
  nlohmann::json run_json(bool final_write, double window_s) const;

  const ScenarioConfig c;
  const VehicleOptions options;
  const Clock& clock;
  const std::atomic<bool>& stop;
  const std::vector<seal::scenarios::Sample> samples;
  TickPlanner planner;
  const InfraRule rule;
  Timeline tl;
  InfraInbox inbox;
  // Wire bytes: every datagram the shim delivers to this participant inside the window.
  std::atomic<std::uint64_t> wire_bytes{0};
  std::atomic<bool> counting{false};
  // What the listeners received from the RSU per ROS topic (results.json run.samples_received)
  // and the bag they record it in; both stop at finish(), so they agree.
  std::unique_ptr<Recorder> recorder;
  mutable std::mutex tap_mutex;
  bool taps_closed = false;
  std::map<std::string, std::uint64_t> received;
  Listener<idl::CameraFrame> frame_listener{
      [this](idl::CameraFrame&& f) { inbox.add_frame(std::move(f), clock.now_ns()); }};
  Listener<idl::VisualTokens> tokens_listener{
      [this](idl::VisualTokens&& t) { inbox.add_tokens(std::move(t), clock.now_ns()); }};
  Listener<idl::SceneDescriptor> descriptor_listener{
      [this](idl::SceneDescriptor&& d) { inbox.add_descriptor(std::move(d), clock.now_ns()); }};
  Listener<idl::RunControl> control_listener{[this](idl::RunControl&& m) { inbox.add_control(m); }};
  // Declared after the listeners so that it is destroyed (readers first) before them.
  AgentParticipant ap;
  dds::DataWriter* traj_w = nullptr;
  dds::DataWriter* control_w = nullptr;

  std::string start_source = "rsu";
  TickMetrics metrics;
  std::string decisions;  // ticks.jsonl of the bag: what each tick chose from the inbox
  double busy_ms_sum = 0.0;
  std::size_t ticks_done = 0;
};

VehicleAgent::Impl::Impl(const ScenarioConfig& config, const VehicleOptions& opts, const Clock& clk,
                         const std::atomic<bool>& stop_flag)
    : c(config),
      options(opts),
      clock(clk),
      stop(stop_flag),
      samples(select_samples(config)),
      planner(config),
      rule(InfraRule::from(config)),
      inbox(opts.max_sample_bytes),
      metrics(config.vehicle.staleness_ms) {
  std::fprintf(stderr, "seal-vehicle: model %s (%s, %s), %zu ticks at %.2f Hz, policy %s\n",
               c.vehicle.model.filename().c_str(), planner.preset().c_str(),
               planner.device().c_str(), samples.size(), c.rate_hz, policy_name(c.vehicle.policy));
  tl.rate_hz = c.rate_hz;
  tl.time_scale = c.time_scale;
  open_recorder();
  open_participant();
}

// The taps count every sample the listeners take and, with record.enabled, record it into
// RUN/bag-vehicle/. The vehicle's own RunControl samples come back on its reader: not counted.
void VehicleAgent::Impl::open_recorder() {
  if (c.record.enabled && !options.run_dir.empty()) {
    recorder = std::make_unique<Recorder>(options.run_dir / "bag-vehicle", c.record.topics);
    recorder->attach("scenario.yaml", c.resolved_yaml);  // what seal-replan re-plans with
  }
  frame_listener.set_tap([this](const idl::CameraFrame& f, const dds::SampleInfo& i) {
    on_received<idl::CameraFramePubSubType>(idl::topics::kInfraCamera, f, i);
  });
  tokens_listener.set_tap([this](const idl::VisualTokens& t, const dds::SampleInfo& i) {
    on_received<idl::VisualTokensPubSubType>(idl::topics::kInfraTokens, t, i);
  });
  descriptor_listener.set_tap([this](const idl::SceneDescriptor& d, const dds::SampleInfo& i) {
    on_received<idl::SceneDescriptorPubSubType>(idl::topics::kInfraDescriptor, d, i);
  });
  control_listener.set_tap([this](const idl::RunControl& m, const dds::SampleInfo& i) {
    if (m.agent_id() != "vehicle")
      on_received<idl::RunControlPubSubType>(idl::topics::kRunControl, m, i);
  });
}

// A received sample: publication time its DDS source timestamp, reception time now.
template <class PubSubType, class T>
void VehicleAgent::Impl::on_received(std::string_view topic, const T& sample,
                                     const dds::SampleInfo& info) {
  const std::int64_t now = clock.now_ns();
  std::lock_guard lock(tap_mutex);
  if (taps_closed) return;
  ++received[ros_topic_name(topic)];
  if (recorder) recorder->record<PubSubType>(topic, sample, info.source_timestamp.to_ns(), now);
}

// A sample this vehicle wrote, published at `publication_ns` (no reception time).
template <class PubSubType, class T>
void VehicleAgent::Impl::record_sent(std::string_view topic, const T& sample,
                                     std::int64_t publication_ns) {
  if (recorder) recorder->record<PubSubType>(topic, sample, publication_ns);
}

void VehicleAgent::Impl::open_participant() {
  ap = make_agent_participant(c, Role::kVehicle, options.peers, options.interfaces);
  Participant& p = *ap.participant;
  if (ap.shim) {
    ap.shim->set_ingress_tap([this](std::int64_t, const unsigned char*, std::uint32_t bytes) {
      if (counting.load(std::memory_order_relaxed))
        wire_bytes.fetch_add(bytes, std::memory_order_relaxed);
    });
  }
  const auto sensor = idl::default_preset(idl::TopicKind::kSensor);
  const auto control = idl::default_preset(idl::TopicKind::kControl);
  p.make_reader(idl::topics::kInfraCamera, dds::TypeSupport(new idl::CameraFramePubSubType()),
                sensor, &frame_listener);
  p.make_reader(idl::topics::kInfraTokens, dds::TypeSupport(new idl::VisualTokensPubSubType()),
                sensor, &tokens_listener);
  p.make_reader(idl::topics::kInfraDescriptor,
                dds::TypeSupport(new idl::SceneDescriptorPubSubType()), sensor,
                &descriptor_listener);
  p.make_reader(idl::topics::kRunControl, dds::TypeSupport(new idl::RunControlPubSubType()),
                control, &control_listener);
  traj_w = p.make_writer(idl::topics::kTrajectory,
                         dds::TypeSupport(new idl::PlannedTrajectoryPubSubType()),
                         idl::default_preset(idl::TopicKind::kReliable));
  control_w = p.make_writer(idl::topics::kRunControl,
                            dds::TypeSupport(new idl::RunControlPubSubType()), control);
}

// RUNNING (stamp t0) on the transient-local control topic: an RSU that starts or restarts
// after the barrier joins this timeline instead of starting its own. started.json tells
// seal-launch when scenario time 0 is (fault injection).
void VehicleAgent::Impl::announce_running() {
  idl::RunControl running =
      run_control(tl.t0_wall_ns, c.name, "vehicle", idl::RunCommand::kRunning, samples.size());
  idl::seal(running);
  const std::int64_t sent_ns = host_now_ns();
  if (control_w->write(&running))
    record_sent<idl::RunControlPubSubType>(idl::topics::kRunControl, running, sent_ns);
  if (options.run_dir.empty()) return;
  const nlohmann::json started = {{"t0_wall_ns", tl.t0_wall_ns},
                                  {"time_scale", tl.time_scale},
                                  {"start_barrier", start_source}};
  seal::common::write_file_atomic(options.run_dir / "started.json", started.dump() + "\n");
}

void VehicleAgent::Impl::wait_for_start() {
  idl::RunControl ready =
      run_control(clock.now_ns(), c.name, "vehicle", idl::RunCommand::kReady, samples.size());
  idl::seal(ready);
  const std::int64_t sent_ns = host_now_ns();
  if (control_w->write(&ready))
    record_sent<idl::RunControlPubSubType>(idl::topics::kRunControl, ready, sent_ns);
  if (c.rsu.enabled) {
    const double barrier_s =
        options.barrier_timeout_s >= 0 ? options.barrier_timeout_s : c.vehicle.barrier_timeout_s;
    if (const auto t0 = inbox.wait_for_start(barrier_s, stop)) {
      tl.t0_wall_ns = *t0;
    } else {
      start_source = "timeout";
      std::fprintf(stderr,
                   "seal-vehicle: no START from the RSU within %.0f s; planning without it\n",
                   barrier_s);
    }
  } else {
    start_source = "self";
  }
  if (tl.t0_wall_ns == 0) tl.t0_wall_ns = clock.now_ns() + 200'000'000;
  if (ap.shim) ap.shim->set_scenario_clock(tl.t0_wall_ns, tl.time_scale);  // link outages
  announce_running();
  // The measurement window (bps) runs from scenario time 0 to the last tick.
  clock.sleep_until_ns(tl.wall_ns(0));
  inbox.set_counting(true);
  counting = true;
}

TickRecord VehicleAgent::Impl::tick(std::size_t k) {
  const auto& s = samples[k];
  const std::int64_t tick_scn = tl.tick_ns(k);
  clock.sleep_until_ns(tl.wall_ns(tick_scn));
  const std::int64_t t_start = clock.now_ns();
  TickRecord rec;
  rec.tick = k;
  rec.sample = &s;
  const InfraChoice infra = choose_infra(k, tick_scn, t_start, rec);
  if (recorder) decisions += decision_json(decision_of(k, tick_scn, clock.now_ns(), infra));
  const seal::model::Trajectory traj = planner.plan(s, infra, rec);
  publish(k, tick_scn, t_start, traj, rec);
  metrics.record(traj, rec);
  ++ticks_done;
  if (ticks_done % 10 == 0) write_results(false);
  return rec;
}

InfraChoice VehicleAgent::Impl::choose_infra(std::size_t k, std::int64_t tick_scn,
                                             std::int64_t t_start, TickRecord& rec) {
  const auto& s = samples[k];
  std::optional<std::int64_t> wait_until;
  if (c.vehicle.policy == StalenessPolicy::kWait && !s.infra_frame_id.empty()) {
    wait_until = t_start + static_cast<std::int64_t>(c.vehicle.wait_ms * 1e6);
  }
  InfraChoice infra = inbox.choose(k, tick_scn, rule, wait_until, clock, stop);
  note_infra_choice(infra, rule, tl, tick_scn, !s.infra_frame_id.empty(), rec);
  return infra;
}

void VehicleAgent::Impl::publish(std::size_t k, std::int64_t tick_scn, std::int64_t t_start,
                                 const seal::model::Trajectory& traj, TickRecord& rec) {
  idl::PlannedTrajectory out = trajectory_message(traj, rec.status, planner.model_id());
  out.header().stamp(idl::to_time(tick_scn));
  out.header().frame_id("vehicle0/ego");
  out.sequence_id(samples[k].sequence_id);
  out.frame_index(static_cast<std::uint32_t>(k));
  out.used_infrastructure(rec.infra_used);
  out.infra_age_ms(static_cast<float>(rec.infra_age_ms));
  out.network_ms(static_cast<float>(rec.latency.network_ms));
  out.preprocess_ms(static_cast<float>(rec.latency.preprocess_ms));
  out.inference_ms(static_cast<float>(std::max(0.0, rec.latency.inference_ms)));
  out.postprocess_ms(static_cast<float>(std::max(0.0, rec.latency.postprocess_ms)));
  rec.latency.total_ms = ms_between(t_start, clock.now_ns());
  out.total_ms(static_cast<float>(rec.latency.total_ms));
  const std::int64_t sent_ns = host_now_ns();
  if (traj_w->write(&out))
    record_sent<idl::PlannedTrajectoryPubSubType>(idl::topics::kTrajectory, out, sent_ns);
  rec.latency.total_ms = ms_between(t_start, clock.now_ns());
  const double stages = rec.latency.preprocess_ms + std::max(0.0, rec.latency.inference_ms) +
                        std::max(0.0, rec.latency.postprocess_ms);
  rec.latency.residual_ms = std::max(0.0, rec.latency.total_ms - stages);
  busy_ms_sum += stages;
}

void VehicleAgent::Impl::write_results(bool final_write) {
  nlohmann::json j;
  j["scenario"] = c.name;
  j["config_sha256"] = sha256_hex(c.resolved_yaml);
  j["versions"] = {{"seal", seal_version()}, {"fastdds", fastdds_version()}};
  const double window_s = static_cast<double>(ticks_done) / c.rate_hz / c.time_scale;
  if (ticks_done > 0) {
    if (busy_ms_sum > 0)
      metrics.summary.set_fps(1000.0 * static_cast<double>(ticks_done) / busy_ms_sum);
    seal::metrics::NetworkFigures net;
    const std::uint64_t payload = inbox.payload_bytes();
    net.bps_payload = window_s > 0 ? 8.0 * static_cast<double>(payload) / window_s : 0.0;
    net.bps_wire = window_s > 0 ? 8.0 * static_cast<double>(wire_bytes.load()) / window_s : 0.0;
    // The paper's communication cost: s^2 W H C f bytes/s of the raw infrastructure image.
    if (!samples.empty() && c.rsu.enabled && c.rsu.encoding != RsuEncoding::kNone) {
      const double s = c.rsu.encoding == RsuEncoding::kJpegStored ? 1.0 : c.rsu.scale;
      net.bps_paper = s * s * c.dataset.width * c.dataset.height * 3.0 * c.rate_hz;
    }
    metrics.summary.set_network(net);
  }
  nlohmann::json body = metrics.summary.to_json();
  j["overall"] = body["overall"];
  if (ticks_done > 0 && !ap.shim)
    j["overall"].erase("bps_wire");  // not measurable without the shim
  j["by_weather"] = body["by_weather"];
  j["baselines"]["constant_velocity"] = metrics.cv_summary.to_json();
  j["run"] = run_json(final_write, window_s);
  seal::common::write_file_atomic(options.run_dir / "results.json", j.dump(2) + "\n");
  seal::common::write_file_atomic(options.run_dir / "frames.csv", metrics.csv());
}

nlohmann::json VehicleAgent::Impl::run_json(bool final_write, double window_s) const {
  nlohmann::json run;
  run["ticks_planned"] = ticks_done;
  run["ticks_expected"] = samples.size();
  run["complete"] = final_write && ticks_done == samples.size();
  run["statuses"] = metrics.statuses;
  run["reasons"] = metrics.reasons;
  run["start_barrier"] = start_source;
  run["label_source"] = label_source_name(c.vehicle.label_source);
  run["policy"] = policy_name(c.vehicle.policy);
  run["staleness_ms"] = c.vehicle.staleness_ms;
  run["rsu_encoding"] = c.rsu.enabled ? encoding_name(c.rsu.encoding) : "disabled";
  run["model"] = c.vehicle.model.filename().string();
  run["model_preset"] = planner.preset();
  run["device"] = planner.device();
  run["oversized_samples_skipped"] = inbox.oversized();
  run["corrupt_samples_dropped"] = inbox.corrupt();
  run["rsu_finished"] = inbox.rsu_finished();
  run["window_s"] = window_s;
  {
    std::lock_guard lock(tap_mutex);
    run["samples_received"] = received;
  }
  if (ap.shim) run["channel"] = nlohmann::json::parse(ap.shim->stats().to_json());
  return run;
}

void VehicleAgent::Impl::finish() {
  counting = false;
  inbox.set_counting(false);
  if (ap.shim) ap.shim->set_ingress_tap({});
  {
    std::lock_guard lock(tap_mutex);
    taps_closed = true;
  }
  if (recorder) {
    recorder->attach("ticks.jsonl", decisions);
    recorder->close();
  }
  write_results(true);
  traj_w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0));
  std::fprintf(stderr, "seal-vehicle: planned %zu/%zu ticks\n", ticks_done, samples.size());
}

VehicleAgent::VehicleAgent(const ScenarioConfig& config, const VehicleOptions& options,
                           const Clock& clock, const std::atomic<bool>& stop)
    : impl_(std::make_unique<Impl>(config, options, clock, stop)) {}

VehicleAgent::~VehicleAgent() = default;

std::size_t VehicleAgent::tick_count() const { return impl_->samples.size(); }
const Timeline& VehicleAgent::timeline() const { return impl_->tl; }
void VehicleAgent::wait_for_start() { impl_->wait_for_start(); }
TickRecord VehicleAgent::tick(std::size_t k) { return impl_->tick(k); }
void VehicleAgent::write_results(bool final_write) { impl_->write_results(final_write); }
void VehicleAgent::finish() { impl_->finish(); }
std::size_t VehicleAgent::ticks_done() const { return impl_->ticks_done; }

int run_vehicle(const ScenarioConfig& config, const VehicleOptions& options, const Clock& clock,
                const std::atomic<bool>& stop) {
  VehicleAgent agent(config, options, clock, stop);
  agent.wait_for_start();
  for (std::size_t k = 0; k < agent.tick_count() && !stop; ++k) (void)agent.tick(k);
  agent.finish();
  return stop ? 130 : 0;
}

}  // namespace seal::agents
