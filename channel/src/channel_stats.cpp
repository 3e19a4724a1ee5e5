#include "seal/channel/channel_stats.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <nlohmann/json.hpp>

namespace seal::channel {

const char* to_string(DropCause cause) {
  switch (cause) {
    case DropCause::kQueueFull: return "queue_full";
    case DropCause::kMediumFull: return "medium_full";
    case DropCause::kLoss: return "loss";
    case DropCause::kDistance: return "distance";
    case DropCause::kShutdown: return "shutdown";
    case DropCause::kOutage: return "outage";
  }
  return "unknown";
}

Histogram::Histogram() : buckets_(1 + kSub * kOctaves, 0) {}

std::size_t Histogram::index(std::int64_t ns) {
  if (ns < 1000) return 0;
  const auto us = static_cast<std::uint64_t>(ns / 1000);  // >= 1
  const int octave = 63 - std::countl_zero(us);           // floor(log2(us))
  if (octave >= kOctaves) return static_cast<std::size_t>(kSub * kOctaves);
  // Position inside [2^octave, 2^(octave+1)) with ns resolution.
  const double base = std::ldexp(1.0, octave) * 1000.0;
  const int sub =
      std::min(kSub - 1, static_cast<int>((static_cast<double>(ns) - base) / base * kSub));
  return 1 + static_cast<std::size_t>(octave * kSub + sub);
}

double Histogram::lower_edge(std::size_t i) {
  if (i == 0) return 0.0;
  const std::size_t k = i - 1;
  const int octave = static_cast<int>(k / kSub);
  const int sub = static_cast<int>(k % kSub);
  const double base = std::ldexp(1.0, octave) * 1000.0;
  return base + base * sub / kSub;
}

double Histogram::upper_edge(std::size_t i) {
  if (i == 0) return 1000.0;
  return lower_edge(i) + std::ldexp(1.0, static_cast<int>((i - 1) / kSub)) * 1000.0 / kSub;
}

void Histogram::record(std::int64_t ns) {
  ns = std::max<std::int64_t>(ns, 0);
  ++buckets_[std::min(index(ns), buckets_.size() - 1)];
  ++count_;
  sum_ns_ += static_cast<double>(ns);
  max_ns_ = std::max(max_ns_, ns);
}

double Histogram::quantile_ns(double q) const {
  if (count_ == 0) return 0.0;
  q = std::clamp(q, 0.0, 1.0);
  const double target = q * static_cast<double>(count_);
  double seen = 0.0;
  for (std::size_t i = 0; i < buckets_.size(); ++i) {
    const double c = static_cast<double>(buckets_[i]);
    if (c == 0.0) continue;
    if (seen + c >= target) {
      const double frac = (target - seen) / c;
      const double lo = lower_edge(i);
      const double hi = std::min(upper_edge(i), static_cast<double>(max_ns_));
      return std::max(lo, std::min(hi, lo + frac * (upper_edge(i) - lo)));
    }
    seen += c;
  }
  return static_cast<double>(max_ns_);
}

void Histogram::merge(const Histogram& other) {
  for (std::size_t i = 0; i < buckets_.size(); ++i) buckets_[i] += other.buckets_[i];
  count_ += other.count_;
  sum_ns_ += other.sum_ns_;
  max_ns_ = std::max(max_ns_, other.max_ns_);
}

std::uint64_t LinkCounters::dropped_total() const {
  std::uint64_t t = 0;
  for (auto d : dropped_datagrams) t += d;
  return t;
}

namespace {
nlohmann::json hist_json(const Histogram& h) {
  return {{"count", h.count()},
          {"mean", h.mean_ns() / 1e6},
          {"p50", h.quantile_ns(0.50) / 1e6},
          {"p95", h.quantile_ns(0.95) / 1e6},
          {"p99", h.quantile_ns(0.99) / 1e6},
          {"max", static_cast<double>(h.max_ns()) / 1e6}};
}
}  // namespace

std::string ChannelStats::to_json(int indent) const {
  nlohmann::json links_json = nlohmann::json::array();
  for (const auto& l : links) {
    const auto& c = l.counters;
    nlohmann::json dropped = nlohmann::json::object();
    for (std::size_t i = 0; i < kDropCauseCount; ++i) {
      dropped[to_string(static_cast<DropCause>(i))] = {{"datagrams", c.dropped_datagrams[i]},
                                                       {"bytes", c.dropped_bytes[i]}};
    }
    links_json.push_back(
        {{"link", l.link},
         {"profile", l.profile},
         {"offered", {{"datagrams", c.offered_datagrams}, {"bytes", c.offered_bytes}}},
         {"delivered",
          {{"datagrams", c.delivered_datagrams},
           {"bytes", c.delivered_bytes},
           {"wire_bytes", c.delivered_wire_bytes}}},
         {"duplicated", c.duplicated},
         {"corrupted", c.corrupted},
         {"reordered", c.reordered},
         {"retried_frames", c.retried_frames},
         {"dropped", dropped},
         {"queue_delay_ms", hist_json(c.queue_delay)},
         {"total_delay_ms", hist_json(c.total_delay)}});
  }
  return nlohmann::json{{"links", links_json}, {"worker_lateness_ms", hist_json(worker_lateness)}}
      .dump(indent);
}

}  // namespace seal::channel
