#include "seal/channel/link_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace seal::channel {

WireSize wire_size(const RateConfig& rate, std::uint64_t datagram_bytes) {
  WireSize w;
  if (rate.mtu_bytes > 0 && datagram_bytes > rate.mtu_bytes) {
    w.frames = static_cast<std::uint32_t>((datagram_bytes + rate.mtu_bytes - 1) / rate.mtu_bytes);
  }
  w.wire_bytes = datagram_bytes + static_cast<std::uint64_t>(w.frames) * rate.overhead_bytes;
  return w;
}

// ---------------------------------------------------------------------------------------------
RateQueue::RateQueue(double rate_bps, std::uint64_t burst_bytes, std::uint64_t queue_bytes,
                     std::uint32_t queue_packets)
    : bytes_per_ns_(rate_bps / 8.0 / 1e9),
      burst_(static_cast<double>(burst_bytes)),
      queue_bytes_(queue_bytes),
      queue_packets_(queue_packets),
      tokens_(static_cast<double>(burst_bytes)) {}

void RateQueue::release(double now) {
  while (!inflight_.empty() && inflight_.front().finish <= now) {
    backlog_ -= inflight_.front().bytes;
    backlog_frames_ -= inflight_.front().frames;
    inflight_.pop_front();
  }
}

std::optional<RateQueue::Slot> RateQueue::offer(Nanos now_ns, std::uint64_t wire_bytes,
                                                std::uint32_t frames) {
  double now = std::max(static_cast<double>(now_ns), last_arrival_);
  last_arrival_ = now;
  if (bytes_per_ns_ <= 0.0) {
    return Slot{static_cast<Nanos>(now), static_cast<Nanos>(now)};
  }
  release(now);
  if (queue_packets_ != 0 && backlog_frames_ + frames > queue_packets_) return std::nullopt;
  if (queue_bytes_ != 0 && backlog_ + wire_bytes > queue_bytes_) return std::nullopt;
  const double start = std::max(now, free_at_);
  double tokens = std::min(burst_, tokens_ + (start - tokens_at_) * bytes_per_ns_);
  const auto b = static_cast<double>(wire_bytes);
  double finish;
  if (tokens >= b) {
    finish = start;
    tokens -= b;
  } else {
    finish = start + (b - tokens) / bytes_per_ns_;
    tokens = 0.0;
  }
  tokens_ = tokens;
  tokens_at_ = finish;
  free_at_ = finish;
  inflight_.push_back({finish, wire_bytes, frames});
  backlog_ += wire_bytes;
  backlog_frames_ += frames;
  return Slot{static_cast<Nanos>(std::llround(start)), static_cast<Nanos>(std::llround(finish))};
}

std::uint64_t RateQueue::backlog_bytes(Nanos now_ns) {
  release(static_cast<double>(now_ns));
  return backlog_;
}

std::size_t RateQueue::backlog_packets(Nanos now_ns) {
  release(static_cast<double>(now_ns));
  return backlog_frames_;
}

// ---------------------------------------------------------------------------------------------
SharedMedium::SharedMedium(const MediumConfig& config)
    : name_(config.name), queue_(config.rate_bps, 0, config.queue_bytes, 0) {
  if (!(config.rate_bps > 0.0)) {
    throw ProfileError(
        "<code>", 0, 0, "medium.rate_bps",
        "a shared medium needs rate_bps > 0 (got " + std::to_string(config.rate_bps) + ")");
  }
}

std::optional<RateQueue::Slot> SharedMedium::offer(Nanos now_ns, std::uint64_t wire_bytes) {
  std::lock_guard<std::mutex> lock(mutex_);
  return queue_.offer(now_ns, wire_bytes);
}

// ---------------------------------------------------------------------------------------------
namespace {

constexpr double kParetoAlpha = 3.0;
// Pareto(xm = 1, alpha = 3): mean 1.5, sd sqrt(3)/2.
double pareto_standard(double u) {
  const double x = std::pow(1.0 - std::min(u, 1.0 - 1e-16), -1.0 / kParetoAlpha);
  return (x - 1.5) / (std::sqrt(3.0) / 2.0);
}

double paretonormal_raw(double u) { return 0.25 * pareto_standard(u) + 0.75 * normal_quantile(u); }

// Standard deviation of the comonotone 25/75 mix, computed once by midpoint integration.
double paretonormal_sd() {
  static const double sd = [] {
    constexpr int kN = 200000;
    double s1 = 0.0, s2 = 0.0;
    for (int i = 0; i < kN; ++i) {
      const double v = paretonormal_raw((i + 0.5) / kN);
      s1 += v;
      s2 += v * v;
    }
    const double mean = s1 / kN;
    return std::sqrt(s2 / kN - mean * mean);
  }();
  return sd;
}

bool delay_is_zero(const DelayConfig& c) {
  if (c.distribution == DelayDistribution::kGamma) return c.delay_ms == 0.0 && c.expected_ms == 0.0;
  return c.delay_ms == 0.0 && c.jitter_ms == 0.0;
}

bool delay_is_random(const DelayConfig& c) {
  if (c.distribution == DelayDistribution::kGamma) return c.expected_ms > c.delay_ms;
  return c.jitter_ms > 0.0;
}

}  // namespace

DelaySampler::DelaySampler(const DelayConfig& config)
    : config_(config), uniform_(config.correlation), zero_(delay_is_zero(config)) {}

double DelaySampler::delay_ms_at(double u) const {
  const auto& c = config_;
  double ms = c.delay_ms;
  switch (c.distribution) {
    case DelayDistribution::kUniform: ms += c.jitter_ms * (2.0 * u - 1.0); break;
    case DelayDistribution::kNormal: ms += c.jitter_ms * normal_quantile(u); break;
    case DelayDistribution::kPareto: ms += c.jitter_ms * pareto_standard(u); break;
    case DelayDistribution::kParetoNormal:
      ms += c.jitter_ms * (paretonormal_raw(u) / paretonormal_sd());
      break;
    case DelayDistribution::kGamma:
      ms += (c.expected_ms - c.delay_ms) * gamma2_quantile(u) / 2.0;
      break;
  }
  return std::max(0.0, ms);
}

Nanos DelaySampler::sample(UniformSource& source, double speed_mps) {
  if (zero_) return 0;
  double ms = delay_is_random(config_) ? delay_ms_at(uniform_.next(source)) : config_.delay_ms;
  if (config_.speed_penalty && speed_mps >= 0.0) {
    const double v = speed_mps * 3.6;
    ms *= std::max(1.0, config_.speed_a + config_.speed_b * v + config_.speed_c * v * v);
  }
  // fmin also maps a NaN (from absurd speed terms) to the bound rather than to an undefined cast.
  return static_cast<Nanos>(std::llround(std::fmin(ms, kMaxDrawnDelayMs) * 1e6));
}

// ---------------------------------------------------------------------------------------------
LossProcess::LossProcess(const LossConfig& config)
    : config_(config),
      uniform_(config.model == LossModel::kBernoulli ? config.correlation : 0.0),
      state_(config.model == LossModel::kGilbertElliott || config.model == LossModel::kMarkov4
                 ? 1
                 : 0) {}

bool LossProcess::lost(UniformSource& source) {
  const auto& c = config_;
  switch (c.model) {
    case LossModel::kNone: return false;
    case LossModel::kBernoulli: return uniform_.next(source) < c.probability;
    case LossModel::kGilbertElliott: {
      const double u_transition = source.next();
      const double u_loss = source.next();
      if (state_ == 1) {
        if (u_transition < c.p) state_ = 2;
        return u_loss < c.loss_good;
      }
      if (u_transition < c.r) state_ = 1;
      return u_loss < c.loss_bad;
    }
    case LossModel::kMarkov4: {
      const double u = source.next();
      switch (state_) {
        case 1:
          if (u < c.p14) {
            state_ = 4;
            return true;
          }
          if (u < c.p14 + c.p13) {
            state_ = 3;
            return true;
          }
          return false;
        case 2:
          if (u < c.p23) {
            state_ = 3;
            return true;
          }
          return false;
        case 3:
          if (u < c.p32) {
            state_ = 2;
            return false;
          }
          if (u < c.p32 + c.p31) {
            state_ = 1;
            return false;
          }
          return true;
        default:  // 4: isolated loss, always back to 1
          state_ = 1;
          return false;
      }
    }
  }
  return false;
}

double LossProcess::stationary_loss() const {
  const auto& c = config_;
  switch (c.model) {
    case LossModel::kNone: return 0.0;
    case LossModel::kBernoulli: return c.probability;
    case LossModel::kGilbertElliott: {
      if (c.p + c.r <= 0.0) return c.loss_good;
      const double pi_bad = c.p / (c.p + c.r);
      return (1.0 - pi_bad) * c.loss_good + pi_bad * c.loss_bad;
    }
    case LossModel::kMarkov4: {
      // Power iteration on the 4-state chain; loss = P(state 3) + P(state 4).
      std::array<double, 4> pi{1.0, 0.0, 0.0, 0.0};
      for (int it = 0; it < 200000; ++it) {
        std::array<double, 4> n{};
        n[3] += pi[0] * c.p14;
        n[2] += pi[0] * c.p13;
        n[0] += pi[0] * (1.0 - c.p13 - c.p14);
        n[2] += pi[1] * c.p23;
        n[1] += pi[1] * (1.0 - c.p23);
        n[1] += pi[2] * c.p32;
        n[0] += pi[2] * c.p31;
        n[2] += pi[2] * (1.0 - c.p31 - c.p32);
        n[0] += pi[3];
        double diff = 0.0;
        for (int i = 0; i < 4; ++i) diff += std::fabs(n[i] - pi[i]);
        // Average consecutive iterates: converges for the periodic chains too.
        for (int i = 0; i < 4; ++i) pi[i] = 0.5 * (pi[i] + n[i]);
        if (diff < 1e-15) break;
      }
      return pi[2] + pi[3];
    }
  }
  return 0.0;
}

double prr_at(const PrrCurve& curve, double distance_m) {
  const auto& p = curve.points;
  if (p.empty()) return 1.0;
  if (distance_m <= p.front().first) return p.front().second;
  if (distance_m >= p.back().first) return p.back().second;
  const auto it = std::upper_bound(p.begin(), p.end(), distance_m,
                                   [](double d, const auto& pt) { return d < pt.first; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double t = (distance_m - a.first) / (b.first - a.first);
  return a.second + t * (b.second - a.second);
}

// ---------------------------------------------------------------------------------------------
Link::Link(LinkProfile profile, std::unique_ptr<UniformSource> source,
           std::shared_ptr<SharedMedium> medium)
    : profile_(std::move(profile)),
      source_(std::move(source)),
      medium_(std::move(medium)),
      rate_(profile_.rate.rate_bps, profile_.rate.burst_bytes, profile_.rate.queue_bytes,
            profile_.rate.queue_packets),
      delay_(profile_.delay),
      loss_(profile_.loss),
      dup_u_(profile_.duplicate.correlation),
      corrupt_u_(profile_.corrupt.correlation),
      reorder_u_(profile_.reorder.correlation),
      ideal_(profile_.is_ideal() && medium_ == nullptr) {
  validate(profile_, "profile '" + profile_.name + "'");
  if (!source_) throw std::invalid_argument("Link: a UniformSource is required");
}

Verdict Link::offer(Nanos now_ns, std::uint64_t bytes, const LinkInputs& inputs) {
  Verdict v;
  ++counters_.offered_datagrams;
  counters_.offered_bytes += bytes;
  const WireSize ws = wire_size(profile_.rate, bytes);
  v.wire_bytes = ws.wire_bytes;
  auto drop = [&](DropCause cause) {
    v.delivered = false;
    v.cause = cause;
    note_dropped(cause, bytes);
    return v;
  };
  if (ideal_) {
    v.delivered = true;
    v.count = 1;
    v.deliveries[0].at_ns = now_ns;
    counters_.queue_delay.record(0);
    return v;
  }

  // 1b. partitions: a link that is down accepts nothing.
  if (inputs.scenario_s >= 0.0) {
    for (const auto& o : profile_.outages)
      if (inputs.scenario_s >= o.start_s && inputs.scenario_s < o.end_s)
        return drop(DropCause::kOutage);
  }

  // 2-3. rate stage and shared medium.
  const auto slot = rate_.offer(now_ns, ws.wire_bytes, ws.frames);
  if (!slot) return drop(DropCause::kQueueFull);
  Nanos queue_ns = slot->start_ns - now_ns;
  Nanos finish = slot->finish_ns;
  if (medium_) {
    const auto m = medium_->offer(finish, ws.wire_bytes);
    if (!m) return drop(DropCause::kMediumFull);
    queue_ns += std::max<Nanos>(0, m->start_ns - finish);
    finish = m->finish_ns;
  }

  // 4. channel loss per frame and attempt.
  std::uint32_t retries_used = 0;
  const bool has_prr = !profile_.prr.points.empty();
  if (has_prr || profile_.loss.model != LossModel::kNone) {
    const double prr = has_prr ? prr_at(profile_.prr, inputs.distance_m) : 1.0;
    for (std::uint32_t f = 0; f < ws.frames; ++f) {
      bool ok = false;
      DropCause cause = DropCause::kLoss;
      for (std::uint32_t a = 0; a <= profile_.loss.max_retries; ++a) {
        if (a > 0) ++retries_used;
        bool lost = false;
        if (has_prr && source_->next() >= prr) {
          lost = true;
          cause = DropCause::kDistance;
        }
        if (loss_.lost(*source_) && !lost) {
          lost = true;
          cause = DropCause::kLoss;
        }
        if (!lost) {
          ok = true;
          break;
        }
      }
      if (!ok) {
        counters_.retried_frames += retries_used;
        return drop(cause);
      }
    }
  }

  // 5. duplicate, corrupt, reorder.
  bool duplicate = false;
  if (profile_.duplicate.probability > 0.0) {
    duplicate = dup_u_.next(*source_) < profile_.duplicate.probability;
  }
  bool corrupt = false;
  std::uint64_t corrupt_bit = 0;
  if (profile_.corrupt.probability > 0.0 && bytes > 0) {
    if (corrupt_u_.next(*source_) < profile_.corrupt.probability) {
      corrupt = true;
      corrupt_bit = std::min<std::uint64_t>(
          bytes * 8 - 1,
          static_cast<std::uint64_t>(source_->next() * static_cast<double>(bytes * 8)));
    }
  }
  bool reordered = false;
  if (profile_.reorder.probability > 0.0) {
    if (reorder_counter_ + 1 < profile_.reorder.gap) {
      ++reorder_counter_;
    } else if (reorder_u_.next(*source_) < profile_.reorder.probability) {
      reordered = true;
      reorder_counter_ = 0;
    } else {
      ++reorder_counter_;
    }
  }

  // 6. propagation delay (+ one per retry).
  Nanos prop = reordered ? 0 : delay_.sample(*source_, inputs.speed_mps);
  Nanos retry_extra = 0;
  for (std::uint32_t i = 0; i < retries_used; ++i)
    retry_extra += delay_.sample(*source_, inputs.speed_mps);

  v.delivered = true;
  v.count = 1;
  v.deliveries[0] = Delivery{finish + prop + retry_extra, queue_ns, false, corrupt, corrupt_bit};
  if (duplicate) {
    const Nanos prop2 = delay_.sample(*source_, inputs.speed_mps);
    v.deliveries[1] = Delivery{finish + prop2 + retry_extra, queue_ns, true, false, 0};
    v.count = 2;
    ++counters_.duplicated;
  }
  if (corrupt) ++counters_.corrupted;
  if (reordered) ++counters_.reordered;
  counters_.retried_frames += retries_used;
  counters_.queue_delay.record(queue_ns);
  return v;
}

void Link::note_delivered(std::uint64_t bytes, std::uint64_t wire_bytes, Nanos total_delay_ns) {
  ++counters_.delivered_datagrams;
  counters_.delivered_bytes += bytes;
  counters_.delivered_wire_bytes += wire_bytes;
  counters_.total_delay.record(total_delay_ns);
}

void Link::note_dropped(DropCause cause, std::uint64_t bytes) {
  const auto i = static_cast<std::size_t>(cause);
  ++counters_.dropped_datagrams[i];
  counters_.dropped_bytes[i] += bytes;
}

}  // namespace seal::channel
