// seal-perceive end to end: seal-gen writes the same 24 worlds with box and with detailed road
// users, the frozen detector is scored on both RSU views; bad command lines and folders.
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

TEST_F(PerceiveTool, BadInputIsNamed) {
  std::string out;
  EXPECT_EQ(run_tool("seal-perceive", {(dir_ / "nowhere").string()}, &out), 2);
  EXPECT_NE(out.find("nowhere"), std::string::npos) << out;
  EXPECT_EQ(run_tool("seal-perceive", {(dir_ / "boxes").string(), "--draw", "3"}, &out), 2);
  EXPECT_NE(out.find("--draw needs --out"), std::string::npos) << out;
  EXPECT_EQ(run_tool("seal-perceive", {(dir_ / "boxes").string(), "--side", "roof"}, &out), 2);
  EXPECT_NE(out.find("--side"), std::string::npos) << out;
  EXPECT_EQ(run_tool("seal-perceive",
                     {(dir_ / "boxes").string(), "--model", (dir_ / "no-model").string()}, &out),
            1);
  EXPECT_NE(out.find("centernet.json"), std::string::npos) << out;
}

}  // namespace
