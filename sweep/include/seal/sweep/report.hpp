// Sweep report: gnuplot plots (PNG + SVG), summary sentences computed from the rows (the knee
// of each curve, the best encoding per bandwidth, the Pareto front, model-vs-measured), a
// Markdown report and a self-contained HTML page (images inlined as base64).
//
// Plots, when the sweep has a numeric x axis (bandwidth_mbps first, else loss, delay_ms, or a
// numeric scenario-field axis) with at least two values: L2 at 4.5 s vs x per weather, and per
// series (the other axes' values, e.g. encodings) when there are several; collision rate vs x;
// delivered wire Mbit/s vs cap with the bandwidth model's line (bandwidth only); infrastructure
// freshness vs x. Always, with two or more measured points: L2 at 4.5 s vs measured wire Mbit/s
// with the Pareto front. The L2-vs-bandwidth plots also place the paper's comm. cost figures
// (SEAL-METHOD.md: s^2*W*H*C*f bytes/s, converted to Mbit/s) on the same axis, labelled.
//
// Closed-loop sweeps (rows with cl.* columns) get their own plots, sentences and table instead:
// collision rate and score of the vehicle's arm vs x with the 95 % intervals as error bars, the
// expert's mean and any vehicle-only point off the x axis as reference lines, infra_used_share vs
// x; the smallest x with infra_used_share >= 0.9, the pairs of points whose collision-rate (and
// score) intervals are disjoint, the expert's figures, timeouts and incomplete runs.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "seal/sweep/results.hpp"
#include "seal/sweep/sweep_spec.hpp"

namespace seal::sweep {

// The paper's table (SEAL-METHOD.md): comm. cost in bytes/s and L2 at 4.5 s.
struct PaperRow {
  const char* method;
  double comm_bytes_per_s;
  double l2_45;
  double col_45_percent;
};
[[nodiscard]] const std::vector<PaperRow>& paper_rows();

struct ReportInput {
  const SweepSpec* spec = nullptr;
  std::vector<PointRecord> rows;
  // For the predicted line: each row's resolved scenario (same order as rows; may be empty).
  std::vector<seal::agents::ScenarioConfig> configs;
  double elapsed_s = 0.0;  // sum of the points' seal-launch wall times
  // Closed loop: the point the cl.paired.* columns are measured against ("" when none).
  std::string paired_baseline;
};

struct ReportOutput {
  std::vector<std::string> summary;   // the sentences
  std::vector<std::string> plots;     // plot names written (<name>.png / <name>.svg)
  std::vector<std::string> warnings;  // e.g. gnuplot failures
};

// Writes <out_dir>/plots/*.{dat,gp,png,svg}, report.md and report.html. `gnuplot` is the
// executable (empty: skip plotting, the report says so). Never throws for a plot failure
// (it is listed in warnings and the report); throws std::runtime_error when it cannot write files.
ReportOutput write_report(const ReportInput& in, const std::filesystem::path& out_dir,
                          const std::string& gnuplot);

// The summary sentences alone (what write_report puts at the top of the report).
[[nodiscard]] std::vector<std::string> summarise(const ReportInput& in);

// RFC 4648 base64.
[[nodiscard]] std::string base64(const std::string& bytes);

}  // namespace seal::sweep
