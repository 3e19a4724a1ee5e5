// Planning metrics against hand-computed values.
#include "seal/metrics/planning.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "seal/metrics/summary.hpp"

namespace {

using seal::geometry::Box2;
using seal::geometry::FutureObstacles;
using seal::geometry::Pose2;

std::vector<Pose2> straight(double speed) {
  std::vector<Pose2> t;
  for (int i = 1; i <= 10; ++i) t.push_back({speed * 0.5 * i, 0.0, 0.0});
  return t;
}

TEST(HorizonIndex, MapsSecondsToWaypoints) {
  EXPECT_EQ(seal::metrics::horizon_index(2.5), 4u);
  EXPECT_EQ(seal::metrics::horizon_index(4.5), 8u);
  EXPECT_EQ(seal::metrics::horizon_index(0.5), 0u);
  EXPECT_THROW((void)seal::metrics::horizon_index(2.4), std::invalid_argument);
  EXPECT_THROW((void)seal::metrics::horizon_index(5.5), std::invalid_argument);
  EXPECT_THROW((void)seal::metrics::horizon_index(0.0), std::invalid_argument);
}

TEST(EvaluateFrame, L2AtAndAverageByHand) {
  // Prediction offset laterally by 0.1*i m at waypoint i (1-based): error_i = 0.1 i.
  auto truth = straight(10.0);
  auto pred = truth;
  for (int i = 0; i < 10; ++i) pred[i].y = 0.1 * (i + 1);
  const auto m = seal::metrics::evaluate_frame(pred, truth, FutureObstacles{});
  EXPECT_NEAR(m.l2_at[0], 0.5, 1e-12);  // 2.5 s = waypoint 5
  EXPECT_NEAR(m.l2_at[1], 0.7, 1e-12);
  EXPECT_NEAR(m.l2_at[2], 0.9, 1e-12);
  EXPECT_NEAR(m.l2_avg[0], 0.3, 1e-12);  // mean(0.1..0.5)
  EXPECT_NEAR(m.l2_avg[1], 0.4, 1e-12);  // mean(0.1..0.7)
  EXPECT_NEAR(m.l2_avg[2], 0.5, 1e-12);  // mean(0.1..0.9)
  EXPECT_FALSE(m.col_any[2]);
}

TEST(EvaluateFrame, CollisionRulesExactly) {
  std::vector<Pose2> truth(10, Pose2{0.0, 0.0, 0.0});
  auto pred = straight(4.0);
  FutureObstacles obs;
  for (auto& step : obs) step.push_back(Box2{8.0, 0.0, 4.0, 2.0, 0.0});
  const auto m = seal::metrics::evaluate_frame(pred, truth, obs);
  // Ego spans [x+0.5-2.042, x+0.5+2.042]; car spans [6, 10].
  // x = 2.5*4 = 10 at t=2.5 -> [8.458, 12.542] overlaps -> col_at[0] true.
  // x = 14 at t=3.5 -> [12.458, ...] clear; x = 18 at t=4.5 clear.
  EXPECT_TRUE(m.col_at[0]);
  EXPECT_FALSE(m.col_at[1]);
  EXPECT_FALSE(m.col_at[2]);
  EXPECT_TRUE(m.col_any[1]);
  EXPECT_TRUE(m.col_any[2]);
  EXPECT_FALSE(m.excluded_from_collision);  // truth at origin: [-1.542, 2.542] clear of [6,10]
}

TEST(EvaluateFrame, GroundTruthCollisionExcludesFrame) {
  auto truth = straight(4.0);
  FutureObstacles obs;
  for (auto& step : obs) step.push_back(Box2{8.0, 0.0, 4.0, 2.0, 0.0});
  const auto m = seal::metrics::evaluate_frame(truth, truth, obs);
  EXPECT_TRUE(m.excluded_from_collision);
}

TEST(EvaluateFrame, PedestriansReportedSeparately) {
  std::vector<Pose2> truth(10, Pose2{0.0, 0.0, 0.0});
  auto pred = straight(4.0);
  FutureObstacles obs;
  obs[4].push_back(Box2{10.0, 0.0, 0.5, 0.5, 0.0, seal::geometry::ObstacleClass::kPedestrian});
  const auto m = seal::metrics::evaluate_frame(pred, truth, obs);
  EXPECT_FALSE(m.col_any[2]);
  EXPECT_TRUE(m.ped_col_any[0]);
}

TEST(BoxesOverlap, RotatedBoxesBySeparatingAxis) {
  // A unit square rotated 45 degrees near the (1,1) corner of a 2x2 axis-aligned square. Its
  // vertices lie at centre +-(0.707, 0) and +-(0, 0.707); the edge facing (1,1) lies on
  // x + y = 2c - 0.707.
  const Box2 a{0.0, 0.0, 2.0, 2.0, 0.0};
  // c = 1.6: edge on x + y = 2.493 > 2 -> separated, although the x and y projections overlap
  // (only the rotated box's own axis separates them).
  const Box2 b_diag_gap{1.6, 1.6, 1.0, 1.0, M_PI / 4};
  // c = 1.2: edge on x + y = 1.693 < 2 -> the corner (1,1) is inside.
  const Box2 b_near{1.2, 1.2, 1.0, 1.0, M_PI / 4};
  EXPECT_FALSE(seal::geometry::boxes_overlap(a, b_diag_gap));
  EXPECT_TRUE(seal::geometry::boxes_overlap(a, b_near));
  // Touching edges count as overlap.
  EXPECT_TRUE(seal::geometry::boxes_overlap(a, Box2{2.0, 0.0, 2.0, 2.0, 0.0}));
  EXPECT_FALSE(seal::geometry::boxes_overlap(a, Box2{2.0 + 1e-9, 0.0, 2.0, 2.0, 0.0}));
}

TEST(EvaluateFrame, RejectsWrongSizesAndNonFinite) {
  auto t = straight(1.0);
  std::vector<Pose2> short_t(t.begin(), t.begin() + 9);
  EXPECT_THROW((void)seal::metrics::evaluate_frame(short_t, t, {}), std::invalid_argument);
  auto bad = t;
  bad[3].x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)seal::metrics::evaluate_frame(bad, t, {}), std::invalid_argument);
  bad[3].x = std::numeric_limits<double>::infinity();
  EXPECT_THROW((void)seal::metrics::evaluate_frame(bad, t, {}), std::invalid_argument);
}

TEST(HeadingsFromMotion, FollowsDirectionAndHoldsWhenStopped) {
  std::vector<Pose2> xy = {{1, 0, 0}, {1, 1, 0}, {1, 1, 0}, {0, 1, 0}};
  const auto h = seal::metrics::with_headings_from_motion(xy);
  EXPECT_NEAR(h[0].yaw, 0.0, 1e-12);
  EXPECT_NEAR(h[1].yaw, M_PI / 2, 1e-12);
  EXPECT_NEAR(h[2].yaw, M_PI / 2, 1e-12);
  EXPECT_NEAR(h[3].yaw, M_PI, 1e-12);
}

TEST(Percentile, LinearInterpolationBetweenRanks) {
  EXPECT_DOUBLE_EQ(seal::metrics::percentile({4, 1, 3, 2}, 50), 2.5);
  EXPECT_DOUBLE_EQ(seal::metrics::percentile({1, 2, 3, 4, 5}, 95), 4.8);
  EXPECT_DOUBLE_EQ(seal::metrics::percentile({7}, 99), 7.0);
  EXPECT_THROW((void)seal::metrics::percentile({}, 50), std::invalid_argument);
}

TEST(Summary, OverallAndByWeatherWithExclusionsAndOmittedKeys) {
  seal::metrics::Summary s;
  seal::metrics::PlanRecord r;
  r.metrics.l2_at = {1.0, 2.0, 3.0};
  r.metrics.l2_avg = {0.5, 1.0, 1.5};
  r.metrics.col_any = {false, true, true};
  s.add(r);
  r.weather = seal::metrics::Weather::kFog;
  r.metrics.l2_at = {3.0, 4.0, 5.0};
  r.metrics.col_any = {false, false, false};
  s.add(r);
  r.metrics.excluded_from_collision = true;
  r.metrics.col_any = {true, true, true};
  s.add(r);
  const auto j = s.to_json();
  EXPECT_EQ(j["overall"]["frames"], 3);
  EXPECT_NEAR(j["overall"]["l2_at"]["2.5"].get<double>(), (1.0 + 3.0 + 3.0) / 3.0, 1e-12);
  EXPECT_NEAR(j["overall"]["col_any"]["3.5"].get<double>(), 0.5, 1e-12);  // excluded frame ignored
  EXPECT_EQ(j["overall"]["collision_excluded_frames"], 1);
  EXPECT_EQ(j["by_weather"]["fog"]["frames"], 2);
  EXPECT_FALSE(j["by_weather"].contains("snow"));
  // Offline records: no latency, no network keys.
  EXPECT_FALSE(j["overall"].contains("latency_ms"));
  EXPECT_FALSE(j["overall"].contains("bps_wire"));
  EXPECT_FALSE(j["overall"].contains("infra_fresh_fraction"));
}

}  // namespace

TEST(WrapAngle, BringsAnglesIntoMinusPiToPi) {
  EXPECT_DOUBLE_EQ(seal::geometry::wrap_angle(0.5), 0.5);
  EXPECT_NEAR(seal::geometry::wrap_angle(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(seal::geometry::wrap_angle(-5 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(seal::geometry::wrap_angle(M_PI), M_PI);
}

TEST(RelativePose, ExpressesAPoseInAnotherPosesFrame) {
  const Pose2 r = seal::geometry::relative_pose({1.0, 1.0, M_PI / 2}, {1.0, 3.0, M_PI});
  EXPECT_NEAR(r.x, 2.0, 1e-12);
  EXPECT_NEAR(r.y, 0.0, 1e-12);
  EXPECT_NEAR(r.yaw, M_PI / 2, 1e-12);
}
