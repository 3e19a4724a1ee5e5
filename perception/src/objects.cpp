// Detections to ground measurements, and tracks against truth (objects.hpp).
#include "seal/perception/objects.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace seal::perception {

std::vector<Detection> suppress_duplicates(const std::vector<Detection>& detections,
                                           double iou_max) {
  std::vector<Detection> sorted = detections;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const Detection& a, const Detection& b) { return a.score > b.score; });
  std::vector<Detection> kept;
  for (const auto& d : sorted) {
    const RoadUserKind k = kind_of_coco(d.class_id);
    if (k == RoadUserKind::kOther) continue;
    const bool duplicate = std::any_of(kept.begin(), kept.end(), [&](const Detection& o) {
      return kind_of_coco(o.class_id) == k &&
             iou(d.x0, d.y0, d.x1, d.y1, o.x0, o.y0, o.x1, o.y1) >= iou_max;
    });
    if (!duplicate) kept.push_back(d);
  }
  return kept;
}

int track_class(RoadUserKind kind) {
  switch (kind) {
    case RoadUserKind::kVehicle: return 2;
    case RoadUserKind::kPedestrian: return 0;
    case RoadUserKind::kCyclist: return 1;
    case RoadUserKind::kOther: return -1;
  }
  return -1;
}

RoadUserKind kind_of_track_class(int c) {
  return c == 2   ? RoadUserKind::kVehicle
         : c == 0 ? RoadUserKind::kPedestrian
         : c == 1 ? RoadUserKind::kCyclist
                  : RoadUserKind::kOther;
}

double half_depth_m(RoadUserKind kind) {
  switch (kind) {
    case RoadUserKind::kVehicle: return 2.0;
    case RoadUserKind::kPedestrian: return 0.15;
    case RoadUserKind::kCyclist: return 0.4;
    case RoadUserKind::kOther: return 0.0;
  }
  return 0.0;
}

std::vector<Measurement> measurements(const std::vector<Detection>& detections,
                                      const GroundCamera& camera) {
  std::vector<Measurement> out;
  for (const auto& d : detections) {
    const RoadUserKind kind = kind_of_coco(d.class_id);
    if (kind == RoadUserKind::kOther) continue;
    const auto g = ground_point(camera, 0.5 * (d.x0 + d.x1), d.y1);
    if (!g) continue;
    const double dx = (*g)[0] - camera.t[0], dy = (*g)[1] - camera.t[1];
    const double n = std::hypot(dx, dy);
    const double push = n > 0 ? half_depth_m(kind) / n : 0.0;
    out.push_back({track_class(kind), d.score, (*g)[0] + dx * push, (*g)[1] + dy * push});
  }
  return out;
}

void TrackScore::add_frame(double t_s, const std::vector<Track>& tracks,
                           const std::vector<TruthObject>& truth) {
  std::vector<bool> taken(truth.size(), false);
  for (const auto& tr : tracks) {
    if (!tr.confirmed) continue;
    ++confirmed_;
    const RoadUserKind kind = kind_of_track_class(tr.class_id);
    int best = -1;
    double best_d = gate_m_;
    for (std::size_t i = 0; i < truth.size(); ++i) {
      if (taken[i] || truth[i].kind != kind) continue;
      const double d = std::hypot(tr.x - truth[i].x, tr.y - truth[i].y);
      if (d <= best_d) best_d = d, best = static_cast<int>(i);
    }
    if (best < 0) {
      ++false_tracks_;
      continue;
    }
    const TruthObject& o = truth[static_cast<std::size_t>(best)];
    taken[static_cast<std::size_t>(best)] = true;
    position_errors_[distance_bin(o.range_m)].push_back(best_d);
    if (o.range_m < 60) position_errors_["<60"].push_back(best_d);
    const auto prev = previous_.find(o.id);
    if (prev != previous_.end() && t_s > prev->second.t_s && tr.hits >= 5) {
      const double dt = t_s - prev->second.t_s;
      const double vx = (o.x - prev->second.x) / dt, vy = (o.y - prev->second.y) / dt;
      speed_errors_.push_back(std::hypot(tr.vx - vx, tr.vy - vy));
    }
  }
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (truth[i].scored) {
      ++recall_.total;
      if (taken[i]) ++recall_.hits;
    }
    previous_[truth[i].id] = {t_s, truth[i].x, truth[i].y};
  }
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)));
  return v[std::min(i, v.size() - 1)];
}

}  // namespace seal::perception
