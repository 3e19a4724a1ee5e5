// The safety layer by hand: a standing car ahead in the lane (the conflict sample, the braking
// rate and the braking plan computed by hand), a car in the next lane and one behind (no
// intervention), a crossing pedestrian (the first conflicting sample), a crossing car whose path
// the first stop would block, latency compensation, the emulated RSU link and a standing ego.
#include "seal/closedloop/safety.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {
using namespace seal::closedloop;
using seal::geometry::ObstacleClass;
using seal::geometry::Pose2;

// 10 m/s straight ahead: waypoints every 0.5 s for 5 s.
Plan straight(double v = 10.0) {
  Plan p;
  p.dt = 0.5;
  for (int i = 1; i <= 10; ++i) p.waypoints.push_back({v * 0.5 * i, 0.0, 0.0});
  return p;
}

PerceivedObject car(double x, double y, double speed = 0, double yaw = 0) {
  return {7, ObstacleClass::kCar, x, y, yaw, speed, 4.5, 1.85, 0.0, false};
}

TEST(Safety, BrakesToStopBeforeAStandingCarInTheLane) {
  const SafetyDecision d = safety_check(straight(), {}, 10.0, 0.0, {car(30, 0)});
  ASSERT_TRUE(d.intervened);
  EXPECT_EQ(d.object_id, 7);
  // The inflated car's rear edge is at 30 - (4.5 + 0.8) / 2 = 27.35 m; the ego box front is
  // 0.5 + 4.084 / 2 = 2.542 m ahead of the rear axle, so they touch at s = 24.808 m (t = 2.48 s):
  // the first 0.1 s sample that overlaps is t = 2.5 s, s = 25 m.
  EXPECT_NEAR(d.conflict_time, 2.5, 1e-9);
  // Stop 2 m before: 23 m of room at 10 m/s -> 100 / 46 m/s^2.
  EXPECT_NEAR(d.decel, 100.0 / 46.0, 1e-9);
  ASSERT_EQ(d.plan.waypoints.size(), 10u);
  EXPECT_NEAR(d.plan.waypoints[0].x, 5.0 - 0.5 * d.decel * 0.25, 1e-9);
  EXPECT_NEAR(d.plan.waypoints[0].y, 0.0, 1e-12);
  // At rest from t = 10 / decel = 4.6 s on, 23 m along the path.
  EXPECT_NEAR(d.plan.waypoints[9].x, 23.0, 1e-9);
  EXPECT_NEAR(d.plan.waypoints[8].x, 23.0 - 0.5 * d.decel * 0.1 * 0.1, 1e-9);
}

TEST(Safety, KeepsThePlanForTheNextLaneAndForFollowers) {
  // Next lane: 3.5 m to the left; the boxes stay 3.5 - 1.325 - 0.925 = 1.25 m apart.
  EXPECT_FALSE(safety_check(straight(), {}, 10.0, 0.0, {car(30, 3.5)}).intervened);
  // Behind the rear axle, faster than the ego: not the ego's to avoid.
  EXPECT_FALSE(safety_check(straight(), {}, 10.0, 0.0, {car(-10, 0, 15)}).intervened);
  // Ahead and as fast: never reached.
  EXPECT_FALSE(safety_check(straight(), {}, 10.0, 0.0, {car(30, 0, 10)}).intervened);
  const Plan p = straight();
  const SafetyDecision d = safety_check(p, {}, 10.0, 0.0, {});
  EXPECT_FALSE(d.intervened);
  EXPECT_EQ(d.plan.waypoints.size(), p.waypoints.size());
  EXPECT_DOUBLE_EQ(d.plan.waypoints[3].x, p.waypoints[3].x);
}

TEST(Safety, CrossingPedestrianFirstConflictingSample) {
  // 0.5 x 0.5 m pedestrian (1.3 x 1.3 inflated) at x = 20 m, 4 m to the right, walking left at
  // 1.5 m/s: laterally inside |y| < 0.925 + 0.65 from t = 1.617 s, longitudinally the ego box
  // [10t - 1.542, 10t + 2.542] meets [19.35, 20.65] for t in [1.681, 2.189]: first sample 1.7 s.
  const PerceivedObject ped{3,    ObstacleClass::kPedestrian, 20, -4, M_PI / 2, 1.5, 0.5, 0.5, 0,
                            false};
  const SafetyDecision d = safety_check(straight(), {}, 10.0, 0.0, {ped});
  ASSERT_TRUE(d.intervened);
  EXPECT_NEAR(d.conflict_time, 1.7, 1e-9);
  // A pedestrian 8 m to the right reaches the lane after the ego has passed.
  PerceivedObject far = ped;
  far.y = -8;
  EXPECT_FALSE(safety_check(straight(), {}, 10.0, 0.0, {far}).intervened);
}

TEST(Safety, DoesNotStopWhereACrossingCarWillPass) {
  // A car crossing from the right at 10 m/s, centre x = 20 m, 25 m to the right (inflated: x in
  // [18.675, 21.325], y within 2.65 of -25 + 10t, so laterally in the ego's band for t in
  // (2.1425, 2.8575)); the ego box [10t - 1.542, 10t + 2.542] overlaps it for t < 2.2867: the
  // first conflict is its side at t = 2.2 s, s = 22 m. Stopping 2 m before (20 m: 2.5 m/s^2)
  // would put the ego's nose at 10t - 1.25t^2 + 2.542 = 18.93 m at t = 2.3 s, inside the car's
  // path as it passes; so the stop moves 2 m before that: 16.3875 - 2 = 14.3875 m of room, where
  // the front (16.93 m) stays clear.
  const SafetyDecision d = safety_check(straight(), {}, 10.0, 0.0, {car(20, -25, 10, M_PI / 2)});
  ASSERT_TRUE(d.intervened);
  EXPECT_NEAR(d.conflict_time, 2.2, 1e-9);
  EXPECT_NEAR(d.decel, 100.0 / (2 * 14.3875), 1e-9);
  EXPECT_NEAR(d.plan.waypoints.back().x, 14.3875, 1e-9);
}

TEST(Safety, PropagatesObjectsToThePlanningTime) {
  // Oncoming in the ego's lane at 5 m/s, reported 1 s ago at x = 40 m: now at 35 m. Its
  // inflated near edge 35 - 2.65 - 5t meets the ego front 10t + 2.542 at t = 1.987 s: sample 2.0.
  PerceivedObject old = car(40, 0, 5.0, M_PI);
  old.stamp = 9.0;
  PerceivedObject now = car(35, 0, 5.0, M_PI);
  now.stamp = 10.0;
  const SafetyDecision a = safety_check(straight(), {}, 10.0, 10.0, {old});
  const SafetyDecision b = safety_check(straight(), {}, 10.0, 10.0, {now});
  ASSERT_TRUE(a.intervened);
  ASSERT_TRUE(b.intervened);
  EXPECT_NEAR(a.conflict_time, 2.0, 1e-9);
  EXPECT_DOUBLE_EQ(a.conflict_time, b.conflict_time);
  EXPECT_DOUBLE_EQ(a.decel, b.decel);
  // Taken as if measured now at 40 m, it would meet the ego at t = 2.32 s: sample 2.4.
  PerceivedObject stale = old;
  stale.stamp = 10.0;
  EXPECT_NEAR(safety_check(straight(), {}, 10.0, 10.0, {stale}).conflict_time, 2.4, 1e-9);
}

// Lists measured at 2 Hz through a link with 0.7 s delay: a tick gets the newest list that has
// arrived (the one measured 1.0 s before it: the 0.5 s-old one is still on its way) while it is
// within the staleness.
TEST(Safety, RsuObjectChannelDelaysDropsAndAgesLists) {
  auto list = [](double t) { return std::vector<PerceivedObject>{car(10 * t, 0, 10)}; };
  SafetyStats stats;
  RsuObjectChannel slow({.delay = 0.7, .loss = 0, .staleness = 3.0, .seed = 1});
  EXPECT_TRUE(slow.deliver(0.0, list(0.0), &stats).empty());
  EXPECT_TRUE(slow.deliver(0.5, list(0.5), &stats).empty());
  for (double t : {1.0, 1.5, 2.0}) {
    const auto got = slow.deliver(t, list(t), &stats);
    ASSERT_EQ(got.size(), 1u) << t;
    EXPECT_DOUBLE_EQ(got[0].x, 10 * (t - 1.0));  // measured 1.0 s before the tick
  }
  EXPECT_EQ(stats.rsu_ticks_without_list, 2);
  EXPECT_EQ(stats.rsu_lists_lost, 0);
  // The same lists older than a 0.9 s staleness are never used.
  RsuObjectChannel stale({.delay = 0.7, .loss = 0, .staleness = 0.9, .seed = 1});
  for (double t : {0.0, 0.5, 1.0, 1.5}) EXPECT_TRUE(stale.deliver(t, list(t)).empty()) << t;
  // No delay: the tick's own list. Every list lost: none, each counted.
  RsuObjectChannel now({});
  EXPECT_DOUBLE_EQ(now.deliver(3.0, list(3.0))[0].x, 30.0);
  SafetyStats lost_stats;
  RsuObjectChannel dead({.delay = 0, .loss = 1.0, .staleness = 3.0, .seed = 1});
  for (int k = 0; k < 10; ++k)
    EXPECT_TRUE(dead.deliver(0.5 * k, list(0.5 * k), &lost_stats).empty());
  EXPECT_EQ(lost_stats.rsu_lists_lost, 10);
  // Half lost: 1000 draws land within 4.5 standard deviations of 500 (500 +- 71).
  SafetyStats half_stats;
  RsuObjectChannel half({.delay = 0, .loss = 0.5, .staleness = 0.0, .seed = 7});
  for (int k = 0; k < 1000; ++k) (void)half.deliver(0.5 * k, list(0.0), &half_stats);
  EXPECT_NEAR(half_stats.rsu_lists_lost, 500, 71);
  EXPECT_EQ(half_stats.rsu_ticks_without_list, half_stats.rsu_lists_lost);
}

// An object at 12 m/s heading 30 deg, measured at t = 10.0 s and delivered 350 ms late through
// the emulated link: the tick at 10.5 s gets the list measured at 10.0 s (the one of 10.5 s is on
// its way) and places the object where it truly is at 10.5 s: 6 m on along its heading.
TEST(Safety, LateObjectIsPlacedWhereItIsAtPlanTime) {
  const double yaw = M_PI / 6, v = 12.0;
  auto truth = [&](double t) {
    return PerceivedObject{5,
                           ObstacleClass::kCar,
                           3.0 + v * std::cos(yaw) * (t - 8.0),
                           -2.0 + v * std::sin(yaw) * (t - 8.0),
                           yaw,
                           v,
                           4.5,
                           1.85,
                           t,
                           true};
  };
  RsuObjectChannel link({.delay = 0.35, .loss = 0, .staleness = 1.0, .seed = 1});
  (void)link.deliver(10.0, {truth(10.0)});
  const auto got = link.deliver(10.5, {truth(10.5)});
  ASSERT_EQ(got.size(), 1u);
  EXPECT_DOUBLE_EQ(got[0].stamp, 10.0);
  const Pose2 p = propagated_pose(got[0], 10.5);
  const PerceivedObject now = truth(10.5);
  EXPECT_LT(std::hypot(p.x - now.x, p.y - now.y), 0.2);
  EXPECT_NEAR(std::hypot(p.x - got[0].x, p.y - got[0].y), 6.0, 1e-9);
}

TEST(Safety, EgoPoseAndStandingEgo) {
  // The same scene rotated and moved: the same decision.
  const Pose2 ego{100, 50, M_PI / 2};
  const PerceivedObject c = car(100, 80, 0, M_PI / 2);
  const SafetyDecision d = safety_check(straight(), ego, 10.0, 0.0, {c});
  ASSERT_TRUE(d.intervened);
  EXPECT_NEAR(d.conflict_time, 2.5, 1e-9);
  // Standing (below min_speed): a plan into a conflict is held at the ego's pose; a clear one is
  // kept. Full braking when the conflict leaves no room.
  const SafetyDecision hold = safety_check(straight(0.2), {}, 0.2, 0.0, {car(3, 0)});
  ASSERT_TRUE(hold.intervened);
  ASSERT_EQ(hold.plan.waypoints.size(), 10u);
  for (const Pose2& w : hold.plan.waypoints) EXPECT_EQ(std::hypot(w.x, w.y), 0.0);
  EXPECT_FALSE(safety_check(straight(0.2), {}, 0.2, 0.0, {car(3, 3.5)}).intervened);
  const SafetyDecision close = safety_check(straight(), {}, 10.0, 0.0, {car(5.5, 0)});
  ASSERT_TRUE(close.intervened);
  EXPECT_DOUBLE_EQ(close.decel, SafetyOptions{}.max_decel);
}

}  // namespace
