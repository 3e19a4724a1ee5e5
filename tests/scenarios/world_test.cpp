// World simulation: determinism, expert safety, behaviour variety.
#include "seal/scenarios/world.hpp"

#include <cmath>
#include <cstdio>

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
