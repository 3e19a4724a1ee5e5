// Detections against labels: IoU, greedy class-aware matching, Wilson intervals, bins, all
// against hand-computed values.
#include "seal/perception/evaluation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "detections.hpp"

namespace seal::perception {
namespace {

using testing::det;

TEST(Evaluation, IouOfKnownBoxes) {
  // 10x10 boxes overlapping in a 5x10 strip: 50 / (100 + 100 - 50) = 1/3.
  EXPECT_NEAR(iou(0, 0, 10, 10, 5, 0, 15, 10), 1.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(iou(0, 0, 10, 10, 0, 0, 10, 10), 1.0);
  EXPECT_DOUBLE_EQ(iou(0, 0, 10, 10, 10, 0, 20, 10), 0.0);  // touching
  EXPECT_DOUBLE_EQ(iou(0, 0, 0, 10, 0, 0, 10, 10), 0.0);    // empty box
  // A box inside another: 4 / 16.
  EXPECT_DOUBLE_EQ(iou(0, 0, 4, 4, 1, 1, 3, 3), 0.25);
}

TEST(Evaluation, KindsMapBothVocabularies) {
  EXPECT_EQ(kind_of_label("Van"), RoadUserKind::kVehicle);
  EXPECT_EQ(kind_of_label("Bus"), RoadUserKind::kVehicle);
  EXPECT_EQ(kind_of_label("Motorcyclist"), RoadUserKind::kCyclist);
  EXPECT_EQ(kind_of_label("TrafficCone"), RoadUserKind::kOther);
  EXPECT_EQ(kind_of_coco(7), RoadUserKind::kVehicle);  // truck
  EXPECT_EQ(kind_of_coco(0), RoadUserKind::kPedestrian);
  EXPECT_EQ(kind_of_coco(1), RoadUserKind::kCyclist);  // bicycle
  EXPECT_EQ(kind_of_coco(9), RoadUserKind::kOther);    // traffic light
}

TEST(Evaluation, TheBestDetectionTakesTheBestOverlapFirst) {
  // Two cars side by side; a wide low-score detection overlaps each at IoU 0.5 (10x10 / 20x10),
  // a tight high-score one the right car at 0.8. Greedy by score, the tight one takes the right
  // car and the wide one the left; taken in the given order, the wide one could take the right
  // car and leave the tight one nothing.
  const std::vector<LabelledBox> labels{{RoadUserKind::kVehicle, 0, 0, 10, 10},
                                        {RoadUserKind::kVehicle, 10, 0, 20, 10}};
  const std::vector<Detection> dets{det(2, 0.4f, 0, 0, 20, 10), det(7, 0.9f, 10, 0, 18, 10)};
  const FrameMatch m = match_frame(dets, labels, 0.5);
  EXPECT_EQ(m.label_match, (std::vector<int>{0, 1}));
  EXPECT_EQ(m.detection_match, (std::vector<int>{0, 1}));
  // A second detection of the same car (another class) is a duplicate: a false positive.
  const std::vector<Detection> dup{det(2, 0.9f, 10, 0, 20, 10), det(5, 0.8f, 10, 0, 19, 10)};
  const FrameMatch d = match_frame(dup, labels, 0.5);
  EXPECT_EQ(d.label_match, (std::vector<int>{-1, 0}));
  EXPECT_EQ(d.detection_match, (std::vector<int>{1, -1}));
}

TEST(Evaluation, ClassesMustAgreeButARiderIsACyclist) {
  const std::vector<LabelledBox> labels{{RoadUserKind::kPedestrian, 0, 0, 4, 10},
                                        {RoadUserKind::kCyclist, 20, 0, 24, 10}};
  // A car on the pedestrian: no match. A person on the cyclist: match.
  const std::vector<Detection> dets{det(2, 0.9f, 0, 0, 4, 10), det(0, 0.8f, 20, 0, 24, 10)};
  const FrameMatch m = match_frame(dets, labels, 0.5);
  EXPECT_EQ(m.label_match, (std::vector<int>{-1, 1}));
  // Below the IoU threshold: 4x5 of 4x10 overlaps, IoU 0.5 passes at 0.5 and fails at 0.6.
  const std::vector<Detection> half{det(0, 0.8f, 0, 5, 4, 10)};
  EXPECT_EQ(match_frame(half, labels, 0.5).label_match[0], 0);
  EXPECT_EQ(match_frame(half, labels, 0.6).label_match[0], -1);
}

TEST(Evaluation, WilsonIntervalOfKnownProportions) {
  // 8 of 10: centre (0.8 + 1.92/20) / (1 + 3.8415/10), half width 1.96 * sqrt(0.016 + 0.0096)
  // / 1.38415: [0.4902, 0.9433] (standard tables).
  const Proportion p{8, 10};
  EXPECT_DOUBLE_EQ(p.value(), 0.8);
  EXPECT_NEAR(p.low(), 0.4902, 1e-4);
  EXPECT_NEAR(p.high(), 0.9433, 1e-4);
  // 0 of 20: [0, 3.8415 / 23.8415 = 0.1611].
  const Proportion z{0, 20};
  EXPECT_DOUBLE_EQ(z.low(), 0.0);
  EXPECT_NEAR(z.high(), 0.1611, 1e-4);
  EXPECT_TRUE(std::isnan(Proportion{}.value()));
}

TEST(Evaluation, TablesCountPerGroupAndBinsHaveTheirEdges) {
  RecallTable t;
  t.add_label("vehicle normal", true);
  t.add_label("vehicle normal", false);
  t.add_label("vehicle fog", false);
  t.add_detection("vehicle normal", true);
  EXPECT_EQ(t.recall().at("vehicle normal").hits, 1);
  EXPECT_EQ(t.recall().at("vehicle normal").total, 2);
  EXPECT_EQ(t.recall().at("vehicle fog").total, 1);
  EXPECT_EQ(t.precision().at("vehicle normal").hits, 1);
  EXPECT_EQ(height_bin(31.9f), "<32");
  EXPECT_EQ(height_bin(32.0f), "32-64");
  EXPECT_EQ(height_bin(128.0f), ">=128");
  EXPECT_EQ(distance_bin(59.99), "30-60");
  EXPECT_EQ(distance_bin(100.0), ">=100");
}

}  // namespace
}  // namespace seal::perception
