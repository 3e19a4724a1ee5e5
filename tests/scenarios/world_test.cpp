// World simulation: determinism, expert safety, behaviour variety.
#include "seal/scenarios/world.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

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
  std::printf("raw simulations: %d, expert collisions: %d, stopped at some point: %d, left/straight/right %d/%d/%d\n",
              runs, collisions, stops, turns[0], turns[1], turns[2]);
  EXPECT_LE(collisions, runs / 10);
  EXPECT_GE(stops, runs / 10);
  EXPECT_GT(turns[0], 0);
  EXPECT_GT(turns[1], 0);
  EXPECT_GT(turns[2], 0);
}

// A training set must teach turns: over random worlds simulated like the generator does (2.5 s
// history, 4 s of recorded frames, 5 s future), a real share of the frames must have a 5 s future
// that leaves the ego's lane sideways, and a third of the turning worlds must show their turn (the rest wait: also worth learning). Session 1's
// worlds (ego 18-60 m out, uniform signal phase) had 0 such frames in 36 worlds of seed 101.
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
  std::printf("frames %d, 5 s future > 1 m sideways: %d (%.1f %%); turning worlds %d, turned %d\n", frames, lateral,
              100.0 * lateral / frames, turning_worlds, turned);
  EXPECT_GE(lateral, frames / 10);
  EXPECT_GE(turning_worlds, 15);
  EXPECT_GE(3 * turned, turning_worlds);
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
