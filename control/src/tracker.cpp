// Pure pursuit + speed control on a kinematic bicycle model (tracker.hpp).
#include "seal/control/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace seal::control {
using seal::geometry::Pose2;
using seal::geometry::wrap_angle;

namespace {

constexpr int kSubsteps = 10;
constexpr double kRestSpeed = 0.2;    // [m/s] a last segment slower than this ends at rest
constexpr double kRestRadius = 0.1;   // [m] nodes this close to the end belong to the rest point
constexpr double kMinSegment = 1e-9;  // [m] shorter segments carry no direction

// The plan in the world frame: nodes P_0 (origin) ... P_N timed every dt, their arc lengths, and
// the ray past P_N along the last waypoint's heading.
struct PlanPath {
  explicit PlanPath(const TrackedPlan& plan) : dt(plan.dt) {
    nodes.push_back(plan.origin);
    for (const Pose2& w : plan.waypoints) nodes.push_back(compose(plan.origin, w));
    arc.push_back(0.0);
    for (std::size_t i = 1; i < nodes.size(); ++i)
      arc.push_back(arc.back() +
                    std::hypot(nodes[i].x - nodes[i - 1].x, nodes[i].y - nodes[i - 1].y));
    end_yaw = nodes.back().yaw;
  }

  [[nodiscard]] std::size_t segments() const { return nodes.size() - 1; }
  [[nodiscard]] double horizon() const { return dt * static_cast<double>(segments()); }
  [[nodiscard]] double length() const { return arc.back(); }

  // Arc length of the point of the path (segments, then the end ray) nearest to (x, y).
  [[nodiscard]] double project(double x, double y) const {
    double best_d = INFINITY, best_s = 0.0;
    for (std::size_t i = 0; i < segments(); ++i) {
      const double ax = nodes[i].x, ay = nodes[i].y;
      const double dx = nodes[i + 1].x - ax, dy = nodes[i + 1].y - ay;
      const double len = arc[i + 1] - arc[i];
      if (len < kMinSegment) continue;
      const double w = std::clamp(((x - ax) * dx + (y - ay) * dy) / (len * len), 0.0, 1.0);
      const double d = std::hypot(x - ax - w * dx, y - ay - w * dy);
      if (d < best_d) {
        best_d = d;
        best_s = arc[i] + w * len;
      }
    }
    const Pose2& e = nodes.back();
    const double c = std::cos(end_yaw), s = std::sin(end_yaw);
    const double along = std::max(0.0, (x - e.x) * c + (y - e.y) * s);
    if (std::hypot(x - e.x - along * c, y - e.y - along * s) < best_d) best_s = length() + along;
    return best_s;
  }

  // The point at arc length s (past the end: on the end ray).
  [[nodiscard]] std::pair<double, double> at(double s) const {
    if (s >= length()) {
      const Pose2& e = nodes.back();
      return {e.x + (s - length()) * std::cos(end_yaw), e.y + (s - length()) * std::sin(end_yaw)};
    }
    const auto it = std::upper_bound(arc.begin(), arc.end(), s);
    const std::size_t i =
        std::min(static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - arc.begin(), 1)) - 1,
                 segments() - 1);
    const double len = arc[i + 1] - arc[i];
    const double w = len < kMinSegment ? 0.0 : std::clamp((s - arc[i]) / len, 0.0, 1.0);
    return {nodes[i].x + w * (nodes[i + 1].x - nodes[i].x),
            nodes[i].y + w * (nodes[i + 1].y - nodes[i].y)};
  }

  // Segment-average speed of segment i.
  [[nodiscard]] double segment_speed(std::size_t i) const { return (arc[i + 1] - arc[i]) / dt; }

  // Speed reference: segment speeds at the segment midpoints, linear in between, the first and
  // last held before and after.
  [[nodiscard]] double speed_at(double tau) const {
    const double m = tau / dt - 0.5;  // in segments from the first midpoint
    if (m <= 0.0) return segment_speed(0);
    const auto i = static_cast<std::size_t>(std::floor(m));
    if (i + 1 >= segments()) return segment_speed(segments() - 1);
    const double w = m - static_cast<double>(i);
    return (1.0 - w) * segment_speed(i) + w * segment_speed(i + 1);
  }

  // Arc length the plan has reached at tau (linear between nodes).
  [[nodiscard]] double arc_at(double tau) const {
    const double k = std::max(0.0, tau / dt);
    const auto i = static_cast<std::size_t>(std::floor(k));
    if (i >= segments()) return length();
    const double w = k - static_cast<double>(i);
    return (1.0 - w) * arc[i] + w * arc[i + 1];
  }

  // Arc length where the plan comes to rest, or -1 when it is still moving at its end.
  [[nodiscard]] double rest_arc() const {
    if (segment_speed(segments() - 1) >= kRestSpeed) return -1.0;
    std::size_t j = segments();
    while (j > 0 && length() - arc[j - 1] < kRestRadius) --j;
    return arc[j];
  }

  double dt;
  std::vector<Pose2> nodes;
  std::vector<double> arc;
  double end_yaw = 0.0;
};

// Applies the jerk limit, the acceleration limits and the speed cap to an acceleration command.
double limit_accel(double cmd, const VehicleState& s, double step, const VehicleLimits& lim) {
  double a = std::clamp(cmd, s.a - lim.max_jerk * step, s.a + lim.max_jerk * step);
  a = std::clamp(a, -lim.max_decel, lim.max_accel);
  if (s.v >= lim.max_speed) a = std::min(a, 0.0);
  return a;
}

// Applies the lateral-acceleration cap and the angle limit to a steering target, then the rate
// limit from the current angle.
double limit_steer(double target, const VehicleState& s, double step, const VehicleLimits& lim) {
  double cap = lim.max_steer;
  if (s.v > 0.1) cap = std::min(cap, std::atan(lim.max_lat_accel * lim.wheelbase / (s.v * s.v)));
  const double d = std::clamp(target, -cap, cap);
  return std::clamp(d, s.steer - lim.max_steer_rate * step, s.steer + lim.max_steer_rate * step);
}

// Integrates the bicycle model over `step` with acceleration a and steering angle delta held.
VehicleState integrate(const VehicleState& s, double a, double delta, double step,
                       const VehicleLimits& lim) {
  VehicleState out = s;
  out.a = a;
  out.steer = delta;
  const double h = step / kSubsteps;
  const double curvature = std::tan(delta) / lim.wheelbase;
  double yaw = s.pose.yaw;  // unwrapped over the step
  for (int k = 0; k < kSubsteps; ++k) {
    const double v_new = std::clamp(out.v + a * h, 0.0, lim.max_speed);
    const double v_mid = 0.5 * (out.v + v_new);
    out.pose.x += v_mid * std::cos(yaw) * h;
    out.pose.y += v_mid * std::sin(yaw) * h;
    yaw += v_mid * curvature * h;
    out.v = v_new;
  }
  out.yaw_rate = (yaw - s.pose.yaw) / step;
  out.pose.yaw = wrap_angle(yaw);
  return out;
}

// Pure pursuit towards the point `lookahead` metres along the path from arc length s.
double pursuit_steer(const PlanPath& path, const VehicleState& st, double s,
                     const VehicleLimits& lim) {
  const double ld = std::max(3.0, 0.9 * st.v + 2.0);
  const auto [tx, ty] = path.at(s + ld);
  const double dx = tx - st.pose.x, dy = ty - st.pose.y;
  const double dist = std::hypot(dx, dy);
  if (dist < 1e-6) return 0.0;
  const double alpha = wrap_angle(std::atan2(dy, dx) - st.pose.yaw);
  return std::atan(2.0 * lim.wheelbase * std::sin(alpha) / dist);
}

void check_step(double step) {
  if (!(step > 0.0 && step <= 1.0))
    throw std::invalid_argument("tracker: step must be in (0, 1] s");
}

}  // namespace

std::optional<std::string> plan_error(const TrackedPlan& plan, const VehicleLimits& limits) {
  if (plan.waypoints.empty()) return "plan has no waypoints";
  if (!(plan.dt > 0.0 && plan.dt <= 5.0)) return "plan dt must be in (0, 5] s";
  auto finite = [](const Pose2& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
  };
  if (!finite(plan.origin) || !std::isfinite(plan.t0)) return "plan origin is not finite";
  Pose2 prev{};
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    const Pose2& w = plan.waypoints[i];
    if (!finite(w)) return "waypoint " + std::to_string(i) + " is not finite";
    if (std::hypot(w.x - prev.x, w.y - prev.y) > limits.max_speed * plan.dt)
      return "waypoint " + std::to_string(i) +
             " is further from the previous one than max_speed * dt";
    prev = w;
  }
  return std::nullopt;
}

VehicleState track(const VehicleState& state, const TrackedPlan& plan, double t, double step,
                   const VehicleLimits& limits, const TrackerGains& gains) {
  check_step(step);
  if (const auto err = plan_error(plan, limits)) throw std::invalid_argument("tracker: " + *err);
  const PlanPath path(plan);
  const double tau = t - plan.t0;
  const double s = path.project(state.pose.x, state.pose.y);
  double cmd;
  if (tau >= path.horizon()) {
    cmd = -std::min(limits.comfort_decel, state.v / step);  // stale: stop
  } else {
    const double v_target =
        path.speed_at(tau + gains.preview) + gains.position_gain * (path.arc_at(tau) - s);
    cmd = (std::max(0.0, v_target) - state.v) / gains.speed_time;
    if (v_target < 0.5 * kRestSpeed) cmd = std::min(cmd, -state.v / step);  // halt, do not creep
    const double rest = path.rest_arc();
    if (rest >= 0.0 && state.v > 0.0) {
      const double need = state.v * state.v / (2.0 * std::max(rest - s, 0.05));
      if (need > kStopCapDecel) cmd = std::min(cmd, -need);
    }
  }
  const double a = limit_accel(cmd, state, step, limits);
  const double delta = limit_steer(pursuit_steer(path, state, s, limits), state, step, limits);
  return integrate(state, a, delta, step, limits);
}

VehicleState brake_to_stop(const VehicleState& state, double step, const VehicleLimits& limits) {
  check_step(step);
  const double a =
      limit_accel(-std::min(limits.comfort_decel, state.v / step), state, step, limits);
  const double delta = limit_steer(0.0, state, step, limits);
  return integrate(state, a, delta, step, limits);
}

}  // namespace seal::control
