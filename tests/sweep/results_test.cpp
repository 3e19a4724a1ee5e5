// Result rows: flattening results.json, scenario-time columns, predictions and the CSV / JSON.
#include "seal/sweep/results.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

using nlohmann::json;

json sample_results() {
  return json::parse(R"({
    "scenario": "x",
    "overall": {"frames": 10, "l2_at": {"2.5": 1.0, "4.5": 2.5}, "bps_wire": 8000000, "bps_payload": 6000000,
                "bps_paper": 1000000, "latency_ms": {"total": {"p50": 12.5}}, "infra_fresh_fraction": 0.5},
    "by_weather": {"snow": {"frames": 4, "l2_at": {"4.5": 3.0}}},
    "baselines": {"constant_velocity": {"overall": {"l2_at": {"4.5": 4.0}}, "by_weather": {"snow": {"l2_at": {"4.5": 5.0}}}}},
    "run": {"ticks_planned": 10, "ticks_expected": 10, "complete": true, "label_source": "descriptor",
            "channel": {"links": []}},
    "launch": {"wall_s": 33.0, "exit_codes": {"vehicle": 0}},
    "channel": {"rsu": {"links": [{"link": "rsu egress default", "offered": {"datagrams": 100, "bytes": 1014400},
                                   "delivered": {"datagrams": 90, "bytes": 900000, "wire_bytes": 910000},
                                   "dropped": {"queue": {"datagrams": 10, "bytes": 100}}}]}}
  })");
}

TEST(FlattenResults, EveryNumericLeafUnderItsColumnName) {
  const auto m = seal::sweep::flatten_results(sample_results());
  EXPECT_DOUBLE_EQ(m.at("frames"), 10);
  EXPECT_DOUBLE_EQ(m.at("l2_at.4.5"), 2.5);
  EXPECT_DOUBLE_EQ(m.at("latency_ms.total.p50"), 12.5);
  EXPECT_DOUBLE_EQ(m.at("snow.l2_at.4.5"), 3.0);
  EXPECT_DOUBLE_EQ(m.at("cv.l2_at.4.5"), 4.0);
  EXPECT_DOUBLE_EQ(m.at("cv.snow.l2_at.4.5"), 5.0);
  EXPECT_DOUBLE_EQ(m.at("run.complete"), 1.0);
  EXPECT_DOUBLE_EQ(m.at("launch.wall_s"), 33.0);
  EXPECT_DOUBLE_EQ(m.at("channel.offered_bytes"), 1014400);
  EXPECT_DOUBLE_EQ(m.at("channel.dropped_datagrams"), 10);
  EXPECT_EQ(m.count("run.label_source"), 0u);  // strings are not metrics
  EXPECT_EQ(m.count("run.channel.links"), 0u);
}

// A seal-world results.json (closed loop over DDS) written by hand: two episodes, the planner
// arm and the expert, with the per-episode wire counters.
json closed_loop_results() {
  return json::parse(R"({
    "closed_loop": {"name": "closed-loop", "clock": "lockstep", "over_dds": true, "complete": false,
      "episodes_planned": 3, "episodes_done": 2, "world_seed": 17, "duration_s": 4.0, "plan_hz": 2,
      "arm": "planner",
      "arms": [
        {"arm": "planner", "episodes": 2, "collision_rate": {"mean": 0.5, "lo": 0.0, "hi": 1.0},
         "score": {"mean": 0.4, "lo": 0.1, "hi": 0.7}, "progress_ratio": {"mean": 0.9, "lo": 0.8, "hi": 1.0},
         "open_loop_l2_3s": {"mean": null, "lo": null, "hi": null}, "collisions_by_class": {"car": 1}},
        {"arm": "expert", "episodes": 2, "collision_rate": {"mean": 0.0, "lo": 0.0, "hi": 0.0},
         "score": {"mean": 0.95, "lo": 0.9, "hi": 1.0}}],
      "differences": [{"a": "expert", "b": "planner", "episodes": 2,
                       "collision_rate": {"mean": -0.5, "lo": -1.0, "hi": 0.0}}],
      "wire": [{"episode": 0, "plans": 8, "timeouts": 1, "fallbacks": 0, "infra_used": 5, "infra_age_ms_mean": 100.0},
               {"episode": 1, "plans": 8, "timeouts": 2, "fallbacks": 1, "infra_used": 7, "infra_age_ms_mean": 40.0},
               {"episode": 2, "plans": 0, "timeouts": 0, "fallbacks": 0, "infra_used": 0, "infra_age_ms_mean": null}],
      "timing": {"wall_s": 12.5, "real_time_factor": 0.64},
      "episodes": [{"episode": 0, "collided": true}]},
    "launch": {"wall_s": 20.0},
    "channel": {"rsu": {"links": [{"link": "rsu egress default", "offered": {"datagrams": 10, "bytes": 5000},
                                   "delivered": {"datagrams": 10, "bytes": 5000, "wire_bytes": 5280}}]}}
  })");
}

TEST(FlattenResults, ClosedLoopArmsIntervalsAndWireCounters) {
  const auto m = seal::sweep::flatten_results(closed_loop_results());
  EXPECT_DOUBLE_EQ(m.at("cl.planner.collision_rate.mean"), 0.5);
  EXPECT_DOUBLE_EQ(m.at("cl.planner.collision_rate.lo"), 0.0);
  EXPECT_DOUBLE_EQ(m.at("cl.planner.collision_rate.hi"), 1.0);
  EXPECT_DOUBLE_EQ(m.at("cl.planner.score.mean"), 0.4);
  EXPECT_DOUBLE_EQ(m.at("cl.planner.progress_ratio.hi"), 1.0);
  EXPECT_DOUBLE_EQ(m.at("cl.planner.episodes"), 2);
  EXPECT_DOUBLE_EQ(m.at("cl.planner.collisions_by_class.car"), 1);
  EXPECT_EQ(m.count("cl.planner.open_loop_l2_3s.mean"), 0u);  // null: not measured
  EXPECT_DOUBLE_EQ(m.at("cl.expert.score.lo"), 0.9);
  EXPECT_DOUBLE_EQ(m.at("cl.diff.expert-planner.collision_rate.mean"), -0.5);
  // Sums over the episodes' wire counters: 12 of 16 plans used an RSU frame.
  EXPECT_DOUBLE_EQ(m.at("cl.plans"), 16);
  EXPECT_DOUBLE_EQ(m.at("cl.infra_used"), 12);
  EXPECT_DOUBLE_EQ(m.at("cl.infra_used_share"), 12.0 / 16.0);
  EXPECT_DOUBLE_EQ(m.at("cl.timeouts"), 3);
  EXPECT_DOUBLE_EQ(m.at("cl.fallbacks"), 1);
  EXPECT_DOUBLE_EQ(m.at("cl.infra_age_ms_mean"), (5 * 100.0 + 7 * 40.0) / 12.0);  // 65 ms
  EXPECT_DOUBLE_EQ(m.at("cl.episodes_done"), 2);
  EXPECT_DOUBLE_EQ(m.at("cl.episodes_planned"), 3);
  EXPECT_DOUBLE_EQ(m.at("cl.complete"), 0.0);
  EXPECT_DOUBLE_EQ(m.at("cl.timing.wall_s"), 12.5);
  EXPECT_DOUBLE_EQ(m.at("launch.wall_s"), 20.0);
  EXPECT_DOUBLE_EQ(m.at("channel.delivered_wire_bytes"), 5280);
  EXPECT_EQ(m.count("cl.episodes.0.collided"), 0u);  // per-episode rows stay in episodes.csv
  EXPECT_EQ(m.count("l2_at.4.5"), 0u);
  // No RSU frame used at all: a share of 0 and no age.
  auto r = closed_loop_results();
  for (auto& e : r["closed_loop"]["wire"]) e["infra_used"] = 0;
  const auto z = seal::sweep::flatten_results(r);
  EXPECT_DOUBLE_EQ(z.at("cl.infra_used_share"), 0.0);
  EXPECT_EQ(z.count("cl.infra_age_ms_mean"), 0u);
}

seal::agents::ScenarioConfig config(double rate_bps, double time_scale) {
  seal::agents::ScenarioConfig c;
  c.rate_hz = 2.0;
  c.time_scale = time_scale;
  c.rsu_to_vehicle.profile.name = "cap";
  c.rsu_to_vehicle.profile.rate.rate_bps = rate_bps;
  return c;
}

// The vehicle's plans.csv of a closed-loop run: plans made with an RSU object list
// (cpm_age_ms >= 0), their share and mean age; a row cut short is not a plan.
TEST(PlansCsvColumns, ObjectListsUsedAndTheirAge) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("seal-plans-csv-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir / "plans.csv");
    f << "tick,episode,status,cpm_age_ms\n0,0,planned,0\n1,0,planned,500\n2,0,planned,-1\n"
         "3,0,planned,1000\n4,0,plan\n";
  }
  std::map<std::string, double> m;
  seal::sweep::add_plans_csv_columns(dir / "plans.csv", m);
  EXPECT_DOUBLE_EQ(m.at("cl.objects_used"), 3);
  EXPECT_DOUBLE_EQ(m.at("cl.objects_used_share"), 0.75);
  EXPECT_DOUBLE_EQ(m.at("cl.objects_age_ms_mean"), 500);
  {
    std::ofstream f(dir / "open-loop.csv");
    f << "tick,status,infra_age_ms\n0,planned,20\n";
  }
  std::map<std::string, double> none;
  seal::sweep::add_plans_csv_columns(dir / "open-loop.csv", none);
  seal::sweep::add_plans_csv_columns(dir / "missing.csv", none);
  EXPECT_TRUE(none.empty());
  std::filesystem::remove_all(dir);
}

// episodes.csv of two closed-loop points over the same four worlds: the second collides in two
// worlds the first did not, so its paired difference is +0.5; the first's own is 0.
TEST(PairedColumns, CollisionRateMinusTheFirstPointOverTheSameWorlds) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("seal-paired-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir / "episodes.csv");
    f << "episode,arm,layout,collided\n0,planner,4way,0\n0,expert,4way,1\n1,planner,4way,1\n"
         "2,planner,4way,0\n3,planner,4way,0\n4,planner\n";
  }
  const std::map<int, double> base = seal::sweep::read_episode_collisions(dir / "episodes.csv");
  // the expert's row and the row cut short are not the vehicle's episodes
  EXPECT_EQ(base, (std::map<int, double>{{0, 0}, {1, 1}, {2, 0}, {3, 0}}));
  EXPECT_TRUE(seal::sweep::read_episode_collisions(dir / "missing.csv").empty());
  std::filesystem::remove_all(dir);

  std::vector<seal::sweep::PointRecord> rows(4);
  rows[0].id = "pending";  // not measured: not the baseline
  rows[0].collided = {{0, 1}};
  rows[1].id = "a";
  rows[1].status = "ok";
  rows[1].collided = base;
  rows[2].id = "b";
  rows[2].status = "ok";
  rows[2].collided = {{0, 1}, {1, 1}, {2, 1}, {3, 0}, {9, 1}};  // world 9: a did not play it
  rows[3].id = "all";
  rows[3].status = "ok";
  rows[3].collided = {{0, 1}, {1, 1}, {2, 1}, {3, 1}};
  EXPECT_EQ(seal::sweep::add_paired_columns(rows), "a");
  EXPECT_FALSE(rows[0].metrics.count("cl.paired.collision_rate.mean"));
  EXPECT_DOUBLE_EQ(rows[1].metrics.at("cl.paired.collision_rate.mean"), 0.0);
  EXPECT_DOUBLE_EQ(rows[1].metrics.at("cl.paired.collision_rate.hi"), 0.0);
  EXPECT_DOUBLE_EQ(rows[2].metrics.at("cl.paired.collision_rate.mean"), 0.5);
  EXPECT_DOUBLE_EQ(rows[2].metrics.at("cl.paired.episodes"), 4);
  EXPECT_GE(rows[2].metrics.at("cl.paired.collision_rate.lo"), 0.0);
  EXPECT_LE(rows[2].metrics.at("cl.paired.collision_rate.hi"), 1.0);
  EXPECT_LT(rows[2].metrics.at("cl.paired.collision_rate.lo"),
            rows[2].metrics.at("cl.paired.collision_rate.hi"));
  // differences 1, 0, 1, 1: mean 0.75, and no resample can fall below 0
  EXPECT_DOUBLE_EQ(rows[3].metrics.at("cl.paired.collision_rate.mean"), 0.75);
  EXPECT_GE(rows[3].metrics.at("cl.paired.collision_rate.lo"), 0.0);
}

TEST(ScenarioTimeColumns, DivideWallRatesByTheTimeScale) {
  auto m = seal::sweep::flatten_results(sample_results());
  seal::sweep::add_scenario_time_columns(config(12e6, 2.0), m);
  EXPECT_DOUBLE_EQ(m.at("cap_mbps"), 6.0);
  EXPECT_DOUBLE_EQ(m.at("wire_mbps"), 4.0);
  EXPECT_DOUBLE_EQ(m.at("payload_mbps"), 3.0);
  EXPECT_DOUBLE_EQ(m.at("paper_mbps"), 8.0);                                    // bytes/s x 8
  EXPECT_DOUBLE_EQ(m.at("link_wire_mbps"), 910000.0 * 8.0 * 2.0 / 10.0 / 1e6);  // 10 ticks at 2 Hz
  auto u = seal::sweep::flatten_results(sample_results());
  seal::sweep::add_scenario_time_columns(config(0.0, 1.0), u);
  EXPECT_TRUE(std::isinf(u.at("cap_mbps")));
}

TEST(Prediction, BytesPerTickFromBothSides) {
  // RSU side: 1014400 B - 144 B x 100 datagrams = 1000000 B over 10 ticks.
  EXPECT_DOUBLE_EQ(seal::sweep::offered_bytes_per_tick(sample_results()), 100000.0);
  // Vehicle side: 6 Mbit/s x 5 s window / 8 / 10 ticks.
  auto m = seal::sweep::flatten_results(sample_results());
  m["run.window_s"] = 5.0;
  EXPECT_DOUBLE_EQ(seal::sweep::received_bytes_per_tick(m), 375000.0);
  m.erase("bps_payload");
  EXPECT_TRUE(std::isnan(seal::sweep::received_bytes_per_tick(m)));
  auto r = sample_results();
  r.erase("channel");
  EXPECT_TRUE(std::isnan(seal::sweep::offered_bytes_per_tick(r)));
}

TEST(Prediction, ScenarioTimeFiguresDoNotDependOnTheTimeScale) {
  std::map<std::string, double> m;
  seal::sweep::add_prediction(config(0.0, 1.0), 100000.0, m);
  EXPECT_DOUBLE_EQ(m.at("pred.sample_bytes"), 100000.0);
  EXPECT_DOUBLE_EQ(m.at("pred.sample_complete"), 1.0);
  EXPECT_DOUBLE_EQ(m.at("pred.delivered_hz"), 2.0);
  EXPECT_GT(m.at("pred.wire_mbps"), 1.6);  // 100 kB x 2 Hz = 1.6 Mbit/s payload, plus headers
  EXPECT_LT(m.at("pred.wire_mbps"), 1.7);
  // Same stream at time scale 2 on a link twice as fast (wall): the same scenario-time figures.
  std::map<std::string, double> m2;
  seal::sweep::add_prediction(config(0.0, 2.0), 100000.0, m2);
  EXPECT_NEAR(m2.at("pred.wire_mbps"), m.at("pred.wire_mbps"), 1e-9);
  EXPECT_NEAR(m2.at("pred.delivered_hz"), 2.0, 1e-9);
  // A cap below the offered load saturates.
  std::map<std::string, double> m3;
  seal::sweep::add_prediction(config(1e6, 1.0), 100000.0, m3);
  EXPECT_DOUBLE_EQ(m3.at("pred.saturated"), 1.0);
  EXPECT_LE(m3.at("pred.wire_mbps"), 1.0 + 1e-9);
  EXPECT_NEAR(seal::sweep::predicted_wire_mbps(config(0.0, 1.0), 100000.0, 1.0),
              m3.at("pred.wire_mbps"), 1e-9);
  std::map<std::string, double> none;
  seal::sweep::add_prediction(config(1e6, 1.0), std::nan(""), none);
  EXPECT_TRUE(none.empty());
}

TEST(Csv, HeaderAxesAndMetricsInFixedOrder) {
  seal::sweep::PointRecord a;
  a.index = 0;
  a.id = "bw1";
  a.status = "ok";
  a.exit_code = 0;
  a.run_dir = "runs/bw1";
  a.axes["bandwidth_mbps"] = "1";
  a.metrics = {
      {"snow.l2_at.4.5", 3.0}, {"l2_at.4.5", 2.0}, {"pred.wire_mbps", 0.9}, {"wire_mbps", 1.0}};
  seal::sweep::PointRecord b;
  b.index = 1;
  b.id = "bw2";
  b.axes["bandwidth_mbps"] = "2";
  const std::string csv = seal::sweep::to_csv({"bandwidth_mbps"}, {a, b});
  std::istringstream in(csv);
  std::string header, r1, r2;
  std::getline(in, header);
  std::getline(in, r1);
  std::getline(in, r2);
  EXPECT_EQ(header,
            "index,id,status,exit_code,run_dir,bandwidth_mbps,l2_at.4.5,wire_mbps,pred.wire_mbps,"
            "snow.l2_at.4.5");
  EXPECT_EQ(r1, "0,bw1,ok,0,runs/bw1,1,2,1,0.9,3");
  EXPECT_EQ(r2, "1,bw2,pending,-1,,2,,,,");
  const auto j = seal::sweep::to_json("s", {"bandwidth_mbps"}, {a, b});
  EXPECT_EQ(j["points"][0]["metrics"]["l2_at.4.5"], 2.0);
  EXPECT_EQ(j["points"][1]["status"], "pending");
}

}  // namespace
