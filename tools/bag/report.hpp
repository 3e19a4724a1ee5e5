// seal-bag report: an HTML run report made from one or two bags alone (a run's bag-rsu and
// bag-vehicle). compute() reads the bags into plain figures (Report); render_html() turns them
// into one self-contained page with inline SVG charts. Split so that tests check the numbers
// without parsing HTML, and the page only formats what compute() found.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "seal/bag/info.hpp"
#include "seal/bag/reader.hpp"

namespace seal::bag::report {

// Which agent recorded a bag (docs/bag.md, "Recording a run").
enum class Side { kUnknown, kRsu, kVehicle };
[[nodiscard]] const char* side_name(Side side);

// Summary statistics of a set of values; p50 / p95 by linear interpolation between the sorted
// values (as seal::metrics::percentile does). All zero when count is 0.
struct Stats {
  std::size_t count = 0;
  double mean = 0, p50 = 0, p95 = 0, min = 0, max = 0;
};
[[nodiscard]] Stats stats_of(std::vector<double> values);

// One point of a chart: x (seconds after the bag's start, or a frame index) and y.
struct Point {
  double x = 0, y = 0;
};

struct TopicFigures {
  std::string name, type;
  // Messages whose publication time falls in [start + i * bin_s, start + (i + 1) * bin_s).
  double bin_s = 1;
  std::vector<std::uint64_t> per_bin;
  // Reception - publication (ms) per message recorded with a reception time: x = publication
  // time in seconds after the bag's start.
  std::vector<Point> latency_ms;
  Stats latency;
  // Messages of a SEAL type whose CDR did not deserialize (reported, otherwise skipped).
  std::uint64_t undecodable = 0;
  bool decoded = false;  // the type is one report knows (frame indexes / plans read from it)
};

struct BagFigures {
  BagInfo info;
  Side side = Side::kUnknown;
  std::string side_reason;  // why: "reception times on /seal/infra/camera", "folder name", ...
  std::vector<TopicFigures> topics;  // in info.topics order
};

// One infrastructure topic through the link: the RSU bag's samples against the vehicle's.
struct DeliveryFigures {
  std::string topic;
  std::uint64_t sent_messages = 0, received_messages = 0;
  std::uint64_t sent_frames = 0, received_frames = 0;  // distinct frame_index values
  std::vector<std::uint32_t> lost;      // sent frame_index values never received, ascending
  double lost_share = 0;                // lost.size() / sent_frames
  std::uint64_t received_not_sent = 0;  // received frame indexes the RSU bag lacks
  // Per frame_index received: vehicle reception - RSU publication (ms), ascending frame_index.
  std::vector<Point> latency_ms;
  Stats latency;
  std::uint64_t undecodable = 0;  // both bags, messages of this topic that did not deserialize
};

// One /seal/vehicle/planned_trajectory message.
struct PlanTick {
  double t_s = 0;  // publication time, seconds after the vehicle bag's start
  std::uint32_t frame_index = 0;
  int status = 0;  // 0 planned, 1 fallback: last valid, 2 fallback: stop
  bool used_infrastructure = false;
  double infra_age_ms = -1, network_ms = 0, total_ms = 0;
  std::string model_id;
};

struct PlanFigures {
  std::string bag;                               // the bag folder they come from
  std::vector<PlanTick> ticks;                   // publication order
  std::array<std::uint64_t, 3> status_counts{};  // planned, fallback last valid, fallback stop
  std::uint64_t status_other = 0;
  Stats total_ms;
  // Over the ticks that used infrastructure. An age can be below 0 (a frame stamped ahead of the
  // vehicle's tick clock: seen at -25 to -35 ms in replay runs), so -1 is not taken for "none";
  // used_infrastructure says that.
  Stats infra_age_ms;
  double used_share = 0;               // ticks with used_infrastructure / ticks
  std::vector<std::string> model_ids;  // distinct, in first-seen order
  std::uint64_t undecodable = 0;
};

struct Report {
  std::vector<BagFigures> bags;           // in the order given
  std::vector<DeliveryFigures> delivery;  // when an RSU and a vehicle bag are given
  std::optional<PlanFigures> plans;       // when a bag holds planned trajectories
  std::vector<std::string> notes;         // what could not be computed, and why
};

// The bag folders that the command-line arguments name: a bag folder as it is, and a run folder
// (no metadata.yaml, with bag-rsu/ and/or bag-vehicle/) as those bags. Throws
// std::invalid_argument for none or more than two bags.
[[nodiscard]] std::vector<std::filesystem::path> resolve_bags(const std::vector<std::string>& args);

// Reads every message of the bags once. Throws BagError when a bag cannot be read.
[[nodiscard]] Report compute(const std::vector<const Reader*>& bags);

// The page: one HTML document, no external resources; every text from the bags escaped.
[[nodiscard]] std::string render_html(const Report& report);

// `text` with & < > " ' replaced by entities.
[[nodiscard]] std::string html_escape(const std::string& text);

// Throws std::invalid_argument "cannot write the report to OUT: why" when `out` cannot be
// written (no such folder, a folder itself); checked before the bags are read.
void check_output(const std::filesystem::path& out);
// Writes the page to `out` (atomically), with the same message when that fails.
void write_report(const std::filesystem::path& out, const std::string& html);

}  // namespace seal::bag::report
