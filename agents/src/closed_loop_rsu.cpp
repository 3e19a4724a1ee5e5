// The RSU process of a closed-loop run (closed_loop.hpp): encodes each RSU camera image the
// world renders and sends it to the vehicle through the channel shim.
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <limits>
#include <mutex>

#include "listener.hpp"
#include "recorder.hpp"
#include "seal/agents/closed_loop.hpp"
#include "seal/common/files.hpp"
#include "seal/idl/integrity.hpp"
#include "seal/idl/qos.hpp"
#include "seal/idl/topics.hpp"

namespace seal::agents {
namespace dds = eprosima::fastdds::dds;

namespace {

// faults.absurd_object_lists_every: the k-th absurd list, cycling through five kinds the
// vehicle must refuse (a NaN position, a 1e30 m length, an unknown class, a reference time 5 s
// ahead, 200 objects).
void make_absurd(idl::CooperativePerception& m, int k) {
  if (m.objects().empty()) {
    idl::PerceivedObject o;
    o.x(10.0f);
    o.length(4.5f);
    o.width(1.8f);
    m.objects().push_back(o);
  }
  idl::PerceivedObject& o = m.objects().front();
  switch (k % 5) {
    case 0: o.x(std::numeric_limits<float>::quiet_NaN()); break;
    case 1: o.length(1e30f); break;
    case 2: o.object_class(9); break;
    case 3: m.header().stamp().sec(m.header().stamp().sec() + 5); break;
    default: m.objects().resize(200, o); break;
  }
}

class Rsu {
 public:
  Rsu(const ScenarioConfig& c, const RsuOptions& o, const std::atomic<bool>& stop)
      : c_(c), o_(o), stop_(stop) {
    // With record.enabled: RUN/bag-rsu gets what this RSU sends the vehicle.
    if (c.record.enabled && !o.run_dir.empty())
      recorder_ = std::make_unique<Recorder>(o.run_dir / "bag-rsu", c.record.topics);
    v2x_ = make_agent_participant(c, Role::kRsu, o.peers, o.interfaces);
    camera_w_ = v2x_.participant->make_writer(idl::topics::kInfraCamera,
                                              dds::TypeSupport(new idl::CameraFramePubSubType()),
                                              idl::default_preset(idl::TopicKind::kSensor));
    if (c.rsu.objects)
      cpm_w_ = v2x_.participant->make_writer(
          idl::topics::kInfraPerception,
          dds::TypeSupport(new idl::CooperativePerceptionPubSubType()),
          idl::default_preset(idl::TopicKind::kSensor));
  }

  // Meets the vehicle on the V2X link first (when it sends anything), then opens the on-board
  // reader the world waits for.
  int run() {
    // The world's control first: a run that ends (or a vehicle that never reads from the RSU,
    // e.g. policy vehicle-only) ends the wait below.
    onboard_ =
        make_onboard_participant(c_, Role::kRsu, "seal-rsu-onboard", o_.peers, o_.interfaces);
    control_r_ = onboard_->make_reader(
        idl::topics::kWorldControl, dds::TypeSupport(new idl::RunControlPubSubType()),
        idl::default_preset(idl::TopicKind::kControl), &control_listener_);
    // The writer the vehicle reads: the camera's, or with encoding none the object list's.
    dds::DataWriter* to_vehicle = c_.rsu.encoding != RsuEncoding::kNone ? camera_w_ : cpm_w_;
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::milliseconds(static_cast<int>(o_.barrier_timeout_s * 1000));
    while (to_vehicle && !wait_for_readers(to_vehicle, 1, std::chrono::milliseconds(100))) {
      if (stop_ || finished_ || std::chrono::steady_clock::now() >= until) {
        write_channel();
        if (finished_) {
          std::fprintf(stderr, "seal-rsu: the run ended; no vehicle read from the RSU\n");
          return 0;
        }
        std::fprintf(stderr, "seal-rsu: no vehicle within %.0f s\n", o_.barrier_timeout_s);
        return stop_ ? 130 : 6;
      }
    }
    if (cpm_w_)
      onboard_->make_reader(idl::topics::kRsuPerception,
                            dds::TypeSupport(new idl::CooperativePerceptionPubSubType()),
                            idl::QosPreset{idl::TopicKind::kReliable, 8}, &cpm_listener_);
    raw_r_ = onboard_->make_reader(idl::topics::kRsuCameraRaw,
                                   dds::TypeSupport(new idl::CameraFramePubSubType()),
                                   idl::QosPreset{idl::TopicKind::kReliable, 8}, &raw_listener_);
    bool world_seen = false;
    int sent = 0;
    while (!stop_) {
      if (std::optional<idl::CameraFrame> f = queue_.take()) {
        send(std::move(*f));
        ++sent;
        continue;
      }
      const bool writer = has_writer(raw_r_);
      world_seen = world_seen || writer;
      if (finished_ || (world_seen && !writer)) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the last frame leaves
    write_channel();
    if (recorder_) recorder_->close();
    std::fprintf(
        stderr,
        "seal-rsu: %d frames sent (%s), %d skipped, %d object lists sent (%d made absurd)\n", sent,
        encoding_name(c_.rsu.encoding), queue_.skipped(), cpm_sent_.load(), absurd_sent_.load());
    return stop_ ? 130 : 0;
  }

 private:
  // The world's raw image encoded as the scenario's RSU sends it; stamp and tick unchanged.
  void send(idl::CameraFrame&& raw) {
    if (c_.rsu.encoding == RsuEncoding::kNone) return;
    const seal::scenarios::RgbImage img{static_cast<int>(raw.width()),
                                        static_cast<int>(raw.height()), std::move(raw.data())};
    idl::CameraFrame out;
    out.header(raw.header());
    out.header().frame_id("rsu0/camera");
    out.sequence_id(raw.sequence_id());
    out.frame_index(raw.frame_index());
    encode_camera_image(c_, img, out);
    idl::seal(out);
    const std::int64_t sent_ns = host_now_ns();
    if (camera_w_->write(&out) && recorder_)
      recorder_->record<idl::CameraFramePubSubType>(idl::topics::kInfraCamera, out, sent_ns);
  }

  void write_channel() {
    if (v2x_.shim)
      seal::common::write_file_atomic(o_.run_dir / "channel-rsu.json",
                                      v2x_.shim->stats().to_json());
  }

  const ScenarioConfig& c_;
  const RsuOptions& o_;
  const std::atomic<bool>& stop_;
  std::unique_ptr<Recorder> recorder_;  // before the listeners that use it: destroyed after them
  Latest<idl::CameraFrame> queue_;
  std::atomic<bool> finished_{false};
  Listener<idl::CameraFrame> raw_listener_{
      [this](idl::CameraFrame&& f) { queue_.push(std::move(f)); }};
  // The object list goes out as it comes in (a few hundred bytes: no encoding work).
  Listener<idl::CooperativePerception> cpm_listener_{[this](idl::CooperativePerception&& m) {
    m.header().frame_id("rsu0/perception");
    const int every = c_.faults.absurd_object_lists_every;
    if (every > 0 && (cpm_sent_ + 1) % every == 0) make_absurd(m, absurd_sent_++);
    idl::seal(m);
    const std::int64_t sent_ns = host_now_ns();
    if (cpm_w_->write(&m) && recorder_)
      recorder_->record<idl::CooperativePerceptionPubSubType>(idl::topics::kInfraPerception, m,
                                                              sent_ns);
    ++cpm_sent_;
  }};
  Listener<idl::RunControl> control_listener_{[this](idl::RunControl&& m) {
    if (m.command() == static_cast<unsigned char>(idl::RunCommand::kFinished)) finished_ = true;
  }};
  AgentParticipant v2x_;
  std::unique_ptr<Participant> onboard_;
  dds::DataWriter* camera_w_ = nullptr;
  dds::DataWriter* cpm_w_ = nullptr;
  std::atomic<int> cpm_sent_{0};
  std::atomic<int> absurd_sent_{0};  // faults.absurd_object_lists_every
  dds::DataReader* control_r_ = nullptr;
  dds::DataReader* raw_r_ = nullptr;
};

}  // namespace

int run_closed_loop_rsu(const ScenarioConfig& config, const RsuOptions& options,
                        const std::atomic<bool>& stop) {
  Rsu r(config, options, stop);
  return r.run();
}

}  // namespace seal::agents
