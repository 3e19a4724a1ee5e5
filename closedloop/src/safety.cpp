// The safety layer (safety.hpp).
#include "seal/closedloop/safety.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>
#include <optional>
#include <random>
#include <utility>

namespace seal::closedloop {
using seal::geometry::Box2;
using seal::geometry::Pose2;

namespace {

// The plan's path (the origin, then the waypoints) with arc lengths and times.
struct Path {
  std::vector<Pose2> pts;
  std::vector<double> s, t;
};

Path plan_path(const Plan& plan) {
  Path p;
  p.pts.push_back({});
  p.s.push_back(0);
  p.t.push_back(0);
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    const Pose2& a = p.pts.back();
    const Pose2& b = plan.waypoints[i];
    p.s.push_back(p.s.back() + std::hypot(b.x - a.x, b.y - a.y));
    p.pts.push_back(b);
    p.t.push_back(static_cast<double>(i + 1) * plan.dt);
  }
  return p;
}

Pose2 lerp(const Pose2& a, const Pose2& b, double f) {
  return {a.x + (b.x - a.x) * f, a.y + (b.y - a.y) * f,
          a.yaw + seal::geometry::wrap_angle(b.yaw - a.yaw) * f};
}

// Pose and arc length of the plan at time tau (past the end: the last pose).
std::pair<Pose2, double> at_time(const Path& p, double tau) {
  for (std::size_t i = 1; i < p.t.size(); ++i) {
    if (tau <= p.t[i]) {
      const double f = (tau - p.t[i - 1]) / (p.t[i] - p.t[i - 1]);
      return {lerp(p.pts[i - 1], p.pts[i], f), p.s[i - 1] + (p.s[i] - p.s[i - 1]) * f};
    }
  }
  return {p.pts.back(), p.s.back()};
}

// Pose at arc length s (past the end: straight on along the last heading).
Pose2 at_arc(const Path& p, double s) {
  for (std::size_t i = 1; i < p.s.size(); ++i) {
    if (s <= p.s[i] && p.s[i] > p.s[i - 1]) {
      return lerp(p.pts[i - 1], p.pts[i], (s - p.s[i - 1]) / (p.s[i] - p.s[i - 1]));
    }
  }
  Pose2 q = p.pts.back();
  const double extra = s - p.s.back();
  q.x += extra * std::cos(q.yaw);
  q.y += extra * std::sin(q.yaw);
  return q;
}

// Braking along the path from `speed` at `decel` to a stop, sampled at the plan's times.
Plan braking_plan(const Path& p, const Plan& plan, double speed, double decel) {
  Plan out;
  out.dt = plan.dt;
  const double t_stop = speed / decel;
  for (std::size_t i = 1; i < p.t.size(); ++i) {
    const double tau = std::min(p.t[i], t_stop);
    out.waypoints.push_back(at_arc(p, speed * tau - 0.5 * decel * tau * tau));
  }
  return out;
}

// Object o's box at planning time + tau, in the ego frame, inflated by `margin` on every side.
Box2 predicted_box(const PerceivedObject& o, const Pose2& ego, double t, double tau,
                   double margin) {
  const Pose2 e = seal::geometry::relative_pose(ego, propagated_pose(o, t + tau));
  return {e.x, e.y, o.length + 2 * margin, o.width + 2 * margin, e.yaw, o.cls};
}

// The first time (o.step apart, up to horizon) at which the ego box at `at(tau)` (pose, arc
// length) overlaps an object's predicted, inflated box.
struct Conflict {
  double tau = 0, s = 0;
  const PerceivedObject* object = nullptr;
};
template <typename PoseAt>
std::optional<Conflict> first_conflict(const PoseAt& at,
                                       const std::vector<const PerceivedObject*>& ahead,
                                       const Pose2& ego, double t, double horizon,
                                       const SafetyOptions& o) {
  for (double tau = o.step; tau <= horizon + 1e-9; tau += o.step) {
    const auto [pose, s] = at(tau);
    const Box2 eb = seal::geometry::ego_box(pose);
    for (const PerceivedObject* obj : ahead)
      if (seal::geometry::boxes_overlap(eb, predicted_box(*obj, ego, t, tau, o.margin)))
        return Conflict{tau, s, obj};
  }
  return std::nullopt;
}

}  // namespace

Pose2 propagated_pose(const PerceivedObject& o, double t) {
  const double dt = t - o.stamp;
  return {o.x + o.speed * std::cos(o.yaw) * dt, o.y + o.speed * std::sin(o.yaw) * dt, o.yaw};
}

SafetyDecision safety_check(const Plan& plan, const Pose2& ego, double speed, double t,
                            const std::vector<PerceivedObject>& objects, const SafetyOptions& o) {
  SafetyDecision d;
  d.plan = plan;
  if (plan.waypoints.empty()) return d;
  const Path path = plan_path(plan);
  std::vector<const PerceivedObject*> ahead;
  for (const PerceivedObject& obj : objects) {
    if (predicted_box(obj, ego, t, 0.0, 0.0).x >= 0.0) ahead.push_back(&obj);
  }
  const double horizon = path.t.back();
  std::optional<Conflict> c =
      first_conflict([&](double tau) { return at_time(path, tau); }, ahead, ego, t, horizon, o);
  if (!c) return d;
  d.intervened = true;
  d.object_id = c->object->id;
  d.object_from_rsu = c->object->from_rsu;
  d.conflict_time = c->tau;
  if (speed < o.min_speed) {  // standing: stay until the plan is clear
    d.plan.waypoints.assign(plan.waypoints.size(), Pose2{});
    return d;
  }
  // Brake to stop stop_gap before the conflict; while the braking plan itself conflicts (the
  // stop lies where a crossing road user will pass), stop before that conflict instead.
  double room = c->s - o.stop_gap;
  for (int k = 0; k < 8; ++k) {
    d.decel =
        room > 0 ? std::clamp(speed * speed / (2 * room), o.min_decel, o.max_decel) : o.max_decel;
    d.plan = braking_plan(path, plan, speed, d.decel);
    if (d.decel >= o.max_decel) break;
    const double t_stop = speed / d.decel;
    const auto braking_at = [&](double tau) {
      const double u = std::min(tau, t_stop);
      const double s_arc = speed * u - 0.5 * d.decel * u * u;
      return std::pair<Pose2, double>{at_arc(path, s_arc), s_arc};
    };
    const std::optional<Conflict> again = first_conflict(braking_at, ahead, ego, t, horizon, o);
    if (!again) break;
    room = std::min(room - 0.5, again->s - o.stop_gap);
  }
  return d;
}

std::vector<PerceivedObject> perceived_objects(const PlannerInput& in,
                                               const SafetyPerception& perception) {
  std::vector<PerceivedObject> out;
  if (!in.capture) return out;
  const auto& agents = in.world.agents();
  const Sightings& seen = in.capture->seen;
  for (std::size_t i = 1; i < agents.size(); ++i) {
    const auto& a = agents[i];
    if (!a.active) continue;
    const bool by_vehicle = perception.vehicle && i < seen.vehicle.size() && seen.vehicle[i];
    const bool by_rsu = perception.rsu && i < seen.rsu.size() && seen.rsu[i];
    if (!by_vehicle && !by_rsu) continue;
    out.push_back({a.id, a.cls, a.x, a.y, a.yaw, a.v, a.length, a.width, in.t, !by_vehicle});
  }
  return out;
}

void add_rsu_objects(std::vector<PerceivedObject>& objects,
                     const std::vector<PerceivedObject>& rsu) {
  for (const PerceivedObject& o : rsu) {
    if (std::none_of(objects.begin(), objects.end(),
                     [&](const PerceivedObject& v) { return v.id == o.id; }))
      objects.push_back(o);
  }
}

std::vector<PerceivedObject> RsuObjectChannel::deliver(double t,
                                                       std::vector<PerceivedObject> measured,
                                                       SafetyStats* stats) {
  const bool lost =
      link_.loss > 0 && std::uniform_real_distribution<double>(0, 1)(rng_) < link_.loss;
  if (lost && stats) ++stats->rsu_lists_lost;
  if (!lost) sent_.emplace_back(t, std::move(measured));
  while (!sent_.empty() && t - sent_.front().first > link_.staleness + 1e-9) sent_.pop_front();
  for (auto it = sent_.rbegin(); it != sent_.rend(); ++it)
    if (it->first + link_.delay <= t + 1e-9) return it->second;
  if (stats) ++stats->rsu_ticks_without_list;
  return {};
}

Planner with_safety(Planner inner, SafetyPerception perception, SafetyOptions options,
                    SafetyStats* stats, RsuObjectLink link) {
  auto rsu_link = std::make_shared<RsuObjectChannel>(link);
  return [inner = std::move(inner), perception, options, stats,
          rsu_link](const PlannerInput& in) -> std::optional<Plan> {
    std::optional<Plan> p = inner(in);
    if (!p) return p;
    std::vector<PerceivedObject> objects =
        perceived_objects(in, {.vehicle = perception.vehicle, .rsu = false});
    if (perception.rsu) {  // the RSU's whole list goes through the link
      add_rsu_objects(
          objects,
          rsu_link->deliver(in.t, perceived_objects(in, {.vehicle = false, .rsu = true}), stats));
      std::sort(objects.begin(), objects.end(),
                [](const PerceivedObject& a, const PerceivedObject& b) { return a.id < b.id; });
    }
    const SafetyDecision d = safety_check(*p, in.ego_pose, in.speed, in.t, objects, options);
    if (stats) {
      ++stats->checks;
      stats->interventions += d.intervened;
      stats->rsu_interventions += d.intervened && d.object_from_rsu;
    }
    return d.plan;
  };
}

}  // namespace seal::closedloop
