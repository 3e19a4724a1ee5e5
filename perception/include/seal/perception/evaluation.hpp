// Scoring detections against labelled 2D boxes: class-aware greedy matching at an IoU threshold
// and recall / precision tables by group (weather, size, distance). Plain C++.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "seal/perception/detector.hpp"

namespace seal::perception {

// What a labelled road user or a COCO detection is, for matching the two vocabularies.
enum class RoadUserKind { kVehicle, kPedestrian, kCyclist, kOther };

// DAIR-V2X label type: Car, Van, Truck, Bus -> vehicle; Pedestrian; Cyclist, Motorcyclist,
// Tricyclist -> cyclist; anything else other.
[[nodiscard]] RoadUserKind kind_of_label(std::string_view dair_type);
// COCO class id: car, bus, truck -> vehicle; person -> pedestrian; bicycle, motorcycle -> cyclist.
[[nodiscard]] RoadUserKind kind_of_coco(int class_id);
[[nodiscard]] const char* kind_name(RoadUserKind kind);

struct LabelledBox {
  RoadUserKind kind = RoadUserKind::kOther;
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // frame pixels
};

// Intersection over union of two boxes (0 when either is empty).
[[nodiscard]] double iou(float ax0, float ay0, float ax1, float ay1, float bx0, float by0,
                         float bx1, float by1);

// Detections best first; each takes the unmatched label of its kind with the highest IoU, if it
// is >= iou_threshold. A cyclist label also accepts a person detection (COCO sees the rider).
struct FrameMatch {
  std::vector<int> label_match;      // per label: index of its detection, -1 when missed
  std::vector<int> detection_match;  // per detection: index of its label, -1 when false
};
[[nodiscard]] FrameMatch match_frame(const std::vector<Detection>& detections,
                                     const std::vector<LabelledBox>& labels,
                                     double iou_threshold = 0.5);

// A proportion with its 95 % Wilson score interval (objects as independent trials).
struct Proportion {
  long long hits = 0;
  long long total = 0;
  [[nodiscard]] double value() const;  // NaN when total == 0
  [[nodiscard]] double low() const;
  [[nodiscard]] double high() const;
};

// Recall per label group and precision per detection group, accumulated over frames.
class RecallTable {
 public:
  void add_label(const std::string& group, bool found);
  void add_detection(const std::string& group, bool true_positive);
  [[nodiscard]] const std::map<std::string, Proportion>& recall() const { return recall_; }
  [[nodiscard]] const std::map<std::string, Proportion>& precision() const { return precision_; }

 private:
  std::map<std::string, Proportion> recall_, precision_;
};

// "<32", "32-64", "64-128", ">=128": a box's height in pixels.
[[nodiscard]] std::string height_bin(float box_height_px);
// "0-30", "30-60", "60-100", ">=100": metres from the camera's sensor.
[[nodiscard]] std::string distance_bin(double metres);

}  // namespace seal::perception
