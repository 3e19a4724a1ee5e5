// World simulation: determinism, expert safety, behaviour variety.
#include "seal/scenarios/world.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "seal/scenarios/renderer.hpp"

namespace seal::scenarios {
namespace {

WorldConfig config_for(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  return random_world_config(rng);
}

TEST(World, SameSeedSameTrajectories) {
  for (std::uint64_t seed : {1u, 7u, 42u}) {
    World a(config_for(seed), seed), b(config_for(seed), seed);
    for (int k = 0; k < 80; ++k) {
      a.step();
      b.step();
    }
    ASSERT_EQ(a.agents().size(), b.agents().size());
    for (std::size_t i = 0; i < a.agents().size(); ++i) {
      EXPECT_EQ(a.agents()[i].x, b.agents()[i].x);
      EXPECT_EQ(a.agents()[i].y, b.agents()[i].y);
      EXPECT_EQ(a.agents()[i].v, b.agents()[i].v);
    }
  }
}

TEST(World, DifferentSeedsDiffer) {
  World a(config_for(1), 1), b(config_for(2), 2);
  for (int k = 0; k < 20; ++k) {
    a.step();
    b.step();
  }
  EXPECT_NE(a.agents()[0].x, b.agents()[0].x);
}

// The expert ego must (almost) never collide in raw simulation; the generator re-draws the rare
// sequences where it does, so generated data never contains an expert collision (generator_test).
TEST(World, ExpertRarelyCollidesAndBehaviourVaries) {
  int collisions = 0, stops = 0, runs = 0;
  int turns[3] = {0, 0, 0};
  for (std::uint64_t seed = 100; seed < 160; ++seed) {
    World w(config_for(seed), seed);
    bool hit = false;
    double vmin = 1e9;
    for (int k = 0; k < 100 && !hit; ++k) {
      w.step();
      hit = w.ego_in_collision();
      vmin = std::min(vmin, w.agents()[0].v);
    }
    ++runs;
    collisions += hit;
    stops += vmin < 0.5;
    ++turns[static_cast<int>(w.config().intention)];
  }
  std::printf(
      "raw simulations: %d, expert collisions: %d, stopped at some point: %d, left/straight/right "
      "%d/%d/%d\n",
      runs, collisions, stops, turns[0], turns[1], turns[2]);
  EXPECT_LE(collisions, runs / 10);
  EXPECT_GE(stops, runs / 10);
  EXPECT_GT(turns[0], 0);
  EXPECT_GT(turns[1], 0);
  EXPECT_GT(turns[2], 0);
}

// A training set must teach turns: over random worlds simulated like the generator does (2.5 s
// history, 4 s of recorded frames, 5 s future), a real share of the frames must have a 5 s future
// that leaves the ego's lane sideways, and a third of the turning worlds must show their turn (the
// rest wait: also worth learning). Egos starting 18-60 m out with a uniform signal phase gave no
// such frame in 36 worlds.
TEST(World, RecordedFuturesContainTurns) {
  constexpr int kHistory = 25, kFrames = 40, kFuture = 50;
  int frames = 0, lateral = 0, turning_worlds = 0, turned = 0;
  for (std::uint64_t seed = 300; seed < 340; ++seed) {
    World w(config_for(seed), seed);
    std::vector<WorldSnapshot> steps;
    for (int k = 0; k < kHistory + kFrames + kFuture; ++k) {
      steps.push_back(w.snapshot());
      w.step();
    }
    const bool turning = w.config().intention != Intention::kStraight;
    turning_worlds += turning;
    bool any = false;
    for (int k = kHistory; k < kHistory + kFrames; ++k) {
      const AgentState& e = steps[static_cast<std::size_t>(k)].agents[0];
      const AgentState& f = steps[static_cast<std::size_t>(k + kFuture)].agents[0];
      const double lat = -std::sin(e.yaw) * (f.x - e.x) + std::cos(e.yaw) * (f.y - e.y);
      ++frames;
      if (std::abs(lat) > 1.0) {
        ++lateral;
        any = true;
      }
    }
    turned += any && turning;
  }
  std::printf("frames %d, 5 s future > 1 m sideways: %d (%.1f %%); turning worlds %d, turned %d\n",
              frames, lateral, 100.0 * lateral / frames, turning_worlds, turned);
  EXPECT_GE(lateral, frames / 10);
  EXPECT_GE(turning_worlds, 15);
  EXPECT_GE(3 * turned, turning_worlds);
}

// Rate 0 must leave the draws without hidden hazards untouched (datasets regenerate byte for byte).
TEST(World, HiddenHazardRateZeroKeepsTheEarlierDraws) {
  for (std::uint64_t seed = 1; seed < 60; ++seed) {
    std::mt19937_64 a(seed), b(seed);
    const WorldConfig x = random_world_config(a), y = random_world_config(b, 0.0);
    EXPECT_EQ(x.layout, y.layout);
    EXPECT_EQ(x.vehicles, y.vehicles);
    EXPECT_EQ(x.ego_start_distance, y.ego_start_distance);
    EXPECT_FALSE(y.hidden_hazard);
    EXPECT_EQ(a(), b()) << "rate 0 consumed extra random numbers, seed " << seed;
  }
}

// Rate 1: every four-way world (and no other) is a hidden-hazard world: unsignalised, an occluder,
// the RSU pole at the near-left corner looking towards the right arm (+y in the local frame, the
// ego arriving on arm 0 driving towards -x), a parked vehicle at the ego's right kerb before the
// junction. In part of them (the hazard comes in half; it may also pass before the ego needs to
// brake, and background traffic adds some) the expert yields to a vehicle entering from that
// arm. That the hazard adds frames only the RSU can decide, without the ego's deceleration
// giving it away, is checked on generated data in generator_test.
TEST(World, HiddenHazardWorldsMakeTheExpertYieldToTheRightArm) {
  // Id and step of the first right-arm vehicle the expert yields to; id -1 when none.
  auto yields_to_right_arm = [](World& w) {
    for (int k = 0; k < 110; ++k) {
      w.step();
      const WorldSnapshot s = w.snapshot();
      if (!s.ego_yielding || s.ego_yield_reason != "vehicle") continue;
      for (const auto& a : w.agents())
        if (a.id == s.ego_yield_to && a.path >= 0 &&
            w.map().paths[static_cast<std::size_t>(a.path)].arm_in == 1)
          return std::pair<int, int>{a.id, k};
    }
    return std::pair<int, int>{-1, 0};
  };
  int four_way = 0, with_hazard_setup = 0, yielded = 0, rsu_shows_it = 0, hazards = 0,
      yielded_to_hazard = 0;
  for (std::uint64_t seed = 500; seed < 580; ++seed) {
    std::mt19937_64 r1(seed);
    const WorldConfig c = random_world_config(r1, 1.0);
    if (c.layout != Layout::kFourWay) {
      EXPECT_FALSE(c.hidden_hazard);
      EXPECT_EQ(World(c, seed).hidden_hazard_id(), -1);
      continue;
    }
    ++four_way;
    ASSERT_TRUE(c.hidden_hazard);
    EXPECT_FALSE(c.signalised);
    EXPECT_GE(c.occluders, 1);
    EXPECT_GE(c.ego_start_distance, 40.0);
    EXPECT_LE(c.ego_start_distance, 70.0);
    World w(c, seed);
    const auto& m = w.map();
    EXPECT_GT(m.infra_position[0], 0.0);
    EXPECT_LT(m.infra_position[1], 0.0);
    EXPECT_GT(std::sin(m.infra_yaw), 0.5) << "RSU not looking towards the right arm, seed " << seed;
    bool kerb_occluder = false;
    for (const auto& a : w.agents())
      if (a.parked && a.x > m.box_half && a.x < m.box_half + 20 && a.y > 0) kerb_occluder = true;
    with_hazard_setup += kerb_occluder;
    EXPECT_DOUBLE_EQ(m.infra_zoom, 2.0);
    // hidden_hazard_id names a vehicle entering from the right arm, when the world has one.
    const int hazard = w.hidden_hazard_id();
    if (hazard >= 0) {
      ++hazards;
      bool from_right = false;
      for (const auto& a : w.agents())
        if (a.id == hazard)
          from_right = a.path >= 0 && w.map().paths[static_cast<std::size_t>(a.path)].arm_in == 1;
      EXPECT_TRUE(from_right) << "seed " << seed;
    }
    const auto [id, step] = yields_to_right_arm(w);
    yielded_to_hazard += id >= 0 && id == hazard;
    if (id < 0) continue;
    ++yielded;
    // One second before the expert starts yielding to it, the RSU camera shows that vehicle
    // inside its image and at least 6 px wide at the planner's 112x64 input (7.6-16 px measured;
    // the normal lens aimed 14-22 m up the arm showed it at about half that size).
    World w0(c, seed);
    for (int k = 0; k < std::max(0, step - 10); ++k) w0.step();
    const PinholeCamera cam = infra_camera(w0.map(), 112, 64);
    for (const auto& a : w0.agents()) {
      if (a.id != id) continue;
      const auto p = cam.project({a.x, a.y, a.height / 2});
      const bool in_view = p && (*p)[0] >= 0 && (*p)[0] < 112 && (*p)[1] >= 0 && (*p)[1] < 64;
      rsu_shows_it += in_view && cam.fx * a.width / (*p)[2] >= 6.0;
    }
  }
  std::printf(
      "four-way worlds %d, parked vehicle at the ego's right kerb %d, expert yields to a right-arm "
      "vehicle %d, "
      "RSU shows it >= 6 px wide at 112x64 1 s before %d; hazard vehicle present %d, the first "
      "right-arm vehicle yielded to is it %d\n",
      four_way, with_hazard_setup, yielded, rsu_shows_it, hazards, yielded_to_hazard);
  // Measured: 16 hazard vehicles in 44 four-way worlds, the expert yields to 7 of them within
  // 11 s (others pass first or are yielded to later); a wrong id would give about none.
  EXPECT_GE(yielded_to_hazard, hazards / 3);
  EXPECT_GE(rsu_shows_it, yielded * 3 / 4);
  EXPECT_GE(four_way, 25);
  EXPECT_GE(with_hazard_setup, four_way * 9 / 10);
  EXPECT_GE(yielded, four_way / 4);
  EXPECT_LE(yielded, four_way * 4 / 5) << "the hazard must be absent from part of the worlds";
}

TEST(World, PathProjectionRoundTrip) {
  World w(config_for(5), 5);
  for (const auto& p : w.map().paths) {
    const double s = p.length() * 0.37;
    const Vec2 q = p.at(s);
    EXPECT_NEAR(p.project(q, 0, p.length()), s, 0.05);
  }
}

}  // namespace
}  // namespace seal::scenarios
