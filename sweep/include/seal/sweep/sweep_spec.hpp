// Sweep files (sweeps/*.yaml): a base scenario plus axes, expanded into points.
//
// A sweep names a base scenario (scenarios/*.yaml), overrides applied to every point (`set`),
// a template for the RSU->vehicle link (`link`) and either `axes` (full grid, first axis varies
// slowest) or `points` (an explicit list of axis -> value mappings). Each point becomes a list of
// seal-launch `--set key.path=value` overrides. The format is schemas/sweep.schema.json: the
// file is checked against it (negative bandwidth, unknown encoding, ...), then for what it cannot
// say (profiles that must exist, duplicate points), then every point as a whole through
// seal::agents::load_scenario, before anything runs: errors throw SweepError naming the sweep
// file, line, column and field (e.g. "axes.bandwidth_mbps[2]").
//
// Axis values are in scenario time: with the scenario's time_scale T (scenario seconds per wall
// second), a bandwidth cap of B bit/s becomes a wall-clock link of B*T bit/s and a delay of D ms
// one of D/T ms, so the curves read the same whatever T was used to make the sweep faster.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "seal/agents/scenario.hpp"
#include "seal/common/config.hpp"

namespace seal::sweep {

// A sweep-file error: "file:line:col: field: message" (line and column 1-based, 0 = unknown).
using SweepError = seal::common::LocatedError;

// The most points a sweep may have (the product of the axis sizes, or the length of `points`):
// each point is one seal-launch run of seconds to minutes, so more is a mistake in the file; it
// is refused with the count before any point is built.
inline constexpr std::uint64_t kMaxSweepPoints = 100000;

// The axes a sweep knows. Any other axis name containing a '.' is a raw scenario field
// (kScenarioField: the value is set as is, e.g. `vehicle.staleness_ms: [100, 500]`).
enum class AxisKind {
  kBandwidth,      // bandwidth_mbps: number > 0 [Mbit/s, scenario time] or "unlimited"
  kLoss,           // loss: probability in [0, 1] (Bernoulli) or a profile `loss` mapping
  kDelay,          // delay_ms: number >= 0 [ms, scenario time] or a profile `delay` mapping
  kProfile,        // profile: a link profile name or file the link template starts from
  kEncoding,       // encoding: RSU encoding name, "no-rsu", or {encoding, scale, quality, label}
  kWeather,        // weather: normal | snow | fog (the run uses only that weather's samples)
  kSeed,           // seed: integer >= 0 (channel randomness)
  kScenarioField,  // any.dotted.path: the raw value
};
[[nodiscard]] const char* axis_kind_name(AxisKind k);

// One value of one axis, as given in the sweep file.
struct AxisValue {
  std::string axis;  // axis name as written ("bandwidth_mbps", "vehicle.wait_ms")
  AxisKind kind = AxisKind::kScenarioField;
  std::string label;             // short human label ("6", "jpeg s0.5 q50", "snow")
  std::string slug;              // file-name-safe token for point ids ("bw6", "jpeg-s0.5-q50")
  std::string yaml;              // the value as flow YAML
  std::optional<double> number;  // numeric value where the axis has one (bandwidth: Mbit/s)
  std::string field;             // "axes.encoding[1]" or "points[3].encoding"
  int line = 0;
  int column = 0;
};

// One run of the sweep.
struct Point {
  std::size_t index = 0;  // position in the expanded list
  std::string id;         // unique, file-name safe, stable across reruns ("bw6_jpeg-stored")
  std::vector<AxisValue> values;  // one per axis, in axis order
  std::vector<std::string>
      overrides;  // seal-launch --set values for this point (without the sweep's `set`)
  [[nodiscard]] const AxisValue* value(const std::string& axis) const;
};

struct SweepSpec {
  std::string name;  // output folder name
  std::string description;
  std::filesystem::path file;      // the sweep file
  std::filesystem::path scenario;  // base scenario (absolute)
  std::vector<std::string> set;    // "key.path=value" for every point (sweep `set`, then CLI --set)
  int concurrency = 1;             // points run at once
  double knee_min_distance = 0.1;  // report: smallest normalised chord distance called a knee
  std::vector<std::string> axes;   // axis names, in order
  std::vector<Point> points;
  // The base scenario with `set` applied (time_scale, rate_hz, frames, dataset, model).
  seal::agents::ScenarioConfig base;
};

struct LoadOptions {
  std::vector<std::string> extra_set;  // CLI --set values, applied after the file's `set`
  // Directory relative scenario fields (dataset.path, vehicle.model) resolve against, as
  // seal-launch does when it runs there (default: the current directory).
  std::filesystem::path base_dir;
  // Validate every point with load_scenario (the CLI always does; tests of the grid may not).
  bool validate_points = true;
};

// Reads, expands and validates a sweep file. Throws SweepError.
[[nodiscard]] SweepSpec load_sweep(const std::filesystem::path& file,
                                   const LoadOptions& options = {});
// Same, from text; `file` names it in errors and relative paths resolve against its directory.
[[nodiscard]] SweepSpec parse_sweep(const std::string& yaml_text, const std::filesystem::path& file,
                                    const LoadOptions& options = {});

// Scenario overrides of a point: the sweep's `set`, then the point's own.
[[nodiscard]] std::vector<std::string> point_overrides(const SweepSpec& spec, const Point& point);

// sha256 of a point's overrides (what decides whether a finished run can be reused).
[[nodiscard]] std::string point_config_sha256(const SweepSpec& spec, const Point& point);

}  // namespace seal::sweep
