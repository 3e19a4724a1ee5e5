// The world with its ego driven from outside (World::step(EgoMotion)): the expert's own motion
// reproduces the recorded world, other road users react to the ego, collisions and the route.
#include "seal/scenarios/world.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "seal/closedloop/worlds.hpp"

namespace seal::scenarios {
namespace {

World world_for(std::uint64_t seed, double hidden = 0.0) {
  std::mt19937_64 rng(seed);
  return World(random_world_config(rng, hidden), seed);
}

EgoMotion motion_of(const Agent& e) { return {e.x, e.y, e.yaw, e.v, e.a, e.yaw_rate}; }

// Each step, a copy of the world steps with the expert and the original is stepped with the
// copy's ego as the external motion: every agent matches the recorded world exactly.
TEST(ClosedLoopWorld, ExternalEgoMovedAsTheExpertReproducesTheRecordedWorld) {
  for (std::uint64_t seed : {3u, 11u, 29u, 57u}) {
    World recorded = world_for(seed, 0.7), driven = world_for(seed, 0.7);
    for (int k = 0; k < 150 && !recorded.ego_route_done(); ++k) {
      recorded.step();
      World ahead = driven;
      ahead.step();
      driven.step(motion_of(ahead.agents()[0]));
      ASSERT_EQ(driven.agents().size(), recorded.agents().size());
      for (std::size_t i = 0; i < recorded.agents().size(); ++i) {
        const Agent& a = recorded.agents()[i];
        const Agent& b = driven.agents()[i];
        ASSERT_EQ(a.x, b.x) << "seed " << seed << " step " << k << " agent " << i;
        ASSERT_EQ(a.y, b.y);
        ASSERT_EQ(a.v, b.v);
        ASSERT_NEAR(a.s, b.s, 1e-9);
        ASSERT_EQ(a.yielding, b.yielding);
      }
    }
  }
}

// An ego that stops dead once its front enters the junction box and stays: road users whose
// paths it blocks see it (as a leader, as they see each other) and wait for it.
TEST(ClosedLoopWorld, OtherRoadUsersWaitForAStoppedEgo) {
  int worlds_with_waiting = 0, worlds = 0;
  for (std::uint64_t seed = 200; seed < 240; ++seed) {
    World w = world_for(seed);
    if (w.map().layout == Layout::kStraight) continue;
    ++worlds;
    const Path& route = w.map().paths[static_cast<std::size_t>(w.agents()[0].path)];
    bool stopped = false, waited = false;
    for (int k = 0; k < 250 && !w.ego_route_done(); ++k) {
      const Agent& e = w.agents()[0];
      stopped = stopped || e.s + 3.0 > route.box_enter_s;
      if (!stopped) {
        w.step();
      } else {
        w.step(EgoMotion{e.x, e.y, e.yaw, 0.0, -e.v / World::kDt, 0.0});
        for (const Agent& a : w.agents())
          waited = waited || (a.id != 0 && a.yield_to == 0 && a.v < 0.5);
      }
    }
    worlds_with_waiting += waited;
  }
  std::printf("junction worlds: %d, with a road user waiting for the stopped ego: %d\n", worlds,
              worlds_with_waiting);
  EXPECT_GE(worlds_with_waiting, worlds / 4);
}

// Worlds whose hidden hazard vehicle is there, each played with an ego that stops once its front
// enters the junction box and with one that keeps its speed and heading. Reacting (seal-gen's
// worlds) the hazard yields to the ego at the junction in some of them; with
// WorldConfig::hazard_reacts false it never does (it may still brake for the ego in its lane, as
// for any leader), and hits it more often.
TEST(ClosedLoopWorld, ANonYieldingHazardNeverYieldsToTheEgo) {
  const seal::closedloop::WorldSetOptions o{.data_seed = 17,
                                            .hidden_hazard_rate = 1.0,
                                            .hidden_hazard_only = true,
                                            .hazard_present = true};
  int waited[2] = {0, 0}, hit[2] = {0, 0};
  for (int i = 0; i < 12; ++i) {
    const seal::closedloop::EpisodeWorld ew = seal::closedloop::episode_world(o, i);
    for (int non_yielding = 0; non_yielding < 2; ++non_yielding) {
      for (const bool drive_on : {false, true}) {
        WorldConfig cfg = ew.config;
        cfg.hazard_reacts = non_yielding == 0;
        World w(cfg, ew.world_seed);
        const int hazard = w.hidden_hazard_id();
        ASSERT_GE(hazard, 0) << "world " << i;
        const Path& route = w.map().paths[static_cast<std::size_t>(w.agents()[0].path)];
        bool stopped = false, wait = false, collided = false;
        for (int k = 0; k < 200 && !w.ego_route_done() && !collided; ++k) {
          const Agent& e = w.agents()[0];
          stopped = stopped || (!drive_on && e.s + 3.0 > route.box_enter_s);
          if (drive_on)
            w.step(EgoMotion{e.x + e.v * std::cos(e.yaw) * World::kDt,
                             e.y + e.v * std::sin(e.yaw) * World::kDt, e.yaw, e.v, 0.0, 0.0});
          else if (stopped)
            w.step(EgoMotion{e.x, e.y, e.yaw, 0.0, -e.v / World::kDt, 0.0});
          else
            w.step();
          for (const Agent& a : w.agents())
            if (a.id == hazard) wait = wait || (a.yield_to == 0 && a.yield_reason == "vehicle");
          const std::vector<int> ids = w.ego_collisions();
          collided = std::find(ids.begin(), ids.end(), hazard) != ids.end();
        }
        waited[non_yielding] += wait;
        hit[non_yielding] += collided;
      }
    }
  }
  std::printf(
      "hazard yielded to the ego: reacting %d, non-yielding %d of 24 episodes; hit it: %d, %d\n",
      waited[0], waited[1], hit[0], hit[1]);
  EXPECT_GE(waited[0], 1);
  EXPECT_EQ(waited[1], 0);
  EXPECT_GT(hit[1], hit[0]);
}

// jaywalkers: every world gets the jaywalker; the worlds that had it anyway are unchanged.
TEST(ClosedLoopWorld, JaywalkersInEveryWorld) {
  seal::closedloop::WorldSetOptions o{.data_seed = 17};
  int had = 0;
  for (int i = 0; i < 20; ++i) {
    const seal::closedloop::EpisodeWorld plain = seal::closedloop::episode_world(o, i);
    o.jaywalkers = true;
    const seal::closedloop::EpisodeWorld forced = seal::closedloop::episode_world(o, i);
    o.jaywalkers = false;
    EXPECT_TRUE(forced.config.jaywalker) << i;
    if (plain.config.jaywalker) {
      ++had;
      EXPECT_EQ(forced.world_seed, plain.world_seed) << i;
    }
  }
  EXPECT_GE(had, 2);  // 30 % of the worlds draw it
}

// Placing the ego on a parked truck names that truck (and only road users it overlaps); the
// route's progress follows the ego along its path and ends where the ego leaves the map.
TEST(ClosedLoopWorld, CollisionsNameTheRoadUserAndTheRouteEnds) {
  std::uint64_t seed = 3;
  auto has_parked = [](const World& x) {
    return std::any_of(x.agents().begin(), x.agents().end(),
                       [](const Agent& a) { return a.parked; });
  };
  while (!has_parked(world_for(seed))) ++seed;
  World w = world_for(seed);
  const auto parked =
      std::find_if(w.agents().begin(), w.agents().end(), [](const Agent& a) { return a.parked; });
  ASSERT_NE(parked, w.agents().end());
  EXPECT_TRUE(w.ego_collisions().empty());
  World hit = w;
  const double back = seal::geometry::kEgoCentreOffset;  // ego box centre on the truck's centre
  hit.step(EgoMotion{parked->x - back * std::cos(parked->yaw),
                     parked->y - back * std::sin(parked->yaw), parked->yaw, 0.0, 0.0, 0.0});
  const std::vector<int> ids = hit.ego_collisions();
  EXPECT_NE(std::find(ids.begin(), ids.end(), parked->id), ids.end());
  EXPECT_TRUE(hit.ego_in_collision());

  double last = w.ego_route_progress();
  EXPECT_EQ(last, 0.0);
  const double length = w.ego_route_length();
  int k = 0;
  for (; k < 1000 && !w.ego_route_done(); ++k) {
    w.step();
    EXPECT_GE(w.ego_route_progress(), last - 1e-9);
    EXPECT_LT(std::abs(w.ego_route_offset()), 1.0);
    last = w.ego_route_progress();
  }
  ASSERT_TRUE(w.ego_route_done()) << "after " << k << " steps";
  EXPECT_NEAR(last, length, 1.5);
}

}  // namespace
}  // namespace seal::scenarios
