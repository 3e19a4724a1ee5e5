// LinkProfile: the configuration of one impaired link (rate, queue, delay, loss, ...).
//
// A profile is plain data. It is read from YAML (parse_profile / load_profile_file; the format
// is schemas/link-profile.schema.json) or built in code; validate() checks every field and both
// paths throw ProfileError naming file, line, column and field. Every part is
// optional: a default-constructed LinkProfile is the ideal link (no rate limit, no delay, no
// loss). Units are in the field names: *_bps bits per second, *_bytes bytes, *_ms milliseconds,
// *_m metres; probabilities are in [0, 1].
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "seal/common/config.hpp"

namespace seal::channel {

// A configuration error: "file:line:col: field: message", the file "<code>" (or the caller's
// name) and line 0 for a profile built in code.
using ProfileError = seal::common::LocatedError;

// Serialisation rate and FIFO queue (token bucket + drop-tail).
struct RateConfig {
  double rate_bps = 0.0;          // [bit/s] link capacity; 0 = unlimited
  std::uint64_t burst_bytes = 0;  // [B] token-bucket depth; 0 = pure serialisation
  std::uint64_t queue_bytes = 0;  // [B] FIFO limit (wire bytes, incl. overhead); 0 = none
  std::uint32_t queue_packets =
      0;  // FIFO limit in link frames (ceil(datagram / mtu_bytes)); 0 = none
  std::uint32_t overhead_bytes = 28;  // [B] per frame (28 = UDP 8 + IPv4 20); counts on the wire
  std::uint32_t mtu_bytes = 0;        // [B] frame payload limit; 0 = one frame per datagram
};

enum class DelayDistribution { kUniform, kNormal, kPareto, kParetoNormal, kGamma };

// Propagation delay added after serialisation: delay_ms + jitter_ms * Z(u), Z by distribution:
//   uniform: 2u - 1 (so delay +- jitter), normal: Phi^-1(u),
//   pareto: standardised Pareto(alpha = 3) (mean 0, sd 1, heavy right tail),
//   paretonormal: 0.25 pareto + 0.75 normal quantile mix (netem's 25/75 mix), sd 1,
//   gamma: MOSAIC GammaRandomDelay, delay_ms + (expected_ms - delay_ms) * G(u) / 2 with
//          G ~ Gamma(shape 2, scale 1), so delay_ms is the minimum and expected_ms the mean
//          (jitter_ms unused).
// u is netem-correlated with the previous draw by `correlation`. Negative results clamp to 0.
// delay_ms, jitter_ms and expected_ms are at most kMaxDelayMs (validation refuses more); a drawn
// delay (heavy-tailed jitter and speed penalty included) is clamped to kMaxDrawnDelayMs, so that
// every delay fits the shim's int64 nanosecond clock.
inline constexpr double kMaxDelayMs = 3.6e6;        // 1 hour
inline constexpr double kMaxDrawnDelayMs = 8.64e7;  // 24 hours (8.64e13 ns)
struct DelayConfig {
  double delay_ms = 0.0;
  double jitter_ms = 0.0;
  DelayDistribution distribution = DelayDistribution::kUniform;
  double correlation = 0.0;  // [0, 1]
  double expected_ms = 0.0;  // gamma only: mean delay, >= delay_ms
  // Speed penalty factor max(1, a + b v + c v^2), v in km/h (MOSAIC GammaSpeedDelay uses
  // a = 1, b = -9.258e-4, c = 7.357e-5). Disabled unless speed_penalty is true; applied only
  // while the link knows the node's speed.
  bool speed_penalty = false;
  double speed_a = 1.0;
  double speed_b = -9.258e-4;
  double speed_c = 7.357e-5;
};

enum class LossModel { kNone, kBernoulli, kGilbertElliott, kMarkov4 };

// Channel loss per frame (after serialisation; a lost frame has used its air time).
//   bernoulli: lose with `probability`, netem-correlated by `correlation`.
//   gilbert_elliott: netem gemodel: p (good->bad), r (bad->good), loss_bad = 1-h (loss in bad),
//     loss_good = 1-k (loss in good).
//   markov4: netem 4-state model (1 good rx, 2 burst rx, 3 burst loss, 4 isolated loss) with
//     transition probabilities p13, p31, p32, p23, p14.
struct LossConfig {
  LossModel model = LossModel::kNone;
  double probability = 0.0;
  double correlation = 0.0;
  double p = 0.0, r = 1.0, loss_bad = 1.0, loss_good = 0.0;
  double p13 = 0.0, p31 = 1.0, p32 = 0.0, p23 = 1.0, p14 = 0.0;
  // MOSAIC transmission.maxRetries: a lost frame is retried up to max_retries times; each retry
  // adds one more independently drawn propagation delay.
  std::uint32_t max_retries = 0;
};

// Distance-dependent packet reception ratio: (distance_m, prr) points, distances strictly
// increasing, linearly interpolated, clamped at both ends. Empty = disabled.
struct PrrCurve {
  std::vector<std::pair<double, double>> points;
};

// netem duplicate / reorder / corrupt.
struct DuplicateConfig {
  double probability = 0.0;
  double correlation = 0.0;
};
// netem reorder: with `gap` g, after g - 1 normally delayed datagrams the next one skips the
// propagation delay with `probability`.
struct ReorderConfig {
  double probability = 0.0;
  double correlation = 0.0;
  std::uint32_t gap = 1;
};
// Flip one uniformly chosen bit of the datagram with `probability`.
struct CorruptConfig {
  double probability = 0.0;
  double correlation = 0.0;
};

// A shared medium (MOSAIC region capacity): links of one ShimTransport whose profiles name the
// same medium draw on one capacity, after their own rate stage.
struct MediumConfig {
  std::string name;               // empty = no shared medium
  double rate_bps = 0.0;          // [bit/s] > 0 when name is set
  std::uint64_t queue_bytes = 0;  // [B] 0 = none
};

// A link partition: from start_s to end_s of scenario time (seconds after the run's scenario
// time 0, on the agents' shared wall clock) the link delivers nothing; before the run's clock is
// known (discovery, start barrier) outages do not apply.
inline constexpr double kMaxOutageS = 8.64e7;  // 1000 days
struct Outage {
  double start_s = 0.0;
  double end_s = 0.0;
};

struct LinkProfile {
  std::string name = "ideal";
  std::string description;
  std::vector<std::string> sources;  // citations for the numbers
  RateConfig rate;
  DelayConfig delay;
  LossConfig loss;
  PrrCurve prr;
  DuplicateConfig duplicate;
  ReorderConfig reorder;
  CorruptConfig corrupt;
  MediumConfig medium;
  std::vector<Outage> outages;  // in any order; may overlap

  // True when every stage is a no-op (datagrams pass through unchanged and undelayed).
  [[nodiscard]] bool is_ideal() const;
};

// Throws ProfileError (file "<code>", line 0) when a field is out of range.
void validate(const LinkProfile& profile, const std::string& file = "<code>");

// Parses YAML text. `file` names the source in errors. Anything the schema rejects (unknown
// keys, wrong types, out-of-range values, unknown enum names) and the cross-field rules throw
// ProfileError at the offending node.
[[nodiscard]] LinkProfile parse_profile(const std::string& yaml_text,
                                        const std::string& file = "<string>");
// Reads and parses a YAML file; a missing file throws ProfileError (line 0, field "").
[[nodiscard]] LinkProfile load_profile_file(const std::string& path);

// Directory of the shipped profiles (the source tree's channel/profiles, fixed at build time).
[[nodiscard]] std::string shipped_profiles_dir();
// Loads a profile by name ("dsrc-6mbps") or path (contains '/' or ends in .yaml). Search order
// for names: `search_dir` when not empty, then $SEAL_CHANNEL_PROFILES, then
// shipped_profiles_dir(). The name "ideal" always resolves, even without files.
[[nodiscard]] LinkProfile load_profile(const std::string& name_or_path,
                                       const std::string& search_dir = "");
// Names (file stems) of the profiles in `dir` (default: shipped_profiles_dir()), sorted.
[[nodiscard]] std::vector<std::string> list_profiles(const std::string& dir = "");

[[nodiscard]] const char* to_string(DelayDistribution d);
[[nodiscard]] const char* to_string(LossModel m);

}  // namespace seal::channel
