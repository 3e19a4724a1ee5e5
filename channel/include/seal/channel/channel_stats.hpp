// Channel counters: what each link was offered, delivered and dropped (by cause), and
// histograms of queueing and total delay. Plain data, copied out as snapshots; no locking here
// (the owner of a LinkCounters serialises access).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace seal::channel {

// Why a datagram did not arrive.
enum class DropCause : std::uint8_t {
  kQueueFull = 0,   // own FIFO full (drop-tail)
  kMediumFull = 1,  // shared-medium FIFO full
  kLoss = 2,        // channel loss model (after retries)
  kDistance = 3,    // distance-PRR curve (after retries)
  kShutdown = 4,    // still scheduled when the transport or its channel closed
  kOutage = 5,      // offered during one of the profile's outages (link partition)
};
inline constexpr std::size_t kDropCauseCount = 6;
[[nodiscard]] const char* to_string(DropCause cause);

// Log-linear histogram of durations in nanoseconds: 16 sub-buckets per power of two from
// 1 us up (relative bucket width <= 6.25%), values below 1 us in bucket 0. record() is O(1).
class Histogram {
 public:
  Histogram();
  void record(std::int64_t ns);
  [[nodiscard]] std::uint64_t count() const { return count_; }
  [[nodiscard]] double mean_ns() const {
    return count_ ? sum_ns_ / static_cast<double>(count_) : 0.0;
  }
  [[nodiscard]] std::int64_t max_ns() const { return max_ns_; }
  // Quantile q in [0, 1], interpolated inside the bucket; 0 when empty.
  [[nodiscard]] double quantile_ns(double q) const;
  void merge(const Histogram& other);

 private:
  static constexpr int kSub = 16;
  static constexpr int kOctaves = 40;
  std::vector<std::uint64_t> buckets_;
  std::uint64_t count_ = 0;
  double sum_ns_ = 0.0;
  std::int64_t max_ns_ = 0;
  static std::size_t index(std::int64_t ns);
  static double lower_edge(std::size_t i);
  static double upper_edge(std::size_t i);
};

struct LinkCounters {
  std::uint64_t offered_datagrams = 0;
  std::uint64_t offered_bytes = 0;  // datagram bytes (RTPS message sizes)
  std::uint64_t delivered_datagrams = 0;
  std::uint64_t delivered_bytes = 0;
  std::uint64_t delivered_wire_bytes = 0;  // + per-frame overhead, as counted by the rate stage
  std::uint64_t duplicated = 0;            // extra copies created (also counted as delivered)
  std::uint64_t corrupted = 0;             // datagrams with a flipped bit
  std::uint64_t reordered = 0;             // datagrams that skipped the delay (netem reorder)
  std::uint64_t retried_frames = 0;        // frame retransmissions (loss.max_retries)
  std::array<std::uint64_t, kDropCauseCount> dropped_datagrams{};
  std::array<std::uint64_t, kDropCauseCount> dropped_bytes{};
  Histogram queue_delay;  // arrival -> start of serialisation
  Histogram total_delay;  // arrival -> delivery

  [[nodiscard]] std::uint64_t dropped_total() const;
};

// One link's counters at a point in time.
struct LinkStatsSnapshot {
  std::string link;     // e.g. "egress default", "egress 10.1.0.2:7411", "ingress"
  std::string profile;  // LinkProfile::name
  LinkCounters counters;
};

// All links of one shim (or several shims merged).
struct ChannelStats {
  std::vector<LinkStatsSnapshot> links;
  // How late the shim's worker handed scheduled datagrams on (now - due time); large values
  // mean the host did not schedule the worker in time (a loaded CPU), not a model effect.
  Histogram worker_lateness;
  // JSON object {"links": [{"link", "profile", "offered": {...}, "delivered": {...},
  // "dropped": {"queue_full": {"datagrams", "bytes"}, ...}, "queue_delay_ms": {"p50", "p95",
  // "p99", "mean", "max"}, "total_delay_ms": {...}}, ...], "worker_lateness_ms": {...}}.
  [[nodiscard]] std::string to_json(int indent = 2) const;
};

}  // namespace seal::channel
