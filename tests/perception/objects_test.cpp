// Detections to ground measurements and tracks against truth, on hand-computed cases.
#include "seal/perception/objects.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "detections.hpp"

namespace seal::perception {
namespace {

using testing::det;

TEST(Objects, DuplicatesOfOneKindAreDroppedOthersKept) {
  // A car seen as car 0.6 and truck 0.5 (IoU 0.9): one kept, the better. A person in the same
  // place is another kind: kept. A traffic light is not a road user: dropped.
  const auto kept = suppress_duplicates({det(7, 0.5f, 0, 0, 10, 9), det(2, 0.6f, 0, 0, 10, 10),
                                         det(0, 0.4f, 0, 0, 10, 10), det(9, 0.9f, 50, 0, 55, 9)});
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].class_id, 2);
  EXPECT_EQ(kept[1].class_id, 0);
  // Two cars side by side (IoU 0) both stay.
  EXPECT_EQ(suppress_duplicates({det(2, 0.6f, 0, 0, 10, 10), det(2, 0.5f, 10, 0, 20, 10)}).size(),
            2u);
}

TEST(Objects, AMeasurementIsTheBoxFootOnTheGroundPushedBackByHalfTheDepth) {
  // Camera 10 m above the origin looking straight down (camera x = world x, camera y = world -y,
  // camera z = world -z), f = 100 px, principal point (50, 50). Pixel (70, 50) sees the ground at
  // world (2, 0); a vehicle's centre is half_depth_m = 2 m further from the camera: (4, 0).
  GroundCamera cam;
  cam.K = {100, 0, 50, 0, 100, 50, 0, 0, 1};
  cam.R = {1, 0, 0, 0, -1, 0, 0, 0, -1};
  cam.t = {0, 0, 10};
  const auto m = measurements({det(2, 0.7f, 60, 40, 80, 50), det(0, 0.5f, 48, 20, 52, 50)}, cam);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].class_id, track_class(RoadUserKind::kVehicle));
  EXPECT_NEAR(m[0].x, 2.0 + half_depth_m(RoadUserKind::kVehicle), 1e-9);
  EXPECT_NEAR(m[0].y, 0.0, 1e-9);
  // The pedestrian's foot (50, 50) is right below the camera: no direction to push along.
  EXPECT_EQ(m[1].class_id, track_class(RoadUserKind::kPedestrian));
  EXPECT_NEAR(m[1].x, 0.0, 1e-9);
  EXPECT_FLOAT_EQ(m[0].score, 0.7f);
}

Track confirmed(int cls, double x, double y, double vx, double vy, int hits) {
  Track t;
  t.class_id = cls;
  t.x = x, t.y = y, t.vx = vx, t.vy = vy;
  t.hits = hits;
  t.confirmed = true;
  return t;
}

TEST(Objects, TracksAreScoredAgainstTheNearestTruthOfTheirKind) {
  TrackScore s(3.0);
  const std::vector<TruthObject> t0{{"a", RoadUserKind::kVehicle, 10, 0, 20, true},
                                    {"b", RoadUserKind::kPedestrian, 12, 0, 20, true}};
  // Frame 1: the vehicle track 1 m from car a; the pedestrian not tracked; a false track.
  s.add_frame(0.0, {confirmed(2, 11, 0, 0, 0, 5), confirmed(2, 40, 0, 0, 0, 5)}, t0);
  EXPECT_EQ(s.recall().hits, 1);
  EXPECT_EQ(s.recall().total, 2);
  EXPECT_EQ(s.false_tracks(), 1);
  ASSERT_EQ(s.position_errors().at("0-30").size(), 1u);
  EXPECT_NEAR(s.position_errors().at("0-30")[0], 1.0, 1e-12);
  EXPECT_TRUE(s.speed_errors().empty());  // no previous truth position yet
  // Frame 2, 0.5 s later: car a moved 2 m along x (4 m/s); the track says (3, 4) m/s: speed error
  // |(3, 4) - (4, 0)| = sqrt(17). A vehicle track near the pedestrian does not take it.
  const std::vector<TruthObject> t1{{"a", RoadUserKind::kVehicle, 12, 0, 20, true},
                                    {"b", RoadUserKind::kPedestrian, 30, 0, 20, true}};
  s.add_frame(0.5, {confirmed(2, 12, 0.5, 3, 4, 6), confirmed(2, 30.5, 0, 0, 0, 6)}, t1);
  ASSERT_EQ(s.speed_errors().size(), 1u);
  EXPECT_NEAR(s.speed_errors()[0], std::sqrt(17.0), 1e-9);
  EXPECT_EQ(s.false_tracks(), 2);
  EXPECT_EQ(s.recall().hits, 2);
  EXPECT_EQ(s.recall().total, 4);
  EXPECT_EQ(s.position_errors().at("<60").size(), 2u);
  // An unconfirmed track is neither matched nor false.
  Track tentative = confirmed(2, 12, 0, 0, 0, 1);
  tentative.confirmed = false;
  s.add_frame(1.0, {tentative}, t1);
  EXPECT_EQ(s.confirmed_tracks(), 4);
  EXPECT_EQ(s.recall().hits, 2);
}

TEST(Objects, QuantileByNearestRank) {
  EXPECT_DOUBLE_EQ(quantile({3, 1, 2}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 0.9), 9.0);
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
}

}  // namespace
}  // namespace seal::perception
