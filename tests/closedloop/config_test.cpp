// Closed-loop evaluation files: a valid file read field by field, and each bad input reported
// at its file, line, column and field.
#include "seal/closedloop/config.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "seal/common/config.hpp"

namespace {
using namespace seal::closedloop;
using seal::common::LocatedError;

const std::string kGood =
    "name: t\n"
    "episodes: 12\n"
    "world_seed: 99\n"
    "hidden_hazards: 1.0\n"
    "hidden_only: true\n"
    "duration_s: 8\n"
    "plan_hz: 5\n"
    "camera: 320x180\n"
    "weather: fog-dense\n"
    "arms: [constant-velocity, planner]\n"
    "out_dir: somewhere\n";

TEST(ClosedLoopConfig, ReadsEveryField) {
  const ClosedLoopConfig c = parse_closed_loop_config(kGood, "t.yaml");
  EXPECT_EQ(c.name, "t");
  EXPECT_EQ(c.clock, "lockstep");
  EXPECT_EQ(c.episodes, 12);
  EXPECT_EQ(c.world_seed, 99u);
  EXPECT_DOUBLE_EQ(c.hidden_hazards, 1.0);
  EXPECT_TRUE(c.hidden_only);
  EXPECT_DOUBLE_EQ(c.duration_s, 8.0);
  EXPECT_DOUBLE_EQ(c.warmup_s, 2.5);
  EXPECT_EQ(c.plan_hz, 5);
  EXPECT_EQ(c.camera_width, 320);
  EXPECT_EQ(c.camera_height, 180);
  EXPECT_EQ(c.weather, "fog-dense");
  EXPECT_EQ(parse_closed_loop_config("episodes: 1\nworld_seed: 1\n", "t.yaml").weather, "clear");
  EXPECT_EQ(c.out_dir, "somewhere");
  // The expert is added as the reference of route progress.
  ASSERT_EQ(c.arms.size(), 3u);
  EXPECT_EQ(c.arms[0], Arm::kConstantVelocity);
  EXPECT_EQ(c.arms[1], Arm::kPlanner);
  EXPECT_EQ(c.arms[2], Arm::kExpert);
  const ClosedLoopConfig s = parse_closed_loop_config(kGood, "t.yaml", {"episodes=3"});
  EXPECT_EQ(s.episodes, 3);
  // The hazard and the emulated object link: defaults, then given.
  EXPECT_FALSE(c.hazard_present);
  EXPECT_TRUE(c.hazard_reacts);
  EXPECT_DOUBLE_EQ(c.objects_delay_ms, 0.0);
  EXPECT_DOUBLE_EQ(c.objects_loss, 0.0);
  EXPECT_DOUBLE_EQ(c.objects_staleness_ms, 500.0);
  const ClosedLoopConfig h = parse_closed_loop_config(
      kGood, "t.yaml",
      {"hazard_present=true", "hazard_reacts=false", "objects_delay_ms=250", "objects_loss=0.1",
       "objects_staleness_ms=2000", "arms=[objects-safety]", "jaywalkers=true"});
  EXPECT_FALSE(c.jaywalkers);
  EXPECT_TRUE(h.jaywalkers);
  EXPECT_TRUE(h.hazard_present);
  EXPECT_FALSE(h.hazard_reacts);
  EXPECT_DOUBLE_EQ(h.objects_delay_ms, 250.0);
  EXPECT_DOUBLE_EQ(h.objects_loss, 0.1);
  EXPECT_DOUBLE_EQ(h.objects_staleness_ms, 2000.0);
  EXPECT_EQ(h.arms.front(), Arm::kObjectsSafety);
}

// A scenario's closed_loop block refuses the emulated object link: over DDS the links do that.
TEST(ClosedLoopConfig, ScenarioBlockRefusesTheEmulatedObjectLink) {
  const YAML::Node block = YAML::Load("episodes: 2\nworld_seed: 1\nobjects_delay_ms: 200\n");
  try {
    (void)scenario_closed_loop(block, "s.yaml", "s", {});
    ADD_FAILURE() << "accepted objects_delay_ms";
  } catch (const LocatedError& e) {
    EXPECT_EQ(e.field(), "closed_loop.objects_delay_ms");
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("links.rsu_to_vehicle"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(
      scenario_closed_loop(YAML::Load("episodes: 2\nworld_seed: 1\nhazard_reacts: false\n"),
                           "s.yaml", "s", {})
          .hazard_reacts);
}

// The error for `kGood` with line `line` (1-based) replaced by `text`.
LocatedError error_with(int line, const std::string& text,
                        const std::vector<std::string>& set = {}) {
  std::string yaml;
  int n = 0;
  for (std::size_t pos = 0; pos < kGood.size();) {
    const std::size_t end = kGood.find('\n', pos);
    ++n;
    yaml += (n == line ? text : kGood.substr(pos, end - pos)) + "\n";
    pos = end + 1;
  }
  try {
    (void)parse_closed_loop_config(yaml, "t.yaml", set);
  } catch (const LocatedError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for line " << line << ": " << text;
  return LocatedError("", 0, 0, "", "");
}

TEST(ClosedLoopConfig, BadInputsNameFileLineColumnField) {
  struct Case {
    int line;
    std::string text, field;
    int column;
  };
  const Case cases[] = {
      {1, "clock: sundial", "clock", 8},
      {1, "clock: realtime", "clock", 8},  // needs the world process
      {6, "duration_s: -3", "duration_s", 13},
      {2, "episodes: 0", "episodes", 11},
      {3, "world_seed: abc", "world_seed", 13},
      {7, "plan_hz: 3", "plan_hz", 10},
      {8, "camera: 320", "camera", 9},
      {9, "weather: rain", "weather", 10},
      {10, "arms: [planner, planner]", "arms", 7},
      {10, "arms: [teleport]", "arms[0]", 8},
      {4, "objects_loss: 1.5", "objects_loss", 15},
      {11, "out_dri: x", "out_dri", 1},
  };
  for (const Case& c : cases) {
    const LocatedError e = error_with(c.line, c.text);
    EXPECT_EQ(e.file(), "t.yaml") << c.text;
    EXPECT_EQ(e.line(), c.line) << c.text << ": " << e.what();
    EXPECT_EQ(e.column(), c.column) << c.text << ": " << e.what();
    EXPECT_EQ(e.field(), c.field) << c.text << ": " << e.what();
  }
}

TEST(ClosedLoopConfig, MissingAndOverriddenValues) {
  EXPECT_THROW((void)parse_closed_loop_config("name: t\nepisodes: 3\n", "t.yaml"), LocatedError);
  const LocatedError e = error_with(0, "", {"episodes=-1"});
  EXPECT_EQ(e.file(), "--set");
  EXPECT_EQ(e.field(), "episodes");
  EXPECT_THROW((void)load_closed_loop_config("/nonexistent/closed-loop.yaml"), LocatedError);
}

TEST(ClosedLoopConfig, ShippedFilesLoad) {
  const char* src = std::getenv("SEAL_SOURCE_DIR");
  ASSERT_NE(src, nullptr);
  int n = 0;
  for (const char* folder : {"experiments/closed-loop", "experiments/cooperative-safety"}) {
    for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(src) / folder)) {
      if (e.path().extension() != ".yaml") continue;
      const ClosedLoopConfig c = load_closed_loop_config(e.path());
      EXPECT_GE(c.episodes, 200) << e.path();  // enough worlds for the intervals the docs state
      EXPECT_EQ(c.arms.back(), Arm::kExpert) << e.path();
      ++n;
    }
  }
  EXPECT_GE(n, 3);
}

}  // namespace
