// What the vehicle has received from the RSU, and which of it a planning tick uses.
//
// The DDS listeners add every infrastructure sample (camera frame, visual tokens, scene
// descriptor) and every RunControl message of the RSU; the planning loop asks, once per tick,
// for the data of that tick (staleness policy). Kept apart from the vehicle agent so that the
// selection rules can be tested on hand-made samples, without DDS or a model.
//
// Selection for tick k at scenario time T (InfraInbox::choose):
//   * with `wait` set, first wait (up to the given wall time) until tick k's data is complete:
//     its frame or tokens and, when the RSU sends descriptors, its descriptor (they travel as
//     separate samples); a descriptor-only RSU completes a tick with its descriptor;
//   * then take the newest frame (image encodings) or tokens (token encodings) whose index is
//     not above k, if its capture time is no more than `staleness_ns` before T; an older one is
//     never taken, even when it is the only one;
//   * the descriptor is the chosen frame's own, else the newest fresh one by the same rule.
// Thread-safety: every member may be called from any thread.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>

#include "seal/agents/run.hpp"
#include "seal/idl/topics.hpp"
#include "seal/scenarios/image_io.hpp"

namespace seal::agents {

// When and how big an infrastructure sample arrived.
struct ReceivedStamp {
  std::int64_t capture_ns = 0;       // scenario time of capture (the sample's header stamp)
  std::int64_t receive_wall_ns = 0;  // wall time the listener saw it
  std::size_t serialized_bytes = 0;  // CDR size
};

template <class T>
struct Received : ReceivedStamp {
  T sample;
};
using ReceivedFrame = Received<idl::CameraFrame>;
using ReceivedTokens = Received<idl::VisualTokens>;
using ReceivedDescriptor = Received<idl::SceneDescriptor>;

// What the RSU sends, seen from the vehicle (derived from the scenario).
struct InfraRule {
  bool use_infra = true;      // false: never use infrastructure data (no RSU, vehicle-only, none)
  bool wants_image = false;   // the RSU sends camera frames
  bool wants_tokens = false;  // the RSU sends visual tokens
  bool descriptors = true;    // the RSU sends a descriptor with each frame / tokens
  double staleness_ns = 500e6;
  [[nodiscard]] static InfraRule from(const ScenarioConfig& config);
};

// The infrastructure data one tick uses (copies: the inbox may drop them meanwhile).
struct InfraChoice {
  std::optional<ReceivedFrame> frame;
  std::optional<ReceivedTokens> tokens;
  std::optional<ReceivedDescriptor> descriptor;
  // The sample whose age and latency count: the frame, else the tokens, else (descriptor-only
  // RSU) the descriptor; null when nothing fresh was chosen.
  [[nodiscard]] const ReceivedStamp* counted(const InfraRule& rule) const;
  // Tick index of the counted sample; -1 when none.
  [[nodiscard]] long index(const InfraRule& rule) const;
};

class InfraInbox {
 public:
  // Samples whose checksum does not match (seal/idl/integrity.hpp), and frames and tokens whose
  // data exceed `max_sample_bytes`, are counted and dropped; each kind keeps its newest `keep`
  // entries (memory stays bounded).
  explicit InfraInbox(std::size_t max_sample_bytes = 64u << 20, std::size_t keep = 64);

  void add_frame(idl::CameraFrame&& frame, std::int64_t receive_wall_ns);
  void add_tokens(idl::VisualTokens&& tokens, std::int64_t receive_wall_ns);
  void add_descriptor(idl::SceneDescriptor&& descriptor, std::int64_t receive_wall_ns);
  // START (its stamp is the wall time of scenario time 0) and FINISHED from the RSU; messages
  // of other agents, and damaged ones (checksum), are ignored.
  void add_control(const idl::RunControl& message);

  // Counts the serialized bytes of infrastructure samples received while on (the measurement
  // window of bps_payload).
  void set_counting(bool on);

  // Waits until START arrived, `stop` is set or `timeout_s` passed; START's t0 if it came.
  [[nodiscard]] std::optional<std::int64_t> wait_for_start(double timeout_s,
                                                           const std::atomic<bool>& stop);

  // The data of tick `k` at scenario time `tick_ns` (rules at the top of this file). With
  // `wait_until_wall_ns`, waits on `clock` until then (or `stop`) for tick k to be complete.
  [[nodiscard]] InfraChoice choose(std::size_t k, std::int64_t tick_ns, const InfraRule& rule,
                                   std::optional<std::int64_t> wait_until_wall_ns,
                                   const Clock& clock, const std::atomic<bool>& stop);

  [[nodiscard]] std::uint64_t payload_bytes() const;
  [[nodiscard]] std::uint64_t oversized() const;
  [[nodiscard]] std::uint64_t corrupt() const;
  [[nodiscard]] bool rsu_finished() const;

 private:
  template <class T>
  void add(std::map<std::uint32_t, Received<T>>& map, T&& sample, std::int64_t receive_wall_ns);
  [[nodiscard]] bool has_tick(std::uint32_t k, const InfraRule& rule) const;

  const std::size_t max_sample_bytes_;
  const std::size_t keep_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::uint32_t, ReceivedFrame> frames_;
  std::map<std::uint32_t, ReceivedTokens> tokens_;
  std::map<std::uint32_t, ReceivedDescriptor> descriptors_;
  std::uint64_t payload_bytes_ = 0;
  std::uint64_t oversized_ = 0;
  std::uint64_t corrupt_ = 0;
  bool counting_ = false;
  bool rsu_finished_ = false;
  std::optional<std::int64_t> start_t0_;
};

// Decodes an infrastructure CameraFrame (jpeg / png through decode_rgb, as seal-eval reads
// stored frames; raw rgb8 resized with INTER_AREA) to w x h in `out`. Returns "" or the reason:
// infra_decode_error, infra_raw_size_mismatch, infra_unknown_encoding.
[[nodiscard]] std::string decode_infra_frame(const idl::CameraFrame& f, int w, int h,
                                             seal::scenarios::RgbImage& out);

}  // namespace seal::agents
