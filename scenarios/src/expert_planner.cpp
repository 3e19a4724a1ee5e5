// The speed planner every moving vehicle runs each step (World::plan_vehicle): the nearest
// reason to stop (a leader in its corridor, a red or late-yellow signal, a conflicting vehicle
// or pedestrian it must yield to) becomes a gap, and IDM gives the acceleration towards it.
// NPCs follow priority rules; the ego (the expert whose futures are the ground truth) accepts a
// gap only with a safety margin, using ground truth of every agent.
#include <algorithm>
#include <cmath>
#include <string>

#include "world_internal.hpp"

namespace seal::scenarios {
using seal::geometry::ObstacleClass;
using seal::geometry::wrap_angle;
using namespace world_detail;

namespace {

struct VehiclePlan {
  VehiclePlan(const WorldMap& world_map, const std::vector<Agent>& all,
              const WorldConflicts& tables, const WorldConfig& config, const Agent& agent,
              bool yields_not_to_ego)
      : map(world_map),
        agents(all),
        conflicts(tables),
        cfg(config),
        a(agent),
        p(map.paths[a.path]),
        no_yield_to_ego(yields_not_to_ego) {
    fo = front_offset(a);
    s_front = a.s + fo;
    // Desired speed reduced ahead of curves (lateral acceleration 2.0 m/s^2, braking 2 m/s^2).
    v0 = a.v_desired;
    for (double ds = 0; ds <= 50; ds += 2.0) {
      const double k = std::abs(p.curvature_at(a.s + ds));
      if (k < 1e-3) continue;
      const double vc = std::sqrt(2.0 / k);
      v0 = std::min(v0, std::sqrt(vc * vc + 2 * 2.0 * ds));
    }
    v0 = std::max(v0, 1.0);
    is_ego = a.id == 0;
    cyclist = a.cls == ObstacleClass::kCyclist;
    amax = is_ego ? 2.0 : (cyclist ? 1.0 : 1.5);
    before_stop = p.stop_s > 0 && s_front < p.stop_s + 0.5;
  }

  // Leader in the corridor.
  void leader() {
    for (const auto& b : agents) {
      if (b.id == a.id || !b.active) continue;
      const Vec2 bc = box_centre(b);
      if (norm(bc - Vec2{a.x, a.y}) > 80) continue;
      double lat = 0;
      const double sb = p.project(bc, a.s, a.s + 75, &lat);
      if (sb <= a.s + 0.1) continue;
      const double dh = wrap_angle(b.yaw - p.heading_at(sb));
      const double half_w =
          std::abs(b.width / 2 * std::cos(dh)) + std::abs(b.length / 2 * std::sin(dh));
      const double margin = b.cls == ObstacleClass::kPedestrian
                                ? 0.6
                                : (cyclist || b.cls == ObstacleClass::kCyclist ? 0.05 : 0.25);
      if (std::abs(lat) > a.width / 2 + half_w + margin) continue;
      const double half_l =
          std::abs(b.length / 2 * std::cos(dh)) + std::abs(b.width / 2 * std::sin(dh));
      const double g = sb - half_l - s_front;
      if (g < gap) {
        gap = g;
        v_lead = std::max(0.0, b.v * std::cos(dh));
        reason = "leader";
        yield_to = b.id;
      }
    }
  }

  // Virtual stop at arc length s_stop (front position) unless it is too late to stop.
  bool stop_at(double s_stop, const char* why, int who) {
    const double d = s_stop - s_front;
    if (d < -0.5) return false;
    const double need = a.v * a.v / (2 * std::max(d, 0.1));
    if (need > (is_ego ? 5.5 : 4.5) && d > 0.5) return false;  // committed
    if (d < gap) {
      gap = std::max(d, 0.0);
      v_lead = 0;
      reason = why;
      yield_to = who;
    }
    return true;
  }

  // A red signal, or a yellow one that leaves room for a comfortable stop.
  void signal(int state) {
    if (state == 2) return;
    const double d = p.stop_s - s_front;
    const double need = a.v * a.v / (2 * std::max(d, 0.1));
    if (state == 0 || need < 3.0) stop_at(p.stop_s, "signal", -1);
  }

  // Vehicles on conflicting paths that have priority (NPCs) or that leave too small a gap (ego).
  void vehicle_conflicts(bool green) {
    const auto& conf = conflicts.vconf[a.path];
    for (const Conflict& c : conf) {
      if (c.s_self + 3.0 < s_front - a.length) continue;  // passed
      if (c.s_self - s_front > 70) continue;
      const double ta_in = t_reach(c.s_self - 2.5 - s_front, a.v, v0, amax);
      const double ta_out =
          t_reach(c.s_self + 2.5 + a.length - s_front + fo - a.length / 2, a.v, v0, amax);
      for (const auto& b : agents) {
        if (b.id == a.id || !b.active || b.parked || b.path != c.other) continue;
        if (no_yield_to_ego && b.id == 0) continue;
        const double fob = front_offset(b);
        const double sbf = b.s + fob;
        if (sbf - b.length > c.s_other + 3.0) continue;  // b passed the conflict
        if (c.s_other - sbf > 80) continue;
        const Path& pb = map.paths[b.path];
        double tb_in = t_reach(c.s_other - 2.5 - sbf, b.v, b.v_desired, 1.5);
        double tb_out = t_reach(c.s_other + 2.5 + b.length - sbf, b.v, b.v_desired, 1.5);
        const bool b_in_box = pb.box_enter_s >= 0 && sbf > pb.box_enter_s;
        if (is_ego && b.yielding && b.v < 1.0 && !b_in_box) {
          // b is itself waiting (for someone else): it will not leave at once. Without this hold
          // time the expert waited behind every queued car and rarely made its turn.
          tb_in += 2.0;
          tb_out += 2.0;
        }
        const bool a_in_box = p.box_enter_s >= 0 && s_front > p.box_enter_s;
        const bool b_held =
            b.yielding && b.v < 2.0 && (b.yield_reason == "signal" || b.yield_to == a.id);
        bool yield = false;
        if (b_held) {
          yield = false;
        } else if (is_ego) {
          // Expert: accept the gap only with 1.5 s margin after clearing (or b far behind).
          yield = tb_in < ta_out + 1.2 && tb_out > ta_in - 0.5;
          if (a_in_box && !b_in_box && tb_in > ta_out) yield = false;
        } else {
          bool b_priority;
          if (b_in_box != a_in_box)
            b_priority = b_in_box;
          else if (green && p.turn == Intention::kLeft && pb.turn != Intention::kLeft)
            b_priority = true;
          else if (green && pb.turn == Intention::kLeft && p.turn != Intention::kLeft)
            b_priority = false;
          else
            b_priority = tb_in < ta_in - 0.3 || (std::abs(tb_in - ta_in) <= 0.3 && b.id < a.id);
          yield = b_priority && tb_out + 0.5 > ta_in;
        }
        if (!yield) continue;
        const double s_stop =
            (before_stop && p.stop_s < c.s_self - 2.0) ? p.stop_s : c.s_self - 3.0 - b.width / 2;
        // Hidden-hazard worlds: the expert keeps its speed until a firm stop (kLateBrake) is
        // needed, like a driver who brakes when it must. Otherwise it brakes the moment it knows,
        // and its own deceleration (in the ego state and history every planner reads) would tell
        // a vehicle-only planner about a vehicle only the RSU can see.
        if (is_ego && cfg.hidden_hazard) {
          constexpr double kLateBrake = 2.2;  // [m/s^2]
          const double d = s_stop - s_front;
          if (d > 3.0 && a.v * a.v / (2 * d) < kLateBrake) continue;
        }
        stop_at(s_stop, "vehicle", b.id);
      }
    }
  }

  // Pedestrians walking on a crossing the path passes in time to meet them.
  void pedestrian_conflicts() {
    for (const Conflict& c : conflicts.pconf[a.path]) {
      if (c.s_self + 1.0 < s_front - a.length) continue;
      if (c.s_self - s_front > 60) continue;
      const double ta_in = t_reach(c.s_self - 1.5 - s_front, a.v, v0, amax);
      const double ta_out = t_reach(c.s_self + 1.5 + a.length - s_front, a.v, v0, amax);
      for (const auto& b : agents) {
        if (b.path != c.other || !b.active || b.cls != ObstacleClass::kPedestrian) continue;
        if (b.v < 0.2) continue;  // waiting at the kerb: it yields to vehicles
        const double hw = a.width / 2 + 1.2;
        const double tp_in = (c.s_other - hw - b.s) / std::max(b.v, 0.3);
        const double tp_out = (c.s_other + hw - b.s) / std::max(b.v, 0.3);
        if (tp_out < 0) continue;
        const bool yield = is_ego ? (tp_in < ta_out + 1.5 && tp_out > ta_in - 1.0)
                                  : (tp_in < ta_out + 0.5 && tp_out > ta_in - 0.3);
        if (!yield) continue;
        stop_at(c.s_self - 2.0 - 0.3, "pedestrian", b.id);
      }
    }
  }

  // IDM acceleration towards the gap (free road when there is none).
  [[nodiscard]] double idm() const {
    const double T = is_ego ? 1.4 : 1.2, s0 = 2.5;
    double acc;
    if (std::isinf(gap)) {
      acc = amax * (1 - std::pow(a.v / v0, 4));
    } else {
      const double dv = a.v - v_lead;
      const double sstar = s0 + std::max(0.0, a.v * T + a.v * dv / (2 * std::sqrt(amax * bcomf)));
      const double g = std::max(gap, 0.1);
      acc = amax * (1 - std::pow(a.v / v0, 4) - (sstar / g) * (sstar / g));
      if (gap < 0.3 && a.v < 0.5)
        acc = std::min(acc, -a.v / World::kDt);  // stand still at the line
    }
    acc = std::clamp(acc, -7.0, amax);
    return acc;
  }

  const WorldMap& map;
  const std::vector<Agent>& agents;
  const WorldConflicts& conflicts;
  const WorldConfig& cfg;
  const Agent& a;
  const Path& p;
  double fo = 0;       // [m] pose to box front
  double s_front = 0;  // [m] arc length of the box front
  double v0 = 0;       // [m/s] desired speed, reduced ahead of curves
  bool is_ego = false;
  bool cyclist = false;
  double amax = 1.5;         // [m/s^2]
  double bcomf = 2.0;        // [m/s^2] comfortable braking
  bool before_stop = false;  // front not yet past the stop line
  double gap = kInf;         // [m] to the nearest reason to stop
  double v_lead = 0;         // [m/s] speed of what is at the gap
  std::string reason;        // "", "leader", "signal", "vehicle", "pedestrian"
  int yield_to = -1;
  // WorldConfig::hazard_reacts false, for the hidden hazard vehicle: it does not yield to the ego
  // at conflicts (it still brakes for the ego in its lane ahead, as for any leader).
  bool no_yield_to_ego = false;
};

}  // namespace

void World::plan_vehicle(Agent& a) {
  const bool no_yield_to_ego = !cfg_.hazard_reacts && a.id == hidden_hazard_id_ && a.id != 0;
  VehiclePlan plan(map_, agents_, *conflicts_, cfg_, a, no_yield_to_ego);
  plan.leader();
  const Path& p = plan.p;
  if (map_.signalised && plan.before_stop && p.arm_in >= 0) plan.signal(signal_state(p.arm_in));
  const bool green = map_.signalised && p.arm_in >= 0 && signal_state(p.arm_in) == 2;
  plan.vehicle_conflicts(green);
  plan.pedestrian_conflicts();
  const double acc = plan.idm();
  const std::string& reason = plan.reason;
  a.yielding = reason == "signal" || reason == "vehicle" || reason == "pedestrian" ||
               (reason == "leader" && plan.gap < 20 && plan.v_lead < 1.0);
  a.yield_reason = reason;
  a.yield_to = plan.yield_to;
  accel_cmd_[static_cast<std::size_t>(&a - agents_.data())] = acc;
}

}  // namespace seal::scenarios
