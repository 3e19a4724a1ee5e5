// Agents of a world (World::spawn_agents): the ego on its route, parked occluders, the hidden
// hazard or a critical crossing vehicle, background traffic, late arrivals, cyclists,
// pedestrians and the jaywalker, drawn from the world's random stream in that order.
#include <algorithm>
#include <cmath>

#include "world_internal.hpp"

namespace seal::scenarios {
using seal::geometry::ObstacleClass;
using seal::geometry::wrap_angle;
using namespace world_detail;

namespace {

void set_size(Agent& a, const Dims& d) {
  a.length = d.l;
  a.width = d.w;
  a.height = d.h;
}

struct AgentSpawner {
  AgentSpawner(WorldMap& map, WorldConfig& config, std::vector<Agent>& out, std::mt19937_64& random)
      : m(map), cfg(config), agents(out), rng(random) {
    n = m.lanes_per_direction;
    wr = n * m.lane_width + m.shoulder;
    junction = m.layout != Layout::kStraight;
    de = dir(m.arm_angles[0]);
    nle = dir(m.arm_angles[0] + kPi / 2);
  }

  int find_path(int arm_in, Intention turn, int lane_pref) const {
    int best = -1;
    for (std::size_t i = 0; i < m.paths.size(); ++i) {
      const Path& p = m.paths[i];
      if (p.pedestrian || p.arm_in != arm_in || p.turn != turn) continue;
      best = static_cast<int>(i);
      if (lane_pref-- <= 0) break;
    }
    return best;
  }

  int add_path(Path p) {
    m.paths.push_back(std::move(p));
    return static_cast<int>(m.paths.size()) - 1;
  }

  // Ego path: from arm 0 with the requested intention (adjusted to what the layout offers).
  // For a T junction the ego arm 0 is a through arm; its options are straight or left (the
  // ego drives towards -x, so the stem at 3pi/2 is on its left). A turn the arm does not offer
  // becomes the other turn, so T junctions keep their share of turning routes.
  void ego_route() {
    Intention want = cfg.intention;
    if (find_path(0, want, 0) < 0 && want != Intention::kStraight)
      want = want == Intention::kLeft ? Intention::kRight : Intention::kLeft;
    if (find_path(0, want, 0) < 0) want = Intention::kStraight;
    cfg.intention = want;
    ego_path = find_path(0, want, n > 1 && want == Intention::kStraight ? uni_int(rng, 0, 1) : 0);
    const Path& ep = m.paths[ego_path];
    ref_stop = junction ? ep.stop_s : m.arm_length - 3.0;
  }

  void place_ego() {
    const Path& ep = m.paths[ego_path];
    ego.id = 0;
    ego.cls = ObstacleClass::kCar;
    ego.length = seal::geometry::kEgoLength;
    ego.width = seal::geometry::kEgoWidth;
    ego.height = 1.5;
    ego.path = ego_path;
    ego.s = ref_stop - cfg.ego_start_distance;
    ego.v = cfg.ego_start_speed;
    ego.v_desired = cfg.ego_speed;
    const Vec2 ep0 = ep.at(ego.s);
    ego.x = ep0.x;
    ego.y = ep0.y;
    ego.yaw = ep.heading_at(ego.s);
    ego.rgb = {240, 240, 240};
    agents.push_back(ego);
  }

  bool overlaps(Vec2 c, double radius) const {
    for (const auto& a : agents) {
      if (norm(box_centre(a) - c) < radius + std::max(a.length, a.width) / 2 + 1.0) return true;
    }
    return false;
  }

  // `g`: the random stream of the vehicle's size and colour (default: the world's).
  bool add_vehicle(int path, double s, ObstacleClass cls, double vdes, double v0,
                   std::mt19937_64* g = nullptr) {
    std::mt19937_64& r = g ? *g : rng;
    Agent a;
    a.id = next_id;
    a.cls = cls;
    set_size(a, dims_of(cls, r));
    a.path = path;
    a.s = s;
    const Path& p = m.paths[path];
    const Vec2 pos = p.at(s);
    if (s < 2 || s > p.length() - 10) return false;
    if (overlaps(pos, a.length / 2 + 3.0)) return false;
    a.x = pos.x;
    a.y = pos.y;
    a.yaw = p.heading_at(s);
    a.v_desired = vdes;
    a.v = v0;
    a.rgb =
        cls == ObstacleClass::kBus ? std::array<std::uint8_t, 3>{200, 120, 30}
        : cls == ObstacleClass::kTruck
            ? std::array<std::uint8_t, 3>{static_cast<std::uint8_t>(uni_int(r, 60, 220)), 90, 60}
        : cls == ObstacleClass::kCyclist ? std::array<std::uint8_t, 3>{30, 60, 160}
                                         : car_colour(r);
    agents.push_back(a);
    ++next_id;
    return true;
  }

  ObstacleClass random_vehicle_class() {
    const double r = uni(rng, 0, 1);
    return r < 0.68   ? ObstacleClass::kCar
           : r < 0.82 ? ObstacleClass::kVan
           : r < 0.93 ? ObstacleClass::kTruck
                      : ObstacleClass::kBus;
  }

  // Occluders: parked large vehicles on the shoulder of the ego approach (between the ego and
  // the stop line / crosswalk) and on the shoulder of the arm to the ego's right.
  void occluders() {
    for (int k = 0; k < cfg.occluders; ++k) {
      Agent a;
      a.id = next_id;
      a.cls = chance(rng, 0.65) ? ObstacleClass::kTruck : ObstacleClass::kBus;
      set_size(a, dims_of(a.cls, rng));
      a.parked = true;
      a.path = -1;
      a.v = 0;
      a.rgb = a.cls == ObstacleClass::kBus
                  ? std::array<std::uint8_t, 3>{40, 140, 90}
                  : std::array<std::uint8_t, 3>{static_cast<std::uint8_t>(uni_int(rng, 150, 230)),
                                                150, 140};
      Vec2 c;
      double yaw;
      const double stop_dist = junction ? m.box_half + 4.0 : 3.0;
      if (k == 0 || !junction) {
        const double front =
            stop_dist + (k == 0 && cfg.hidden_hazard ? uni(rng, 0.5, 3.0) : uni(rng, 1.0, 7.0)) +
            (k > 0 ? 14.0 * k : 0.0);
        c = (front + a.length / 2) * de + (n * m.lane_width + m.shoulder / 2) * nle;
        yaw = m.arm_angles[0] + kPi;
        if (k == 0) truck_front = front;
      } else {
        // Arm to the ego's right (or any other arm), parked on its inbound shoulder near the
        // corner.
        const int arm = 1 + (k - 1) % static_cast<int>(m.arm_angles.size() - 1);
        const Vec2 da = dir(m.arm_angles[arm]), nla = dir(m.arm_angles[arm] + kPi / 2);
        const double front = stop_dist + uni(rng, 1.0, 6.0);
        c = (front + a.length / 2) * da + (n * m.lane_width + m.shoulder / 2) * nla;
        yaw = m.arm_angles[arm] + kPi;
      }
      if (overlaps(c, a.length / 2)) continue;
      a.x = c.x;
      a.y = c.y;
      a.yaw = wrap_angle(yaw);
      agents.push_back(a);
      ++next_id;
    }
  }

  // A critical crossing vehicle timed to reach the ego's conflict point near the ego's arrival.
  void crossing_vehicle() {
    const WorldConflicts tables = build_conflicts(m);
    const auto& ego_conf = tables.vconf[ego_path];
    const double ego_t_stop = t_reach(ref_stop - ego.s, ego.v, ego.v_desired, 1.5);
    // In half of the hidden-hazard worlds the arm stays empty of it (and of the ordinary critical
    // crossing vehicle): the parked truck and the RSU's aim look the same either way, so only the
    // RSU image tells whether the ego will have to yield.
    bool hazard_placed = false;
    const bool drawn_present = cfg.hidden_hazard && chance(rng, 0.5);
    const bool hazard_present =
        cfg.hidden_hazard && (cfg.hazard_twin == 2 ? !drawn_present : drawn_present);
    if (cfg.hidden_hazard && !hazard_present)
      hazard_placed = true;  // suppresses the critical vehicle
    // Twins (cfg.hazard_twin 1 / 2): the hazard's draws come from a stream of their own, seeded
    // by one draw that both members make, so that the world's stream continues identically.
    const bool twin = cfg.hidden_hazard && cfg.hazard_twin != 0;
    std::mt19937_64 twin_rng(twin ? rng() : 0u);
    std::mt19937_64& hr = twin ? twin_rng : rng;
    const std::size_t agents_before_hazard = agents.size();
    if (hazard_present) {
      // The hidden hazard: a vehicle entering from arm 1 (the ego's right) on a path crossing the
      // ego's, reaching the conflict 0-1.5 s before the ego would (so it has priority and the
      // expert yields), at t >= 3.2 s, i.e. inside the futures of the recorded frames.
      std::vector<const Conflict*> cand;
      for (const Conflict& c : ego_conf)
        if (m.paths[c.other].arm_in == 1 && !m.paths[c.other].pedestrian) cand.push_back(&c);
      if (!cand.empty()) {
        const Conflict& c = *cand[uni_int(hr, 0, static_cast<int>(cand.size()) - 1)];
        const double vdes = uni(hr, 8, 13);
        const double ego_t_conf =
            t_reach(c.s_self - ego.s - ego.length / 2, ego.v, ego.v_desired, 2.0);
        const double t_arr = std::max(ego_t_conf - uni(hr, 0.0, 1.5), uni(hr, 3.2, 5.0));
        const double r = uni(hr, 0, 1);
        const ObstacleClass cls = r < 0.6
                                      ? ObstacleClass::kCar
                                      : (r < 0.85 ? ObstacleClass::kVan : ObstacleClass::kTruck);
        // Its rear at s0 (the 160 m arm leaves room: vdes * t_arr stays well under it).
        const double s0 = c.s_other - 2.5 - vdes * t_arr - 2.5;
        hazard_placed = add_vehicle(c.other, s0, cls, vdes, vdes, &hr);
        if (hazard_placed) hazard_id = agents.back().id;
      }
    }
    if (twin && agents.size() == agents_before_hazard) ++next_id;  // both members' later ids agree
    if (!hazard_placed && !ego_conf.empty() && chance(rng, 0.55)) {
      const Conflict& c = ego_conf[uni_int(rng, 0, static_cast<int>(ego_conf.size()) - 1)];
      const double vdes = uni(rng, 7, 13);
      const double t_arr = ego_t_stop + uni(rng, -1.5, 3.5);
      const double s0 = c.s_other - vdes * std::max(0.5, t_arr);
      add_vehicle(c.other, s0, chance(rng, 0.8) ? ObstacleClass::kCar : ObstacleClass::kVan, vdes,
                  vdes);
    }
  }

  // Background traffic on random paths (including a leader in the ego lane sometimes).
  void background_traffic() {
    for (std::size_t i = 0; i < m.paths.size(); ++i)
      if (!m.paths[i].pedestrian) vpaths.push_back(static_cast<int>(i));
    for (int k = 0, tries = 0; k < cfg.vehicles && tries < cfg.vehicles * 6; ++tries) {
      const int path = (k == 0 && chance(rng, 0.35))
                           ? ego_path
                           : vpaths[uni_int(rng, 0, static_cast<int>(vpaths.size()) - 1)];
      const Path& p = m.paths[path];
      double s;
      if (path == ego_path)
        s = ego.s + uni(rng, 15, 45);
      else
        s = uni(rng, 20, std::max(25.0, (p.stop_s > 0 ? p.stop_s : p.length() / 2) + 15));
      const double vdes = uni(rng, 6, 13);
      if (add_vehicle(path, s, random_vehicle_class(), vdes, vdes * uni(rng, 0.4, 1.0))) ++k;
    }
    // Late arrivals entering from the far ends during the sequence.
    for (int k = 0; k < cfg.vehicles / 2; ++k) {
      const int path = vpaths[uni_int(rng, 0, static_cast<int>(vpaths.size()) - 1)];
      const std::size_t before = agents.size();
      if (add_vehicle(path, uni(rng, 3, 8), random_vehicle_class(), uni(rng, 7, 13), 8.0) &&
          agents.size() > before) {
        agents.back().active = false;
        agents.back().start_time = uni(rng, 1.0, 12.0);
      }
    }
  }

  // Cyclists: paths shifted 1.4 m to the right of the outer lane's straight/right paths.
  void cyclists() {
    for (int k = 0; k < cfg.cyclists; ++k) {
      std::vector<int> cand;
      for (int i : vpaths) {
        const Path& p = m.paths[i];
        if (p.turn != Intention::kLeft && p.lane == n - 1) cand.push_back(i);
      }
      if (cand.empty()) break;
      const Path& base = m.paths[cand[uni_int(rng, 0, static_cast<int>(cand.size()) - 1)]];
      Path cp = make_path(offset_polyline(base, 1.4));
      cp.arm_in = base.arm_in;
      cp.arm_out = base.arm_out;
      cp.turn = base.turn;
      cp.stop_s = base.stop_s;
      cp.box_enter_s = base.box_enter_s;
      cp.box_exit_s = base.box_exit_s;
      const int pi = add_path(std::move(cp));
      const double vdes = uni(rng, 3.5, 6.0);
      add_vehicle(pi, uni(rng, 20, std::max(25.0, m.paths[pi].stop_s)), ObstacleClass::kCyclist,
                  vdes, vdes);
    }
  }

  void add_ped(int path, double s, double start_time, double trigger_time) {
    Agent a;
    a.id = next_id++;
    a.cls = ObstacleClass::kPedestrian;
    set_size(a, dims_of(a.cls, rng));
    a.path = path;
    a.s = s;
    const Vec2 pos = m.paths[path].at(s);
    a.x = pos.x;
    a.y = pos.y;
    a.yaw = m.paths[path].heading_at(s);
    a.v_desired = uni(rng, 1.0, 1.6);
    a.v = s > 0.5 ? a.v_desired : 0.0;
    a.start_time = start_time;
    a.trigger_time = trigger_time;
    static const std::array<std::array<std::uint8_t, 3>, 6> kClothes = {{{40, 40, 60},
                                                                         {150, 30, 30},
                                                                         {30, 100, 150},
                                                                         {200, 200, 190},
                                                                         {70, 60, 40},
                                                                         {180, 140, 40}}};
    a.rgb = kClothes[uni_int(rng, 0, 5)];
    agents.push_back(a);
  }

  // Pedestrians on crosswalk paths.
  void pedestrians() {
    std::vector<int> ppaths;
    for (std::size_t i = 0; i < m.paths.size(); ++i)
      if (m.paths[i].pedestrian) ppaths.push_back(static_cast<int>(i));
    for (int k = 0; k < cfg.pedestrians && !ppaths.empty(); ++k) {
      const int path = ppaths[uni_int(rng, 0, static_cast<int>(ppaths.size()) - 1)];
      const bool walking = chance(rng, 0.4);
      add_ped(path, walking ? uni(rng, 0, m.paths[path].length()) : 0.0,
              walking ? 0.0 : uni(rng, 0.0, 10.0), -1);
    }
  }

  // Jaywalker: steps out from in front of the parked vehicle on the ego approach (right side),
  // or onto the ego-side crosswalk from behind it, when the ego comes within a trigger distance.
  void jaywalker() {
    if (!cfg.jaywalker) return;
    const double d =
        truck_front > 0 ? truck_front - uni(rng, 0.8, 2.0) : (junction ? m.box_half + 6.0 : 6.0);
    const Vec2 a = d * de + (wr + 1.0) * nle, b = d * de - (wr + 1.5) * nle;
    Path p = make_path({a, b});
    p.pedestrian = true;
    p.arm_in = 0;
    const int pi = add_path(std::move(p));
    add_ped(pi, 0.0, 0.0, uni(rng, 2.5, 5.0));
  }

  WorldMap& m;
  WorldConfig& cfg;
  std::vector<Agent>& agents;
  std::mt19937_64& rng;
  int n = 1;             // lanes per direction
  double wr = 0;         // [m] road half width
  bool junction = true;  // false: straight road
  Vec2 de, nle;          // direction of arm 0 and its left normal
  int ego_path = -1;
  double ref_stop = 0;  // [m] arc length of the ego's stop line (straight roads: road end)
  Agent ego;            // as placed (agents[0])
  int next_id = 1;
  int hazard_id = -1;       // the hidden hazard vehicle, when placed
  double truck_front = -1;  // [m] front of the occluder on the ego approach, -1: none
  std::vector<int> vpaths;  // vehicle paths
};

}  // namespace

void World::spawn_agents(std::mt19937_64& rng) {
  AgentSpawner s(map_, cfg_, agents_, rng);
  s.ego_route();
  ego_path_ = s.ego_path;
  s.place_ego();
  s.occluders();
  s.crossing_vehicle();
  s.background_traffic();
  s.cyclists();
  s.pedestrians();
  s.jaywalker();
  hidden_hazard_id_ = s.hazard_id;
  accel_cmd_.assign(agents_.size(), 0.0);
}

}  // namespace seal::scenarios
