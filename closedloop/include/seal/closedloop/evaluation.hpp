// Closed-loop metrics: per episode and arm (from an EpisodeResult and the expert's result on the
// same world), the score, and per-arm aggregates with 95 % percentile-bootstrap intervals over
// episodes, plus paired differences between arms on the same episodes. Pure functions;
// deterministic for a given seed. Formulas: docs/closed-loop.md.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "seal/closedloop/episode.hpp"

namespace seal::closedloop {

// Open-loop figures of the same planning ticks: the plan against the privileged expert's plan
// from the same state (its ground-truth future while the world is the same), averaged over the
// ticks whose plan was valid. NaN when no tick was.
struct OpenLoopFigures {
  int ticks = 0;
  double l2_1s = 0, l2_2s = 0, l2_3s = 0;  // [m] mean displacement at 1, 2, 3 s
};

struct EpisodeMetrics {
  int episode = 0;
  std::string arm;
  std::string layout, intention;
  bool hidden_hazard = false;
  bool collided = false;
  double collision_time = -1;  // [s] closed-loop time
  std::string other_class;     // "" without collision
  bool other_parked = false;
  bool other_hazard = false;  // the hidden hazard vehicle
  // Which camera saw the other party at the last avoidable tick: "vehicle", "rsu", "both",
  // "neither" ("" without collision).
  std::string seen_by;
  bool route_done = false;
  double completion_time = -1;  // [s] to the route's end; -1 when not reached
  double progress = 0, expert_progress = 0;
  double progress_ratio = 1;  // progress / expert_progress (1 when the expert moved < 1 m)
  double distance = 0;        // [m]
  int red_lights = 0;
  double min_ttc = 0;  // [s] (infinite: never on a collision course)
  int hard_brakes = 0;
  double max_decel = 0, max_accel = 0, max_abs_jerk = 0, max_lateral_accel = 0;
  bool comfortable = true;
  int plans = 0, invalid_plans = 0;
  OpenLoopFigures open_loop;
  double score = 0;
};

// nuPlan's thresholds, as the score uses them.
inline constexpr double kScoreMinTtc = 0.95;        // [s]
inline constexpr double kScoreMinProgress = 0.2;    // progress ratio that counts as progress
inline constexpr double kComfortMaxAccel = 2.40;    // [m/s^2]
inline constexpr double kComfortMaxDecel = 4.05;    // [m/s^2]
inline constexpr double kComfortMaxLateral = 4.89;  // [m/s^2]
inline constexpr double kComfortMaxJerk = 8.37;     // [m/s^3]

// score = [no collision] * [no red light] * [progress_ratio >= 0.2]
//         * (5 * min(1, progress_ratio) + 5 * [min_ttc >= 0.95 s] + 2 * [comfortable]) / 12
[[nodiscard]] double closed_loop_score(const EpisodeMetrics& m);

[[nodiscard]] EpisodeMetrics episode_metrics(int episode, const std::string& arm,
                                             const seal::scenarios::WorldConfig& world,
                                             const EpisodeResult& result,
                                             const EpisodeResult& expert,
                                             const OpenLoopFigures& open_loop = {});

// Wraps `planner`: at each tick also asks the privileged expert from the same state and adds the
// displacement of the two plans at 1, 2 and 3 s to `figures` (divide by figures->ticks: done by
// finish_open_loop).
[[nodiscard]] Planner with_open_loop(Planner planner, OpenLoopFigures* figures);
void finish_open_loop(OpenLoopFigures& f);

struct Interval {
  double mean = 0, lo = 0, hi = 0;  // 95 % percentile bootstrap over episodes
};

struct ArmSummary {
  std::string arm;
  int episodes = 0;
  Interval collision_rate, collisions_per_km, score, progress_ratio, completion_rate,
      red_light_rate, hard_brakes, ttc_below_bound, comfortable, invalid_plans, l2_3s;
  std::map<std::string, int> collisions_by_class;
  std::map<std::string, int> collisions_seen_by;  // "vehicle", "rsu", "both", "neither"
  int hazard_collisions = 0;                      // with the hidden hazard vehicle
};

// `episodes`: one arm's episodes (non-empty). seed: the bootstrap's.
[[nodiscard]] ArmSummary summarise(const std::vector<EpisodeMetrics>& episodes, int resamples,
                                   std::uint64_t seed);

// b - a over the same episodes (episode i of both), for the collision indicator and the score.
struct PairedDifference {
  std::string a, b;
  int episodes = 0;
  Interval collision_rate, score, progress_ratio;
};
[[nodiscard]] PairedDifference paired_difference(const std::vector<EpisodeMetrics>& a,
                                                 const std::vector<EpisodeMetrics>& b,
                                                 int resamples, std::uint64_t seed);

// Percentile-bootstrap interval of sum(num) / sum(den) over resampled indices (den all 1: a mean).
[[nodiscard]] Interval bootstrap_ratio(const std::vector<double>& num,
                                       const std::vector<double>& den, int resamples,
                                       std::uint64_t seed);

// The closed_loop block's description of the run: name, clock, completeness, the worlds, the
// episode, the camera and the score's formula (seal-closedloop and seal-world add their arms).
[[nodiscard]] nlohmann::json run_json(const ClosedLoopConfig& config, int episodes_done);

[[nodiscard]] nlohmann::json to_json(const EpisodeMetrics& m);
[[nodiscard]] nlohmann::json to_json(const ArmSummary& s);
[[nodiscard]] nlohmann::json to_json(const PairedDifference& d);

// One CSV line per episode and arm; the header names the columns.
[[nodiscard]] std::string episode_csv_header();
[[nodiscard]] std::string episode_csv_row(const EpisodeMetrics& m);
// One CSV line per world step of an episode.
[[nodiscard]] std::string tick_csv_header();
[[nodiscard]] std::string tick_csv_rows(int episode, const std::string& arm,
                                        const EpisodeResult& r);

}  // namespace seal::closedloop
