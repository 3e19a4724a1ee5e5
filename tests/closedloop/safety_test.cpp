// The safety layer by hand: a standing car ahead in the lane (the conflict sample, the braking
// rate and the braking plan computed by hand), a car in the next lane and one behind (no
// intervention), a crossing pedestrian (the first conflicting sample), latency compensation and
// a standing ego.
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

TEST(Safety, EgoPoseAndStandingEgo) {
  // The same scene rotated and moved: the same decision.
  const Pose2 ego{100, 50, M_PI / 2};
  const PerceivedObject c = car(100, 80, 0, M_PI / 2);
  const SafetyDecision d = safety_check(straight(), ego, 10.0, 0.0, {c});
  ASSERT_TRUE(d.intervened);
  EXPECT_NEAR(d.conflict_time, 2.5, 1e-9);
  // Too slow to check, and full braking when the conflict leaves no room.
  EXPECT_FALSE(safety_check(straight(0.2), {}, 0.2, 0.0, {car(3, 0)}).intervened);
  const SafetyDecision close = safety_check(straight(), {}, 10.0, 0.0, {car(5.5, 0)});
  ASSERT_TRUE(close.intervened);
  EXPECT_DOUBLE_EQ(close.decel, SafetyOptions{}.max_decel);
}

}  // namespace
