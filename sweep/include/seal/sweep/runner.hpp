// Runs a sweep: prepares datasets, runs each point as a seal-launch process (bounded
// concurrency), resumes from the manifest, shows progress with an ETA, and writes points.csv,
// points.json and the report into the output folder.
//
// Output folder layout: manifest.json (point id -> status, exit code, run folder, config hash,
// attempts, wall time; rewritten atomically after every change), runs/<point id>/ (seal-launch's
// run folder: results.json, frames.csv, logs, plus launch.log with seal-launch's own output;
// earlier failed or interrupted attempts are kept as runs/<point id>.attempt-<n>), dataset.log,
// points.csv, points.json, plots/, report.md, report.html.
//
// Resume: a point is skipped when the manifest says "ok" with the same config hash and its
// results.json exists; every other point (never run, failed, interrupted, or "running" when the
// previous seal-sweep was killed) runs again. Threading: single-threaded; `stop` may be set
// from a signal handler, after which running points get SIGTERM (seal-launch then stops its
// agents and writes partial results) and the sweep writes its outputs and returns 130.
#pragma once

#include <atomic>
#include <filesystem>
#include <string>

#include "seal/sweep/sweep_spec.hpp"

namespace seal::sweep {

struct RunOptions {
  std::filesystem::path out_dir;    // sweeps/<name>/
  std::filesystem::path launch;     // seal-launch executable
  std::filesystem::path bin_dir;    // seal-gen, seal-weather (dataset preparation)
  std::string gnuplot = "gnuplot";  // empty: no images
  int concurrency = 1;              // overrides the sweep file's when > 0
  bool progress_bar = true;         // redraw a bar on stderr (only when it is a terminal)
  bool report_only = false;         // run nothing; rebuild CSV / JSON / report from the manifest
  std::filesystem::path base_dir;   // where seal-launch runs (relative scenario paths)
  const std::atomic<bool>* stop = nullptr;
};

// Exit codes: 0 every point ok, 3 dataset missing / generation failed or a model file is
// missing, 4 some point failed (the others still ran, a point whose run folder cannot be made
// among them), 130 interrupted. Throws seal::common::FolderError when out_dir cannot be created.
[[nodiscard]] int run_sweep(const SweepSpec& spec, const RunOptions& options);

}  // namespace seal::sweep
