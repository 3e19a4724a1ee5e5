// The HTML replay: the page is self-contained and carries every episode, arm and world step of
// the recorded episodes (its inline data parsed back and compared with the results), and it runs:
// headless chromium loads it, draws every frame and reports "ok"; a page with a broken script
// or broken data does not. chromium is required (deploy/install-deps.sh installs it).
#include "seal/closedloop/replay.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "seal/closedloop/planners.hpp"
#include "seal/closedloop/worlds.hpp"
#include "seal/common/process.hpp"

namespace {
using namespace seal::closedloop;
namespace fs = std::filesystem;

constexpr int kEpisodes = 2;
constexpr double kDuration = 6.0;  // [s]

// Two hidden-hazard episodes, each driven by the expert and by constant velocity, recorded.
class Replay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    WorldSetOptions set{.data_seed = 17, .hidden_hazard_rate = 1.0, .hidden_hazard_only = true};
    EpisodeOptions eo;
    eo.duration = kDuration;
    eo.record_scene = true;
    set.seconds = eo.warmup + eo.duration;
    for (int i = 0; i < kEpisodes; ++i) {
      Recorded& r = recorded()[static_cast<std::size_t>(i)];
      const EpisodeWorld ew = episode_world(set, i);
      const seal::scenarios::World world(ew.config, ew.world_seed);
      r.map = world.map();
      r.expert = run_episode(world, expert_planner(), eo);
      r.cv = run_episode(world, constant_velocity_planner(), eo);
      r.expert_m = episode_metrics(i, "expert", ew.config, r.expert, r.expert);
      r.cv_m = episode_metrics(i, "constant-velocity", ew.config, r.cv, r.expert);
    }
  }
  struct Recorded {
    seal::scenarios::WorldMap map;
    EpisodeResult expert, cv;
    EpisodeMetrics expert_m, cv_m;
  };
  static std::array<Recorded, kEpisodes>& recorded() {
    static std::array<Recorded, kEpisodes> r;
    return r;
  }
  static std::vector<ReplayEpisode> episodes() {
    std::vector<ReplayEpisode> v;
    for (int i = 0; i < kEpisodes; ++i) {
      const Recorded& r = recorded()[static_cast<std::size_t>(i)];
      v.push_back(
          {.episode = i,
           .map = &r.map,
           .arms = {{"constant-velocity", &r.cv, &r.cv_m}, {"expert", &r.expert, &r.expert_m}},
           .expert = &r.expert});
    }
    return v;
  }
  // The inline data object of a page.
  static nlohmann::json data_of(const std::string& html) {
    const std::string open = "<script id=\"replay-data\" type=\"application/json\">";
    const auto a = html.find(open);
    if (a == std::string::npos) throw std::runtime_error("no data element");
    const auto b = html.find("</script>", a);
    return nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
  }
};

// The DOM headless chromium has after loading `html` (url_suffix: e.g. "#selftest"). Fails the
// test when chromium cannot be run.
std::string browser_dom(const std::string& html, const std::string& name,
                        const std::string& url_suffix) {
  const fs::path dir = fs::temp_directory_path() / ("seal_replay_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path page = dir / (name + ".html");
  std::ofstream(page) << html;
  std::string out;
  const int rc =
      seal::common::run_capture({"timeout", "90", "chromium", "--headless", "--no-sandbox",
                                 "--disable-gpu", "--user-data-dir=" + (dir / "profile").string(),
                                 "--dump-dom", "file://" + page.string() + url_suffix},
                                &out);
  fs::remove_all(dir);
  EXPECT_EQ(rc, 0) << "chromium did not run (install it: deploy/install-deps.sh; apt-get install "
                      "chromium); output:\n"
                   << out;
  return out;
}

TEST_F(Replay, PageIsSelfContainedAndNamesEveryArm) {
  const std::string html = replay_html("hidden hazards <demo>", episodes());
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find(" src="), std::string::npos);
  EXPECT_EQ(html.find(" href="), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_NE(html.find("<title>hidden hazards &lt;demo&gt;</title>"), std::string::npos);
  EXPECT_NE(html.find("<div id=\"replay-status\">loading</div>"), std::string::npos);
  EXPECT_NE(html.find("\"name\":\"constant-velocity\""), std::string::npos);
  EXPECT_NE(html.find("\"name\":\"expert\""), std::string::npos);
  const nlohmann::json d = data_of(html);
  EXPECT_EQ(d["title"], "hidden hazards <demo>");
  ASSERT_EQ(d["episodes"].size(), static_cast<std::size_t>(kEpisodes));
  std::printf("page: %zu bytes for %d episodes x 2 arms of %.0f s\n", html.size(), kEpisodes,
              kDuration);
}

// Every world step of every arm is in the data, to the centimetre, with the sightings of each
// planning tick, each valid plan and the collision point.
TEST_F(Replay, DataHoldsEveryStep) {
  const nlohmann::json d = data_of(replay_html("t", episodes()));
  int collisions = 0;
  for (int i = 0; i < kEpisodes; ++i) {
    const Recorded& rec = recorded()[static_cast<std::size_t>(i)];
    const nlohmann::json& e = d["episodes"][static_cast<std::size_t>(i)];
    EXPECT_EQ(e["episode"], i);
    EXPECT_EQ(e["map"]["ground"].size(), rec.map.ground.size());
    EXPECT_EQ(e["map"]["rsu"][0], std::llround(rec.map.infra_position[0] * 100));
    EXPECT_EQ(e["ghost"].size(), 3 * rec.expert.ticks.size());
    ASSERT_EQ(e["arms"].size(), 2u);
    EXPECT_EQ(e["arms"][1]["m"]["score"], std::round(rec.expert_m.score * 1000) / 1000);
    const EpisodeResult& r = rec.cv;
    const nlohmann::json& a = e["arms"][0];
    ASSERT_EQ(a["ego"].size(), 3 * r.ticks.size());
    ASSERT_EQ(a["agents"].size(), r.ticks.size());
    ASSERT_EQ(a["info"].size(), r.ticks[0].agents.size() - 1);
    int plans = 0;
    for (std::size_t k = 0; k < r.ticks.size(); ++k) {
      const TickRecord& t = r.ticks[k];
      const double yaw = t.ego.pose.yaw;
      EXPECT_EQ(a["ego"][3 * k], std::llround((t.ego.pose.x + 0.5 * std::cos(yaw)) * 100));
      EXPECT_EQ(a["ego"][3 * k + 2], std::llround(yaw * 1000));
      for (std::size_t j = 1; j < t.agents.size(); ++j) {
        const nlohmann::json& x = a["agents"][k][3 * (j - 1)];
        if (t.agents[j].active)
          EXPECT_EQ(x, std::llround(t.agents[j].x * 100));
        else
          EXPECT_TRUE(x.is_null());
      }
      EXPECT_EQ(a["seen"][k].is_string(), t.planned);
      if (t.planned) {
        const std::string code = a["seen"][k];
        ASSERT_EQ(code.size(), t.agents.size());
        for (std::size_t j = 1; j < code.size(); ++j)
          EXPECT_EQ(code[j], t.seen.vehicle[j] && t.seen.rsu[j] ? 'b'
                             : t.seen.vehicle[j]                ? 'v'
                             : t.seen.rsu[j]                    ? 'r'
                                                                : 'n');
      }
      plans += !t.plan.empty();
    }
    EXPECT_EQ(a["plans"].size(), static_cast<std::size_t>(plans));
    EXPECT_EQ(a["col"].is_null(), !r.collided);
    collisions += r.collided;
  }
  // At least one recorded collision, so the browser check draws the marker.
  EXPECT_GT(collisions, 0);
}

TEST_F(Replay, DataCannotCloseItsScript) {
  std::vector<ReplayEpisode> v = episodes();
  v[0].arms[0].arm = "</script><script>alert(1)</script>";
  const std::string html = replay_html("t", v);
  EXPECT_EQ(html.find("</script><script>alert"), std::string::npos);
  EXPECT_EQ(data_of(html)["episodes"][0]["arms"][0]["name"], v[0].arms[0].arm);
}

TEST_F(Replay, RefusesEpisodesWithoutSceneRecord) {
  const Recorded& rec = recorded()[0];
  EpisodeResult bare = rec.cv;
  for (TickRecord& t : bare.ticks) t.agents.clear();
  EXPECT_THROW((void)replay_html("t", {{.episode = 0, .map = &rec.map, .arms = {{"x", &bare}}}}),
               std::invalid_argument);
  EXPECT_THROW((void)replay_html("t", {{.episode = 0, .map = nullptr, .arms = {}}}),
               std::invalid_argument);
}

// The real page in a real browser: it parses its data and draws every frame of every arm.
TEST_F(Replay, RunsInHeadlessChromium) {
  const std::string html = replay_html("browser check", episodes());
  std::size_t frames = 0;
  for (const Recorded& r : recorded()) frames += r.cv.ticks.size() + r.expert.ticks.size();
  const std::string dom = browser_dom(html, "good", "#selftest");
  EXPECT_NE(dom.find("replay-status\">ok " + std::to_string(kEpisodes) + " episodes, " +
                     std::to_string(frames) + " frames drawn<"),
            std::string::npos)
      << dom.substr(0, 4000);
  EXPECT_NE(dom.find("<title>browser check</title>"), std::string::npos);
  // Without #selftest: the first frame only.
  EXPECT_NE(browser_dom(html, "plain", "").find("replay-status\">ok 2 episodes<"),
            std::string::npos);
}

// A broken page must not pass the browser check: a truncated script, broken data.
TEST_F(Replay, BrokenPageFailsInHeadlessChromium) {
  const std::string html = replay_html("broken", episodes());
  const auto script = html.rfind("<script>");
  const auto end = html.rfind("</script>");
  ASSERT_NE(script, std::string::npos);
  std::string truncated = html;
  truncated.erase(script + (end - script) / 2, end - script - (end - script) / 2);
  std::string dom = browser_dom(truncated, "truncated", "#selftest");
  EXPECT_EQ(dom.find("replay-status\">ok"), std::string::npos) << dom.substr(0, 2000);
  EXPECT_NE(dom.find("replay-status\">error: "), std::string::npos) << dom.substr(0, 2000);

  std::string bad_data = html;
  const auto data = bad_data.find("\"episodes\":[");
  ASSERT_NE(data, std::string::npos);
  bad_data.insert(data, "}");
  dom = browser_dom(bad_data, "bad-data", "");
  EXPECT_EQ(dom.find("replay-status\">ok"), std::string::npos) << dom.substr(0, 2000);
  EXPECT_NE(dom.find("replay-status\">error: "), std::string::npos) << dom.substr(0, 2000);
}

}  // namespace
