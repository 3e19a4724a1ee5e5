// seal-closedloop end to end: lockstep determinism (two runs of the same evaluation give
// byte-identical per-episode metrics, the shipped planner's arms included), the results files,
// --replay's page, and bad input (exit 2, nothing written).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "../model/tool_runner.hpp"

namespace {
namespace fs = std::filesystem;
using namespace seal::model::testing;

class ClosedLoopTool : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(bin_dir().empty()) << "SEAL_BIN_DIR";
    dir_ = fresh_dir("seal_closedloop_tool_test");
    const char* src = std::getenv("SEAL_SOURCE_DIR");
    ASSERT_NE(src, nullptr);
    std::ofstream(dir_ / "eval.yaml")
        << "name: t\nepisodes: 2\nworld_seed: 17\nhidden_hazards: 1.0\nhidden_only: true\n"
           "duration_s: 4\ncamera: 320x180\nbootstrap: 200\n"
           "model: "
        << (fs::path(src) / "models/seal-base.pt").string() << "\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  int run(const std::string& args, std::string* out) {
    return run_tool("seal-closedloop", words((dir_ / "eval.yaml").string() + " --quiet " + args),
                    out);
  }
  fs::path dir_;
};

TEST_F(ClosedLoopTool, LockstepRunsAreByteIdentical) {
  std::string out;
  ASSERT_EQ(run("--out " + (dir_ / "a").string() + " --ticks", &out), 0) << out;
  ASSERT_EQ(run("--out " + (dir_ / "b").string() + " --ticks", &out), 0) << out;
  const std::string a = slurp(dir_ / "a/episodes.csv");
  EXPECT_EQ(a, slurp(dir_ / "b/episodes.csv"));
  EXPECT_EQ(slurp(dir_ / "a/ticks.csv"), slurp(dir_ / "b/ticks.csv"));
  // Header + 2 episodes x 4 arms.
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 9);
  const auto j = nlohmann::json::parse(slurp(dir_ / "a/results.json"))["closed_loop"];
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_EQ(j["episodes_done"], 2);
  ASSERT_EQ(j["arms"].size(), 4u);
  EXPECT_EQ(j["arms"][0]["arm"], "planner");
  EXPECT_EQ(j["episodes"].size(), 8u);
  // The model arms planned at every tick (2 Hz over 4 s, less after an early end).
  for (const auto& e : j["episodes"]) {
    EXPECT_EQ(e["invalid_plans"], 0) << e.dump();
    if (e["arm"] == "planner" || e["arm"] == "vehicle-only") {
      EXPECT_GT(e["open_loop"]["ticks"].get<int>(), 0) << e.dump();
    }
  }
  EXPECT_EQ(j["differences"][0]["a"], "vehicle-only");
  EXPECT_EQ(j["differences"][0]["b"], "planner");
}

// --replay N: replay.html holds the first N episodes with every arm; without it, no page.
TEST_F(ClosedLoopTool, ReplayWritesThePage) {
  std::string out;
  const std::string arms = " --set arms=[constant-velocity,expert] --out ";
  ASSERT_EQ(run("--replay 1" + arms + (dir_ / "r").string(), &out), 0) << out;
  const std::string html = slurp(dir_ / "r/replay.html");
  EXPECT_NE(html.find("\"name\":\"constant-velocity\""), std::string::npos);
  EXPECT_NE(html.find("\"name\":\"expert\""), std::string::npos);
  EXPECT_NE(html.find("\"episode\":0,"), std::string::npos);
  EXPECT_EQ(html.find("\"episode\":1,"), std::string::npos);  // 2 episodes run, 1 kept
  EXPECT_NE(out.find("replay.html (1 episodes)"), std::string::npos) << out;
  ASSERT_EQ(run(arms.substr(1) + (dir_ / "n").string(), &out), 0) << out;
  EXPECT_TRUE(fs::exists(dir_ / "n/results.json"));
  EXPECT_FALSE(fs::exists(dir_ / "n/replay.html"));
}

// The objects-safety arm is vehicle-only-safety plus the RSU's object lists: with every list
// lost on the emulated link it drives exactly as vehicle-only-safety (every lost list counted);
// with the lists delivered it reads them. Worlds whose non-yielding hazard vehicle is there.
TEST_F(ClosedLoopTool, ObjectsSafetyWithEveryListLostIsVehicleOnlySafety) {
  const std::string common =
      " --set hazard_present=true --set hazard_reacts=false"
      " --set arms=[vehicle-only-safety,objects-safety] --out ";
  std::string out;
  ASSERT_EQ(run("--set objects_loss=1" + common + (dir_ / "lost").string(), &out), 0) << out;
  ASSERT_EQ(run(common.substr(1) + (dir_ / "kept").string(), &out), 0) << out;
  auto rows = [&](const std::string& run_dir, const std::string& arm) {
    std::istringstream csv(slurp(dir_ / run_dir / "episodes.csv"));
    std::string line, kept;
    while (std::getline(csv, line)) {
      const std::size_t a = line.find(',');
      if (line.compare(a + 1, arm.size() + 1, arm + ",") == 0)
        kept += line.substr(0, a) + line.substr(a + 1 + arm.size()) + "\n";
    }
    return kept;
  };
  const std::string own = rows("lost", "vehicle-only-safety");
  EXPECT_EQ(std::count(own.begin(), own.end(), '\n'), 2);
  EXPECT_EQ(rows("lost", "objects-safety"), own);
  const auto arms = [&](const std::string& run_dir) {
    return nlohmann::json::parse(slurp(dir_ / run_dir / "results.json"))["closed_loop"]["arms"];
  };
  const auto lost = arms("lost")[1]["safety"];
  EXPECT_EQ(lost["rsu_lists_lost"], lost["checks"]);
  EXPECT_EQ(lost["rsu_interventions"], 0);
  const auto kept = arms("kept")[1];
  EXPECT_EQ(kept["arm"], "objects-safety");
  EXPECT_EQ(kept["safety"]["rsu_lists_lost"], 0);
  EXPECT_EQ(kept["safety"]["rsu_ticks_without_list"], 0);
  EXPECT_TRUE(
      nlohmann::json::parse(slurp(dir_ / "kept/results.json"))["closed_loop"]["hazard_present"]
          .get<bool>());
}

TEST_F(ClosedLoopTool, BadInputExitsTwoAndStartsNothing) {
  const fs::path out_dir = dir_ / "never";
  for (const std::string set :
       {"clock=realtime", "duration_s=-1", "episodes=0", "world_seed=abc"}) {
    std::string out;
    EXPECT_EQ(run("--set " + set + " --out " + out_dir.string(), &out), 2) << set << ": " << out;
    EXPECT_NE(out.find("--set"), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(out_dir)) << set;
  }
  std::ofstream(dir_ / "bad.yaml") << "name: t\nepisodes: 2\nworld_seed: 1\nclock: warp\n";
  std::string out;
  EXPECT_EQ(run_tool("seal-closedloop", {(dir_ / "bad.yaml").string()}, &out), 2);
  EXPECT_NE(out.find("bad.yaml:4:8: clock"), std::string::npos) << out;
  std::ofstream(dir_ / "nomodel.yaml")
      << "name: t\nepisodes: 1\nworld_seed: 1\nmodel: /nonexistent.pt\nout_dir: "
      << out_dir.string() << "\n";
  EXPECT_EQ(run_tool("seal-closedloop", {(dir_ / "nomodel.yaml").string()}, &out), 2);
  EXPECT_NE(out.find("model"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(out_dir));
  // --out under a regular file: bad input naming the folder (it was exit 1, a filesystem_error).
  std::ofstream(dir_ / "a-file") << "x";
  const fs::path under_file = dir_ / "a-file" / "results";
  EXPECT_EQ(run("--out " + under_file.string(), &out), 2) << out;
  EXPECT_NE(out.find("cannot create the results folder (out_dir / --out) " + under_file.string() +
                     ": Not a directory"),
            std::string::npos)
      << out;
  // A device is no evaluation file (it was read forever).
  EXPECT_EQ(run_tool("seal-closedloop", {"/dev/zero"}, &out), 2);
  EXPECT_NE(out.find("/dev/zero:0:0: not a regular file"), std::string::npos) << out;
}

}  // namespace
