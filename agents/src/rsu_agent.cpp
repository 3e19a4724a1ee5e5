#include "seal/agents/rsu_agent.hpp"

#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string_view>
#include <thread>

#include "recorder.hpp"
#include "seal/common/files.hpp"
#include "seal/idl/integrity.hpp"
#include "seal/idl/time.hpp"
#include "seal/idl/topics.hpp"
#include "seal/model/planner.hpp"
#include "seal/scenarios/image_io.hpp"

namespace seal::agents {

namespace dds = eprosima::fastdds::dds;

namespace {

bool is_image_encoding(RsuEncoding e) {
  return e == RsuEncoding::kJpegStored || e == RsuEncoding::kJpeg || e == RsuEncoding::kPng ||
         e == RsuEncoding::kRaw;
}

bool is_token_encoding(RsuEncoding e) {
  return e == RsuEncoding::kTokensFp16 || e == RsuEncoding::kTokensInt8;
}

seal::scenarios::RgbImage rescale(const seal::scenarios::RgbImage& in, double scale) {
  if (scale >= 1.0) return in;
  const int w = std::max(1, static_cast<int>(std::lround(in.width * scale)));
  const int h = std::max(1, static_cast<int>(std::lround(in.height * scale)));
  return seal::scenarios::resize_rgb(in, w, h);
}

// Fills `frame` for sample `s`; returns an error string on failure.
std::string fill_camera_frame(const ScenarioConfig& c, const seal::scenarios::Sample& s,
                              idl::CameraFrame& frame) {
  auto bytes = seal::scenarios::read_file_bytes(s.infra_image);
  if (!bytes) return "cannot read " + s.infra_image.string();
  frame.scale(static_cast<float>(c.rsu.encoding == RsuEncoding::kJpegStored ? 1.0 : c.rsu.scale));
  if (c.rsu.encoding == RsuEncoding::kJpegStored) {
    const auto header = seal::scenarios::probe_image(*bytes);
    if (!header) return "stored image is not a JPEG/PNG: " + s.infra_image.string();
    frame.encoding(header->format == seal::scenarios::ImageFormat::kPng ? "png" : "jpeg");
    frame.width(static_cast<std::uint32_t>(header->width));
    frame.height(static_cast<std::uint32_t>(header->height));
    frame.quality(0);
    frame.data(std::move(*bytes));
    return {};
  }
  auto decoded = seal::scenarios::decode_rgb_full(*bytes);
  if (!decoded.ok()) return "cannot decode " + s.infra_image.string() + ": " + decoded.error;
  encode_camera_image(c, decoded.image, frame);
  return {};
}

// One tick's payload, encoded before its capture instant (encoding is the RSU's own cost).
struct Prepared {
  idl::CameraFrame frame;
  idl::VisualTokens tokens;
  std::string error;
  bool has_infra = false;
};

// What the vehicle's RunControl samples say.
struct VehicleState {
  bool ready = false;                         // READY: waiting for START
  std::optional<std::int64_t> running_t0_ns;  // RUNNING: its run's t0
};

}  // namespace

void encode_camera_image(const ScenarioConfig& c, const seal::scenarios::RgbImage& image,
                         idl::CameraFrame& frame) {
  const seal::scenarios::RgbImage img = rescale(image, c.rsu.scale);
  frame.scale(static_cast<float>(c.rsu.scale));
  frame.width(static_cast<std::uint32_t>(img.width));
  frame.height(static_cast<std::uint32_t>(img.height));
  switch (c.rsu.encoding) {
    case RsuEncoding::kJpeg:
      frame.encoding("jpeg");
      frame.quality(static_cast<std::uint8_t>(c.rsu.quality));
      frame.data(seal::scenarios::encode_jpeg(img, c.rsu.quality));
      break;
    case RsuEncoding::kPng:
      frame.encoding("png");
      frame.quality(0);
      frame.data(seal::scenarios::encode_png(img));
      break;
    default:
      frame.encoding("raw");
      frame.quality(0);
      frame.data(img.data);
      break;
  }
}

struct RsuAgent::Impl {
  Impl(const ScenarioConfig& config, const RsuOptions& opts, const Clock& clk,
       const std::atomic<bool>& stop_flag);

  int wait_for_vehicle();
  bool tick(std::size_t k);
  void finish();

  void open_participant();
  template <class PubSubType, class T>
  void write_sample(dds::DataWriter* writer, std::string_view topic, T& sample);
  void write_stats();
  [[nodiscard]] VehicleState vehicle_state() const;
  void join(std::int64_t t0_wall_ns);
  [[nodiscard]] Prepared prepare(const seal::scenarios::Sample& s);
  void encode_tokens(const seal::scenarios::Sample& s, Prepared& p);
  void publish_descriptor(std::size_t k, const seal::scenarios::Sample& s, const idl::Time& stamp);
  void publish_payload(std::size_t k, const seal::scenarios::Sample& s, const idl::Time& stamp,
                       Prepared& p);

  const ScenarioConfig c;
  const RsuOptions options;
  const Clock& clock;
  const std::atomic<bool>& stop;
  const std::vector<seal::scenarios::Sample> samples;
  std::optional<seal::model::Planner> encoder;
  AgentParticipant ap;
  dds::DataWriter* camera_w = nullptr;
  dds::DataWriter* desc_w = nullptr;
  dds::DataWriter* tokens_w = nullptr;
  dds::DataWriter* control_w = nullptr;
  dds::DataReader* control_r = nullptr;
  Timeline tl;
  std::size_t first_tick = 0;  // > 0: joined a run under way (late start or restart)
  std::size_t published = 0;
  std::size_t failed = 0;
  std::map<std::string, std::uint64_t> written;  // samples written per ROS topic (rsu.json)
  std::unique_ptr<Recorder> recorder;            // record.enabled: RUN/bag-rsu/
};

RsuAgent::Impl::Impl(const ScenarioConfig& config, const RsuOptions& opts, const Clock& clk,
                     const std::atomic<bool>& stop_flag)
    : c(config), options(opts), clock(clk), stop(stop_flag), samples(select_samples(config)) {
  std::fprintf(stderr, "seal-rsu: %zu ticks at %.2f Hz, encoding %s\n", samples.size(), c.rate_hz,
               encoding_name(c.rsu.encoding));
  if (is_token_encoding(c.rsu.encoding)) {
    seal::model::PlannerOptions po;
    po.model_path = c.vehicle.model.string();
    po.device = seal::model::parse_device(c.vehicle.device);
    po.threads = c.vehicle.threads;
    encoder.emplace(po);
  }
  if (c.record.enabled && !options.run_dir.empty())
    recorder = std::make_unique<Recorder>(options.run_dir / "bag-rsu", c.record.topics);
  open_participant();
}

// Writes `sample` on `topic`; counts it and records it (published now) when the write succeeds.
template <class PubSubType, class T>
void RsuAgent::Impl::write_sample(dds::DataWriter* writer, std::string_view topic, T& sample) {
  const std::int64_t sent_ns = host_now_ns();
  if (!writer->write(&sample)) return;
  ++written[ros_topic_name(topic)];
  if (recorder) recorder->record<PubSubType>(topic, sample, sent_ns);
}

void RsuAgent::Impl::open_participant() {
  ap = make_agent_participant(c, Role::kRsu, options.peers, options.interfaces);
  Participant& p = *ap.participant;
  const auto sensor = idl::default_preset(idl::TopicKind::kSensor);
  const auto control = idl::default_preset(idl::TopicKind::kControl);
  camera_w = p.make_writer(idl::topics::kInfraCamera,
                           dds::TypeSupport(new idl::CameraFramePubSubType()), sensor);
  desc_w = p.make_writer(idl::topics::kInfraDescriptor,
                         dds::TypeSupport(new idl::SceneDescriptorPubSubType()), sensor);
  tokens_w = p.make_writer(idl::topics::kInfraTokens,
                           dds::TypeSupport(new idl::VisualTokensPubSubType()), sensor);
  control_w = p.make_writer(idl::topics::kRunControl,
                            dds::TypeSupport(new idl::RunControlPubSubType()), control);
  control_r = p.make_reader(idl::topics::kRunControl,
                            dds::TypeSupport(new idl::RunControlPubSubType()), control);
}

// channel-rsu.json (shim counters) and rsu.json (what this RSU wrote).
void RsuAgent::Impl::write_stats() {
  if (options.run_dir.empty()) return;
  if (ap.shim)
    seal::common::write_file_atomic(options.run_dir / "channel-rsu.json",
                                    ap.shim->stats().to_json());
  const nlohmann::json rsu = {
      {"ticks_published", published}, {"ticks_failed", failed}, {"samples_written", written}};
  seal::common::write_file_atomic(options.run_dir / "rsu.json", rsu.dump(2) + "\n");
}

// Takes every pending RunControl sample of the vehicle: READY, or RUNNING with its t0 (the
// newest wins; a run under way outranks a READY still in the transient-local history).
VehicleState RsuAgent::Impl::vehicle_state() const {
  VehicleState state;
  idl::RunControl msg;
  dds::SampleInfo info;
  while (control_r->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data || !idl::intact(msg) || msg.agent_id() != "vehicle") continue;
    if (msg.command() == static_cast<unsigned char>(idl::RunCommand::kRunning)) {
      state.running_t0_ns = idl::to_ns(msg.header().stamp());
    } else if (msg.command() == static_cast<unsigned char>(idl::RunCommand::kReady)) {
      state.ready = true;
    }
  }
  return state;
}

// Joins the vehicle's timeline t0: the first tick published is the first whose capture time
// is at least 200 ms ahead (time to encode it); the ticks before it are the RSU's gap.
void RsuAgent::Impl::join(std::int64_t t0_wall_ns) {
  tl.t0_wall_ns = t0_wall_ns;
  if (ap.shim) ap.shim->set_scenario_clock(tl.t0_wall_ns, tl.time_scale);
  const std::int64_t ahead = clock.now_ns() + 200'000'000;
  first_tick = 0;
  while (first_tick < samples.size() && tl.wall_ns(tl.tick_ns(first_tick)) < ahead) ++first_tick;
  std::fprintf(stderr,
               "seal-rsu: the vehicle's run is under way (%.3f s in); joining it at tick %zu\n",
               static_cast<double>(tl.scenario_ns(clock.now_ns())) / 1e9, first_tick);
}

int RsuAgent::Impl::wait_for_vehicle() {
  tl.rate_hz = c.rate_hz;
  tl.time_scale = c.time_scale;
  VehicleState state;
  const std::int64_t barrier_deadline =
      clock.now_ns() + static_cast<std::int64_t>(options.barrier_timeout_s * 1e9);
  while (!state.ready && !state.running_t0_ns && !stop && clock.now_ns() < barrier_deadline) {
    const VehicleState now = vehicle_state();
    state.ready = state.ready || now.ready;
    if (now.running_t0_ns) state.running_t0_ns = now.running_t0_ns;
    if (!state.ready && !state.running_t0_ns)
      control_r->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 100'000'000));
  }
  // A READY from the history may arrive just before the RUNNING that followed it.
  if (state.ready && !state.running_t0_ns && !stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    state.running_t0_ns = vehicle_state().running_t0_ns;
  }
  if (stop) {
    write_stats();
    return 130;
  }
  if (state.running_t0_ns) {
    join(*state.running_t0_ns);
    return 0;
  }
  if (!state.ready) {
    std::fprintf(stderr, "seal-rsu: no READY from the vehicle within %.0f s\n",
                 options.barrier_timeout_s);
    write_stats();
    return 6;
  }
  tl.t0_wall_ns = clock.now_ns() + 1'000'000'000;  // 1 s for START to arrive
  if (ap.shim) ap.shim->set_scenario_clock(tl.t0_wall_ns, tl.time_scale);  // link outages
  idl::RunControl start =
      run_control(tl.t0_wall_ns, c.name, "rsu", idl::RunCommand::kStart, samples.size());
  start.header().frame_id("rsu0");
  idl::seal(start);
  write_sample<idl::RunControlPubSubType>(control_w, idl::topics::kRunControl, start);
  std::fprintf(stderr, "seal-rsu: vehicle ready, START sent\n");
  return 0;
}

void RsuAgent::Impl::encode_tokens(const seal::scenarios::Sample& s, Prepared& p) {
  const int vw = encoder->view_width(), vh = encoder->view_height();
  auto img = seal::scenarios::decode_rgb_file(s.infra_image, vw, vh);
  if (!img.ok()) {
    p.error = img.error;
    return;
  }
  const auto t = encoder->encode_view({img.image.data.data(), vh, vw},
                                      c.rsu.encoding == RsuEncoding::kTokensInt8
                                          ? seal::model::TokenDType::kInt8
                                          : seal::model::TokenDType::kFloat16);
  p.tokens.token_count(static_cast<std::uint32_t>(t.count));
  p.tokens.dim(static_cast<std::uint32_t>(t.dim));
  p.tokens.dtype(t.dtype == seal::model::TokenDType::kInt8 ? 1 : 0);
  p.tokens.scale(t.scale);
  p.tokens.data(t.data);
  p.tokens.encoder_id(c.vehicle.model.filename().string());
}

Prepared RsuAgent::Impl::prepare(const seal::scenarios::Sample& s) {
  Prepared p;
  p.has_infra = !s.infra_frame_id.empty();
  if (p.has_infra && is_image_encoding(c.rsu.encoding)) {
    p.error = fill_camera_frame(c, s, p.frame);
  } else if (p.has_infra && encoder) {
    encode_tokens(s, p);
  }
  return p;
}

void RsuAgent::Impl::publish_descriptor(std::size_t k, const seal::scenarios::Sample& s,
                                        const idl::Time& stamp) {
  idl::SceneDescriptor d;
  d.header().stamp(stamp);
  d.header().frame_id("rsu0");
  d.sequence_id(s.sequence_id);
  d.frame_index(static_cast<std::uint32_t>(k));
  d.scenario_label(static_cast<std::uint8_t>(s.scenario_label));
  d.description(s.infra_description);
  if (c.rsu.objects) {
    for (const auto& b : s.obstacles_now) {
      idl::DetectedObject o;
      o.object_class(static_cast<std::uint8_t>(b.cls));
      o.x(static_cast<float>(b.x));
      o.y(static_cast<float>(b.y));
      o.length(static_cast<float>(b.length));
      o.width(static_cast<float>(b.width));
      o.yaw(static_cast<float>(b.yaw));
      d.objects().push_back(o);
    }
  }
  idl::seal(d);
  write_sample<idl::SceneDescriptorPubSubType>(desc_w, idl::topics::kInfraDescriptor, d);
}

void RsuAgent::Impl::publish_payload(std::size_t k, const seal::scenarios::Sample& s,
                                     const idl::Time& stamp, Prepared& p) {
  if (is_image_encoding(c.rsu.encoding)) {
    p.frame.header().stamp(stamp);
    p.frame.header().frame_id("rsu0/camera");
    p.frame.sequence_id(s.sequence_id);
    p.frame.frame_index(static_cast<std::uint32_t>(k));
    idl::seal(p.frame);
    write_sample<idl::CameraFramePubSubType>(camera_w, idl::topics::kInfraCamera, p.frame);
  } else if (encoder) {
    p.tokens.header().stamp(stamp);
    p.tokens.header().frame_id("rsu0/camera");
    p.tokens.sequence_id(s.sequence_id);
    p.tokens.frame_index(static_cast<std::uint32_t>(k));
    idl::seal(p.tokens);
    write_sample<idl::VisualTokensPubSubType>(tokens_w, idl::topics::kInfraTokens, p.tokens);
  }
}

bool RsuAgent::Impl::tick(std::size_t k) {
  const auto& s = samples[k];
  const std::int64_t capture_ns = tl.tick_ns(k) + infra_skew_ns(s);
  const idl::Time stamp = idl::to_time(std::max<std::int64_t>(0, capture_ns));
  Prepared p = prepare(s);
  clock.sleep_until_ns(tl.wall_ns(std::max<std::int64_t>(0, capture_ns)));
  if (stop) return false;
  // Descriptor first: it is small and the vehicle waits for both.
  if (p.has_infra && c.rsu.descriptor && c.rsu.encoding != RsuEncoding::kNone)
    publish_descriptor(k, s, stamp);
  if (!p.error.empty()) {
    ++failed;
    std::fprintf(stderr, "seal-rsu: tick %zu: %s\n", k, p.error.c_str());
  } else if (p.has_infra) {
    publish_payload(k, s, stamp, p);
  }
  ++published;
  return true;
}

void RsuAgent::Impl::finish() {
  idl::RunControl fin =
      run_control(clock.now_ns(), c.name, "rsu", idl::RunCommand::kFinished, published);
  idl::seal(fin);
  write_sample<idl::RunControlPubSubType>(control_w, idl::topics::kRunControl, fin);
  control_w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  // Let the last best-effort samples leave the shim's queue.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  if (recorder) recorder->close();
  write_stats();
  std::fprintf(stderr, "seal-rsu: published %zu ticks, %zu failed\n", published, failed);
}

RsuAgent::RsuAgent(const ScenarioConfig& config, const RsuOptions& options, const Clock& clock,
                   const std::atomic<bool>& stop)
    : impl_(std::make_unique<Impl>(config, options, clock, stop)) {}

RsuAgent::~RsuAgent() = default;

std::size_t RsuAgent::tick_count() const { return impl_->samples.size(); }
std::size_t RsuAgent::first_tick() const { return impl_->first_tick; }
int RsuAgent::wait_for_vehicle() { return impl_->wait_for_vehicle(); }
bool RsuAgent::tick(std::size_t k) { return impl_->tick(k); }
void RsuAgent::finish() { impl_->finish(); }

int run_rsu(const ScenarioConfig& config, const RsuOptions& options, const Clock& clock,
            const std::atomic<bool>& stop) {
  RsuAgent agent(config, options, clock, stop);
  if (const int rc = agent.wait_for_vehicle(); rc != 0) return rc;
  for (std::size_t k = agent.first_tick(); k < agent.tick_count() && !stop; ++k) {
    if (!agent.tick(k)) break;
  }
  agent.finish();
  return stop ? 130 : 0;
}

}  // namespace seal::agents
