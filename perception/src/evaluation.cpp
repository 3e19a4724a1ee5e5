// Detections against labelled boxes (evaluation.hpp).
#include "seal/perception/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace seal::perception {

RoadUserKind kind_of_label(std::string_view t) {
  if (t == "Car" || t == "Van" || t == "Truck" || t == "Bus") return RoadUserKind::kVehicle;
  if (t == "Pedestrian") return RoadUserKind::kPedestrian;
  if (t == "Cyclist" || t == "Motorcyclist" || t == "Tricyclist") return RoadUserKind::kCyclist;
  return RoadUserKind::kOther;
}

RoadUserKind kind_of_coco(int id) {
  switch (id) {
    case 2:  // car
    case 5:  // bus
    case 7:  // truck
      return RoadUserKind::kVehicle;
    case 0: return RoadUserKind::kPedestrian;  // person
    case 1:                                    // bicycle
    case 3:                                    // motorcycle
      return RoadUserKind::kCyclist;
    default: return RoadUserKind::kOther;
  }
}

const char* kind_name(RoadUserKind k) {
  switch (k) {
    case RoadUserKind::kVehicle: return "vehicle";
    case RoadUserKind::kPedestrian: return "pedestrian";
    case RoadUserKind::kCyclist: return "cyclist";
    case RoadUserKind::kOther: return "other";
  }
  return "other";
}

double iou(float ax0, float ay0, float ax1, float ay1, float bx0, float by0, float bx1, float by1) {
  const double aw = ax1 - ax0, ah = ay1 - ay0, bw = bx1 - bx0, bh = by1 - by0;
  if (aw <= 0 || ah <= 0 || bw <= 0 || bh <= 0) return 0.0;
  const double iw = std::min<double>(ax1, bx1) - std::max<double>(ax0, bx0);
  const double ih = std::min<double>(ay1, by1) - std::max<double>(ay0, by0);
  if (iw <= 0 || ih <= 0) return 0.0;
  const double inter = iw * ih;
  return inter / (aw * ah + bw * bh - inter);
}

namespace {
bool kinds_match(RoadUserKind label, int coco_id) {
  const RoadUserKind d = kind_of_coco(coco_id);
  if (label == RoadUserKind::kOther || d == RoadUserKind::kOther) return false;
  return d == label || (label == RoadUserKind::kCyclist && d == RoadUserKind::kPedestrian);
}
}  // namespace

FrameMatch match_frame(const std::vector<Detection>& dets, const std::vector<LabelledBox>& labels,
                       double iou_threshold) {
  FrameMatch m;
  m.label_match.assign(labels.size(), -1);
  m.detection_match.assign(dets.size(), -1);
  std::vector<std::size_t> order(dets.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return dets[a].score > dets[b].score; });
  for (const std::size_t d : order) {
    const Detection& det = dets[d];
    int best = -1;
    double best_iou = iou_threshold;
    for (std::size_t l = 0; l < labels.size(); ++l) {
      if (m.label_match[l] >= 0 || !kinds_match(labels[l].kind, det.class_id)) continue;
      const LabelledBox& b = labels[l];
      const double o = iou(det.x0, det.y0, det.x1, det.y1, b.x0, b.y0, b.x1, b.y1);
      if (o >= best_iou) {
        best_iou = o;
        best = static_cast<int>(l);
      }
    }
    if (best < 0) continue;
    m.label_match[static_cast<std::size_t>(best)] = static_cast<int>(d);
    m.detection_match[d] = best;
  }
  return m;
}

double Proportion::value() const {
  return total > 0 ? static_cast<double>(hits) / static_cast<double>(total) : std::nan("");
}

namespace {
// Wilson score interval at z = 1.96; sign picks the bound.
double wilson(const Proportion& p, double sign) {
  if (p.total == 0) return std::nan("");
  constexpr double z = 1.959963984540054;
  const double n = static_cast<double>(p.total), ph = p.value();
  const double centre = ph + z * z / (2 * n);
  const double half = z * std::sqrt(ph * (1 - ph) / n + z * z / (4 * n * n));
  return std::clamp((centre + sign * half) / (1 + z * z / n), 0.0, 1.0);
}
}  // namespace

double Proportion::low() const { return wilson(*this, -1.0); }
double Proportion::high() const { return wilson(*this, 1.0); }

void RecallTable::add_label(const std::string& group, bool found) {
  Proportion& p = recall_[group];
  ++p.total;
  if (found) ++p.hits;
}

void RecallTable::add_detection(const std::string& group, bool true_positive) {
  Proportion& p = precision_[group];
  ++p.total;
  if (true_positive) ++p.hits;
}

std::string height_bin(float h) {
  if (h < 32) return "<32";
  if (h < 64) return "32-64";
  if (h < 128) return "64-128";
  return ">=128";
}

std::string distance_bin(double m) {
  if (m < 30) return "0-30";
  if (m < 60) return "30-60";
  if (m < 100) return "60-100";
  return ">=100";
}

}  // namespace seal::perception
