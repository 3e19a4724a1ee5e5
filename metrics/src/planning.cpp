#include "seal/metrics/planning.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace seal::metrics {

std::size_t horizon_index(double horizon_s) {
  const double steps = horizon_s / kWaypointDt;
  const double rounded = std::round(steps);
  if (!(horizon_s > 0.0) || std::abs(steps - rounded) > 1e-9 || rounded > kNumWaypoints) {
    throw std::invalid_argument("horizon " + std::to_string(horizon_s) +
                                " s is not a multiple of 0.5 s within 5.0 s");
  }
  return static_cast<std::size_t>(rounded) - 1;
}

namespace {

struct Corners {
  double x[4];
  double y[4];
};

Corners corners_of(const Box2& b) {
  const double c = std::cos(b.yaw);
  const double s = std::sin(b.yaw);
  const double hl = 0.5 * b.length;
  const double hw = 0.5 * b.width;
  const double lx[4] = {hl, hl, -hl, -hl};
  const double ly[4] = {hw, -hw, -hw, hw};
  Corners out{};
  for (int i = 0; i < 4; ++i) {
    out.x[i] = b.x + c * lx[i] - s * ly[i];
    out.y[i] = b.y + s * lx[i] + c * ly[i];
  }
  return out;
}

// True when the projections of both boxes on axis (ax, ay) are disjoint.
bool separated_on(const Corners& a, const Corners& b, double ax, double ay) {
  double amin = INFINITY, amax = -INFINITY, bmin = INFINITY, bmax = -INFINITY;
  for (int i = 0; i < 4; ++i) {
    const double pa = a.x[i] * ax + a.y[i] * ay;
    const double pb = b.x[i] * ax + b.y[i] * ay;
    amin = std::min(amin, pa);
    amax = std::max(amax, pa);
    bmin = std::min(bmin, pb);
    bmax = std::max(bmax, pb);
  }
  return amax < bmin || bmax < amin;
}

bool finite(const Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
}

bool collides(const Box2& ego, const std::vector<Box2>& obstacles, bool pedestrians) {
  for (const Box2& o : obstacles) {
    const bool is_ped = o.cls == ObstacleClass::kPedestrian;
    if (is_ped != pedestrians) continue;
    if (boxes_overlap(ego, o)) return true;
  }
  return false;
}

}  // namespace

bool boxes_overlap(const Box2& a, const Box2& b) {
  const Corners ca = corners_of(a);
  const Corners cb = corners_of(b);
  for (const Box2* box : {&a, &b}) {
    const double c = std::cos(box->yaw);
    const double s = std::sin(box->yaw);
    if (separated_on(ca, cb, c, s) || separated_on(ca, cb, -s, c)) return false;
  }
  return true;
}

Box2 ego_box(const Pose2& waypoint) {
  Box2 box;
  box.x = waypoint.x + kEgoCentreOffset * std::cos(waypoint.yaw);
  box.y = waypoint.y + kEgoCentreOffset * std::sin(waypoint.yaw);
  box.length = kEgoLength;
  box.width = kEgoWidth;
  box.yaw = waypoint.yaw;
  return box;
}

FrameMetrics evaluate_frame(std::span<const Pose2> predicted, std::span<const Pose2> truth,
                            const FutureObstacles& obstacles) {
  if (predicted.size() != kNumWaypoints || truth.size() != kNumWaypoints) {
    throw std::invalid_argument("evaluate_frame: expected " + std::to_string(kNumWaypoints) +
                                " waypoints, got predicted=" + std::to_string(predicted.size()) +
                                " truth=" + std::to_string(truth.size()));
  }
  for (std::size_t i = 0; i < kNumWaypoints; ++i) {
    if (!finite(predicted[i]) || !finite(truth[i])) {
      throw std::invalid_argument("evaluate_frame: non-finite waypoint at index " +
                                  std::to_string(i));
    }
  }
  std::array<double, kNumWaypoints> err{};
  std::array<bool, kNumWaypoints> col{}, ped{}, gt_col{};
  for (std::size_t i = 0; i < kNumWaypoints; ++i) {
    err[i] = std::hypot(predicted[i].x - truth[i].x, predicted[i].y - truth[i].y);
    const Box2 ego = ego_box(predicted[i]);
    col[i] = collides(ego, obstacles[i], false);
    ped[i] = collides(ego, obstacles[i], true);
    gt_col[i] = collides(ego_box(truth[i]), obstacles[i], false);
  }
  FrameMetrics m;
  for (std::size_t h = 0; h < kHorizons.size(); ++h) {
    const std::size_t k = horizon_index(kHorizons[h]);
    m.l2_at[h] = err[k];
    double sum = 0.0;
    bool any = false, any_ped = false;
    for (std::size_t i = 0; i <= k; ++i) {
      sum += err[i];
      any = any || col[i];
      any_ped = any_ped || ped[i];
    }
    m.l2_avg[h] = sum / static_cast<double>(k + 1);
    m.col_at[h] = col[k];
    m.col_any[h] = any;
    m.ped_col_any[h] = any_ped;
  }
  const std::size_t last = horizon_index(kHorizons.back());
  for (std::size_t i = 0; i <= last; ++i) m.excluded_from_collision = m.excluded_from_collision || gt_col[i];
  return m;
}

std::vector<Pose2> with_headings_from_motion(std::span<const Pose2> xy) {
  std::vector<Pose2> out(xy.begin(), xy.end());
  double prev_x = 0.0, prev_y = 0.0, heading = 0.0;
  for (Pose2& p : out) {
    const double dx = p.x - prev_x;
    const double dy = p.y - prev_y;
    if (std::hypot(dx, dy) > 1e-6) heading = std::atan2(dy, dx);
    p.yaw = heading;
    prev_x = p.x;
    prev_y = p.y;
  }
  return out;
}

}  // namespace seal::metrics
