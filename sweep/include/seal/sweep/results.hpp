// Sweep rows: each point's axes, every numeric metric of its results.json (flattened), values
// converted to scenario time, and the analytic bandwidth model's prediction for the point's link.
//
// Column names (points.csv / points.json "metrics"):
//   <key.path>            overall figures of results.json: "l2_at.4.5", "latency_ms.total.p50", ...
//   <weather>.<key.path>  by_weather figures: "snow.l2_at.4.5"
//   cv.<key.path>, cv.<weather>.<key.path>   the constant-velocity baseline
//   run.<key>, launch.wall_s, channel.<key>  run bookkeeping and RSU-egress channel counters
//   cap_mbps, wire_mbps, payload_mbps, paper_mbps   [Mbit/s, scenario time]: the link cap, measured
//                         bps_wire / bps_payload, and the paper's raw-image figure bps_paper (B/s)
//                         x 8
//   link_wire_mbps        [Mbit/s, scenario time] the RSU egress link's delivered wire bytes over
//                         the ticks' window (the link's own counter: everything the RSU sent,
//                         whoever read it)
//   pred.*                the bandwidth model (see add_prediction)
// Closed-loop runs (a results.json `closed_loop` block; docs/closed-loop.md):
//   cl.<arm>.<metric>.mean / .lo / .hi   each arm's figures with their 95 % bootstrap interval;
//                         arm = planner | vehicle-only (the vehicle's arm) | expert (reference),
//                         metric = collision_rate, score, progress_ratio, collisions_per_km, ...
//   cl.<arm>.episodes, cl.<arm>.collisions_by_class.<class>, cl.<arm>.collisions_seen_by.<who>
//   cl.diff.<a>-<b>.<metric>.mean / .lo / .hi   the paired differences (a - b over the episodes)
//   cl.episodes_done, cl.episodes_planned, cl.complete, cl.duration_s, cl.plan_hz, cl.world_seed
//   cl.plans, cl.timeouts, cl.fallbacks, cl.infra_used   sums of the per-episode `wire` counters
//   cl.infra_used_share   cl.infra_used / cl.plans: share of plans made with an RSU frame
//   cl.infra_age_ms_mean  mean age of the RSU frames used (episode means weighted by infra_used)
//   cl.timing.<key>       the closed-loop timing block (wall_s, real_time_factor, shares)
//   cl.objects_used, cl.objects_used_share, cl.objects_age_ms_mean   plans made with an RSU object
//                         list, their share and mean age (the vehicle's plans.csv)
//   cl.paired.collision_rate.mean / .lo / .hi, cl.paired.episodes   the point's collision rate
//                         minus the first measured point's, paired over the episodes both played
//                         (every point plays the same worlds), 95 % bootstrap over episodes
#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "seal/agents/scenario.hpp"

namespace seal::sweep {

struct PointRecord {
  std::size_t index = 0;
  std::string id;
  std::string status = "pending";  // ok | failed | interrupted | pending
  int exit_code = -1;              // seal-launch exit code (-1: not run)
  std::string run_dir;             // relative to the sweep output folder
  int attempts = 0;
  std::map<std::string, std::string> axes;     // axis -> label
  std::map<std::string, double> axis_numbers;  // axis -> numeric value where it has one
  std::map<std::string, double> metrics;       // column -> value (absent = not measured)
  std::map<int, double> collided;  // closed loop: episode -> 1 collided / 0 (episodes.csv)
  [[nodiscard]] double metric(const std::string& key) const;  // NaN when absent
};

// Every numeric leaf of results.json under the column names above (booleans as 0 / 1).
[[nodiscard]] std::map<std::string, double> flatten_results(const nlohmann::json& results);

// Closed-loop runs: from the vehicle's plans.csv (a row per plan; cpm_age_ms -1 when the plan
// used no RSU object list), cl.objects_used (plans made with an object list),
// cl.objects_used_share (of the plans) and cl.objects_age_ms_mean (scenario ms, over those plans).
// Nothing is added when the file is missing or has no cpm_age_ms column.
void add_plans_csv_columns(const std::filesystem::path& plans_csv,
                           std::map<std::string, double>& metrics);

// episode -> collided (0 / 1) of the vehicle's arm (every arm but the expert) in a closed-loop
// run's episodes.csv; empty when the file is missing or has no episode / collided column.
[[nodiscard]] std::map<int, double> read_episode_collisions(const std::filesystem::path& csv);

// cl.paired.* columns of every row with episodes, against the first such row (its own
// difference is 0): mean of collided - baseline collided over the shared episodes, 95 %
// percentile bootstrap over episodes (2000 resamples, seed 1). Returns the baseline's id ("" when
// no row has episodes).
std::string add_paired_columns(std::vector<PointRecord>& rows);

// Scenario-time columns (cap_mbps, wire_mbps, payload_mbps, paper_mbps) from the flattened
// metrics and the point's resolved scenario (its link profile and time scale).
void add_scenario_time_columns(const seal::agents::ScenarioConfig& config,
                               std::map<std::string, double>& metrics);

// Serialized infrastructure bytes per tick the vehicle received (bps_payload x run.window_s /
// 8 / run.ticks_planned): on a link that loses nothing this is what the RSU offered per tick
// (image + descriptor / tokens). NaN when not measured.
[[nodiscard]] double received_bytes_per_tick(const std::map<std::string, double>& metrics);

// (RSU egress offered bytes - 144 B RTPS header per datagram) / ticks: everything the RSU sent,
// discovery and heartbeats included (dominant in very short runs). NaN without RSU counters.
[[nodiscard]] double offered_bytes_per_tick(const nlohmann::json& results);

// The analytic model (seal::channel::predict) for the point's RSU->vehicle link, offered one
// best-effort sample of `sample_bytes` per tick (the runner uses offered_bytes_per_tick, what the
// RSU put on the link; the largest received_bytes_per_tick among points that differ only in
// their link when the RSU's counters are missing). Adds pred.sample_bytes, pred.wire_mbps,
// pred.goodput_mbps, pred.sample_complete, pred.delivered_hz, pred.utilisation, pred.saturated
// and pred.latency_mean_ms (scenario time); nothing when sample_bytes is NaN or <= 0.
void add_prediction(const seal::agents::ScenarioConfig& config, double sample_bytes,
                    std::map<std::string, double>& metrics);

// The model's wire rate [Mbit/s, scenario time] for `sample_bytes` per tick through `profile`
// scaled to a cap of cap_mbps (scenario time); for the predicted line of the delivered-vs-cap plot.
[[nodiscard]] double predicted_wire_mbps(const seal::agents::ScenarioConfig& config,
                                         double sample_bytes, double cap_mbps);

// points.csv: index, id, status, exit_code, run_dir, the axes (labels), then every metric
// column present in any row, in a fixed order (overall, weathers, baseline, derived, pred, run).
[[nodiscard]] std::string to_csv(const std::vector<std::string>& axes,
                                 const std::vector<PointRecord>& rows);
[[nodiscard]] std::vector<std::string> metric_columns(const std::vector<PointRecord>& rows);
// points.json: {"sweep": ..., "axes": [...], "points": [{..., "axes": {}, "metrics": {}}]}.
[[nodiscard]] nlohmann::json to_json(const std::string& sweep, const std::vector<std::string>& axes,
                                     const std::vector<PointRecord>& rows);

}  // namespace seal::sweep
