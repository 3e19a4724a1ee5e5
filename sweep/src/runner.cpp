#include "seal/sweep/runner.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>
#include <utility>

#include "seal/agents/dataset_prep.hpp"
#include "seal/common/files.hpp"
#include "seal/common/process.hpp"
#include "seal/sweep/report.hpp"
#include "seal/sweep/results.hpp"

namespace seal::sweep {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

bool stopping(const RunOptions& o) { return o.stop && o.stop->load(); }

using seal::common::exit_code;

std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

// Generates every missing dataset the points use (as seal-launch would, once, before any point
// runs, so concurrent points never race and a weather axis never generates a partial set).
int prepare_datasets(const std::vector<seal::agents::ScenarioConfig>& configs,
                     const RunOptions& o) {
  static const std::atomic<bool> kNever{false};
  std::map<std::string, std::pair<const seal::agents::ScenarioConfig*, std::set<int>>> need;
  for (const auto& c : configs) {
    if (c.closed_loop) continue;  // the world generates its episodes; no dataset to prepare
    auto& [cfg, weathers] = need[c.dataset.path.string()];
    if (!cfg) cfg = &c;
    for (auto w : c.dataset.weathers) weathers.insert(static_cast<int>(w));
  }
  seal::agents::DatasetPrep prep;
  prep.bin_dir = o.bin_dir;
  prep.log = o.out_dir / "dataset.log";
  prep.tool = "seal-sweep";
  for (const auto& [path, entry] : need) {
    const auto& [cfg, weathers] = entry;
    std::vector<seal::agents::Weather> wanted;
    for (const int w : weathers) wanted.push_back(static_cast<seal::agents::Weather>(w));
    if (const int rc =
            seal::agents::ensure_dataset(cfg->dataset, wanted, prep, o.stop ? *o.stop : kNever);
        rc != 0)
      return rc;
  }
  return 0;
}

struct Running {
  std::size_t point;
  Clock::time_point started;
  int slot;
};

// The manifest of an earlier run of this sweep (its points), or a fresh one.
nlohmann::json load_manifest(const SweepSpec& spec, const fs::path& path) {
  nlohmann::json manifest = {{"sweep", spec.name},
                             {"sweep_file", spec.file.string()},
                             {"points", nlohmann::json::object()}};
  if (fs::exists(path)) {
    std::ifstream in(path);
    auto j = nlohmann::json::parse(in, nullptr, false);
    if (!j.is_discarded() && j.is_object() && j.contains("points"))
      manifest["points"] = j["points"];
  }
  return manifest;
}

// Before any point runs: every point's checkpoint and dataset path pass check_run_inputs,
// seal-launch exists, the datasets are present or generated.
int preflight(const std::vector<seal::agents::ScenarioConfig>& configs,
              const std::vector<std::size_t>& todo, const RunOptions& o) {
  for (std::size_t i : todo) {
    try {
      seal::agents::check_run_inputs(configs[i]);
    } catch (const seal::agents::ScenarioError& e) {
      std::fprintf(stderr, "seal-sweep: %s\n", e.what());
      return 3;
    }
  }
  if (!fs::exists(o.launch)) {
    std::fprintf(stderr, "seal-sweep: seal-launch not found at %s (use --launch)\n",
                 o.launch.c_str());
    return 3;
  }
  std::vector<seal::agents::ScenarioConfig> todo_cfg;
  for (std::size_t i : todo) todo_cfg.push_back(configs[i]);
  return prepare_datasets(todo_cfg, o);
}

// Runs the points still to do as seal-launch processes, at most `concurrency` at once, keeping
// the manifest up to date after every change and showing progress with an ETA.
class PointRunner {
 public:
  PointRunner(const SweepSpec& spec, const RunOptions& o, nlohmann::json& manifest,
              fs::path manifest_path, const std::vector<std::string>& sha,
              const std::vector<std::size_t>& todo, std::size_t already, Clock::time_point t0)
      : spec_(spec),
        o_(o),
        manifest_(manifest),
        manifest_path_(std::move(manifest_path)),
        sha_(sha),
        todo_(todo),
        already_(already),
        t0_(t0),
        conc_(std::max(1, o.concurrency > 0 ? o.concurrency : spec.concurrency)),
        tty_(o.progress_bar && isatty(STDERR_FILENO)),
        slots_(static_cast<std::size_t>(conc_), false) {
    // Prior estimate of one point's wall time: earlier runs in the manifest, else the ticks.
    for (const auto& [id, e] : manifest_["points"].items()) {
      if (e.value("status", "") == "ok" && e.contains("wall_s")) {
        prior_s_ += e["wall_s"].get<double>();
        ++prior_n_;
      }
    }
    ticks_s_ =
        (spec.base.frames > 0 ? spec.base.frames : 60) / spec.base.rate_hz / spec.base.time_scale;
  }

  // Runs until every point has finished or, after a stop, every running one has exited.
  // Returns 4 when a point failed, else 0.
  int run() {
    auto last_draw = Clock::now() - std::chrono::seconds(10);
    while (true) {
      if (stopping(o_) && !interrupted_) {
        interrupted_ = true;
        for (const auto& [pid, r] : running_) kill(pid, SIGTERM);
      }
      while (!interrupted_ && next_ < todo_.size() && static_cast<int>(running_.size()) < conc_)
        start(todo_[next_++]);
      if (running_.empty()) break;
      int status = 0;
      const pid_t pid = waitpid(-1, &status, WNOHANG);
      if (pid > 0 && running_.count(pid)) {
        finish(pid, status);
        last_draw = Clock::now() - std::chrono::seconds(10);
        continue;
      }
      if (Clock::now() - last_draw > std::chrono::seconds(1)) {
        draw(false);
        last_draw = Clock::now();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    if (tty_) std::fprintf(stderr, "\r\033[K");
    return rc_;
  }

  [[nodiscard]] bool interrupted() const { return interrupted_; }

 private:
  void save_manifest() {
    seal::common::write_file_atomic(manifest_path_, manifest_.dump(2) + "\n");
  }

  double mean_s() const {
    if (run_done_) return run_s_ / static_cast<double>(run_done_);
    if (prior_n_) return prior_s_ / static_cast<double>(prior_n_);
    return ticks_s_ + 15.0;
  }

  void draw(bool final_line) const {
    if (!tty_) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0_).count();
    double left = static_cast<double>(todo_.size() - finished_) * mean_s();
    for (const auto& [pid, r] : running_)
      left -= std::min(mean_s(), std::chrono::duration<double>(Clock::now() - r.started).count());
    left /= conc_;
    const std::size_t total = spec_.points.size(), done = already_ + finished_;
    const int width = 30;
    const int filled =
        static_cast<int>(width * static_cast<double>(done) / static_cast<double>(total));
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar += std::string(static_cast<std::size_t>(width - filled), '.');
    std::string cur;
    for (const auto& [pid, r] : running_)
      cur += (cur.empty() ? "" : ", ") + spec_.points[r.point].id;
    std::fprintf(stderr, "\r\033[K[%s] %zu/%zu points, elapsed %s, ETA %s%s%s", bar.c_str(), done,
                 total, duration(elapsed).c_str(), duration(left).c_str(),
                 cur.empty() ? "" : " | running ", cur.c_str());
    if (final_line) std::fprintf(stderr, "\n");
  }

  // seal-launch's command line for a point in a concurrency slot.
  std::vector<std::string> launch_args(const Point& p, const fs::path& dir, int slot) const {
    std::vector<std::string> args = {o_.launch.string(), spec_.scenario.string(), "--out",
                                     dir.string()};
    for (const auto& s : point_overrides(spec_, p)) {
      args.push_back("--set");
      args.push_back(s);
    }
    if (conc_ > 1) {
      const int base = spec_.base.domain_id >= 0 ? spec_.base.domain_id : 150;
      args.push_back("--set");
      args.push_back("domain_id=" + std::to_string((base + slot) % 233));
    }
    return args;
  }

  void start(std::size_t idx) {
    const Point& p = spec_.points[idx];
    auto& e = manifest_["points"][p.id];
    const int attempts = e.is_object() ? e.value("attempts", 0) : 0;
    const fs::path rel = fs::path("runs") / p.id;
    const fs::path dir = o_.out_dir / rel;
    if (fs::exists(dir)) {
      fs::path keep = dir.string() + ".attempt-" + std::to_string(std::max(attempts, 1));
      for (int n = std::max(attempts, 1); fs::exists(keep); ++n)
        keep = dir.string() + ".attempt-" + std::to_string(n + 1);
      fs::rename(dir, keep);
    }
    try {
      seal::common::create_folder(dir, "the point's run folder");
    } catch (const seal::common::FolderError& err) {
      fail_unstarted(p, rel, attempts, err.what());
      return;
    }
    int slot = 0;
    while (slots_[static_cast<std::size_t>(slot)]) ++slot;
    slots_[static_cast<std::size_t>(slot)] = true;
    const std::vector<std::string> args = launch_args(p, dir, slot);
    {
      std::ofstream cmd(dir / "sweep-command.txt");
      for (const auto& a : args) cmd << a << "\n";
    }
    seal::common::SpawnOptions spawn;
    spawn.log = dir / "launch.log";
    const pid_t pid = seal::common::spawn(args, spawn);
    running_[pid] = {idx, Clock::now(), slot};
    e = {{"status", "running"},
         {"exit_code", -1},
         {"run_dir", rel.string()},
         {"config_sha256", sha_[idx]},
         {"attempts", attempts + 1}};
    save_manifest();
    if (!tty_)
      std::fprintf(stderr, "seal-sweep: [%zu/%zu] %s started\n", already_ + finished_ + 1,
                   spec_.points.size(), p.id.c_str());
  }

  // A point whose run could not even be set up: failed, the others go on.
  void fail_unstarted(const Point& p, const fs::path& rel, int attempts, const std::string& why) {
    manifest_["points"][p.id] = {{"status", "failed"},       {"exit_code", -1},
                                 {"run_dir", rel.string()},  {"config_sha256", sha_[p.index]},
                                 {"attempts", attempts + 1}, {"error", why}};
    rc_ = 4;
    ++finished_;
    save_manifest();
    std::fprintf(stderr, "seal-sweep: [%zu/%zu] %s failed: %s\n", already_ + finished_,
                 spec_.points.size(), p.id.c_str(), why.c_str());
  }

  void finish(pid_t pid, int status) {
    const Running r = running_[pid];
    running_.erase(pid);
    slots_[static_cast<std::size_t>(r.slot)] = false;
    const Point& p = spec_.points[r.point];
    const double wall = std::chrono::duration<double>(Clock::now() - r.started).count();
    const int code = exit_code(status);
    auto& e = manifest_["points"][p.id];
    e["exit_code"] = code;
    e["wall_s"] = wall;
    const bool has_results = fs::exists(o_.out_dir / e.value("run_dir", "") / "results.json");
    if (code == 0 && has_results) {
      e["status"] = "ok";
      run_s_ += wall;
      ++run_done_;
    } else if (code == 130 || interrupted_) {
      e["status"] = "interrupted";
    } else {
      e["status"] = "failed";
      rc_ = 4;
    }
    ++finished_;
    save_manifest();
    if (tty_) std::fprintf(stderr, "\r\033[K");
    const double left = static_cast<double>(todo_.size() - finished_) * mean_s() / conc_;
    std::fprintf(
        stderr, "seal-sweep: [%zu/%zu] %s %s in %s (exit %d)%s\n", already_ + finished_,
        spec_.points.size(), p.id.c_str(), e["status"].get<std::string>().c_str(),
        duration(wall).c_str(), code,
        finished_ < todo_.size() && !interrupted_ ? (", ETA " + duration(left)).c_str() : "");
    if (e["status"] == "failed") {
      std::fprintf(stderr, "seal-sweep:   see %s\n",
                   (o_.out_dir / e.value("run_dir", "") / "launch.log").c_str());
    }
  }

  const SweepSpec& spec_;
  const RunOptions& o_;
  nlohmann::json& manifest_;
  const fs::path manifest_path_;
  const std::vector<std::string>& sha_;
  const std::vector<std::size_t>& todo_;
  const std::size_t already_;
  const Clock::time_point t0_;
  const int conc_;
  const bool tty_;
  std::vector<bool> slots_;
  std::map<pid_t, Running> running_;
  std::size_t next_ = 0, finished_ = 0;
  double prior_s_ = 0.0, ticks_s_ = 0.0, run_s_ = 0.0;
  std::size_t prior_n_ = 0, run_done_ = 0;
  bool interrupted_ = false;
  int rc_ = 0;
};

// A point's row from its manifest entry and, when it has run, its results.json.
PointRecord point_row(const Point& p, const nlohmann::json& points, const std::string& sha,
                      const seal::agents::ScenarioConfig& config, const fs::path& out_dir,
                      double& elapsed_s) {
  PointRecord r;
  r.index = p.index;
  r.id = p.id;
  for (const auto& v : p.values) {
    r.axes[v.axis] = v.label;
    if (v.number) r.axis_numbers[v.axis] = *v.number;
  }
  if (!points.contains(p.id)) return r;
  const auto& e = points[p.id];
  r.status = e.value("status", "pending");
  if (r.status == "running") r.status = "interrupted";
  if (e.value("config_sha256", "") != sha)
    r.status = "pending";  // stale entry from an edited sweep
  r.exit_code = e.value("exit_code", -1);
  r.run_dir = e.value("run_dir", "");
  r.attempts = e.value("attempts", 0);
  if (e.contains("wall_s") && r.status == "ok") elapsed_s += e["wall_s"].get<double>();
  const fs::path res = out_dir / r.run_dir / "results.json";
  if (r.status != "pending" && !r.run_dir.empty() && fs::exists(res)) {
    std::ifstream f(res);
    const auto j = nlohmann::json::parse(f, nullptr, false);
    if (!j.is_discarded()) {
      r.metrics = flatten_results(j);
      add_scenario_time_columns(config, r.metrics);
      add_plans_csv_columns(out_dir / r.run_dir / "plans.csv", r.metrics);
      r.collided = read_episode_collisions(out_dir / r.run_dir / "episodes.csv");
      const double offered = offered_bytes_per_tick(j);
      if (!std::isnan(offered)) r.metrics["channel.offered_bytes_per_tick"] = offered;
      const double received = received_bytes_per_tick(r.metrics);
      if (!std::isnan(received)) r.metrics["received_bytes_per_tick"] = received;
    }
  }
  return r;
}

// Predictions: offered per tick = what the RSU put on its link; without RSU counters, the
// largest size any point differing only in its link received (the least impaired one).
void add_predictions(const SweepSpec& spec,
                     const std::vector<seal::agents::ScenarioConfig>& configs,
                     std::vector<PointRecord>& rows) {
  std::map<std::string, double> offered;
  auto group = [&](const Point& p) {
    std::string key;
    for (const auto& v : p.values) {
      const bool link = v.kind == AxisKind::kBandwidth || v.kind == AxisKind::kLoss ||
                        v.kind == AxisKind::kDelay || v.kind == AxisKind::kProfile;
      if (!link) key += v.axis + "=" + v.label + ";";
    }
    return key;
  };
  for (const auto& p : spec.points) {
    const auto& r = rows[p.index];
    const double b = r.metric("received_bytes_per_tick");
    if (r.status == "ok" && !std::isnan(b)) offered[group(p)] = std::max(offered[group(p)], b);
  }
  for (const auto& p : spec.points) {
    auto& r = rows[p.index];
    if (r.metrics.empty()) continue;
    double s = r.metric("channel.offered_bytes_per_tick");
    if (!(s > 0.0) && offered.count(group(p))) s = offered[group(p)];
    try {
      add_prediction(configs[p.index], s, r.metrics);
    } catch (const std::exception& ex) {
      std::fprintf(stderr, "seal-sweep: %s: no prediction: %s\n", p.id.c_str(), ex.what());
    }
  }
}

// points.csv, points.json and the report from whatever has been measured, and the summary on
// stdout.
void write_outputs(const SweepSpec& spec, const RunOptions& o, const ReportInput& in) {
  seal::common::write_file_atomic(o.out_dir / "points.csv", to_csv(spec.axes, in.rows));
  seal::common::write_file_atomic(o.out_dir / "points.json",
                                  to_json(spec.name, spec.axes, in.rows).dump(2) + "\n");
  const ReportOutput rep = write_report(in, o.out_dir, o.gnuplot);
  std::printf("\nSweep '%s' -> %s\n", spec.name.c_str(), o.out_dir.c_str());
  for (const auto& s : rep.summary) std::printf("- %s\n", s.c_str());
  for (const auto& w : rep.warnings) std::printf("- warning: %s\n", w.c_str());
  std::printf("points.csv, points.json, report.md, report.html, %zu plots in plots/\n",
              rep.plots.size());
}

}  // namespace

int run_sweep(const SweepSpec& spec, const RunOptions& o) {
  seal::common::create_folder(o.out_dir / "runs", "the sweep's output folder");
  const fs::path manifest_path = o.out_dir / "manifest.json";
  nlohmann::json manifest = load_manifest(spec, manifest_path);

  std::vector<seal::agents::ScenarioConfig> configs;
  for (const auto& p : spec.points)
    configs.push_back(
        seal::agents::load_scenario(spec.scenario, point_overrides(spec, p), o.base_dir));

  // A point is done when the manifest says ok for the same config and its results exist.
  std::vector<std::string> sha;
  std::vector<std::size_t> todo;
  for (const auto& p : spec.points) {
    sha.push_back(point_config_sha256(spec, p));
    const auto& m = manifest["points"];
    const bool done = m.contains(p.id) && m[p.id].value("status", "") == "ok" &&
                      m[p.id].value("config_sha256", "") == sha.back() &&
                      fs::exists(o.out_dir / m[p.id].value("run_dir", "") / "results.json");
    if (!done) todo.push_back(p.index);
  }
  const std::size_t already = spec.points.size() - todo.size();
  int rc = 0;
  bool interrupted = false;
  const auto t0 = Clock::now();

  if (!o.report_only && !todo.empty()) {
    if (already > 0) {
      std::fprintf(stderr, "seal-sweep: resuming: %zu of %zu points already done, %zu to run\n",
                   already, spec.points.size(), todo.size());
    }
    if (const int p = preflight(configs, todo, o); p != 0) return p;
    PointRunner runner(spec, o, manifest, manifest_path, sha, todo, already, t0);
    rc = runner.run();
    interrupted = runner.interrupted();
  }

  ReportInput in;
  in.spec = &spec;
  for (const auto& p : spec.points) {
    in.rows.push_back(
        point_row(p, manifest["points"], sha[p.index], configs[p.index], o.out_dir, in.elapsed_s));
  }
  add_predictions(spec, configs, in.rows);
  in.paired_baseline = add_paired_columns(in.rows);
  in.configs = configs;
  write_outputs(spec, o, in);
  if (interrupted) return 130;
  for (const auto& r : in.rows) {
    if (r.status == "failed") rc = 4;
  }
  return rc;
}

}  // namespace seal::sweep
