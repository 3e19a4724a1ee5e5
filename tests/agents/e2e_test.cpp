// End-to-end runs through seal-launch: real seal-rsu and seal-vehicle processes exchanging DDS
// traffic through the channel shim, checked against seal-eval on the same frames.
// Uses the shipped checkpoint models/seal-base.pt (or $SEAL_E2E_MODEL). Domains 40..51 (48 is
// vehicle_agent_test's).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "seal/bag/reader.hpp"
#include "seal/common/files.hpp"
#include "seal/common/process.hpp"
#include "seal/idl/integrity.hpp"
#include "seal/idl/topics.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kBin = SEAL_BIN_DIR;
const fs::path kSource = SEAL_SOURCE_DIR;

using seal::common::wait_exit;

json read_json(const fs::path& p) { return json::parse(seal::common::read_file(p)); }

// Runs a command to completion; its exit code (-1: not started), its output in `output`.
int run(const std::vector<std::string>& args, std::string* output = nullptr) {
  return seal::common::run_capture(args, output);
}

// Starts a command with its output in the file `out`.
pid_t start(const std::vector<std::string>& args, const fs::path& out) {
  seal::common::SpawnOptions o;
  o.log = out;
  o.truncate_log = true;
  return seal::common::spawn(args, o);
}

class EndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("seal-e2e-" + std::to_string(getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    data_ = root_ / "data";
    std::string log;
    ASSERT_EQ(run({(kBin / "seal-gen").string(), "--out", data_.string(), "--sequences", "2",
                   "--frames-per-sequence", "6", "--seed", "5", "--resolution", "480x270"},
                  &log),
              0)
        << log;
    ASSERT_EQ(
        run({(kBin / "seal-weather").string(), "--in", data_.string(), "--out", data_.string(),
             "--weather", "snow,fog", "--seed", "5", "--no-progress", "--contact-rows", "0"},
            &log),
        0)
        << log;
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  // Writes a scenario for the tiny dataset; `extra` is appended YAML.
  fs::path scenario(const std::string& name, int domain, const std::string& extra) const {
    const fs::path p = root_ / (name + ".yaml");
    std::ofstream out(p);
    // rate_hz: 8 unless `extra` sets it (a key may appear once).
    const bool own_rate =
        extra.rfind("rate_hz:", 0) == 0 || extra.find("\nrate_hz:") != std::string::npos;
    out << "name: " << name << "\nseed: 3\n"
        << (own_rate ? "" : "rate_hz: 8\n") << "timeout_s: 180\ndomain_id: " << domain
        << "\ndataset: {path: " << data_.string() << ", generate: false, resolution: 480x270}\n"
        << extra;
    return p;
  }

  json launch(const fs::path& scenario_file, const std::string& run_name, int* rc = nullptr) const {
    std::string log;
    const fs::path dir = root_ / run_name;
    const int code =
        run({(kBin / "seal-launch").string(), scenario_file.string(), "--out", dir.string()}, &log);
    if (rc)
      *rc = code;
    else
      EXPECT_EQ(code, 0) << log;
    return fs::exists(dir / "results.json") ? read_json(dir / "results.json") : json();
  }

  json eval(const std::vector<std::string>& extra) const {
    const fs::path out = root_ / ("eval-" + std::to_string(counter_++) + ".json");
    std::vector<std::string> args = {(kBin / "seal-eval").string(),
                                     "--checkpoint",
                                     model().string(),
                                     "--data",
                                     data_.string(),
                                     "--json",
                                     out.string(),
                                     "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::string log;
    EXPECT_EQ(run(args, &log), 0) << log;
    return read_json(out);
  }

  // The shipped checkpoint, or $SEAL_E2E_MODEL.
  static fs::path model() {
    const char* env = std::getenv("SEAL_E2E_MODEL");
    return env ? fs::path(env) : kSource / "models" / "seal-base.pt";
  }

  static void expect_same_metrics(const json& a, const json& b, const std::string& where) {
    ASSERT_EQ(a["frames"], b["frames"]) << where;
    for (const char* key : {"l2_at", "l2_avg", "col_at", "col_any"}) {
      if (!a.contains(key) && !b.contains(key)) continue;
      ASSERT_TRUE(a.contains(key) && b.contains(key)) << where << " " << key;
      for (const char* h : {"2.5", "3.5", "4.5"}) {
        EXPECT_NEAR(a[key][h].get<double>(), b[key][h].get<double>(), 1e-4)
            << where << " " << key << "@" << h;
      }
    }
  }

  static inline fs::path root_;
  static inline fs::path data_;
  static inline int counter_ = 0;
};

const char* kVehicle =
    "vehicle: {model: MODEL, label_source: LABEL, policy: POLICY, wait_ms: WAIT, "
    "barrier_timeout_s: BARRIER}\n";

// `wait_ms` bounds how long each tick waits for its frame (every tick, when nothing arrives);
// `barrier_s` how long the vehicle waits for the RSU's START before it starts alone.
std::string vehicle(const std::string& label, const std::string& policy, int wait_ms = 2000,
                    int barrier_s = 6) {
  std::string v = kVehicle;
  v.replace(v.find("WAIT"), 4, std::to_string(wait_ms));
  v.replace(v.find("BARRIER"), 7, std::to_string(barrier_s));
  const char* env = std::getenv("SEAL_E2E_MODEL");
  v.replace(v.find("MODEL"), 5,
            env ? std::string(env) : (kSource / "models" / "seal-base.pt").string());
  v.replace(v.find("LABEL"), 5, label);
  v.replace(v.find("POLICY"), 6, policy);
  return v;
}

TEST_F(EndToEnd, IdealLinkStoredJpegMatchesSealEval) {
  const auto s =
      scenario("ideal", 40, "rsu: {encoding: jpeg-stored}\n" + vehicle("descriptor", "wait"));
  const json r = launch(s, "ideal");
  ASSERT_TRUE(r.contains("overall"));
  EXPECT_EQ(r["run"]["ticks_planned"], r["run"]["ticks_expected"]);
  EXPECT_DOUBLE_EQ(r["overall"]["infra_fresh_fraction"].get<double>(), 1.0);
  EXPECT_GT(r["overall"]["bps_wire"].get<double>(), r["overall"]["bps_payload"].get<double>());
  EXPECT_TRUE(r["overall"].contains("latency_ms"));
  const json e = eval({"--label-source", "descriptor", "--infra", "image"});
  expect_same_metrics(r["overall"], e["overall"], "overall");
  for (const char* w : {"normal", "snow", "fog"}) {
    ASSERT_TRUE(r["by_weather"].contains(w)) << w;
    expect_same_metrics(r["by_weather"][w], e["by_weather"][w], w);
  }
  expect_same_metrics(r["baselines"]["constant_velocity"]["overall"],
                      e["baselines"]["constant_velocity"]["overall"], "constant velocity");
}

TEST_F(EndToEnd, TotalLossOnRsuLinkPlansEveryTickLikeNoInfrastructure) {
  const auto s = scenario("total-loss", 42,
                          "rsu: {encoding: jpeg-stored}\n" + vehicle("predicted", "wait", 100) +
                              "links:\n  rsu_to_vehicle:\n    name: blackout\n    loss: {model: "
                              "bernoulli, probability: 1.0}\n");
  // The RSU never discovers the vehicle through a dead link: it gives up at its barrier or is
  // stopped by seal-launch. The vehicle planned every tick alone: a complete run (exit 0) whose
  // record says the RSU never started it.
  int rc = 0;
  const json r = launch(s, "total-loss", &rc);
  EXPECT_EQ(rc, 0);
  ASSERT_TRUE(r.contains("overall"));
  EXPECT_EQ(r["launch"]["exit_codes"]["vehicle"], 0);
  EXPECT_EQ(r["launch"]["rsu_started"], false);
  EXPECT_EQ(r["launch"]["warnings"].size(), 1u);
  EXPECT_EQ(r["run"]["start_barrier"], "timeout");
  EXPECT_EQ(r["run"]["ticks_planned"], r["run"]["ticks_expected"]);
  EXPECT_EQ(r["overall"]["frames"], r["run"]["ticks_expected"]);
  EXPECT_DOUBLE_EQ(r["overall"]["infra_fresh_fraction"].get<double>(), 0.0);
  const json e = eval({"--label-source", "predicted", "--infra", "none"});
  expect_same_metrics(r["overall"], e["overall"], "overall");
}

TEST_F(EndToEnd, KillingTheRsuLeavesTheVehiclePlanningAndResultsComplete) {
  const auto s =
      scenario("rsu-killed", 44,
               "rate_hz: 4\nrsu: {encoding: jpeg-stored}\n" + vehicle("descriptor", "newest"));
  const fs::path dir = root_ / "rsu-killed";
  const pid_t launch_pid = start(
      {(kBin / "seal-launch").string(), s.string(), "--out", dir.string()}, root_ / "killed.out");
  ASSERT_GT(launch_pid, 0);
  // Wait until the RSU has started publishing, then kill it hard.
  pid_t rsu = 0;
  for (int i = 0; i < 600 && rsu == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    std::ifstream log(dir / "rsu.log");
    std::stringstream ss;
    ss << log.rdbuf();
    if (ss.str().find("START sent") != std::string::npos && fs::exists(dir / "pids.json")) {
      rsu = read_json(dir / "pids.json")["rsu"].get<pid_t>();
    }
  }
  ASSERT_GT(rsu, 0) << "the RSU never started";
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));  // ~10 ticks with the RSU
  ASSERT_EQ(kill(rsu, SIGKILL), 0);
  const int rc = wait_exit(launch_pid);
  EXPECT_EQ(rc, 4) << "seal-launch should report the failed RSU";
  const json r = read_json(dir / "results.json");
  EXPECT_EQ(r["launch"]["rsu_started"], true);
  EXPECT_EQ(r["run"]["ticks_planned"], r["run"]["ticks_expected"]);
  EXPECT_TRUE(r["run"]["complete"].get<bool>());
  EXPECT_EQ(r["launch"]["exit_codes"]["rsu"], 128 + SIGKILL);
  EXPECT_EQ(r["launch"]["exit_codes"]["vehicle"], 0);
  const double fresh = r["overall"]["infra_fresh_fraction"].get<double>();
  EXPECT_GT(fresh, 0.0);
  EXPECT_LT(fresh, 1.0);
  // frames.csv has one row per tick plus the header.
  std::ifstream csv(dir / "frames.csv");
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, r["run"]["ticks_expected"].get<int>() + 1);
}

TEST_F(EndToEnd, RsuThatNeverStartsLeavesACompleteRunWithAWarning) {
  // seal-rsu is a stand-in that fails at once; seal-vehicle is the real one.
  const fs::path bin = root_ / "rsu-fails-bin";
  fs::create_directories(bin);
  fs::create_symlink(kBin / "seal-vehicle", bin / "seal-vehicle");
  std::ofstream(bin / "seal-rsu") << "#!/bin/sh\necho 'seal-rsu: stand-in that cannot start' >&2\n"
                                     "exit 1\n";
  fs::permissions(bin / "seal-rsu", fs::perms::owner_all);
  const auto s = scenario("rsu-fails", 46, vehicle("descriptor", "wait", 100));
  const fs::path dir = root_ / "rsu-fails";
  std::string out;
  const int rc = run({(kBin / "seal-launch").string(), s.string(), "--out", dir.string(),
                      "--bin-dir", bin.string()},
                     &out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("warning: seal-rsu never started the run"), std::string::npos) << out;
  EXPECT_NE(out.find("seal-rsu never started the run (exit 1, see " + (dir / "rsu.log").string()),
            std::string::npos)
      << out;
  const json r = read_json(dir / "results.json");
  EXPECT_TRUE(r["run"]["complete"].get<bool>());
  EXPECT_EQ(r["run"]["start_barrier"], "timeout");
  EXPECT_EQ(r["launch"]["exit_codes"]["rsu"], 1);
  EXPECT_EQ(r["launch"]["rsu_started"], false);
  ASSERT_EQ(r["launch"]["warnings"].size(), 1u);
  EXPECT_NE(r["launch"]["warnings"][0].get<std::string>().find("without infrastructure data"),
            std::string::npos);
}

// Column `name` of a run folder's frames.csv, one cell per tick.
std::vector<std::string> frames_column(const fs::path& dir, const std::string& name) {
  std::ifstream csv(dir / "frames.csv");
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> header;
  for (std::stringstream h(line); std::getline(h, line, ',');) header.push_back(line);
  const auto col = std::find(header.begin(), header.end(), name) - header.begin();
  EXPECT_LT(col, static_cast<long>(header.size())) << "frames.csv has no " << name << " column";
  std::vector<std::string> out;
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    for (std::stringstream c(line); std::getline(c, line, ',');) cells.push_back(line);
    out.push_back(static_cast<std::size_t>(col) < cells.size() ? cells[col] : "");
  }
  return out;
}

// frames.csv's infra_fresh column of a run folder, one entry per tick.
std::vector<bool> fresh_ticks(const fs::path& dir) {
  std::vector<bool> fresh;
  for (const auto& cell : frames_column(dir, "infra_fresh")) fresh.push_back(cell == "1");
  return fresh;
}

// The median of a numeric frames.csv column over the ticks that used RSU data.
double median_used(const fs::path& dir, const std::string& name) {
  const auto used = frames_column(dir, "infra_used");
  const auto cells = frames_column(dir, name);
  std::vector<double> v;
  for (std::size_t k = 0; k < cells.size() && k < used.size(); ++k) {
    if (used[k] == "1") v.push_back(std::stod(cells[k]));
  }
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The first tick at or after scenario time `t_s` with fresh RSU data; -1 when none.
int first_fresh_from(const std::vector<bool>& fresh, double t_s, double rate_hz = 8.0) {
  for (std::size_t k = static_cast<std::size_t>(std::ceil(t_s * rate_hz)); k < fresh.size(); ++k) {
    if (fresh[k]) return static_cast<int>(k);
  }
  return -1;
}

// faults.rsu_restarts: seal-launch kills the RSU at 1.0 s and starts it again at 1.5 s; the new
// RSU reads the vehicle's RUNNING (t0) and publishes on the same timeline, so the vehicle has
// fresh frames again a bounded time later. Without the rejoin a restarted RSU began its own
// timeline at tick 0 and every frame it sent was seconds stale.
TEST_F(EndToEnd, RestartedRsuRejoinsTheRunAndTheVehicleHasFreshDataAgain) {
  const auto s = scenario("rsu-restart", 41,
                          "rsu: {encoding: jpeg-stored}\n" + vehicle("descriptor", "newest") +
                              "faults: {rsu_restarts: [{at_s: 1.0, down_s: 0.5}]}\n");
  const json r = launch(s, "rsu-restart");
  ASSERT_TRUE(r.contains("run"));
  EXPECT_TRUE(r["run"]["complete"].get<bool>());
  EXPECT_EQ(r["launch"]["exit_codes"]["rsu"], 0) << "the restarted RSU ends the run normally";
  ASSERT_EQ(r["launch"]["faults"].size(), 1u) << r["launch"].dump();
  const json f = r["launch"]["faults"][0];
  EXPECT_EQ(f["kind"], "rsu_restart");
  EXPECT_EQ(f["killed_exit"], 128 + SIGKILL);
  EXPECT_NEAR(f["killed_at_s"].get<double>(), 1.0, 0.2);
  const double restarted = f["restarted_at_s"].get<double>();
  EXPECT_NEAR(restarted, 1.5, 0.2);
  const std::string log = seal::common::read_file(f["log"].get<std::string>());
  EXPECT_NE(log.find("joining it at tick"), std::string::npos) << log;

  const std::vector<bool> fresh = fresh_ticks(root_ / "rsu-restart");
  ASSERT_EQ(fresh.size(), 36u);
  // Fresh before the kill (tick 0 may plan before the first frame is in) ...
  for (int k = 1; k < 8; ++k) EXPECT_TRUE(fresh[k]) << "tick " << k << " before the kill";
  // ... none from 1.0 s + staleness (500 ms) until the new RSU is up (its start-up alone takes
  // about 0.8 s) ...
  for (int k = 13; k <= 14; ++k) EXPECT_FALSE(fresh[k]) << "tick " << k << " while it is down";
  // ... and fresh again a bounded time after the restart (measured: 1.3 s; SPDP announces every
  // second), to the end.
  const int back = first_fresh_from(fresh, restarted);
  ASSERT_GE(back, 0) << "no fresh RSU data after the restart";
  const double recovery_s = back / 8.0 - restarted;
  EXPECT_LT(recovery_s, 2.5);
  int fresh_after = 0;
  for (std::size_t k = back; k < fresh.size(); ++k) fresh_after += fresh[k] ? 1 : 0;
  EXPECT_GE(fresh_after, static_cast<int>(fresh.size()) - back - 2);
  int without = 0;
  for (std::size_t k = 1; k < fresh.size(); ++k) without += fresh[k] ? 0 : 1;
  std::printf(
      "rsu restart at %.3f s, up at %.3f s: fresh again at tick %d (%.3f s after the "
      "restart); %d of %zu ticks without fresh RSU data\n",
      f["killed_at_s"].get<double>(), restarted, back, recovery_s, without, fresh.size());
}

// faults.rsu_start_delay_s past vehicle.barrier_timeout_s: the vehicle starts alone, the RSU
// starts 4 s after the vehicle process, finds the vehicle RUNNING and joins its timeline; the run
// is not reported as one without infrastructure. 4 Hz: 36 ticks are 9 s.
TEST_F(EndToEnd, LateJoiningRsuJoinsTheVehiclesTimeline) {
  const std::string v = vehicle("descriptor", "newest", 2000, 1);
  const auto s = scenario(
      "rsu-late", 43,
      "rate_hz: 4\nrsu: {encoding: jpeg-stored}\n" + v + "faults: {rsu_start_delay_s: 4}\n");
  const json r = launch(s, "rsu-late");
  ASSERT_TRUE(r.contains("run"));
  EXPECT_TRUE(r["run"]["complete"].get<bool>());
  EXPECT_EQ(r["run"]["start_barrier"], "timeout");
  EXPECT_EQ(r["launch"]["rsu_started"], false);
  EXPECT_EQ(r["launch"]["rsu_joined_late"], true);
  EXPECT_TRUE(r["launch"]["warnings"].empty()) << r["launch"]["warnings"].dump();
  ASSERT_EQ(r["launch"]["faults"].size(), 1u) << r["launch"].dump();
  ASSERT_TRUE(r["launch"]["faults"][0]["started_at_s"].is_number()) << r["launch"].dump();
  const double started = r["launch"]["faults"][0]["started_at_s"].get<double>();
  // The vehicle's t0 is 0.2 s after its start-up (about 0.8 s) and its 1 s barrier.
  EXPECT_GT(started, 0.0);
  EXPECT_LT(started, 3.5);
  const std::vector<bool> fresh = fresh_ticks(root_ / "rsu-late");
  ASSERT_EQ(fresh.size(), 36u);
  for (int k = 0; k < static_cast<int>(started * 4.0); ++k)
    EXPECT_FALSE(fresh[k]) << "tick " << k << " before the RSU started";
  const int first = first_fresh_from(fresh, started, 4.0);
  ASSERT_GE(first, 0) << "the late RSU never delivered fresh data";
  const double join_s = first / 4.0 - started;
  // Start-up (~0.8 s), rediscovery (announcements every 1 s) and the 200 ms lead: 1.1-1.9 s
  // measured, 3.55 s once while the whole suite ran at -j2. A late RSU that never joins fails
  // the ASSERT above; this bounds how late it joins.
  EXPECT_LT(join_s, 4.0);
  std::printf("late RSU started at %.3f s: first fresh tick %d (%.3f s after its start)\n", started,
              first, join_s);
}

// faults.rsu_clock_offset_s: the RSU's host clock is off. It sets t0 and sends tick k's data at
// t0 + k / rate on its own clock, so 0.3 s behind means every frame arrives 0.3 s late (at 8 Hz
// the newest one in at a tick is 3 ticks old: 375 ms) and 0.3 s ahead means 0.3 s early. The
// vehicle's freshness compares scenario-time stamps, so the ages it reports are the true ones in
// both cases; only its network latency (receive time minus capture time, two clocks) carries
// the offset.
TEST_F(EndToEnd, RsuClockOffsetShowsAsTrueAgesAndOffsetLatency) {
  struct Case {
    double offset_s;
    double age_lo_ms, age_hi_ms, net_lo_ms, net_hi_ms;
  } cases[] = {{-0.3, 300, 450, 280, 450}, {+0.3, -60, 60, -320, -200}};
  for (const auto& c : cases) {
    const std::string name = c.offset_s < 0 ? "clock-behind" : "clock-ahead";
    const auto s =
        scenario(name, 48,
                 "rsu: {encoding: jpeg-stored}\n" + vehicle("descriptor", "newest") +
                     "faults: {rsu_clock_offset_s: " + std::to_string(c.offset_s) + "}\n");
    const json r = launch(s, name);
    ASSERT_TRUE(r.contains("run")) << name;
    EXPECT_TRUE(r["run"]["complete"].get<bool>()) << name;
    EXPECT_EQ(r["run"]["start_barrier"], "rsu") << name;
    ASSERT_EQ(r["launch"]["faults"].size(), 1u) << r["launch"].dump();
    EXPECT_EQ(r["launch"]["faults"][0]["kind"], "rsu_clock_offset");
    EXPECT_DOUBLE_EQ(r["launch"]["faults"][0]["offset_s"].get<double>(), c.offset_s);
    const double age = median_used(root_ / name, "infra_age_ms");
    const double net = median_used(root_ / name, "network_ms");
    EXPECT_GE(age, c.age_lo_ms) << name;
    EXPECT_LE(age, c.age_hi_ms) << name;
    EXPECT_GE(net, c.net_lo_ms) << name;
    EXPECT_LE(net, c.net_hi_ms) << name;
    const auto fresh = fresh_ticks(root_ / name);
    const auto n_fresh = std::count(fresh.begin(), fresh.end(), true);
    // Fresh (age <= 500 ms) from the first ticks whose data can have arrived.
    EXPECT_GE(n_fresh, static_cast<long>(fresh.size()) - 5) << name;
    std::printf("RSU clock %+.1f s: infra age p50 %.1f ms, network p50 %.1f ms, %ld of %zu fresh\n",
                c.offset_s, age, net, static_cast<long>(n_fresh), fresh.size());
  }
}

// A start delay longer than the run: the vehicle plans alone, the RSU is never started, and the
// record and the warning say so (no exit code of an RSU that never ran).
TEST_F(EndToEnd, RsuStartDelayLongerThanTheRunIsRecordedAsNotStarted) {
  const std::string v = vehicle("descriptor", "newest", 2000, 1);
  const auto s = scenario(
      "rsu-never", 45,
      "frames: 8\nrsu: {encoding: jpeg-stored}\n" + v + "faults: {rsu_start_delay_s: 600}\n");
  const json r = launch(s, "rsu-never");
  ASSERT_TRUE(r.contains("run"));
  EXPECT_TRUE(r["run"]["complete"].get<bool>());
  EXPECT_FALSE(r["launch"]["exit_codes"].contains("rsu"));
  ASSERT_EQ(r["launch"]["faults"].size(), 1u) << r["launch"].dump();
  EXPECT_TRUE(r["launch"]["faults"][0]["started_at_s"].is_null());
  EXPECT_EQ(r["launch"]["faults"][0]["skipped"], "the run ended before the delay");
  ASSERT_EQ(r["launch"]["warnings"].size(), 1u);
  EXPECT_EQ(r["launch"]["warnings"][0].get<std::string>().rfind(
                "seal-rsu was not started (faults.rsu_start_delay_s)", 0),
            0u)
      << r["launch"]["warnings"][0];
}

// A partition of the RSU's link from 1.5 s to 3 s of scenario time (8 Hz, staleness 500 ms):
// ticks up to 1.5 s + 500 ms still have a fresh frame, ticks from there to 3 s have none, and
// the first tick after 3 s has one again.
TEST_F(EndToEnd, LinkOutageLeavesTheTicksInsideItWithoutRsuData) {
  const auto s = scenario("partition", 49,
                          "rsu: {encoding: jpeg-stored}\n" + vehicle("descriptor", "newest") +
                              "links:\n  rsu_to_vehicle:\n    name: partition\n    outages: "
                              "[{start_s: 1.5, end_s: 3.0}]\n");
  const json r = launch(s, "partition");
  ASSERT_TRUE(r.contains("run"));
  ASSERT_EQ(r["run"]["start_barrier"], "rsu");
  const std::vector<bool> fresh = fresh_ticks(root_ / "partition");
  // Tick 0 may plan before the first frame is in (policy newest: no waiting).
  std::vector<int> without;
  for (std::size_t k = 1; k < fresh.size(); ++k) {
    if (!fresh[k]) without.push_back(static_cast<int>(k));
  }
  EXPECT_EQ(fresh.size(), 36u);
  // Ticks 16 (2.0 s) .. 23 (2.875 s) lack a fresh frame; one tick of slack at either end for
  // the camera skew and planning times (measured: 15 .. 24, fresh again at 3.125 s). Policy
  // newest does not wait: when the whole suite loads both cores, tick 25 can plan before the
  // first frame after the partition is in (seen: 15 .. 25).
  ASSERT_FALSE(without.empty());
  EXPECT_GE(without.front(), 15);
  EXPECT_LE(without.front(), 17);
  EXPECT_GE(without.back(), 22);
  EXPECT_LE(without.back(), 25);
  EXPECT_EQ(without.back() - without.front() + 1, static_cast<int>(without.size()))
      << "ticks without RSU data outside the partition";
  std::uint64_t outage_drops = 0;
  for (const auto& l : r["channel"]["rsu"]["links"])
    outage_drops += l["dropped"]["outage"]["datagrams"].get<std::uint64_t>();
  EXPECT_GT(outage_drops, 0u);
  std::printf(
      "partition 1.5-3.0 s: ticks %d..%d (%zu) without fresh RSU data, %llu datagrams "
      "dropped\n",
      without.front(), without.back(), without.size(),
      static_cast<unsigned long long>(outage_drops));
}

// Per ROS topic name: what a bag's db holds.
std::map<std::string, seal::bag::TopicStats> bag_stats(const seal::bag::Reader& bag) {
  std::map<std::string, seal::bag::TopicStats> out;
  for (const auto& [id, st] : bag.stats()) out[bag.topics().at(id).name] = st;
  return out;
}

// A recorded message back into its type (the bag stores its CDR with the encapsulation header).
template <class PubSubType, class T>
bool deserialize(const seal::bag::Message& m, T& out) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(m.data.size()));
  std::copy(m.data.begin(), m.data.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(m.data.size());
  return type.deserialize(&payload, &out);
}

// The frames of a bag's camera topic by frame index, with their publication times.
std::map<std::uint32_t, std::pair<seal::idl::CameraFrame, seal::bag::Message>> camera_frames(
    const seal::bag::Reader& bag) {
  std::map<std::uint32_t, std::pair<seal::idl::CameraFrame, seal::bag::Message>> out;
  auto cursor = bag.messages({"/seal/infra/camera"});
  for (seal::bag::Message m; cursor.next(m);) {
    seal::idl::CameraFrame f;
    EXPECT_TRUE((deserialize<seal::idl::CameraFramePubSubType>(m, f)));
    EXPECT_TRUE(seal::idl::intact(f)) << "frame " << f.frame_index();
    out[f.frame_index()] = {f, m};
  }
  return out;
}

TEST_F(EndToEnd, RecordedBagsHoldWhatTheRsuSentAndWhatCameThroughALossyLink) {
  const auto s =
      scenario("record", 50,
               "rsu: {encoding: jpeg-stored}\n" + vehicle("descriptor", "wait", 100, 10) +
                   "transport: shim\nrecord: {enabled: true}\nlinks:\n  rsu_to_vehicle:"
                   "\n    name: lossy\n    loss: {model: bernoulli, probability: 0.3}\n");
  // START (reliable) crosses the lossy link too and now and then arrives after the barrier
  // (seen with 10 s and 30 s barriers); the vehicle then starts alone. The bags must agree with
  // the counters either way, so the start path is not asserted.
  // Now and then (1 in 18 runs without recording) the vehicle discovers nothing of the RSU
  // through this link in the whole run: then the run is tried once more.
  std::string name = "record";
  json r = launch(s, name);
  ASSERT_TRUE(r.contains("run"));
  if (r["run"]["samples_received"].empty()) {
    std::printf("the vehicle received nothing through the lossy link; running again\n");
    name = "record-again";
    r = launch(s, name);
    ASSERT_TRUE(r.contains("run"));
  }
  const fs::path dir = root_ / name;
  ASSERT_EQ(r["launch"]["bags"]["rsu"], (dir / "bag-rsu").string());
  ASSERT_EQ(r["launch"]["bags"]["vehicle"], (dir / "bag-vehicle").string());
  const seal::bag::Reader rsu(dir / "bag-rsu"), veh(dir / "bag-vehicle");
  EXPECT_TRUE(rsu.has_reception_time() && veh.has_reception_time());
  const auto rs = bag_stats(rsu), vs = bag_stats(veh);
  const auto stat = [&](const auto& stats, const std::string& topic) {
    const auto it = stats.find(topic);
    if (it != stats.end()) return it->second;
    ADD_FAILURE() << "no " << topic << " in " << (&stats == &rs ? "the RSU's" : "the vehicle's")
                  << " bag; results: " << r.dump();
    return seal::bag::TopicStats{};
  };
  // The RSU's bag: every sample it wrote (rsu.json counts them), nothing else.
  const json& written = r["rsu"]["samples_written"];
  ASSERT_TRUE(written.contains("/seal/infra/camera"));
  EXPECT_EQ(written.size(), rs.size());
  for (const auto& [topic, n] : written.items())
    EXPECT_EQ(rs.count(topic) ? stat(rs, topic).count : 0, n.get<std::uint64_t>()) << topic;
  EXPECT_EQ(stat(rs, "/seal/infra/camera").count, r["rsu"]["ticks_published"].get<std::uint64_t>());
  if (r["run"]["start_barrier"] == "rsu") {  // else the RSU may have joined late: no START
    EXPECT_EQ(stat(rs, "/seal/run_control").count, 2u);  // START, FINISHED
  }
  EXPECT_EQ(stat(rs, "/seal/infra/camera").latency_count, 0u);  // sent: no reception time
  // The vehicle's bag: what its readers took from the RSU (run.samples_received), fewer frames
  // than were sent through 30 % loss, and its own plans.
  // Received samples are the ones with a reception time; /seal/run_control also holds the
  // vehicle's own READY and RUNNING, without one.
  const json& got = r["run"]["samples_received"];
  for (const auto& [topic, n] : got.items())
    EXPECT_EQ(vs.count(topic) ? stat(vs, topic).latency_count : 0, n.get<std::uint64_t>()) << topic;
  const auto got_n = [&](const char* topic) { return got.value(topic, std::uint64_t{0}); };
  EXPECT_EQ(got_n("/seal/infra/camera"), stat(vs, "/seal/infra/camera").count);
  EXPECT_EQ(got_n("/seal/infra/descriptor"), stat(vs, "/seal/infra/descriptor").count);
  EXPECT_EQ(stat(vs, "/seal/run_control").count, got_n("/seal/run_control") + 2);
  ASSERT_TRUE(vs.count("/seal/infra/camera"));
  EXPECT_LT(stat(vs, "/seal/infra/camera").count, stat(rs, "/seal/infra/camera").count);
  EXPECT_GT(stat(vs, "/seal/infra/camera").count, 0u);
  EXPECT_EQ(stat(vs, "/seal/vehicle/planned_trajectory").count,
            r["run"]["ticks_planned"].get<std::uint64_t>());
  EXPECT_EQ(stat(vs, "/seal/vehicle/planned_trajectory").latency_count, 0u);
  for (const auto& [id, t] : veh.topics()) {
    EXPECT_EQ(t.serialization_format, "cdr");
    if (t.name == "/seal/infra/camera") {
      EXPECT_EQ(t.type, "seal_msgs/msg/CameraFrame");
    } else if (t.name == "/seal/vehicle/planned_trajectory") {
      EXPECT_EQ(t.type, "seal_msgs/msg/PlannedTrajectory");
    }
  }
  // Received samples carry a reception time no earlier than their publication.
  auto cursor = veh.messages({"/seal/infra/camera", "/seal/infra/descriptor"});
  std::size_t received = 0;
  for (seal::bag::Message m; cursor.next(m); ++received) {
    ASSERT_TRUE(m.reception_ns.has_value()) << m.topic;
    EXPECT_GE(*m.reception_ns, m.publication_ns) << m.topic;
  }
  EXPECT_EQ(received,
            stat(vs, "/seal/infra/camera").count + stat(vs, "/seal/infra/descriptor").count);
  // Each frame the vehicle recorded is one the RSU sent: the same tick, header and bytes,
  // published (DDS source timestamp) just after the RSU took its publication time.
  const auto sent = camera_frames(rsu), came = camera_frames(veh);
  EXPECT_EQ(sent.size(), stat(rs, "/seal/infra/camera").count);
  for (const auto& [k, fm] : came) {
    ASSERT_TRUE(sent.count(k)) << "frame " << k;
    const auto& [f, m] = fm;
    const auto& [f0, m0] = sent.at(k);
    EXPECT_LT(k, r["run"]["ticks_expected"].get<std::uint32_t>());
    EXPECT_EQ(f.header().frame_id(), "rsu0/camera");
    EXPECT_EQ(f.header().stamp().sec(), f0.header().stamp().sec()) << k;
    EXPECT_EQ(f.header().stamp().nanosec(), f0.header().stamp().nanosec()) << k;
    EXPECT_EQ(f.sequence_id(), f0.sequence_id()) << k;
    EXPECT_EQ(f.data(), f0.data()) << k;
    EXPECT_EQ(m.data, m0.data) << k;
    EXPECT_GE(m.publication_ns, m0.publication_ns) << k;
    EXPECT_LT(m.publication_ns - m0.publication_ns, 1'000'000'000) << k;
  }
  std::printf("recorded: RSU bag %llu frames, vehicle bag %llu frames (30 %% loss), start %s\n",
              static_cast<unsigned long long>(stat(rs, "/seal/infra/camera").count),
              static_cast<unsigned long long>(stat(vs, "/seal/infra/camera").count),
              r["run"]["start_barrier"].get<std::string>().c_str());
}

// seal-replan on the vehicle's bag of a run through a lossy link: with the run's checkpoint every
// plan comes out bit-identical and each tick used the infrastructure tick frames.csv names; with
// a tiny model trained here the plans differ and the comparison is printed.
TEST_F(EndToEnd, ReplanningARecordedRunReproducesItsPlansAndComparesAnotherModel) {
  const auto s =
      scenario("replan", 52,
               "rsu: {encoding: jpeg-stored}\n" + vehicle("descriptor", "newest", 100, 10) +
                   "transport: shim\nrecord: {enabled: true}\nlinks:\n  rsu_to_vehicle:"
                   "\n    name: lossy\n    loss: {model: bernoulli, probability: 0.5}\n");
  const json r = launch(s, "replan");
  ASSERT_TRUE(r.contains("run"));
  const fs::path dir = root_ / "replan";
  const fs::path same = root_ / "replan-same.json", other = root_ / "replan-other.json";
  std::string log;
  ASSERT_EQ(run({(kBin / "seal-replan").string(), dir.string(), "-q", "-o", same.string()}, &log),
            0)
      << log;
  const json a = read_json(same);
  const auto planned = r["run"]["ticks_planned"].get<std::size_t>();
  EXPECT_EQ(a["ticks_replanned"], planned);
  EXPECT_EQ(a["ticks_with_recorded_plan"], planned);
  EXPECT_EQ(a["identical_plans"], planned) << log;
  EXPECT_EQ(a["samples_missing"], 0);
  // The recorded plans, scored from the bag's float waypoints, score as the live run did.
  expect_same_metrics(a["recorded"], r["overall"], "recorded plans");
  expect_same_metrics(a["replanned"], r["overall"], "re-planned");
  // Each tick used the infrastructure tick the vehicle's frames.csv names (-1: none).
  std::ifstream csv(dir / "frames.csv");
  std::string line;
  std::getline(csv, line);
  std::size_t k = 0, without = 0;
  for (; std::getline(csv, line); ++k) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
    ASSERT_GT(cells.size(), 7u);
    ASSERT_LT(k, a["ticks"].size());
    EXPECT_EQ(a["ticks"][k]["infra_tick"].get<long>(), std::stol(cells[7])) << "tick " << k;
    if (cells[7] == "-1") ++without;
  }
  EXPECT_EQ(k, planned);
  // Another model: a tiny one trained for two steps on the same data.
  std::ofstream(root_ / "tiny.yaml")
      << "seed: 3\nthreads: 1\nout_dir: " << (root_ / "tiny").string() << "\ndata:\n  train: ["
      << data_.string() << "]\n  val: [" << data_.string()
      << "]\nstages:\n  - name: student\n    preset: tiny\n"
         "    epochs: 1\n    batch_size: 2\n    max_steps: 2\n";
  ASSERT_EQ(
      run({(kBin / "seal-train").string(), "--quiet", "--config", (root_ / "tiny.yaml").string()},
          &log),
      0)
      << log;
  ASSERT_EQ(run({(kBin / "seal-replan").string(), (dir / "bag-vehicle").string(), "-q", "--model",
                 (root_ / "tiny" / "student.pt").string(), "-o", other.string()},
                &log),
            0)
      << log;
  const json b = read_json(other);
  EXPECT_EQ(b["model"], "student.pt");
  EXPECT_EQ(b["recorded_model"], "seal-base.pt");
  EXPECT_LT(b["identical_plans"].get<std::size_t>(), planned);
  expect_same_metrics(b["recorded"], r["overall"], "recorded plans");
  EXPECT_NE(log.find("re-planned - recorded [95 % CI over worlds]"), std::string::npos) << log;
  EXPECT_NE(log.find("with student.pt (recorded with seal-base.pt)"), std::string::npos) << log;
  // The RSU's bag is not one to re-plan: a clear error.
  EXPECT_EQ(run({(kBin / "seal-replan").string(), (dir / "bag-rsu").string(), "-q"}, &log), 2);
  EXPECT_NE(log.find("bag-rsu: no attachment scenario.yaml"), std::string::npos) << log;
  std::printf("re-planned %zu ticks (%zu without infrastructure): %zu identical; tiny model %zu\n",
              planned, without, a["identical_plans"].get<std::size_t>(),
              b["identical_plans"].get<std::size_t>());
}

// The plans of a vehicle bag by tick: x, y, yaw and status.
std::map<std::uint32_t, std::vector<float>> plans(const seal::bag::Reader& bag) {
  std::map<std::uint32_t, std::vector<float>> out;
  auto cursor = bag.messages({"/seal/vehicle/planned_trajectory"});
  for (seal::bag::Message m; cursor.next(m);) {
    seal::idl::PlannedTrajectory p;
    EXPECT_TRUE((deserialize<seal::idl::PlannedTrajectoryPubSubType>(m, p)));
    std::vector<float> v(p.x().begin(), p.x().end());
    v.insert(v.end(), p.y().begin(), p.y().end());
    v.insert(v.end(), p.yaw().begin(), p.yaw().end());
    v.push_back(p.status());
    out[p.frame_index()] = v;
  }
  return out;
}

// Column `col` of a frames.csv.
std::vector<std::string> csv_column(const fs::path& file, std::size_t col) {
  std::ifstream in(file);
  std::vector<std::string> out;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (std::size_t i = 0; i <= col && std::getline(row, cell, ','); ++i) {
    }
    out.push_back(cell);
  }
  return out;
}

// seal-replay plays a recorded run's bags into a live seal-vehicle (no RSU) over an ideal link:
// the RSU's bag delivers every frame the RSU sent; the vehicle's bag replays what came through a
// link partitioned from 1 s to 2.5 s at its reception times, so the new vehicle chooses the same
// infrastructure tick at every tick and publishes the same plans, bit for bit.
TEST_F(EndToEnd, ReplayingBagsIntoALiveVehicleReproducesWhatItReceived) {
  const auto s =
      scenario("replay", 53,
               "rsu: {encoding: jpeg-stored}\n" + vehicle("descriptor", "wait", 100, 10) +
                   "transport: shim\nrecord: {enabled: true}\nlinks:\n  rsu_to_vehicle:"
                   "\n    name: partition\n    outages: [{start_s: 1.0, end_s: 2.5}]\n");
  const json a = launch(s, "replay");
  ASSERT_TRUE(a.contains("run"));
  ASSERT_EQ(a["run"]["start_barrier"], "rsu");
  const fs::path dir = root_ / "replay";
  const fs::path config = dir / "resolved.yaml";
  const auto play = [&](const std::string& bag, const std::string& name) {
    const fs::path out = root_ / name;
    fs::create_directories(out);
    const pid_t vehicle = start({(kBin / "seal-vehicle").string(), "--config", config.string(),
                                 "--run-dir", out.string(), "--set", "record.enabled=true"},
                                out / "vehicle.log");
    EXPECT_GT(vehicle, 0);
    std::string log;
    EXPECT_EQ(run({(kBin / "seal-replay").string(), "--config", config.string(), "--run-dir",
                   out.string(), "--set", "links.rsu_to_vehicle=ideal", "-q", (dir / bag).string()},
                  &log),
              0)
        << log;
    EXPECT_EQ(wait_exit(vehicle), 0);
    return std::make_pair(read_json(out / "results.json"), read_json(out / "replay.json"));
  };
  const seal::bag::Reader rsu(dir / "bag-rsu"), veh(dir / "bag-vehicle");
  const auto sent = bag_stats(rsu).at("/seal/infra/camera").count;
  // The RSU's bag: every frame it sent, played at its publication times.
  const auto [b, pb] = play("bag-rsu", "replay-rsu");
  EXPECT_EQ(pb["times"], "publication");
  EXPECT_EQ(pb["written"]["/seal/infra/camera"], sent);
  EXPECT_EQ(b["run"]["start_barrier"], "rsu");
  EXPECT_EQ(b["run"]["ticks_planned"], a["run"]["ticks_expected"]);
  EXPECT_EQ(b["run"]["samples_received"]["/seal/infra/camera"], sent);
  // The vehicle's bag: what came through the lossy link, at its reception times.
  const auto [c, pc] = play("bag-vehicle", "replay-vehicle");
  EXPECT_EQ(pc["times"], "reception");
  const auto got = a["run"]["samples_received"]["/seal/infra/camera"].get<std::uint64_t>();
  EXPECT_LT(got, sent);
  EXPECT_EQ(pc["written"]["/seal/infra/camera"], got);
  EXPECT_EQ(c["run"]["start_barrier"], "rsu");
  EXPECT_EQ(c["run"]["samples_received"]["/seal/infra/camera"], got);
  EXPECT_EQ(csv_column(root_ / "replay-vehicle" / "frames.csv", 7),
            csv_column(dir / "frames.csv", 7));  // infra_tick
  const auto before = plans(veh);
  const auto after = plans(seal::bag::Reader(root_ / "replay-vehicle" / "bag-vehicle"));
  EXPECT_EQ(after.size(), before.size());
  EXPECT_TRUE(after == before) << "the replayed stream gave other plans";
  // A corrupt bag: a clear error, exit 2.
  const fs::path cut = root_ / "cut";
  fs::create_directories(cut);
  fs::copy(dir / "bag-rsu" / "metadata.yaml", cut / "metadata.yaml");
  std::string log;
  EXPECT_EQ(run({(kBin / "seal-replay").string(), "--config", config.string(), "--run-dir",
                 cut.string(), "-q", cut.string()},
                &log),
            2);
  EXPECT_NE(log.find("bag-rsu_0.db3: missing"), std::string::npos) << log;
  std::printf("replayed: RSU bag %llu frames, vehicle bag %llu frames; late by at most %.1f ms\n",
              static_cast<unsigned long long>(sent), static_cast<unsigned long long>(got),
              std::max(pb["max_late_ms"].get<double>(), pc["max_late_ms"].get<double>()));
}

TEST_F(EndToEnd, CtrlCClosesBothBags) {
  const auto s = scenario("record-int", 51,
                          "rate_hz: 2\nrsu: {encoding: jpeg-stored}\n" +
                              vehicle("descriptor", "newest") + "record: {enabled: true}\n");
  const fs::path dir = root_ / "record-int";
  const pid_t launch_pid = start(
      {(kBin / "seal-launch").string(), s.string(), "--out", dir.string()}, root_ / "int.out");
  ASSERT_GT(launch_pid, 0);
  for (int i = 0; i < 600 && !fs::exists(dir / "started.json"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_TRUE(fs::exists(dir / "started.json")) << "the vehicle never started";
  std::this_thread::sleep_for(std::chrono::milliseconds(3000));  // ~6 of 36 ticks
  ASSERT_EQ(kill(launch_pid, SIGINT), 0);
  EXPECT_EQ(wait_exit(launch_pid), 130);
  const json r = read_json(dir / "results.json");
  EXPECT_TRUE(r["launch"]["interrupted"].get<bool>());
  EXPECT_FALSE(r["run"]["complete"].get<bool>());
  // Both agents closed their bags (metadata.yaml written: Reader opens them) with what they
  // counted.
  const seal::bag::Reader rsu(r["launch"]["bags"]["rsu"].get<std::string>());
  const seal::bag::Reader veh(r["launch"]["bags"]["vehicle"].get<std::string>());
  const auto rs = bag_stats(rsu), vs = bag_stats(veh);
  ASSERT_TRUE(rs.count("/seal/infra/camera"));
  EXPECT_EQ(rs.at("/seal/infra/camera").count,
            r["rsu"]["samples_written"]["/seal/infra/camera"].get<std::uint64_t>());
  EXPECT_LT(rs.at("/seal/infra/camera").count, r["run"]["ticks_expected"].get<std::uint64_t>());
  ASSERT_TRUE(vs.count("/seal/infra/camera"));
  EXPECT_EQ(vs.at("/seal/infra/camera").count,
            r["run"]["samples_received"]["/seal/infra/camera"].get<std::uint64_t>());
  EXPECT_EQ(vs.at("/seal/vehicle/planned_trajectory").count,
            r["run"]["ticks_planned"].get<std::uint64_t>());
}

TEST_F(EndToEnd, UnusableRunFolderIsABadInputNotACrash) {
  const auto s = scenario("folder", 47, vehicle("descriptor", "wait"));
  const fs::path file = root_ / "a-file";
  std::ofstream(file) << "x";
  const std::string launcher = (kBin / "seal-launch").string();
  // --runs-dir under a regular file: refused by --dry-run and by the run (it aborted, exit 134).
  for (const bool dry : {true, false}) {
    std::vector<std::string> args = {launcher, s.string(), "--runs-dir", (file / "runs").string()};
    if (dry) args.push_back("--dry-run");
    std::string out;
    EXPECT_EQ(run(args, &out), 2) << out;
    EXPECT_NE(out.find("cannot create the run folder " + (file / "runs").string()),
              std::string::npos)
        << out;
    EXPECT_NE(out.find(file.string() + " exists and is not a folder"), std::string::npos) << out;
  }
  // --out under /proc: no folder can be made there.
  std::string out;
  EXPECT_EQ(run({launcher, s.string(), "--out", "/proc/seal-e2e-run"}, &out), 2) << out;
  EXPECT_NE(out.find("cannot create the run folder /proc/seal-e2e-run: "), std::string::npos)
      << out;
  // A 240-character name: <name>-<timestamp> is longer than a file name may be.
  const std::string name(240, 'n');
  const auto long_name = scenario(name, 47, vehicle("descriptor", "wait"));
  for (const bool dry : {true, false}) {
    std::vector<std::string> args = {launcher, long_name.string(), "--runs-dir",
                                     (root_ / "runs").string()};
    if (dry) args.push_back("--dry-run");
    EXPECT_EQ(run(args, &out), 2) << out;
    EXPECT_NE(out.find("cannot create the run folder " + (root_ / "runs" / name).string()),
              std::string::npos)
        << out;
    EXPECT_NE(out.find("above the file system's limit of 255"), std::string::npos) << out;
  }
}

TEST_F(EndToEnd, DryRunChecksTheCheckpointTheDatasetPathAndTheFileItself) {
  const std::string launcher = (kBin / "seal-launch").string();
  std::ofstream(root_ / "notes.txt") << "not a checkpoint\n";
  const std::string data = "dataset: {path: " + data_.string() + ", generate: false}\n";
  struct Case {
    std::string yaml;
    std::string expect;
  } cases[] = {
      {"name: bad\n" + data + "vehicle: {model: " + (root_ / "missing.pt").string() + "}\n",
       "bad.yaml:3:18: vehicle.model: no such checkpoint"},
      {"name: bad\n" + data + "vehicle: {model: " + (root_ / "notes.txt").string() + "}\n",
       "bad.yaml:3:18: vehicle.model: " + (root_ / "notes.txt").string() +
           " is not a LibTorch checkpoint"},
      {"name: bad\ndataset: {path: " + (root_ / "notes.txt").string() + "}\n" +
           vehicle("descriptor", "wait"),
       "bad.yaml:2:17: dataset.path: " + (root_ / "notes.txt").string() +
           " exists and is not a folder"},
  };
  for (const auto& c : cases) {
    const fs::path p = root_ / "bad.yaml";
    std::ofstream(p) << c.yaml;
    for (const bool dry : {true, false}) {
      std::vector<std::string> args = {launcher, p.string(), "--out", (root_ / "bad-run").string()};
      if (dry) args.push_back("--dry-run");
      std::string out;
      EXPECT_EQ(run(args, &out), 2) << c.yaml;
      EXPECT_NE(out.find(c.expect), std::string::npos) << out;
    }
  }
  // A device is no scenario file: refused at once (it was read forever).
  std::string out;
  EXPECT_EQ(run({launcher, "/dev/zero", "--dry-run"}, &out), 2);
  EXPECT_NE(out.find("/dev/zero:0:0: not a regular file"), std::string::npos) << out;
}

// A PKI that DDS Security would refuse is refused before anything starts, naming the agent, the
// file and the flaw (Fast DDS itself logs nearly nothing for these).
TEST_F(EndToEnd, DryRunRefusesAnExpiredIdentityAndAnEditedGovernance) {
  const fs::path pki = root_ / "pki", tampered = root_ / "tampered-pki";
  std::string log;
  ASSERT_EQ(run({(kSource / "deploy/security/make-pki.sh").string(), "--out", pki.string()}, &log),
            0)
      << log;
  ASSERT_EQ(run({(kSource / "tests/multihost/make-bad-identities.sh").string(), pki.string(),
                 tampered.string()},
                &log),
            0)
      << log;
  const fs::path s = scenario("secured", 47, vehicle("descriptor", "wait"));
  auto launch = [&](const std::vector<std::string>& sets) {
    std::vector<std::string> args = {(kBin / "seal-launch").string(), s.string(), "--dry-run"};
    for (const auto& set : sets) args.insert(args.end(), {"--set", set});
    std::string out;
    EXPECT_EQ(run(args, &out), 2) << out;
    return out;
  };
  std::string out =
      launch({"security.enabled=true", "security.pki=" + pki.string(), "rsu.identity=expired"});
  EXPECT_NE(out.find("seal-launch: rsu: security: identity certificate " +
                     (pki / "expired/cert.pem").string() +
                     " has expired: it was valid until 2020-02-01 00:00:00 UTC"),
            std::string::npos)
      << out;
  out = launch(
      {"security.enabled=true", "security.pki=" + tampered.string(), "vehicle.identity=rsu"});
  EXPECT_NE(out.find("seal-launch: vehicle: security: governance " +
                     (tampered / "governance.p7s").string() +
                     ": its signature does not verify with the permissions CA"),
            std::string::npos)
      << out;
  // The same scenario with the valid PKI passes the dry run.
  EXPECT_EQ(run({(kBin / "seal-launch").string(), s.string(), "--dry-run", "--set",
                 "security.enabled=true", "--set", "security.pki=" + pki.string()},
                &out),
            0)
      << out;
}

TEST_F(EndToEnd, MalformedScenarioFilesAreRejectedWithFileLineAndField) {
  struct Case {
    std::string yaml;
    std::string expect;
  } cases[] = {
      {"name: bad\ndataset: {path: d}\nvehicle: {model: m, policy: sometimes}\n", "bad.yaml:3:"},
      {"name: bad\ndataset: {path: d}\nvehicle: {model: m}\nrate_hz: -2\n",
       "rate_hz: value -2 out of range"},
      {"name: bad\ndataset: {path: d}\nvehicle: {model: m}\nlinks: {rsu_to_vehicle: {rate: "
       "{rate_bps: -1}}}\n",
       "links.rsu_to_vehicle"},
      {"name: bad\n  dataset: [\n", "YAML syntax"},
  };
  for (const auto& c : cases) {
    const fs::path p = root_ / "bad.yaml";
    std::ofstream(p) << c.yaml;
    std::string out;
    EXPECT_EQ(run({(kBin / "seal-launch").string(), p.string(), "--dry-run"}, &out), 2) << c.yaml;
    EXPECT_NE(out.find(c.expect), std::string::npos) << out;
  }
  std::string out;
  EXPECT_EQ(run({(kBin / "seal-launch").string(), (root_ / "missing.yaml").string()}, &out), 2);
  EXPECT_NE(out.find("cannot open scenario file"), std::string::npos) << out;
}

}  // namespace
