// The pure link model: given (arrival time, datagram size) a Link answers "deliver at t (maybe
// twice, maybe with a flipped bit)" or "dropped because ...". No DDS, no clock, no threads:
// time is an argument (nanoseconds on any monotonic axis), randomness an injected
// UniformSource. Stages, in order, each a no-op unless configured:
//   1. wire size: datagram + overhead per frame (frames = ceil(size / mtu) when mtu is set);
//      then partitions: inside one of the profile's outages (LinkInputs::scenario_s) the
//      datagram is dropped, before any draw;
//   2. own rate stage: token bucket (rate, burst) feeding a drop-tail FIFO (bytes, packets);
//   3. shared medium (SharedMedium, MOSAIC region capacity), same mechanics;
//   4. channel loss per frame and attempt: distance-PRR draw, then the loss model's draws;
//      a frame that fails all 1 + max_retries attempts drops the datagram;
//   5. duplicate draw, corrupt draw (+ bit-index draw), reorder draw (netem gap logic);
//   6. propagation delay draw (skipped when reordered), plus one per retry used; the duplicate
//      copy draws its own delay. Deliver time = end of serialisation + propagation delay.
// Uniform draws happen exactly in this order, so tests can script them (see random.hpp).
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "seal/channel/channel_stats.hpp"
#include "seal/channel/link_profile.hpp"
#include "seal/channel/random.hpp"

namespace seal::channel {

using Nanos = std::int64_t;

struct WireSize {
  std::uint32_t frames = 1;
  std::uint64_t wire_bytes = 0;  // datagram + frames * overhead
};
// Frames and wire bytes of a datagram under a rate config.
[[nodiscard]] WireSize wire_size(const RateConfig& rate, std::uint64_t datagram_bytes);

// Token bucket + drop-tail FIFO over virtual time. A datagram of B wire bytes arriving at t
// starts serialising at s = max(t, end of the previous one); with T tokens available at s
// (T <= burst) it finishes at s when T >= B, else at s + (B - T) / rate. Backlog = datagrams
// whose finish is after the arrival time. rate_bps = 0: no limit (finish = arrival).
// queue_packets counts link frames (a datagram of F frames, see wire_size, takes F places), as a
// device's txqueuelen counts the IP fragments of a large UDP datagram; queue_bytes counts wire
// bytes.
// Arrival times before the previous arrival are clamped to it (monotone virtual time).
class RateQueue {
 public:
  RateQueue(double rate_bps, std::uint64_t burst_bytes, std::uint64_t queue_bytes,
            std::uint32_t queue_packets);
  struct Slot {
    Nanos start_ns;
    Nanos finish_ns;
  };
  // Admits the datagram (`frames` link frames) or returns nullopt when a FIFO limit would be
  // exceeded.
  std::optional<Slot> offer(Nanos now_ns, std::uint64_t wire_bytes, std::uint32_t frames = 1);
  // Backlog at `now_ns` (after releasing finished datagrams).
  [[nodiscard]] std::uint64_t backlog_bytes(Nanos now_ns);
  [[nodiscard]] std::size_t backlog_packets(Nanos now_ns);  // in link frames

 private:
  void release(double now);
  double bytes_per_ns_;
  double burst_;
  std::uint64_t queue_bytes_;
  std::uint32_t queue_packets_;
  double tokens_;
  double tokens_at_ = 0.0;  // virtual time of tokens_
  double free_at_ = 0.0;    // end of the last serialisation
  double last_arrival_ = 0.0;
  struct Inflight {
    double finish;
    std::uint64_t bytes;
    std::uint32_t frames;
  };
  std::deque<Inflight> inflight_;
  std::uint64_t backlog_ = 0;
  std::uint64_t backlog_frames_ = 0;
};

// A capacity shared by several links (thread-safe).
class SharedMedium {
 public:
  explicit SharedMedium(const MediumConfig& config);
  std::optional<RateQueue::Slot> offer(Nanos now_ns, std::uint64_t wire_bytes);
  [[nodiscard]] const std::string& name() const { return name_; }

 private:
  std::string name_;
  std::mutex mutex_;
  RateQueue queue_;
};

// Propagation delay sampler (DelayConfig semantics; one correlated uniform per draw).
class DelaySampler {
 public:
  explicit DelaySampler(const DelayConfig& config);
  // True when every draw is zero (no uniform is consumed then).
  [[nodiscard]] bool is_zero() const { return zero_; }
  // Draws one delay [ns]. speed_mps < 0 means unknown (no speed penalty).
  Nanos sample(UniformSource& source, double speed_mps = -1.0);
  // Delay [ms] for a given (already correlated) uniform u, without speed penalty.
  [[nodiscard]] double delay_ms_at(double u) const;

 private:
  DelayConfig config_;
  CorrelatedUniform uniform_;
  bool zero_;
};

// Channel loss process (LossConfig semantics, netem draw order). Stateful.
class LossProcess {
 public:
  explicit LossProcess(const LossConfig& config);
  // Draws the fate of one frame: true = lost. kNone draws nothing.
  bool lost(UniformSource& source);
  // Current state for the Markov models (1-based as in netem; 1 = good for Gilbert-Elliott,
  // 2 = bad), 0 for memoryless models.
  [[nodiscard]] int state() const { return state_; }
  // Long-run frame loss probability (stationary distribution), ignoring Bernoulli correlation.
  [[nodiscard]] double stationary_loss() const;

 private:
  LossConfig config_;
  CorrelatedUniform uniform_;
  int state_ = 0;
};

// PRR at a distance [m] by linear interpolation (1.0 when the curve is empty).
[[nodiscard]] double prr_at(const PrrCurve& curve, double distance_m);

// Per-datagram inputs that come from the scenario.
struct LinkInputs {
  double distance_m = 0.0;   // sender-receiver distance for the PRR curve
  double speed_mps = -1.0;   // node speed for the delay speed penalty; < 0 = unknown
  double scenario_s = -1.0;  // the run's scenario time [s] (outages); < 0 = not known yet
};

struct Delivery {
  Nanos at_ns = 0;         // delivery time
  Nanos queue_ns = 0;      // waiting before serialisation (own + medium)
  bool duplicate = false;  // the extra netem copy
  bool corrupt = false;
  std::uint64_t corrupt_bit = 0;  // bit index into the datagram (bit 0 = LSB of byte 0)
};

struct Verdict {
  bool delivered = false;
  DropCause cause = DropCause::kQueueFull;  // meaningful when !delivered
  std::uint32_t count = 0;                  // deliveries used (1 or 2)
  std::array<Delivery, 2> deliveries{};
  std::uint64_t wire_bytes = 0;
};

// One direction of one link. Not thread-safe: the owner serialises calls.
class Link {
 public:
  Link(LinkProfile profile, std::unique_ptr<UniformSource> source,
       std::shared_ptr<SharedMedium> medium = nullptr);

  // Decides the fate of a datagram of `bytes` arriving at `now_ns`; updates counters
  // (offered, dropped, duplicated, corrupted, reordered, queue-delay histogram). Delivered
  // counters are updated by note_delivered() when the datagram is actually handed on.
  Verdict offer(Nanos now_ns, std::uint64_t bytes, const LinkInputs& inputs = {});
  // Records a completed delivery (bytes, wire bytes, total delay).
  void note_delivered(std::uint64_t bytes, std::uint64_t wire_bytes, Nanos total_delay_ns);
  // Records a scheduled delivery that was abandoned (transport shutdown / channel closed).
  void note_dropped(DropCause cause, std::uint64_t bytes);

  [[nodiscard]] const LinkProfile& profile() const { return profile_; }
  [[nodiscard]] const LinkCounters& counters() const { return counters_; }
  [[nodiscard]] bool is_ideal() const { return ideal_; }

 private:
  LinkProfile profile_;
  std::unique_ptr<UniformSource> source_;
  std::shared_ptr<SharedMedium> medium_;
  RateQueue rate_;
  DelaySampler delay_;
  LossProcess loss_;
  CorrelatedUniform dup_u_, corrupt_u_, reorder_u_;
  std::uint32_t reorder_counter_ = 0;
  bool ideal_;
  LinkCounters counters_;
};

}  // namespace seal::channel
