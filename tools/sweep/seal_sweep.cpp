// seal-sweep: runs a sweep file (sweeps/*.yaml) — a base scenario crossed with axes such as
// bandwidth caps, loss, delay, RSU encodings, weathers and seeds — as one seal-launch run per
// point, resumably, and writes points.csv, points.json, gnuplot plots and a report
// (Markdown + self-contained HTML) into sweeps/<name>/.
//
// Exit codes: 0 every point ok, 2 bad command line or sweep file, or an output folder that
// cannot be created (nothing ran), 3 dataset or checkpoint missing, 4 some point failed, 130
// interrupted (re-run to resume), 1 any other error.
#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "seal/common/cli.hpp"
#include "seal/common/process.hpp"
#include "seal/sweep/runner.hpp"
#include "seal/sweep/sweep_spec.hpp"

namespace fs = std::filesystem;

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  std::string sweep_file, out_dir, launch, bin_dir, gnuplot = "gnuplot";
  std::vector<std::string> sets;
  int concurrency = 0;
  bool no_progress = false, dry_run = false, report_only = false;
  CLI::App app{
      "seal-sweep: run a sweep file (a base scenario x axes: bandwidth_mbps, loss, delay_ms, "
      "profile, encoding, "
      "weather, seed, or any scenario field) as one seal-launch run per point, resuming an "
      "interrupted sweep "
      "without redoing finished points, and write points.csv, points.json, plots (gnuplot PNG + "
      "SVG), report.md "
      "and report.html into <sweep file dir>/<name>/. Every axis value and every point is "
      "validated before "
      "anything runs."};
  app.add_option("sweep", sweep_file, "sweep YAML (e.g. sweeps/bandwidth.yaml)")->required();
  app.add_option(
      "--set", sets,
      "override a scenario field for every point, key.path=value in YAML syntax, applied after the "
      "sweep's own `set` (e.g. --set vehicle.model=/tmp/tiny-model.pt); repeatable");
  app.add_option("--out", out_dir, "output folder (default: <sweep file dir>/<name>)");
  app.add_option("--launch", launch, "seal-launch executable (default: next to seal-sweep)");
  app.add_option(
      "--bin-dir", bin_dir,
      "where seal-gen and seal-weather are, for dataset generation (default: next to seal-sweep)");
  app.add_option("-j,--concurrency", concurrency,
                 "points run at once (default: the sweep's `concurrency`, else 1)")
      ->check(CLI::Range(1, 64));
  app.add_option("--gnuplot", gnuplot,
                 "gnuplot executable; 'none' writes plot data and scripts only")
      ->capture_default_str();
  app.add_flag("--no-progress", no_progress,
               "no redrawn progress bar (one line per point instead)");
  app.add_flag("--dry-run", dry_run,
               "validate the sweep and print its points and their overrides; run nothing");
  app.add_flag(
      "--report-only", report_only,
      "run nothing; rebuild points.csv, points.json, plots and report from the runs so far");
  if (const auto rc = seal::common::parse_cli(app, argc, argv, "seal-sweep")) return *rc;
  const fs::path self = seal::common::self_exe().parent_path();
  seal::sweep::SweepSpec spec;
  seal::sweep::LoadOptions lo;
  lo.extra_set = sets;
  lo.base_dir = fs::current_path();
  try {
    spec = seal::sweep::load_sweep(sweep_file, lo);
  } catch (const seal::sweep::SweepError& e) {
    std::fprintf(stderr, "seal-sweep: %s\n", e.what());
    return 2;
  }
  if (dry_run) {
    std::printf("sweep      %s (%s), %zu points, base scenario %s\n", spec.name.c_str(),
                sweep_file.c_str(), spec.points.size(), spec.scenario.c_str());
    std::printf(
        "time scale %g (axis values are scenario time; link rates x%g, delays /%g on the wall "
        "clock)\n",
        spec.base.time_scale, spec.base.time_scale, spec.base.time_scale);
    for (const auto& s : spec.set) std::printf("set        %s\n", s.c_str());
    for (const auto& p : spec.points) {
      std::printf("point %zu   %s\n", p.index, p.id.c_str());
      for (const auto& o : p.overrides) std::printf("           --set %s\n", o.c_str());
    }
    return 0;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  seal::sweep::RunOptions ro;
  ro.out_dir =
      out_dir.empty() ? (fs::path(sweep_file).parent_path() / spec.name) : fs::path(out_dir);
  if (ro.out_dir.empty()) ro.out_dir = spec.name;
  ro.launch = launch.empty() ? self / "seal-launch" : fs::path(launch);
  ro.bin_dir = bin_dir.empty() ? self : fs::path(bin_dir);
  ro.gnuplot = gnuplot == "none" ? std::string() : gnuplot;
  ro.concurrency = concurrency;
  ro.progress_bar = !no_progress;
  ro.report_only = report_only;
  ro.base_dir = fs::current_path();
  ro.stop = &g_stop;
  // An output folder that cannot be made is bad input (2), like a bad sweep file.
  return seal::common::run_reporting("seal-sweep",
                                     [&] { return seal::sweep::run_sweep(spec, ro); });
}
