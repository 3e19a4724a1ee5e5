// Closed loop over DDS through seal-launch: seal-world, seal-rsu and seal-vehicle as three
// processes, the RSU camera through the channel shim. Lockstep determinism (two runs, same seeds,
// ideal link: byte-identical per-episode metrics), the realtime clock (a delayed RSU frame is
// late), killing the RSU (the run completes without it) or the world (the run ends with partial
// results), a stalled world (lockstep: the same episodes), recording a run, re-planning its bag and
// replaying it into a new vehicle, and bad closed_loop values (exit 2, nothing started). Uses the
// shipped checkpoint. Domains 70..79 (78 and 79 each by two runs one after the other).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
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
#include "seal/idl/topics.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kBin = SEAL_BIN_DIR;
const fs::path kSource = SEAL_SOURCE_DIR;

json read_json(const fs::path& p) { return json::parse(seal::common::read_file(p)); }

int count_lines(const fs::path& p) {
  if (!fs::exists(p)) return 0;
  std::ifstream in(p);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

class ClosedLoopDds : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("seal-cl-e2e-" + std::to_string(getpid()));
    fs::create_directories(root_);
    fs::current_path(kSource);  // scenarios/closed-loop.yaml names models/seal-base.pt
  }
  void TearDown() override { fs::remove_all(root_); }

  // seal-launch scenarios/closed-loop.yaml with small episodes and `sets`.
  std::vector<std::string> command(const std::string& run, int domain,
                                   const std::vector<std::string>& sets) const {
    std::vector<std::string> args = {(kBin / "seal-launch").string(),
                                     (kSource / "scenarios/closed-loop.yaml").string(),
                                     "--out",
                                     (root_ / run).string(),
                                     "--set",
                                     "domain_id=" + std::to_string(domain),
                                     "--set",
                                     "closed_loop.camera=320x180",
                                     "--set",
                                     "timeout_s=300"};
    for (const auto& s : sets) {
      args.push_back("--set");
      args.push_back(s);
    }
    return args;
  }

  fs::path root_;
};

TEST_F(ClosedLoopDds, ThreeProcessesLockstepRunsAreByteIdentical) {
  const std::vector<std::string> small = {"closed_loop.episodes=2", "closed_loop.duration_s=4"};
  std::string log;
  ASSERT_EQ(seal::common::run_capture(command("a", 70, small), &log), 0) << log;
  ASSERT_EQ(seal::common::run_capture(command("b", 71, small), &log), 0) << log;
  const std::string a = seal::common::read_file(root_ / "a/episodes.csv");
  EXPECT_EQ(a, seal::common::read_file(root_ / "b/episodes.csv"));
  EXPECT_EQ(count_lines(root_ / "a/episodes.csv"), 3);  // header + 2 episodes
  // World, RSU and vehicle ran as processes of their own.
  const json pids = read_json(root_ / "a/pids.json");
  EXPECT_TRUE(pids.contains("world") && pids.contains("rsu") && pids.contains("vehicle"))
      << pids.dump();
  const json r = read_json(root_ / "a/results.json");
  const json& cl = r["closed_loop"];
  EXPECT_TRUE(cl["complete"].get<bool>()) << cl.dump();
  EXPECT_TRUE(cl["over_dds"].get<bool>());
  EXPECT_EQ(cl["arm"], "planner");
  ASSERT_EQ(cl["arms"].size(), 2u);
  EXPECT_EQ(cl["arms"][1]["arm"], "expert");
  // Every tick planned over the wire, nearly all with the RSU frame of the same tick.
  int plans = 0, used = 0, timeouts = 0;
  for (const auto& w : cl["wire"]) {
    plans += w["plans"].get<int>();
    used += w["infra_used"].get<int>();
    timeouts += w["timeouts"].get<int>();
  }
  EXPECT_GT(plans, 0);
  EXPECT_EQ(timeouts, 0);
  EXPECT_EQ(used, plans);
  EXPECT_EQ(count_lines(root_ / "a/plans.csv"), plans + 1);
  EXPECT_TRUE(r.contains("launch"));
  EXPECT_TRUE(r["channel"].contains("rsu")) << "the RSU's shim counters";
}

// Starts seal-launch and returns its pid once the world has finished `episodes` episodes.
pid_t start_and_wait(const std::vector<std::string>& args, const fs::path& run, int episodes) {
  seal::common::SpawnOptions o;
  o.log = run.string() + ".log";
  o.truncate_log = true;
  const pid_t pid = seal::common::spawn(args, o);
  for (int i = 0; i < 1200 && count_lines(run / "episodes.csv") < episodes + 1; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  return pid;
}

int agent_pid(const fs::path& run, const char* name) {
  return read_json(run / "pids.json")[name].get<int>();
}

TEST_F(ClosedLoopDds, KillingTheRsuLeavesWorldAndVehicleDriving) {
  const fs::path run = root_ / "kill-rsu";
  const pid_t launch = start_and_wait(
      command("kill-rsu", 72,
              {"closed_loop.episodes=3", "closed_loop.duration_s=4", "vehicle.wait_ms=200"}),
      run, 1);
  ASSERT_GT(launch, 0);
  ASSERT_EQ(kill(agent_pid(run, "rsu"), SIGKILL), 0);
  const int rc = seal::common::wait_exit(launch);
  EXPECT_EQ(rc, 0) << seal::common::read_file(run.string() + ".log");
  const json cl = read_json(run / "results.json")["closed_loop"];
  EXPECT_TRUE(cl["complete"].get<bool>());
  EXPECT_EQ(cl["episodes_done"], 3);
  // The last episode planned without the RSU: its frames stopped coming.
  const json& last = cl["wire"].back();
  EXPECT_EQ(last["infra_used"], 0) << cl["wire"].dump();
  EXPECT_EQ(last["timeouts"], 0);
}

TEST_F(ClosedLoopDds, KillingTheWorldEndsTheRunWithPartialResults) {
  const fs::path run = root_ / "kill-world";
  const pid_t launch = start_and_wait(
      command("kill-world", 73, {"closed_loop.episodes=50", "closed_loop.duration_s=4"}), run, 1);
  ASSERT_GT(launch, 0);
  ASSERT_EQ(kill(agent_pid(run, "world"), SIGTERM), 0);
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = seal::common::wait_exit(launch);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(30));
  EXPECT_EQ(rc, 4);  // the world did not finish
  const json r = read_json(run / "results.json");
  const json& cl = r["closed_loop"];
  EXPECT_FALSE(cl["complete"].get<bool>());
  EXPECT_GE(cl["episodes_done"].get<int>(), 1);
  EXPECT_LT(cl["episodes_done"].get<int>(), 50);
  EXPECT_EQ(cl["episodes"].size(), cl["episodes_done"].get<std::size_t>());
  EXPECT_TRUE(r.contains("launch"));
}

// Realtime: the world steps at time_scale and never waits. A 300 ms link delay beyond the
// vehicle's 100 ms wait makes every RSU frame one tick (500 ms) old when it is used; on an ideal
// link the frame of the same tick is used. Plans are applied when they arrive, after their tick.
TEST_F(ClosedLoopDds, RealtimeClockMakesADelayedFrameLate) {
  const std::vector<std::string> rt = {"closed_loop.clock=realtime", "closed_loop.episodes=1",
                                       "closed_loop.duration_s=5", "time_scale=1"};
  auto with = [&](std::vector<std::string> v, const std::vector<std::string>& more) {
    v.insert(v.end(), more.begin(), more.end());
    return v;
  };
  std::string log;
  ASSERT_EQ(seal::common::run_capture(
                command("rt-delay", 75,
                        with(rt, {"links.rsu_to_vehicle={name: slow, delay: {delay_ms: 300}}",
                                  "vehicle.wait_ms=100"})),
                &log),
            0)
      << log;
  ASSERT_EQ(
      seal::common::run_capture(command("rt-ideal", 76, with(rt, {"vehicle.wait_ms=1000"})), &log),
      0)
      << log;
  const json slow = read_json(root_ / "rt-delay/results.json")["closed_loop"];
  const json ideal = read_json(root_ / "rt-ideal/results.json")["closed_loop"];
  EXPECT_EQ(slow["clock"], "realtime");
  const json& ws = slow["wire"][0];
  const json& wi = ideal["wire"][0];
  // 10 ticks; the first has no earlier frame to fall back on.
  EXPECT_EQ(ws["plans"], 10);
  EXPECT_GE(ws["infra_used"].get<int>(), 8) << ws.dump();
  EXPECT_NEAR(ws["infra_age_ms_mean"].get<double>(), 500.0, 1.0) << ws.dump();
  EXPECT_GE(wi["infra_used"].get<int>(), 9) << wi.dump();
  EXPECT_LT(wi["infra_age_ms_mean"].get<double>(), 100.0) << wi.dump();
  // Plans are applied after their tick: at least the vehicle's 100 ms wait later.
  EXPECT_GE(ws["applied"].get<int>(), 8);
  EXPECT_GE(ws["plan_delay_s_mean"].get<double>(), 0.1);
  EXPECT_LT(ws["plan_delay_s_mean"].get<double>(), 0.5);
  // Realtime: 5 s of scenario time took about 5 s.
  EXPECT_NEAR(slow["timing"]["real_time_factor"].get<double>(), 1.0, 0.2);
}

// The RSU's object list (CPM) through the shim and the vehicle's cooperative safety layer: every
// tick the vehicle reads the list of its own tick, and the layer's interventions are recorded.
TEST_F(ClosedLoopDds, CooperativeSafetyReadsTheRsuObjectList) {
  std::string log;
  ASSERT_EQ(seal::common::run_capture(
                command("cpm", 77,
                        {"closed_loop.episodes=3", "closed_loop.duration_s=6", "rsu.encoding=none",
                         "rsu.objects=true", "vehicle.safety=cooperative"}),
                &log),
            0)
      << log;
  const json cl = read_json(root_ / "cpm/results.json")["closed_loop"];
  EXPECT_EQ(cl["arm"], "vehicle-only+cooperative-safety");
  std::ifstream in(root_ / "cpm/plans.csv");
  std::string line;
  std::getline(in, line);
  ASSERT_NE(line.find("cpm_age_ms"), std::string::npos) << line;
  int rows = 0, same_tick = 0;
  while (std::getline(in, line)) {
    ++rows;
    if (line.substr(line.rfind(',') + 1) == "0") ++same_tick;  // cpm_age_ms, the last column
  }
  EXPECT_GT(rows, 0);
  EXPECT_EQ(same_tick, rows);
  EXPECT_NE(seal::common::read_file(root_ / "cpm/rsu.log").find("object lists sent"),
            std::string::npos);
}

// Absurd object lists sealed with a valid checksum (faults.absurd_object_lists_every: a NaN
// position, a 1e30 m car, an unknown class, a reference time 5 s ahead, 200 objects): the vehicle
// refuses each one, says why, and plans every tick.
TEST_F(ClosedLoopDds, AbsurdObjectListsAreRefusedAndCounted) {
  std::string log;
  ASSERT_EQ(seal::common::run_capture(
                command("absurd", 67,
                        {"closed_loop.episodes=2", "closed_loop.duration_s=6", "rsu.encoding=none",
                         "rsu.objects=true", "vehicle.safety=cooperative",
                         "faults.absurd_object_lists_every=2"}),
                &log),
            0)
      << log;
  const std::string rsu = seal::common::read_file(root_ / "absurd/rsu.log");
  const std::string vehicle = seal::common::read_file(root_ / "absurd/vehicle.log");
  const std::size_t at = rsu.find(" made absurd)");
  ASSERT_NE(at, std::string::npos) << rsu;
  const int absurd = std::stoi(rsu.substr(rsu.rfind('(', at) + 1));
  EXPECT_GE(absurd, 10) << rsu;  // 2 x 12 ticks, every second list
  const std::size_t r = vehicle.find(" RSU object lists refused");
  ASSERT_NE(r, std::string::npos) << vehicle;
  // A list from the future is refused when a tick chooses it; one that came too late for its
  // tick is never chosen (at most one per run under load).
  const int refused = std::stoi(vehicle.substr(vehicle.rfind(',', r) + 2));
  EXPECT_LE(refused, absurd) << vehicle;
  EXPECT_GE(refused, absurd - 1) << vehicle;
  for (const char* why : {"x nan m", "length 1e+30 m", "class 9", "after planning tick"})
    EXPECT_NE(vehicle.find(why), std::string::npos) << why << "\n" << vehicle;
  std::ifstream in(root_ / "absurd/plans.csv");
  std::string line;
  std::getline(in, line);
  int rows = 0, planned = 0;
  while (std::getline(in, line)) {
    ++rows;
    planned += line.find(",planned,") != std::string::npos;
  }
  EXPECT_GT(rows, 0);
  EXPECT_EQ(planned, rows);
}

// The plans of a vehicle bag by tick: x, y, yaw and status.
std::map<std::uint32_t, std::vector<float>> plans_of(const fs::path& bag_dir) {
  std::map<std::uint32_t, std::vector<float>> out;
  const seal::bag::Reader bag(bag_dir);
  auto cursor = bag.messages({"/seal/vehicle/planned_trajectory"});
  for (seal::bag::Message m; cursor.next(m);) {
    seal::idl::PlannedTrajectoryPubSubType type;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(
        static_cast<std::uint32_t>(m.data.size()));
    std::copy(m.data.begin(), m.data.end(), payload.data);
    payload.length = static_cast<std::uint32_t>(m.data.size());
    seal::idl::PlannedTrajectory p;
    EXPECT_TRUE(type.deserialize(&payload, &p));
    std::vector<float> v(p.x().begin(), p.x().end());
    v.insert(v.end(), p.y().begin(), p.y().end());
    v.insert(v.end(), p.yaw().begin(), p.yaw().end());
    v.push_back(p.status());
    out[p.frame_index()] = v;
  }
  return out;
}

// A recorded closed-loop run (RSU camera and object lists, cooperative safety): seal-replan on the
// vehicle's bag re-plans every tick bit-identically with the run's checkpoint, safety
// interventions included, and seal-replay playing that bag into a new closed-loop vehicle gets
// the same plans from it.
TEST_F(ClosedLoopDds, RecordedRunReplansAndReplaysBitIdentically) {
  std::string log;
  ASSERT_EQ(seal::common::run_capture(
                command("rec", 78,
                        {"closed_loop.episodes=2", "closed_loop.duration_s=6", "rsu.objects=true",
                         "vehicle.safety=cooperative", "record.enabled=true"}),
                &log),
            0)
      << log;
  const fs::path run = root_ / "rec";
  const json r = read_json(run / "results.json");
  EXPECT_EQ(r["launch"]["bags"]["vehicle"], (run / "bag-vehicle").string());
  EXPECT_EQ(r["launch"]["bags"]["rsu"], (run / "bag-rsu").string());
  const int plans = count_lines(run / "plans.csv") - 1;
  ASSERT_GT(plans, 0);
  int safety = 0;
  {
    std::ifstream in(run / "plans.csv");
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::stringstream row(line);
      for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
      ASSERT_GT(cells.size(), 9u);
      safety += cells[9] == "1";
    }
  }
  const fs::path out = root_ / "replan.json";
  ASSERT_EQ(seal::common::run_capture(
                {(kBin / "seal-replan").string(), run.string(), "-q", "-o", out.string()}, &log),
            0)
      << log;
  const json a = read_json(out);
  EXPECT_TRUE(a["closed_loop"].get<bool>());
  EXPECT_EQ(a["ticks_replanned"], plans);
  EXPECT_EQ(a["identical_plans"], plans) << log;
  EXPECT_EQ(a["samples_missing"], 0);
  EXPECT_EQ(a["observations_missing"], 0);
  EXPECT_EQ(a["replanned"]["safety_interventions"], safety);
  EXPECT_NE(log.find("closed-loop episodes"), std::string::npos) << log;
  // seal-replay plays the bag as world and RSU into a new closed-loop vehicle: the same plans.
  const fs::path again = root_ / "again";
  fs::create_directories(again);
  const fs::path config = run / "resolved.yaml";
  seal::common::SpawnOptions so;
  so.log = again / "vehicle.log";
  const pid_t vehicle =
      seal::common::spawn({(kBin / "seal-vehicle").string(), "--config", config.string(),
                           "--run-dir", again.string(), "--set", "record.enabled=true"},
                          so);
  ASSERT_GT(vehicle, 0);
  EXPECT_EQ(
      seal::common::run_capture({(kBin / "seal-replay").string(), "--config", config.string(),
                                 "--run-dir", again.string(), "--set", "links.rsu_to_vehicle=ideal",
                                 "-q", (run / "bag-vehicle").string()},
                                &log),
      0)
      << log;
  EXPECT_EQ(seal::common::wait_exit(vehicle), 0) << seal::common::read_file(again / "vehicle.log");
  const json played = read_json(again / "replay.json");
  EXPECT_TRUE(played["closed_loop"].get<bool>());
  EXPECT_EQ(played["written"]["/seal/world/vehicle_observation"], plans);
  const auto before = plans_of(run / "bag-vehicle"), after = plans_of(again / "bag-vehicle");
  EXPECT_EQ(before.size(), static_cast<std::size_t>(plans));
  EXPECT_TRUE(after == before) << "the replayed observations gave other plans: " << after.size()
                               << " plans, recorded " << before.size() << "\n"
                               << seal::common::read_file(again / "vehicle.log");
  std::printf("closed loop: %d plans re-planned and replayed, %d with a safety intervention\n",
              plans, safety);
}

// faults.world_stalls: the world stopped (SIGSTOP) for 2 s half a second into playing. In lockstep
// the vehicle and the RSU wait for it: the episodes come out byte-identical to a run without the
// stall.
TEST_F(ClosedLoopDds, AStalledWorldInLockstepLeavesTheEpisodesUnchanged) {
  const std::vector<std::string> small = {"closed_loop.episodes=2", "closed_loop.duration_s=4"};
  std::vector<std::string> stalled = small;
  stalled.push_back("faults.world_stalls=[{at_s: 0.5, down_s: 2}]");
  std::string log;
  ASSERT_EQ(seal::common::run_capture(command("calm", 79, small), &log), 0) << log;
  ASSERT_EQ(seal::common::run_capture(command("stall", 79, stalled), &log), 0) << log;
  EXPECT_EQ(seal::common::read_file(root_ / "stall/episodes.csv"),
            seal::common::read_file(root_ / "calm/episodes.csv"));
  const json launch = read_json(root_ / "stall/results.json")["launch"];
  ASSERT_EQ(launch["faults"].size(), 1u) << launch.dump();
  const json& f = launch["faults"][0];
  EXPECT_EQ(f["kind"], "world_stall");
  ASSERT_TRUE(f["stopped_at_s"].is_number()) << f.dump();
  ASSERT_TRUE(f["continued_at_s"].is_number()) << f.dump();
  const double stopped = f["continued_at_s"].get<double>() - f["stopped_at_s"].get<double>();
  EXPECT_NEAR(stopped, 2.0, 0.2);
  // Wall times are printed, not compared: the calm run's own varies by about a second with the
  // machine's load (2.03 s idle, 2.89 s in CI).
  const double calm_s = read_json(root_ / "calm/results.json")["launch"]["wall_s"].get<double>();
  std::printf("world stalled %.2f s at %.2f s: episodes identical, wall %.2f s vs %.2f s\n",
              stopped, f["stopped_at_s"].get<double>(), launch["wall_s"].get<double>(), calm_s);
}

TEST_F(ClosedLoopDds, BadClosedLoopValuesStartNothing) {
  const struct {
    std::string set, field;
  } cases[] = {{"closed_loop.clock=sundial", "closed_loop.clock"},
               {"closed_loop.duration_s=-1", "closed_loop.duration_s"},
               {"closed_loop.episodes=0", "closed_loop.episodes"},
               {"closed_loop.world_seed=abc", "closed_loop.world_seed"}};
  for (const auto& c : cases) {
    std::string log;
    const fs::path run = root_ / "never";
    std::vector<std::string> args = command("never", 74, {c.set});
    EXPECT_EQ(seal::common::run_capture(args, &log), 2) << c.set << ": " << log;
    EXPECT_NE(log.find("--set:0:0: " + c.field), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(run)) << c.set;
  }
  // In a file: its line and column.
  std::string text = seal::common::read_file(kSource / "scenarios/closed-loop.yaml");
  const std::string from = "  episodes: 20", to = "  episodes: 0";
  text.replace(text.find(from), from.size(), to);
  const fs::path bad = root_ / "bad.yaml";
  std::ofstream(bad) << text;
  int line = 1;
  for (std::size_t i = 0; i < text.find(to); ++i) line += text[i] == '\n';
  std::string log;
  EXPECT_EQ(seal::common::run_capture({(kBin / "seal-launch").string(), bad.string(), "--out",
                                       (root_ / "never").string()},
                                      &log),
            2);
  EXPECT_NE(log.find(bad.string() + ":" + std::to_string(line) + ":13: closed_loop.episodes"),
            std::string::npos)
      << log;
}

}  // namespace
