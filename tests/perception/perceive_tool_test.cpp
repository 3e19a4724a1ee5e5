// seal-perceive end to end: seal-gen writes the same 24 worlds with box and with detailed road
// users, the frozen detector is scored on both RSU views; 4 sequences of 20 frames are tracked;
// bad command lines and folders.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <iterator>
#include <nlohmann/json.hpp>

#include "../model/tool_runner.hpp"

namespace {

namespace fs = std::filesystem;
using seal::model::testing::fresh_dir;
using seal::model::testing::run_tool;
using seal::model::testing::slurp;
using seal::model::testing::words;

class PerceiveTool : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fresh_dir("perceive_tool_test");
    for (const char* style : {"boxes", "detailed"}) {
      std::string out;
      ASSERT_EQ(run_tool("seal-gen",
                         words("--sequences 24 --frames-per-sequence 1 --seed 21 --resolution "
                               "640x360 --hidden-hazards 0.5 --no-maps --road-users " +
                               std::string(style) + " --out " + (dir_ / style).string()),
                         &out),
                0)
          << out;
    }
    std::string out;
    ASSERT_EQ(run_tool("seal-gen",
                       words("--sequences 4 --frames-per-sequence 20 --seed 21 --resolution "
                             "640x360 --hidden-hazards 0.5 --no-maps --road-users detailed --out " +
                             (dir_ / "sequences").string()),
                       &out),
              0)
        << out;
  }
  static nlohmann::json perceive(const std::string& style) {
    std::string out;
    const fs::path res = dir_ / ("out-" + style);
    EXPECT_EQ(run_tool("seal-perceive",
                       {(dir_ / style).string(), "--out", res.string(), "--draw", "2"}, &out),
              0)
        << out;
    return nlohmann::json::parse(slurp(res / "summary.json"));
  }
  static fs::path dir_;
};
fs::path PerceiveTool::dir_;

TEST_F(PerceiveTool, DetailedRoadUsersAreFoundWhereBoxesAreNot) {
  const auto boxes = perceive("boxes");
  const auto detailed = perceive("detailed");
  for (const auto* s : {&boxes, &detailed}) {
    EXPECT_EQ((*s)["frames"], 24);
    EXPECT_TRUE((*s)["complete"].get<bool>());
  }
  // Measured on 300 worlds: 0.2 % of vehicles taller than 32 px found as boxes, 52 % detailed
  // (docs/perception.md). On these 24 worlds the gap must stay wide.
  const auto& b = boxes["recall"]["vehicle normal"];
  const auto& d = detailed["recall"]["vehicle normal"];
  ASSERT_GT(d["total"].get<int>(), 30);
  EXPECT_LE(b["value"].get<double>(), 0.05);
  EXPECT_GE(d["value"].get<double>(), 0.35);
  EXPECT_LE(d["ci95"][0].get<double>(), d["value"].get<double>());
  // The per-frame lines and the drawn frames are there.
  const std::string lines = slurp(dir_ / "out-detailed" / "objects.jsonl");
  EXPECT_EQ(std::count(lines.begin(), lines.end(), '\n'), 24);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "out-detailed" / "frames"),
                          fs::directory_iterator()),
            2);
}

// Tracks on the ground from the RSU's calibration: measured 0.34 m median position error within
// 60 m and 66 % of the road users taller than 32 px tracked in these 80 frames
// (docs/perception.md).
TEST_F(PerceiveTool, TracksLieWhereTheRoadUsersAre) {
  std::string out;
  const fs::path res = dir_ / "out-tracks";
  ASSERT_EQ(run_tool("seal-perceive",
                     {(dir_ / "sequences").string(), "--tracks", "--out", res.string()}, &out),
            0)
      << out;
  EXPECT_NE(out.find("position error median"), std::string::npos) << out;
  const auto tr = nlohmann::json::parse(slurp(res / "summary.json"))["tracking"];
  ASSERT_GT(tr["position_error_by_range_m"]["<60"]["n"].get<int>(), 50);
  EXPECT_LE(tr["position_error_by_range_m"]["<60"]["median_m"].get<double>(), 1.0);
  EXPECT_GE(tr["recall"]["value"].get<double>(), 0.4);
  EXPECT_LE(tr["speed_error_mps"]["median"].get<double>(), 1.5);
  EXPECT_LT(tr["false_tracks"].get<int>() * 4, tr["confirmed_tracks"].get<int>());
  // Each frame's confirmed tracks are in its line.
  const std::string lines = slurp(res / "objects.jsonl");
  EXPECT_NE(lines.find("\"tracks\":[{"), std::string::npos);
}

// Generated hidden-hazard worlds: seed 5's first three are worlds 0, 6 and 8 of its draws; world
// 8 has its hazard vehicle, which the expert yields to at 9.2 s and the RSU tracks from 0.1 s.
TEST_F(PerceiveTool, HiddenHazardWorldsReportTheLeadOfTheRsuTracks) {
  std::string out;
  const fs::path res = dir_ / "out-hazards";
  ASSERT_EQ(
      run_tool("seal-perceive", words("--hazard-worlds 3 --seed 5 --out " + res.string()), &out), 0)
      << out;
  const auto s = nlohmann::json::parse(slurp(res / "hazard_lead.json"));
  EXPECT_EQ(s["hidden_hazard_worlds"], 3);
  EXPECT_EQ(s["hazard_present"], 1);
  ASSERT_EQ(s["expert_yields"], 1);
  EXPECT_EQ(s["lead_ok"]["hits"], 1);
  const auto& w = s["worlds"][2];
  EXPECT_EQ(w["world"], 8);
  EXPECT_NEAR(w["yield_s"].get<double>() - w["first_held_s"].get<double>(),
              w["lead_s"].get<double>(), 1e-9);
  EXPECT_GE(w["lead_s"].get<double>(), 1.5);
  EXPECT_NE(out.find("held by a confirmed RSU track"), std::string::npos) << out;
}

TEST_F(PerceiveTool, BadInputIsNamed) {
  std::string out;
  EXPECT_EQ(run_tool("seal-perceive", {(dir_ / "nowhere").string()}, &out), 2);
  EXPECT_NE(out.find("nowhere"), std::string::npos) << out;
  EXPECT_EQ(run_tool("seal-perceive", {(dir_ / "boxes").string(), "--draw", "3"}, &out), 2);
  EXPECT_NE(out.find("--draw needs --out"), std::string::npos) << out;
  EXPECT_EQ(run_tool("seal-perceive", {}, &out), 2);
  EXPECT_NE(out.find("an SPD folder (or --hazard-worlds N) is needed"), std::string::npos) << out;
  EXPECT_EQ(run_tool("seal-perceive", {(dir_ / "boxes").string(), "--hazard-worlds", "2"}, &out),
            2);
  EXPECT_NE(out.find("takes no SPD folder"), std::string::npos) << out;
  EXPECT_EQ(run_tool("seal-perceive", {(dir_ / "boxes").string(), "--side", "roof"}, &out), 2);
  EXPECT_NE(out.find("--side"), std::string::npos) << out;
  EXPECT_EQ(run_tool("seal-perceive",
                     {(dir_ / "boxes").string(), "--model", (dir_ / "no-model").string()}, &out),
            1);
  EXPECT_NE(out.find("centernet.json"), std::string::npos) << out;
}

}  // namespace
