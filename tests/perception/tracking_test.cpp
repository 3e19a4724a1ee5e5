// Ground projection and the tracker: hand-computed values, then behaviour over sequences.
#include "seal/perception/tracking.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace {

using seal::perception::ground_point;
using seal::perception::GroundCamera;
using seal::perception::Measurement;
using seal::perception::Track;
using seal::perception::Tracker;
using seal::perception::TrackerOptions;

// f = 1000 px, principal point (500, 400), at height `h` over the origin, looking along world +x
// and pitched down by `pitch` (camera z forward, x right = world -y, y down).
GroundCamera camera(double h, double pitch) {
  GroundCamera c;
  c.K = {1000, 0, 500, 0, 1000, 400, 0, 0, 1};
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  // Columns: the camera's x, y, z axes in the world.
  const std::array<double, 3> x = {0, -1, 0};
  const std::array<double, 3> y = {-sp, 0, -cp};
  const std::array<double, 3> z = {cp, 0, -sp};
  for (int r = 0; r < 3; ++r) {
    c.R[r * 3 + 0] = x[r];
    c.R[r * 3 + 1] = y[r];
    c.R[r * 3 + 2] = z[r];
  }
  c.t = {0, 0, h};
  return c;
}

TEST(GroundPoint, HandComputedRays) {
  // Pitched down 45 deg from 10 m: the principal ray meets the ground 10 m ahead.
  const auto centre = ground_point(camera(10, M_PI / 4), 500, 400);
  ASSERT_TRUE(centre.has_value());
  EXPECT_NEAR((*centre)[0], 10.0, 1e-9);
  EXPECT_NEAR((*centre)[1], 0.0, 1e-9);
  // Straight down from 10 m: 100 px right of the centre is 1 m to the camera's right (world -y),
  // 100 px below it 1 m towards the image bottom, i.e. backwards (world -x).
  const auto right = ground_point(camera(10, M_PI / 2), 600, 500);
  ASSERT_TRUE(right.has_value());
  EXPECT_NEAR((*right)[0], -1.0, 1e-9);
  EXPECT_NEAR((*right)[1], -1.0, 1e-9);
  // Level camera: the principal ray is parallel to the ground, rows above it point up.
  EXPECT_FALSE(ground_point(camera(10, 0), 500, 400).has_value());
  EXPECT_FALSE(ground_point(camera(10, 0), 500, 300).has_value());
  // 50 px below the centre of a level camera at 5 m: tan = 0.05, 100 m ahead.
  const auto far = ground_point(camera(5, 0), 500, 450);
  ASSERT_TRUE(far.has_value());
  EXPECT_NEAR((*far)[0], 100.0, 1e-9);
  // A camera on (or under) the ground sees no ground point.
  EXPECT_FALSE(ground_point(camera(0, M_PI / 4), 500, 400).has_value());
}

// One track, one prediction and one update by hand (r = 0.5 m, sigma_v0 = 10 m/s, sigma_a =
// 2 m/s^2, dt = 0.5 s): P_pred,xx = 0.25 + 0.25 * 100 + 4 * 0.0625 / 4 = 25.3125, P_pred,vx x =
// 0.5 * 100 + 4 * 0.125 / 2 = 50.25; S = 25.5625. A 1 m innovation moves x by 25.3125 / 25.5625
// and vx by 50.25 / 25.5625.
TEST(Tracker, FirstUpdateMatchesTheHandComputedKalmanGain) {
  Tracker t;
  const auto& first = t.update(0.0, {{2, 0.9f, 2.0, 3.0}});
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].id, 1);
  EXPECT_DOUBLE_EQ(first[0].x, 2.0);
  EXPECT_DOUBLE_EQ(first[0].vx, 0.0);
  EXPECT_FALSE(first[0].confirmed);  // one hit of the two needed
  const auto& second = t.update(0.5, {{2, 0.8f, 3.0, 3.0}});
  ASSERT_EQ(second.size(), 1u);
  const Track& tr = second[0];
  EXPECT_EQ(tr.id, 1);
  EXPECT_NEAR(tr.x, 2.0 + 25.3125 / 25.5625, 1e-12);
  EXPECT_NEAR(tr.vx, 50.25 / 25.5625, 1e-12);
  EXPECT_NEAR(tr.y, 3.0, 1e-12);
  EXPECT_NEAR(tr.vy, 0.0, 1e-12);
  EXPECT_NEAR(tr.P[0], 25.3125 * 0.25 / 25.5625, 1e-12);  // (1 - K) P_pred
  EXPECT_TRUE(tr.confirmed);
  EXPECT_FLOAT_EQ(tr.confidence, 0.8f);
  EXPECT_DOUBLE_EQ(tr.heading, 0.0);
}

TEST(Tracker, ConstantVelocityTargetIsEstimated) {
  Tracker t;
  for (int k = 0; k <= 30; ++k) {
    const double time = 0.1 * k;
    t.update(time, {{2, 0.9f, 5.0 * time, 1.0 - 2.0 * time}});
  }
  ASSERT_EQ(t.tracks().size(), 1u);
  const Track& tr = t.tracks()[0];
  EXPECT_NEAR(tr.vx, 5.0, 0.05);
  EXPECT_NEAR(tr.vy, -2.0, 0.05);
  EXPECT_NEAR(tr.x, 15.0, 0.05);
  EXPECT_NEAR(tr.heading, std::atan2(-2.0, 5.0), 0.01);
}

// Two cars on lanes 2 m apart (inside each other's 3 m gate), one overtaking the other, with
// measurements given in swapped order every other frame: nearest-first keeps each on its id.
TEST(Tracker, NeighboursKeepTheirIds) {
  Tracker t;
  for (int k = 0; k <= 20; ++k) {
    const double time = 0.1 * k;
    Measurement a{2, 0.9f, 10.0 * time, 0.0}, b{2, 0.9f, 2.0 + 6.0 * time, 2.0};
    const auto& tracks = t.update(time, k % 2 ? std::vector{b, a} : std::vector{a, b});
    ASSERT_EQ(tracks.size(), 2u) << "frame " << k;
  }
  for (const Track& tr : t.tracks()) {
    ASSERT_TRUE(tr.id == 1 || tr.id == 2);
    EXPECT_NEAR(tr.vx, tr.id == 1 ? 10.0 : 6.0, 0.1) << "track " << tr.id;
    EXPECT_NEAR(tr.y, tr.id == 1 ? 0.0 : 2.0, 0.05) << "track " << tr.id;
  }
}

TEST(Tracker, CoastsThroughAGapAndDropsAfterMaxCoast) {
  TrackerOptions o;
  o.max_coast_s = 1.0;
  Tracker t(o);
  for (int k = 0; k <= 10; ++k) t.update(0.1 * k, {{0, 0.7f, 2.0 * 0.1 * k, 0.0}});
  // 0.5 s without the pedestrian: the track is predicted on (about 2 m/s) and kept.
  t.update(1.5, {});
  ASSERT_EQ(t.tracks().size(), 1u);
  EXPECT_NEAR(t.tracks()[0].x, 3.0, 0.1);
  // Back where the motion says: the same track.
  t.update(1.6, {{0, 0.7f, 3.2, 0.0}});
  ASSERT_EQ(t.tracks().size(), 1u);
  EXPECT_EQ(t.tracks()[0].id, 1);
  // Then 1.1 s without: dropped.
  t.update(2.7, {});
  EXPECT_TRUE(t.tracks().empty());
}

TEST(Tracker, ClassesAndTheGateSeparateTracks) {
  Tracker t;
  t.update(0.0, {{2, 0.9f, 0.0, 0.0}});
  // A person where the car was, and a car 4 m away (outside the 3 m gate): two new tracks.
  const auto& tracks = t.update(0.1, {{0, 0.9f, 0.0, 0.0}, {2, 0.9f, 4.0, 0.0}});
  ASSERT_EQ(tracks.size(), 3u);
  EXPECT_EQ(tracks[0].hits, 1);  // the car track was not updated
  EXPECT_EQ(tracks[1].id, 2);
  EXPECT_EQ(tracks[2].id, 3);
  EXPECT_THROW(t.update(0.05, {}), std::invalid_argument);
}

}  // namespace
