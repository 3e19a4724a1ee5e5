// Cooperative driving world (world.hpp).
#include "seal/scenarios/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace seal::scenarios {
using seal::metrics::ObstacleClass;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

double wrap(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}
Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
Vec2 operator*(double k, Vec2 a) { return {k * a.x, k * a.y}; }
double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
double norm(Vec2 a) { return std::hypot(a.x, a.y); }
Vec2 dir(double th) { return {std::cos(th), std::sin(th)}; }

double uni(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
int uni_int(std::mt19937_64& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
bool chance(std::mt19937_64& rng, double p) { return uni(rng, 0, 1) < p; }

// Resamples a polyline every `step` metres and fills s / heading / curvature.
Path make_path(const std::vector<Vec2>& raw, double step = 0.5) {
  Path p;
  std::vector<double> cum(raw.size(), 0.0);
  for (std::size_t i = 1; i < raw.size(); ++i) cum[i] = cum[i - 1] + norm(raw[i] - raw[i - 1]);
  const double total = cum.back();
  const int n = std::max(2, static_cast<int>(std::ceil(total / step)) + 1);
  std::size_t seg = 0;
  for (int k = 0; k < n; ++k) {
    const double s = std::min(total, k * total / (n - 1));
    while (seg + 2 < raw.size() && cum[seg + 1] < s) ++seg;
    const double len = cum[seg + 1] - cum[seg];
    const double w = len > 1e-9 ? (s - cum[seg]) / len : 0.0;
    p.pts.push_back(raw[seg] + w * (raw[seg + 1] - raw[seg]));
    p.s.push_back(s);
  }
  const std::size_t m = p.pts.size();
  p.heading.resize(m);
  for (std::size_t i = 0; i < m; ++i) {
    const Vec2 a = p.pts[i == 0 ? 0 : i - 1], b = p.pts[i + 1 < m ? i + 1 : m - 1];
    p.heading[i] = std::atan2(b.y - a.y, b.x - a.x);
  }
  p.curvature.assign(m, 0.0);
  for (std::size_t i = 2; i + 2 < m; ++i) {
    const double ds = p.s[i + 2] - p.s[i - 2];
    p.curvature[i] = ds > 1e-9 ? wrap(p.heading[i + 2] - p.heading[i - 2]) / ds : 0.0;
  }
  return p;
}

std::vector<Vec2> bezier(Vec2 p0, double h0, Vec2 p3, double h3, int n) {
  const double k = 0.5 * norm(p3 - p0);
  const Vec2 p1 = p0 + k * dir(h0), p2 = p3 - k * dir(h3);
  std::vector<Vec2> out;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n, u = 1 - t;
    out.push_back(u * u * u * p0 + 3 * u * u * t * p1 + 3 * u * t * t * p2 + t * t * t * p3);
  }
  return out;
}

std::vector<Vec2> offset_polyline(const Path& p, double right) {
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < p.pts.size(); ++i) {
    const double h = p.heading[i];
    out.push_back(p.pts[i] + right * Vec2{std::sin(h), -std::cos(h)});
  }
  return out;
}

// Time to travel distance d from speed v with acceleration amax up to vmax.
double t_reach(double d, double v, double vmax, double amax) {
  if (d <= 0) return 0.0;
  v = std::max(0.0, v);
  vmax = std::max(vmax, v);
  const double t_acc = (vmax - v) / amax;
  const double d_acc = v * t_acc + 0.5 * amax * t_acc * t_acc;
  if (d <= d_acc) return (-v + std::sqrt(v * v + 2 * amax * d)) / amax;
  return t_acc + (d - d_acc) / std::max(vmax, 0.1);
}

std::array<std::uint8_t, 3> car_colour(std::mt19937_64& rng) {
  static const std::array<std::array<std::uint8_t, 3>, 10> kPalette = {{{200, 200, 205}, {30, 30, 35},
      {160, 20, 25}, {20, 50, 130}, {235, 235, 235}, {110, 115, 120}, {60, 90, 60}, {190, 160, 60},
      {80, 40, 30}, {140, 150, 170}}};
  return kPalette[uni_int(rng, 0, static_cast<int>(kPalette.size()) - 1)];
}

struct Dims {
  double l, w, h;
};
Dims dims_of(ObstacleClass c, std::mt19937_64& rng) {
  switch (c) {
    case ObstacleClass::kCar: return {uni(rng, 4.2, 4.9), uni(rng, 1.75, 1.9), uni(rng, 1.4, 1.6)};
    case ObstacleClass::kVan: return {uni(rng, 4.8, 5.5), uni(rng, 1.9, 2.05), uni(rng, 1.9, 2.3)};
    case ObstacleClass::kTruck: return {uni(rng, 7.0, 10.5), uni(rng, 2.4, 2.55), uni(rng, 3.0, 3.8)};
    case ObstacleClass::kBus: return {uni(rng, 10.5, 12.0), uni(rng, 2.5, 2.55), uni(rng, 3.0, 3.3)};
    case ObstacleClass::kCyclist: return {uni(rng, 1.7, 1.9), 0.6, uni(rng, 1.6, 1.8)};
    case ObstacleClass::kPedestrian: return {0.55, 0.55, uni(rng, 1.55, 1.85)};
  }
  return {4.5, 1.85, 1.5};
}

// Offset from the agent pose to its box front, along its heading.
double front_offset(const Agent& a) {
  return a.id == 0 ? seal::metrics::kEgoCentreOffset + a.length / 2 : a.length / 2;
}
Vec2 box_centre(const Agent& a) {
  const double off = a.id == 0 ? seal::metrics::kEgoCentreOffset : 0.0;
  return Vec2{a.x, a.y} + off * dir(a.yaw);
}

}  // namespace

struct Conflict {
  int other;       // other path index
  double s_self;   // arc length on this path
  double s_other;  // arc length on the other path
};

struct WorldConflicts {
  std::vector<std::vector<Conflict>> vconf;  // per path: conflicts with other vehicle paths
  std::vector<std::vector<Conflict>> pconf;  // per vehicle path: conflicts with pedestrian paths
};

const char* layout_name(Layout l) {
  switch (l) {
    case Layout::kFourWay: return "4way";
    case Layout::kTJunction: return "tjunction";
    case Layout::kStraight: return "straight";
  }
  return "4way";
}

const char* intention_name(Intention i) {
  switch (i) {
    case Intention::kLeft: return "left";
    case Intention::kStraight: return "straight";
    case Intention::kRight: return "right";
  }
  return "straight";
}

Vec2 Path::at(double arc) const {
  if (pts.empty()) return {};
  if (arc <= 0) return pts.front() + arc * dir(heading.front());
  if (arc >= length()) return pts.back() + (arc - length()) * dir(heading.back());
  const auto it = std::upper_bound(s.begin(), s.end(), arc);
  const std::size_t i = static_cast<std::size_t>(it - s.begin()) - 1;
  const double w = (arc - s[i]) / (s[i + 1] - s[i]);
  return pts[i] + w * (pts[i + 1] - pts[i]);
}

double Path::heading_at(double arc) const {
  if (pts.empty()) return 0;
  const double a = std::clamp(arc, 0.0, length());
  const auto it = std::upper_bound(s.begin(), s.end(), a);
  std::size_t i = static_cast<std::size_t>(it - s.begin());
  i = i == 0 ? 0 : i - 1;
  if (i + 1 >= s.size()) return heading.back();
  const double w = (a - s[i]) / (s[i + 1] - s[i]);
  return heading[i] + w * wrap(heading[i + 1] - heading[i]);
}

double Path::curvature_at(double arc) const {
  if (pts.empty()) return 0;
  const double a = std::clamp(arc, 0.0, length());
  const auto it = std::upper_bound(s.begin(), s.end(), a);
  std::size_t i = static_cast<std::size_t>(it - s.begin());
  i = i == 0 ? 0 : i - 1;
  return curvature[std::min(i, curvature.size() - 1)];
}

double Path::project(Vec2 p, double lo, double hi, double* lateral) const {
  double best_d = kInf, best_s = std::clamp(lo, 0.0, length()), best_lat = 0;
  const double step = s.size() > 1 ? s[1] : 0.5;
  const std::size_t i0 = static_cast<std::size_t>(std::clamp(std::floor(lo / step) - 1, 0.0, static_cast<double>(s.size() - 1)));
  const std::size_t i1 = static_cast<std::size_t>(std::clamp(std::ceil(hi / step) + 1, 0.0, static_cast<double>(s.size() - 1)));
  for (std::size_t i = i0; i < i1; ++i) {
    const Vec2 a = pts[i], b = pts[i + 1], ab = b - a;
    const double len2 = dot(ab, ab);
    const double w = len2 > 0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    const Vec2 q = a + w * ab;
    const double d = norm(p - q);
    if (d < best_d) {
      best_d = d;
      best_s = s[i] + w * (s[i + 1] - s[i]);
      const Vec2 r = p - q;
      best_lat = (ab.x * r.y - ab.y * r.x) / std::sqrt(std::max(len2, 1e-12));
    }
  }
  if (lateral) *lateral = best_lat;
  return best_s;
}

WorldConfig random_world_config(std::mt19937_64& rng, double hidden_hazard_rate) {
  WorldConfig c;
  const double r = uni(rng, 0, 1);
  c.layout = r < 0.5 ? Layout::kFourWay : (r < 0.8 ? Layout::kTJunction : Layout::kStraight);
  c.lanes_per_direction = chance(rng, 0.45) ? 2 : 1;
  c.signalised = c.layout != Layout::kStraight && chance(rng, 0.35);
  const double ri = uni(rng, 0, 1);
  c.intention = ri < 0.33 ? Intention::kLeft : (ri < 0.67 ? Intention::kStraight : Intention::kRight);
  if (c.layout == Layout::kStraight) c.intention = Intention::kStraight;
  c.vehicles = uni_int(rng, 2, 9);
  c.cyclists = uni_int(rng, 0, 2);
  c.pedestrians = uni_int(rng, 0, 4);
  c.occluders = uni_int(rng, 0, 3);
  c.jaywalker = chance(rng, 0.3);
  c.ego_speed = uni(rng, 7.0, 14.0);
  // The ego starts 6-32 m before its stop line so that, within 2.5 s of history + the recorded
  // frames + the 5 s future, most egos reach the junction (18-60 m left most of them queued or
  // yielding before it: seed 101's 36 worlds had no turning future at all).
  c.ego_start_distance = uni(rng, 6.0, 32.0);
  c.ego_start_speed = c.ego_speed * uni(rng, 0.3, 1.0);
  // Phase at t = 0 for the ego's arm: green with 4-14 s left (60 %), or red turning green within
  // 10 s. A uniform phase left a third of the signalised egos waiting at red for the whole
  // recorded window, so the training sets held almost no turns through signalised junctions.
  c.signal_offset = chance(rng, 0.6) ? uni(rng, 0, 10) : uni(rng, 26, 36);
  // Drawn last and only when asked for, so rate 0 leaves every earlier draw (and world) unchanged.
  if (hidden_hazard_rate > 0 && c.layout == Layout::kFourWay && chance(rng, hidden_hazard_rate)) {
    c.hidden_hazard = true;
    c.signalised = false;
    c.occluders = std::max(c.occluders, 1);
    c.ego_start_distance = uni(rng, 40.0, 70.0);
  }
  return c;
}

static WorldConflicts build_conflicts(const WorldMap& m) {
  WorldConflicts w;
  const std::size_t n = m.paths.size();
  w.vconf.resize(n);
  w.pconf.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Path& pi = m.paths[i];
    if (pi.pedestrian) continue;
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      const Path& pj = m.paths[j];
      if (!pj.pedestrian && norm(pi.pts.front() - pj.pts.front()) < 1.0) continue;  // same approach lane
      // Search region: around the junction box (vehicles) or the whole path (pedestrians).
      const double lo = pi.box_enter_s >= 0 ? pi.box_enter_s - 12 : 0;
      const double hi = pi.box_exit_s >= 0 ? pi.box_exit_s + 4 : pi.length();
      const double thr = pj.pedestrian ? 0.35 : 1.8;
      for (std::size_t k = 0; k < pi.pts.size(); ++k) {
        if (pi.s[k] < lo || pi.s[k] > hi) continue;
        const double lo_j = pj.pedestrian ? 0 : (pj.box_enter_s >= 0 ? pj.box_enter_s - 12 : 0);
        const double hi_j = pj.pedestrian ? pj.length() : (pj.box_exit_s >= 0 ? pj.box_exit_s + 4 : pj.length());
        const double sj = pj.project(pi.pts[k], lo_j, hi_j);
        const double d = norm(pj.at(sj) - pi.pts[k]);
        if (d < thr) {
          const double dh = std::abs(wrap(pi.heading[k] - pj.heading_at(sj)));
          if (!pj.pedestrian && dh < 0.15 && norm(pi.pts.back() - pj.pts.back()) > 1.0) break;  // parallel, not merging
          (pj.pedestrian ? w.pconf : w.vconf)[i].push_back({static_cast<int>(j), pi.s[k], sj});
          break;
        }
      }
    }
  }
  return w;
}

int World::add_path(Path p) {
  map_.paths.push_back(std::move(p));
  return static_cast<int>(map_.paths.size()) - 1;
}

World::World(const WorldConfig& config, std::uint64_t seed) : cfg_(config), rng_(seed) {
  build_map(rng_);
  spawn_agents(rng_);
  conflicts_ = std::make_shared<const WorldConflicts>(build_conflicts(map_));
}

void World::build_map(std::mt19937_64& rng) {
  WorldMap& m = map_;
  m.layout = cfg_.layout;
  m.lanes_per_direction = cfg_.lanes_per_direction;
  m.signalised = cfg_.signalised;
  const int n = m.lanes_per_direction;
  const double w = m.lane_width;
  const double wr = n * w + m.shoulder;  // road half width
  switch (m.layout) {
    case Layout::kFourWay: m.arm_angles = {0, kPi / 2, kPi, 3 * kPi / 2}; break;
    case Layout::kTJunction: m.arm_angles = {0, kPi, 3 * kPi / 2}; break;
    case Layout::kStraight: m.arm_angles = {0, kPi}; break;
  }
  const bool junction = m.layout != Layout::kStraight;
  m.box_half = junction ? wr + 1.5 : 0.0;
  const double L = m.arm_length;
  const double cw_near = junction ? m.box_half : -1.5;  // crosswalk spans [cw_near, cw_near + 3]
  const double stop_dist = junction ? m.box_half + 4.0 : 3.0;

  // Vehicle paths: from each arm to every other arm.
  const std::size_t na = m.arm_angles.size();
  for (std::size_t a = 0; a < na; ++a) {
    const double ta = m.arm_angles[a];
    const Vec2 da = dir(ta), nla = dir(ta + kPi / 2);
    for (std::size_t b = 0; b < na; ++b) {
      if (a == b) continue;
      const double tb = m.arm_angles[b];
      const Vec2 db = dir(tb), nlb = dir(tb + kPi / 2);
      const double turn_angle = wrap(tb - (ta + kPi));
      const Intention turn = std::abs(turn_angle) < 0.3 ? Intention::kStraight
                             : (turn_angle > 0 ? Intention::kLeft : Intention::kRight);
      std::vector<int> lanes;
      if (turn == Intention::kLeft) lanes = {0};
      else if (turn == Intention::kRight) lanes = {n - 1};
      else for (int k = 0; k < n; ++k) lanes.push_back(k);
      for (int k : lanes) {
        const double o = (k + 0.5) * w;
        const Vec2 start = L * da + o * nla;
        const double entry_d = junction ? m.box_half : 0.0;
        const Vec2 p0 = entry_d * da + o * nla;
        const Vec2 p3 = entry_d * db - o * nlb;
        std::vector<Vec2> raw = {start, p0};
        if (turn == Intention::kStraight) {
          raw.push_back(p3);
        } else {
          auto c = bezier(p0, ta + kPi, p3, tb, 24);
          raw.insert(raw.end(), c.begin() + 1, c.end());
        }
        raw.push_back(L * db - o * nlb);
        Path p = make_path(raw);
        p.arm_in = static_cast<int>(a);
        p.arm_out = static_cast<int>(b);
        p.turn = turn;
        p.lane = k;
        p.stop_s = L - stop_dist;
        p.box_enter_s = L - entry_d;
        p.box_exit_s = p.project(p3, p.box_enter_s, p.length());
        add_path(std::move(p));
      }
    }
  }
  // Crosswalks and pedestrian paths.
  const double walk = wr + 2.0;
  for (std::size_t a = 0; a < (junction ? na : 1); ++a) {
    const double ta = m.arm_angles[a];
    const Vec2 da = dir(ta), nla = dir(ta + kPi / 2);
    const double c = cw_near + 1.5;
    Crosswalk cw{junction ? static_cast<int>(a) : -1, c * da + walk * nla, c * da - walk * nla, 3.0};
    m.crosswalks.push_back(cw);
    for (int d = 0; d < 2; ++d) {
      Path p = make_path(d == 0 ? std::vector<Vec2>{cw.a, cw.b} : std::vector<Vec2>{cw.b, cw.a});
      p.pedestrian = true;
      p.arm_in = static_cast<int>(a);
      add_path(std::move(p));
    }
  }

  // Ground polygons: base sidewalk, road arms, box, shoulders, markings, crosswalk stripes.
  auto quad = [](Vec2 c, Vec2 u, Vec2 v, double hu, double hv) {  // centre, axes, half sizes
    return std::vector<Vec2>{c - hu * u - hv * v, c + hu * u - hv * v, c + hu * u + hv * v, c - hu * u + hv * v};
  };
  const auto ag = static_cast<std::uint8_t>(uni_int(rng, 70, 95));
  m.ground.push_back({quad({0, 0}, {1, 0}, {0, 1}, L + 40, L + 40), SemanticClass::kSidewalk,
                      {static_cast<std::uint8_t>(uni_int(rng, 140, 175)), static_cast<std::uint8_t>(uni_int(rng, 135, 165)),
                       static_cast<std::uint8_t>(uni_int(rng, 125, 150))}, 0.0});
  for (std::size_t a = 0; a < na; ++a) {
    const Vec2 da = dir(m.arm_angles[a]), nla = dir(m.arm_angles[a] + kPi / 2);
    const double start = junction ? m.box_half - 0.5 : 0.0;
    // kerb strip, then road
    m.ground.push_back({quad(0.5 * (start + L) * da, da, nla, 0.5 * (L - start), wr + 0.3), SemanticClass::kKerb,
                        {175, 175, 170}, 0.0});
    m.ground.push_back({quad(0.5 * (start + L) * da, da, nla, 0.5 * (L - start), wr), SemanticClass::kRoad,
                        {ag, ag, static_cast<std::uint8_t>(ag + 4)}, 0.0});
  }
  if (junction) {
    m.ground.push_back({quad({0, 0}, {1, 0}, {0, 1}, m.box_half, m.box_half), SemanticClass::kRoad,
                        {ag, ag, static_cast<std::uint8_t>(ag + 4)}, 0.0});
  }
  const std::array<std::uint8_t, 3> white{225, 225, 220}, yellow{215, 180, 40};
  for (std::size_t a = 0; a < na; ++a) {
    const Vec2 da = dir(m.arm_angles[a]), nla = dir(m.arm_angles[a] + kPi / 2);
    const double from = junction ? stop_dist : 3.0;
    // centre line: double yellow (solid), lane dividers dashed white, shoulder edge solid white
    for (double off : {-0.15, 0.15}) {
      m.ground.push_back({quad(0.5 * (from + L) * da + off * nla, da, nla, 0.5 * (L - from), 0.06),
                          SemanticClass::kLaneMarking, yellow, 0.0});
    }
    for (int side = -1; side <= 1; side += 2) {
      m.ground.push_back({quad(0.5 * (from + L) * da + side * n * w * nla, da, nla, 0.5 * (L - from), 0.08),
                          SemanticClass::kLaneMarking, white, 0.0});
      for (int k = 1; k < n; ++k) {
        for (double d0 = from + 1; d0 < L; d0 += 9.0) {
          m.ground.push_back({quad((d0 + 1.5) * da + side * k * w * nla, da, nla, 1.5, 0.07),
                              SemanticClass::kLaneMarking, white, 0.0});
        }
      }
    }
    if (junction) {  // stop line across the inbound lanes
      m.ground.push_back({quad((stop_dist - 0.2) * da + 0.5 * n * w * nla, da, nla, 0.2, 0.5 * n * w),
                          SemanticClass::kLaneMarking, white, 0.0});
    }
  }
  for (const auto& cw : m.crosswalks) {
    const Vec2 across = (1.0 / norm(cw.b - cw.a)) * (cw.b - cw.a);
    const Vec2 along{-across.y, across.x};
    const Vec2 mid = 0.5 * (cw.a + cw.b);
    for (double t = -wr + 0.4; t < wr - 0.3; t += 1.0) {
      m.ground.push_back({quad(mid + t * across, across, along, 0.25, 1.5), SemanticClass::kLaneMarking, white, 0.0});
    }
  }

  // Buildings along the arms.
  for (std::size_t a = 0; a < na; ++a) {
    const double ta = m.arm_angles[a];
    const Vec2 da = dir(ta), nla = dir(ta + kPi / 2);
    for (int side = -1; side <= 1; side += 2) {
      double d = (junction ? m.box_half : 0.0) + uni(rng, 5, 9);
      if (!junction && side == -1) d = uni(rng, -40, -20);
      while (d < L) {
        const double len = uni(rng, 10, 30), depth = uni(rng, 8, 16), h = uni(rng, 6, 28);
        const double setback = wr + uni(rng, 4.0, 7.0) + depth / 2;
        StaticBox b;
        b.centre = (d + len / 2) * da + side * setback * nla;
        b.length = len;
        b.width = depth;
        b.height = h;
        b.yaw = ta;
        b.cls = SemanticClass::kBuilding;
        const int tone = uni_int(rng, 0, 4);
        static const std::array<std::array<std::uint8_t, 3>, 5> kTones = {
            {{170, 160, 145}, {140, 130, 125}, {190, 185, 175}, {120, 110, 100}, {160, 150, 160}}};
        b.rgb = kTones[tone];
        b.windows = true;
        m.boxes.push_back(b);
        d += len + uni(rng, 1.0, 8.0);
      }
    }
    // For straight roads the arm at pi covers the other half; skip its negative side fill.
  }
  // Signal poles and heads: near the stop line, right side of each inbound approach.
  if (m.signalised) {
    for (std::size_t a = 0; a < na; ++a) {
      const Vec2 da = dir(m.arm_angles[a]), nla = dir(m.arm_angles[a] + kPi / 2);
      const Vec2 base = (stop_dist - 1.0) * da + (wr + 0.8) * nla;
      m.boxes.push_back({base, 0.2, 0.2, 4.2, 0, 0, SemanticClass::kPole, {90, 95, 90}, -1, false});
      const Vec2 head = base - (0.5 * n * w + 1.0) * nla;
      m.boxes.push_back({head, 0.35, 0.35, 1.0, m.arm_angles[a], 4.2, SemanticClass::kTrafficLight, {30, 30, 30},
                         static_cast<int>(a), false});
      // arm from pole to head
      m.boxes.push_back({0.5 * (base + head), 0.15, norm(head - base), 0.15, m.arm_angles[a], 4.9,
                         SemanticClass::kPole, {90, 95, 90}, -1, false});
    }
  }
  // Street lamp poles for texture.
  for (std::size_t a = 0; a < na; ++a) {
    const Vec2 da = dir(m.arm_angles[a]), nla = dir(m.arm_angles[a] + kPi / 2);
    for (double d = stop_dist + uni(rng, 8, 20); d < L; d += uni(rng, 25, 35)) {
      const int side = chance(rng, 0.5) ? 1 : -1;
      m.boxes.push_back({d * da + side * (wr + 1.0) * nla, 0.25, 0.25, 7.5, 0, 0, SemanticClass::kPole,
                         {120, 120, 115}, -1, false});
    }
  }
  // Vegetation blocks (hedges / tree crowns) on some corners.
  for (std::size_t a = 0; a < na; ++a) {
    if (!chance(rng, 0.5)) continue;
    const Vec2 da = dir(m.arm_angles[a]), nla = dir(m.arm_angles[a] + kPi / 2);
    const int side = chance(rng, 0.5) ? 1 : -1;
    const double d = stop_dist + uni(rng, 5, 30);
    m.boxes.push_back({d * da + side * (wr + 3.0) * nla, uni(rng, 3, 8), 1.2, uni(rng, 1.0, 2.5), m.arm_angles[a], 0,
                       SemanticClass::kVegetation, {50, static_cast<std::uint8_t>(uni_int(rng, 90, 120)), 45}, -1, false});
  }

  // Infrastructure camera: on a pole at a corner across from / beside the ego approach, looking
  // at the junction and the ego's approach.
  const int ego_arm = 0;  // the ego always arrives on arm 0 in the local frame (see spawn)
  const Vec2 de = dir(m.arm_angles[ego_arm]), nle = dir(m.arm_angles[ego_arm] + kPi / 2);
  const double h = uni(rng, 6.0, 8.0);
  Vec2 pos, target;
  if (junction && cfg_.hidden_hazard) {
    // Near-left corner, looking across the box up the arm on the ego's right (arm 1 at +y),
    // through a 2x longer lens (26 deg) aimed 30-45 m up its inbound lanes: where the hidden
    // vehicle is while the ego still decides (it reaches the conflict 3.2-5 s later at 8-13 m/s).
    // Session 5 aimed the normal lens 14-22 m up the arm; the vehicle was then a median 5 px wide at the
    // planner's 112x64 input a second before the expert yields (docs/notes/world.md, session 6). Same draws as before.
    const Vec2 da = dir(m.arm_angles[1]);
    const double cd = m.box_half + 3.5;
    pos = cd * de - cd * da;
    target = uni(rng, 30.0, 45.0) * da + 0.5 * w * dir(m.arm_angles[1] + kPi / 2) + uni(rng, -1, 1) * de;  // inbound lanes
    m.infra_zoom = 2.0;
  } else if (junction) {
    const int corner = uni_int(rng, 0, 2);
    const double cd = m.box_half + 3.5;
    if (corner == 0) pos = -cd * de + (wr + 1.5) * nle;       // far right
    else if (corner == 1) pos = -cd * de - (wr + 1.5) * nle;  // far left
    else pos = cd * de - (wr + 1.5) * nle;                    // near left
    target = (m.box_half * 0.6) * de + uni(rng, -2, 2) * nle;
  } else {
    pos = uni(rng, -22, -12) * de + (wr + 1.5) * (chance(rng, 0.5) ? 1.0 : -1.0) * nle;
    target = 12.0 * de;
  }
  m.infra_position = {pos.x, pos.y, h};
  m.infra_yaw = std::atan2(target.y - pos.y, target.x - pos.x);
  // Aim at a point at least 28 m away so the view covers the junction and its approaches.
  m.infra_pitch = std::atan2(h, std::max(28.0, norm(target - pos))) * uni(rng, 0.8, 1.0);
  m.boxes.push_back({pos, 0.3, 0.3, h - 0.4, 0, 0, SemanticClass::kPole, {100, 100, 100}, -1, false});

  // Local -> world: random placement.
  const double yaw = uni(rng, -kPi, kPi);
  m.local_to_world = RigidTransform::from_yaw(yaw, uni(rng, -3000, 3000), uni(rng, -3000, 3000), 0.0);
  static const char* kLocs[] = {"yizhuang02", "yizhuang06", "yizhuang08", "yizhuang09", "yizhuang10",
                                "yizhuang13", "yizhuang16"};
  m.intersection_loc = std::string("synthetic_") + kLocs[uni_int(rng, 0, 6)] + "_" + layout_name(m.layout);
}

void World::spawn_agents(std::mt19937_64& rng) {
  WorldMap& m = map_;
  const int n = m.lanes_per_direction;
  const double wr = n * m.lane_width + m.shoulder;
  // Ego path: from arm 0 with the requested intention (adjusted to what the layout offers).
  auto find_path = [&](int arm_in, Intention turn, int lane_pref) -> int {
    int best = -1;
    for (std::size_t i = 0; i < m.paths.size(); ++i) {
      const Path& p = m.paths[i];
      if (p.pedestrian || p.arm_in != arm_in || p.turn != turn) continue;
      best = static_cast<int>(i);
      if (lane_pref-- <= 0) break;
    }
    return best;
  };
  // For a T junction the ego arm 0 is a through arm; its options are straight or left (the
  // ego drives towards -x, so the stem at 3pi/2 is on its left). A turn the arm does not offer
  // becomes the other turn, so T junctions keep their share of turning routes.
  Intention want = cfg_.intention;
  if (find_path(0, want, 0) < 0 && want != Intention::kStraight) want = want == Intention::kLeft ? Intention::kRight : Intention::kLeft;
  if (find_path(0, want, 0) < 0) want = Intention::kStraight;
  cfg_.intention = want;
  ego_path_ = find_path(0, want, n > 1 && want == Intention::kStraight ? uni_int(rng, 0, 1) : 0);
  const Path& ep = m.paths[ego_path_];
  const bool junction = m.layout != Layout::kStraight;
  const double ref_stop = junction ? ep.stop_s : m.arm_length - 3.0;

  Agent ego;
  ego.id = 0;
  ego.cls = ObstacleClass::kCar;
  ego.length = seal::metrics::kEgoLength;
  ego.width = seal::metrics::kEgoWidth;
  ego.height = 1.5;
  ego.path = ego_path_;
  ego.s = ref_stop - cfg_.ego_start_distance;
  ego.v = cfg_.ego_start_speed;
  ego.v_desired = cfg_.ego_speed;
  const Vec2 ep0 = ep.at(ego.s);
  ego.x = ep0.x;
  ego.y = ep0.y;
  ego.yaw = ep.heading_at(ego.s);
  ego.rgb = {240, 240, 240};
  agents_.push_back(ego);

  int next_id = 1;
  auto overlaps = [&](Vec2 c, double radius) {
    for (const auto& a : agents_) {
      if (norm(box_centre(a) - c) < radius + std::max(a.length, a.width) / 2 + 1.0) return true;
    }
    return false;
  };
  // `g`: the random stream of the vehicle's size and colour (default: the world's).
  auto add_vehicle = [&](int path, double s, ObstacleClass cls, double vdes, double v0,
                         std::mt19937_64* g = nullptr) -> bool {
    std::mt19937_64& r = g ? *g : rng;
    Agent a;
    a.id = next_id;
    a.cls = cls;
    const Dims d = dims_of(cls, r);
    a.length = d.l;
    a.width = d.w;
    a.height = d.h;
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
    a.rgb = cls == ObstacleClass::kBus ? std::array<std::uint8_t, 3>{200, 120, 30}
            : cls == ObstacleClass::kTruck ? std::array<std::uint8_t, 3>{static_cast<std::uint8_t>(uni_int(r, 60, 220)), 90, 60}
            : cls == ObstacleClass::kCyclist ? std::array<std::uint8_t, 3>{30, 60, 160}
                                             : car_colour(r);
    agents_.push_back(a);
    ++next_id;
    return true;
  };
  auto random_vehicle_class = [&]() {
    const double r = uni(rng, 0, 1);
    return r < 0.68 ? ObstacleClass::kCar : r < 0.82 ? ObstacleClass::kVan : r < 0.93 ? ObstacleClass::kTruck
                                                                                      : ObstacleClass::kBus;
  };

  // Occluders: parked large vehicles on the shoulder of the ego approach (between the ego and
  // the stop line / crosswalk) and on the shoulder of the arm to the ego's right.
  const Vec2 de = dir(m.arm_angles[0]), nle = dir(m.arm_angles[0] + kPi / 2);
  double truck_front = -1;
  for (int k = 0; k < cfg_.occluders; ++k) {
    Agent a;
    a.id = next_id;
    a.cls = chance(rng, 0.65) ? ObstacleClass::kTruck : ObstacleClass::kBus;
    const Dims d = dims_of(a.cls, rng);
    a.length = d.l;
    a.width = d.w;
    a.height = d.h;
    a.parked = true;
    a.path = -1;
    a.v = 0;
    a.rgb = a.cls == ObstacleClass::kBus ? std::array<std::uint8_t, 3>{40, 140, 90}
                                         : std::array<std::uint8_t, 3>{static_cast<std::uint8_t>(uni_int(rng, 150, 230)), 150, 140};
    Vec2 c;
    double yaw;
    const double stop_dist = junction ? m.box_half + 4.0 : 3.0;
    if (k == 0 || !junction) {
      const double front = stop_dist + (k == 0 && cfg_.hidden_hazard ? uni(rng, 0.5, 3.0) : uni(rng, 1.0, 7.0)) +
                           (k > 0 ? 14.0 * k : 0.0);
      c = (front + a.length / 2) * de + (n * m.lane_width + m.shoulder / 2) * nle;
      yaw = m.arm_angles[0] + kPi;
      if (k == 0) truck_front = front;
    } else {
      // Arm to the ego's right (or any other arm), parked on its inbound shoulder near the corner.
      const int arm = 1 + (k - 1) % static_cast<int>(m.arm_angles.size() - 1);
      const Vec2 da = dir(m.arm_angles[arm]), nla = dir(m.arm_angles[arm] + kPi / 2);
      const double front = stop_dist + uni(rng, 1.0, 6.0);
      c = (front + a.length / 2) * da + (n * m.lane_width + m.shoulder / 2) * nla;
      yaw = m.arm_angles[arm] + kPi;
    }
    if (overlaps(c, a.length / 2)) continue;
    a.x = c.x;
    a.y = c.y;
    a.yaw = wrap(yaw);
    agents_.push_back(a);
    ++next_id;
  }

  // A critical crossing vehicle timed to reach the ego's conflict point near the ego's arrival.
  const WorldConflicts tables = build_conflicts(m);
  const auto& ego_conf = tables.vconf[ego_path_];
  const double ego_t_stop = t_reach(ref_stop - ego.s, ego.v, ego.v_desired, 1.5);
  // In half of the hidden-hazard worlds the arm stays empty of it (and of the ordinary critical
  // crossing vehicle): the parked truck and the RSU's aim look the same either way, so only the
  // RSU image tells whether the ego will have to yield.
  bool hazard_placed = false;
  const bool drawn_present = cfg_.hidden_hazard && chance(rng, 0.5);
  const bool hazard_present = cfg_.hidden_hazard && (cfg_.hazard_twin == 2 ? !drawn_present : drawn_present);
  if (cfg_.hidden_hazard && !hazard_present) hazard_placed = true;  // suppresses the critical vehicle
  // Twins (cfg_.hazard_twin 1 / 2): the hazard's draws come from a stream of their own, seeded
  // by one draw that both members make, so that the world's stream continues identically.
  const bool twin = cfg_.hidden_hazard && cfg_.hazard_twin != 0;
  std::mt19937_64 twin_rng(twin ? rng() : 0u);
  std::mt19937_64& hr = twin ? twin_rng : rng;
  const std::size_t agents_before_hazard = agents_.size();
  if (hazard_present) {
    // The hidden hazard: a vehicle entering from arm 1 (the ego's right) on a path crossing the
    // ego's, reaching the conflict 0-1.5 s before the ego would (so it has priority and the expert
    // yields), at t >= 3.2 s, i.e. inside the futures of the recorded frames.
    std::vector<const Conflict*> cand;
    for (const Conflict& c : ego_conf)
      if (m.paths[c.other].arm_in == 1 && !m.paths[c.other].pedestrian) cand.push_back(&c);
    if (!cand.empty()) {
      const Conflict& c = *cand[uni_int(hr, 0, static_cast<int>(cand.size()) - 1)];
      const double vdes = uni(hr, 8, 13);
      const double ego_t_conf = t_reach(c.s_self - ego.s - ego.length / 2, ego.v, ego.v_desired, 2.0);
      const double t_arr = std::max(ego_t_conf - uni(hr, 0.0, 1.5), uni(hr, 3.2, 5.0));
      const double r = uni(hr, 0, 1);
      const ObstacleClass cls = r < 0.6 ? ObstacleClass::kCar : (r < 0.85 ? ObstacleClass::kVan : ObstacleClass::kTruck);
      // Its rear at s0 (the 160 m arm leaves room: vdes * t_arr stays well under it).
      const double s0 = c.s_other - 2.5 - vdes * t_arr - 2.5;
      hazard_placed = add_vehicle(c.other, s0, cls, vdes, vdes, &hr);
    }
  }
  if (twin && agents_.size() == agents_before_hazard) ++next_id;  // both members' later ids agree
  if (!hazard_placed && !ego_conf.empty() && chance(rng, 0.55)) {
    const Conflict& c = ego_conf[uni_int(rng, 0, static_cast<int>(ego_conf.size()) - 1)];
    const double vdes = uni(rng, 7, 13);
    const double t_arr = ego_t_stop + uni(rng, -1.5, 3.5);
    const double s0 = c.s_other - vdes * std::max(0.5, t_arr);
    add_vehicle(c.other, s0, chance(rng, 0.8) ? ObstacleClass::kCar : ObstacleClass::kVan, vdes, vdes);
  }
  // Background traffic on random paths (including a leader in the ego lane sometimes).
  std::vector<int> vpaths;
  for (std::size_t i = 0; i < m.paths.size(); ++i)
    if (!m.paths[i].pedestrian) vpaths.push_back(static_cast<int>(i));
  for (int k = 0, tries = 0; k < cfg_.vehicles && tries < cfg_.vehicles * 6; ++tries) {
    const int path = (k == 0 && chance(rng, 0.35)) ? ego_path_ : vpaths[uni_int(rng, 0, static_cast<int>(vpaths.size()) - 1)];
    const Path& p = m.paths[path];
    double s;
    if (path == ego_path_) s = ego.s + uni(rng, 15, 45);
    else s = uni(rng, 20, std::max(25.0, (p.stop_s > 0 ? p.stop_s : p.length() / 2) + 15));
    const double vdes = uni(rng, 6, 13);
    if (add_vehicle(path, s, random_vehicle_class(), vdes, vdes * uni(rng, 0.4, 1.0))) ++k;
  }
  // Late arrivals entering from the far ends during the sequence.
  for (int k = 0; k < cfg_.vehicles / 2; ++k) {
    const int path = vpaths[uni_int(rng, 0, static_cast<int>(vpaths.size()) - 1)];
    const std::size_t before = agents_.size();
    if (add_vehicle(path, uni(rng, 3, 8), random_vehicle_class(), uni(rng, 7, 13), 8.0) && agents_.size() > before) {
      agents_.back().active = false;
      agents_.back().start_time = uni(rng, 1.0, 12.0);
    }
  }
  // Cyclists: paths shifted 1.4 m to the right of the outer lane's straight/right paths.
  for (int k = 0; k < cfg_.cyclists; ++k) {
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
    add_vehicle(pi, uni(rng, 20, std::max(25.0, m.paths[pi].stop_s)), ObstacleClass::kCyclist, vdes, vdes);
  }
  // Pedestrians on crosswalk paths.
  std::vector<int> ppaths;
  for (std::size_t i = 0; i < m.paths.size(); ++i)
    if (m.paths[i].pedestrian) ppaths.push_back(static_cast<int>(i));
  auto add_ped = [&](int path, double s, double start_time, double trigger_time) {
    Agent a;
    a.id = next_id++;
    a.cls = ObstacleClass::kPedestrian;
    const Dims d = dims_of(a.cls, rng);
    a.length = d.l;
    a.width = d.w;
    a.height = d.h;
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
    static const std::array<std::array<std::uint8_t, 3>, 6> kClothes = {
        {{40, 40, 60}, {150, 30, 30}, {30, 100, 150}, {200, 200, 190}, {70, 60, 40}, {180, 140, 40}}};
    a.rgb = kClothes[uni_int(rng, 0, 5)];
    agents_.push_back(a);
  };
  for (int k = 0; k < cfg_.pedestrians && !ppaths.empty(); ++k) {
    const int path = ppaths[uni_int(rng, 0, static_cast<int>(ppaths.size()) - 1)];
    const bool walking = chance(rng, 0.4);
    add_ped(path, walking ? uni(rng, 0, m.paths[path].length()) : 0.0, walking ? 0.0 : uni(rng, 0.0, 10.0), -1);
  }
  // Jaywalker: steps out from in front of the parked vehicle on the ego approach (right side),
  // or onto the ego-side crosswalk from behind it, when the ego comes within a trigger distance.
  if (cfg_.jaywalker) {
    const double d = truck_front > 0 ? truck_front - uni(rng, 0.8, 2.0) : (junction ? m.box_half + 6.0 : 6.0);
    const Vec2 a = d * de + (wr + 1.0) * nle, b = d * de - (wr + 1.5) * nle;
    Path p = make_path({a, b});
    p.pedestrian = true;
    p.arm_in = 0;
    const int pi = add_path(std::move(p));
    add_ped(pi, 0.0, 0.0, uni(rng, 2.5, 5.0));
  }
  accel_cmd_.assign(agents_.size(), 0.0);
}

int World::signal_state(int arm) const {
  if (!map_.signalised) return 2;
  const double cycle = 36.0;
  const double t = std::fmod(t_ + cfg_.signal_offset, cycle);
  int group;
  if (map_.layout == Layout::kFourWay) group = arm % 2;
  else group = arm == 2 ? 1 : 0;  // T: arms 0, 1 through; 2 stem
  const double local = group == 0 ? t : std::fmod(t + cycle / 2, cycle);
  if (local < 14.0) return 2;
  if (local < 17.0) return 1;
  return 0;
}

void World::plan_vehicle(Agent& a) {
  const Path& p = map_.paths[a.path];
  const double fo = front_offset(a);
  const double s_front = a.s + fo;
  // Desired speed reduced ahead of curves (lateral acceleration 2.0 m/s^2, braking 2 m/s^2).
  double v0 = a.v_desired;
  for (double ds = 0; ds <= 50; ds += 2.0) {
    const double k = std::abs(p.curvature_at(a.s + ds));
    if (k < 1e-3) continue;
    const double vc = std::sqrt(2.0 / k);
    v0 = std::min(v0, std::sqrt(vc * vc + 2 * 2.0 * ds));
  }
  v0 = std::max(v0, 1.0);
  const bool is_ego = a.id == 0;
  const bool cyclist = a.cls == ObstacleClass::kCyclist;
  const double amax = is_ego ? 2.0 : (cyclist ? 1.0 : 1.5), bcomf = 2.0;

  double gap = kInf, v_lead = 0;
  std::string reason;
  int yield_to = -1;
  // Leader in the corridor.
  for (const auto& b : agents_) {
    if (b.id == a.id || !b.active) continue;
    const Vec2 bc = box_centre(b);
    if (norm(bc - Vec2{a.x, a.y}) > 80) continue;
    double lat = 0;
    const double sb = p.project(bc, a.s, a.s + 75, &lat);
    if (sb <= a.s + 0.1) continue;
    const double dh = wrap(b.yaw - p.heading_at(sb));
    const double half_w = std::abs(b.width / 2 * std::cos(dh)) + std::abs(b.length / 2 * std::sin(dh));
    const double margin = b.cls == ObstacleClass::kPedestrian ? 0.6 : (cyclist || b.cls == ObstacleClass::kCyclist ? 0.05 : 0.25);
    if (std::abs(lat) > a.width / 2 + half_w + margin) continue;
    const double half_l = std::abs(b.length / 2 * std::cos(dh)) + std::abs(b.width / 2 * std::sin(dh));
    const double g = sb - half_l - s_front;
    if (g < gap) {
      gap = g;
      v_lead = std::max(0.0, b.v * std::cos(dh));
      reason = "leader";
      yield_to = b.id;
    }
  }
  // Virtual stop at arc length s_stop (front position) unless it is too late to stop.
  auto stop_at = [&](double s_stop, const char* why, int who) {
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
  };
  const bool before_stop = p.stop_s > 0 && s_front < p.stop_s + 0.5;
  // Signals.
  if (map_.signalised && before_stop && p.arm_in >= 0) {
    const int st = signal_state(p.arm_in);
    if (st != 2) {
      const double d = p.stop_s - s_front;
      const double need = a.v * a.v / (2 * std::max(d, 0.1));
      if (st == 0 || need < 3.0) stop_at(p.stop_s, "signal", -1);
    }
  }
  const bool green = map_.signalised && p.arm_in >= 0 && signal_state(p.arm_in) == 2;
  // Vehicle conflicts.
  const auto& conf = conflicts_->vconf[a.path];
  for (const Conflict& c : conf) {
    if (c.s_self + 3.0 < s_front - a.length) continue;  // passed
    if (c.s_self - s_front > 70) continue;
    const double ta_in = t_reach(c.s_self - 2.5 - s_front, a.v, v0, amax);
    const double ta_out = t_reach(c.s_self + 2.5 + a.length - s_front + fo - a.length / 2, a.v, v0, amax);
    for (const auto& b : agents_) {
      if (b.id == a.id || !b.active || b.parked || b.path != c.other) continue;
      const double fob = front_offset(b);
      const double sbf = b.s + fob;
      if (sbf - b.length > c.s_other + 3.0) continue;  // b passed the conflict
      if (c.s_other - sbf > 80) continue;
      const Path& pb = map_.paths[b.path];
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
      const bool b_held = b.yielding && b.v < 2.0 && (b.yield_reason == "signal" || b.yield_to == a.id);
      bool yield = false;
      if (b_held) {
        yield = false;
      } else if (is_ego) {
        // Expert: accept the gap only with 1.5 s margin after clearing (or b far behind).
        yield = tb_in < ta_out + 1.2 && tb_out > ta_in - 0.5;
        if (a_in_box && !b_in_box && tb_in > ta_out) yield = false;
      } else {
        bool b_priority;
        if (b_in_box != a_in_box) b_priority = b_in_box;
        else if (green && p.turn == Intention::kLeft && pb.turn != Intention::kLeft) b_priority = true;
        else if (green && pb.turn == Intention::kLeft && p.turn != Intention::kLeft) b_priority = false;
        else b_priority = tb_in < ta_in - 0.3 || (std::abs(tb_in - ta_in) <= 0.3 && b.id < a.id);
        yield = b_priority && tb_out + 0.5 > ta_in;
      }
      if (!yield) continue;
      const double s_stop = (before_stop && p.stop_s < c.s_self - 2.0) ? p.stop_s : c.s_self - 3.0 - b.width / 2;
      // Hidden-hazard worlds: the expert keeps its speed until a firm stop (kLateBrake) is
      // needed, like a driver who brakes when it must. Otherwise it brakes the moment it knows,
      // and its own deceleration (in the ego state and history every planner reads) would tell
      // a vehicle-only planner about a vehicle only the RSU can see.
      if (is_ego && cfg_.hidden_hazard) {
        constexpr double kLateBrake = 2.2;  // [m/s^2]
        const double d = s_stop - s_front;
        if (d > 3.0 && a.v * a.v / (2 * d) < kLateBrake) continue;
      }
      stop_at(s_stop, "vehicle", b.id);
    }
  }
  // Pedestrian conflicts.
  for (const Conflict& c : conflicts_->pconf[a.path]) {
    if (c.s_self + 1.0 < s_front - a.length) continue;
    if (c.s_self - s_front > 60) continue;
    const double ta_in = t_reach(c.s_self - 1.5 - s_front, a.v, v0, amax);
    const double ta_out = t_reach(c.s_self + 1.5 + a.length - s_front, a.v, v0, amax);
    for (const auto& b : agents_) {
      if (b.path != c.other || !b.active || b.cls != ObstacleClass::kPedestrian) continue;
      if (b.v < 0.2) continue;  // waiting at the kerb: it yields to vehicles
      const double hw = a.width / 2 + 1.2;
      const double tp_in = (c.s_other - hw - b.s) / std::max(b.v, 0.3);
      const double tp_out = (c.s_other + hw - b.s) / std::max(b.v, 0.3);
      if (tp_out < 0) continue;
      const bool yield = is_ego ? (tp_in < ta_out + 1.5 && tp_out > ta_in - 1.0) : (tp_in < ta_out + 0.5 && tp_out > ta_in - 0.3);
      if (!yield) continue;
      stop_at(c.s_self - 2.0 - 0.3, "pedestrian", b.id);
    }
  }
  // IDM.
  const double T = is_ego ? 1.4 : 1.2, s0 = 2.5;
  double acc;
  if (std::isinf(gap)) {
    acc = amax * (1 - std::pow(a.v / v0, 4));
  } else {
    const double dv = a.v - v_lead;
    const double sstar = s0 + std::max(0.0, a.v * T + a.v * dv / (2 * std::sqrt(amax * bcomf)));
    const double g = std::max(gap, 0.1);
    acc = amax * (1 - std::pow(a.v / v0, 4) - (sstar / g) * (sstar / g));
    if (gap < 0.3 && a.v < 0.5) acc = std::min(acc, -a.v / kDt);  // stand still at the line
  }
  acc = std::clamp(acc, -7.0, amax);
  a.yielding = reason == "signal" || reason == "vehicle" || reason == "pedestrian" ||
               (reason == "leader" && gap < 20 && v_lead < 1.0);
  a.yield_reason = reason;
  a.yield_to = yield_to;
  accel_cmd_[static_cast<std::size_t>(&a - agents_.data())] = acc;
}

void World::move_vehicle(Agent& a, double accel) {
  const Path& p = map_.paths[a.path];
  const double wheelbase = a.id == 0 ? 2.7 : std::max(1.0, 0.6 * a.length);
  const double yaw0 = a.yaw, v0 = a.v;
  const int sub = 2;
  const double h = kDt / sub;
  for (int k = 0; k < sub; ++k) {
    const double ld = std::max(3.0, 0.9 * a.v + 2.0);
    const Vec2 target = p.at(a.s + ld);
    const double alpha = wrap(std::atan2(target.y - a.y, target.x - a.x) - a.yaw);
    const double delta = std::clamp(std::atan(2 * wheelbase * std::sin(alpha) / ld), -0.6, 0.6);
    const double v_new = std::max(0.0, a.v + accel * h);
    const double v_mid = 0.5 * (a.v + v_new);
    a.x += v_mid * std::cos(a.yaw) * h;
    a.y += v_mid * std::sin(a.yaw) * h;
    a.yaw = wrap(a.yaw + v_mid / wheelbase * std::tan(delta) * h);
    a.v = v_new;
    a.s = p.project({a.x, a.y}, a.s - 1.0, a.s + v_mid * h + 2.0);
  }
  a.a = (a.v - v0) / kDt;
  a.yaw_rate = wrap(a.yaw - yaw0) / kDt;
  if (a.s > p.length() - 3.0) a.active = false;
}

void World::move_pedestrian(Agent& b) {
  const Path& p = map_.paths[b.path];
  const double wr = map_.lanes_per_direction * map_.lane_width + map_.shoulder;
  const double kerb_s = (p.length() / 2) - wr;  // where the path leaves the sidewalk
  if (b.s < kerb_s - 0.05 || b.v < 0.2) {
    bool go = t_ >= b.start_time;
    if (go && b.trigger_time > 0) {
      const Agent& ego = agents_[0];
      go = norm(Vec2{ego.x, ego.y} - p.at(kerb_s + wr)) / std::max(ego.v, 1.0) < b.trigger_time;
    }
    if (go && b.s < kerb_s) {
      // Wait for vehicles that could not stop: any vehicle reaching the crossing within 2 s.
      const Vec2 cross = p.at(kerb_s + wr);
      for (const auto& v : agents_) {
        if (!v.active || v.parked || v.cls == ObstacleClass::kPedestrian || v.v < 2.0) continue;
        const Vec2 rel = cross - Vec2{v.x, v.y};
        const double along = dot(rel, dir(v.yaw));
        const double lateral = std::abs(rel.x * std::sin(v.yaw) - rel.y * std::cos(v.yaw));
        if (along > 0 && lateral < wr + 2 && along / v.v < 2.0 && b.trigger_time < 0) go = false;
      }
    }
    if (!go) {
      b.v = 0;
      b.a = 0;
      return;
    }
  }
  b.v = b.v_desired;
  b.s += b.v * kDt;
  if (b.s >= p.length()) {
    if (b.trigger_time > 0) {
      b.active = false;
      return;
    }
    b.s = 0;  // walks back later
    b.v = 0;
    b.start_time = t_ + std::uniform_real_distribution<double>(3.0, 15.0)(rng_);
  }
  const Vec2 q = p.at(b.s);
  b.x = q.x;
  b.y = q.y;
  b.yaw = p.heading_at(b.s);
}

void World::step() {
  for (auto& a : agents_) {
    if (!a.active && !a.parked && a.start_time > 0 && t_ >= a.start_time && a.cls != ObstacleClass::kPedestrian) {
      // Late arrival: enter if the entry is free.
      const Vec2 pos = map_.paths[a.path].at(a.s);
      bool free = true;
      for (const auto& b : agents_)
        if (b.active && b.id != a.id && norm(Vec2{b.x, b.y} - pos) < 12) free = false;
      if (free) {
        a.active = true;
        a.x = pos.x;
        a.y = pos.y;
        a.yaw = map_.paths[a.path].heading_at(a.s);
        a.start_time = 0;
      }
    }
  }
  for (auto& a : agents_) {
    if (!a.active || a.parked || a.cls == ObstacleClass::kPedestrian) continue;
    plan_vehicle(a);
  }
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    Agent& a = agents_[i];
    if (!a.active || a.parked) continue;
    if (a.cls == ObstacleClass::kPedestrian) move_pedestrian(a);
    else move_vehicle(a, accel_cmd_[i]);
  }
  t_ += kDt;
}

bool World::ego_in_collision() const {
  const Agent& e = agents_[0];
  const seal::metrics::Box2 eb = seal::metrics::ego_box({e.x, e.y, e.yaw});
  for (std::size_t i = 1; i < agents_.size(); ++i) {
    const Agent& b = agents_[i];
    if (!b.active) continue;
    const seal::metrics::Box2 bb{b.x, b.y, b.length, b.width, b.yaw, b.cls};
    if (seal::metrics::boxes_overlap(eb, bb)) return true;
  }
  return false;
}

WorldSnapshot World::snapshot() const {
  WorldSnapshot s;
  s.t = t_;
  s.agents.reserve(agents_.size());
  for (const auto& a : agents_) {
    s.agents.push_back({a.id, a.cls, a.length, a.width, a.height, a.x, a.y, a.yaw, a.v, a.a, a.yaw_rate,
                        a.active, a.parked, a.rgb});
  }
  if (map_.signalised)
    for (std::size_t i = 0; i < map_.arm_angles.size(); ++i) s.signal_state.push_back(signal_state(static_cast<int>(i)));
  s.ego_yielding = agents_[0].yielding;
  s.ego_yield_reason = agents_[0].yield_reason;
  s.ego_yield_to = agents_[0].yield_to;
  return s;
}

WorldSnapshot interpolate(const WorldSnapshot& a, const WorldSnapshot& b, double w) {
  WorldSnapshot out = w < 0.5 ? a : b;
  out.t = a.t + w * (b.t - a.t);
  for (std::size_t i = 0; i < out.agents.size() && i < a.agents.size() && i < b.agents.size(); ++i) {
    const AgentState& p = a.agents[i];
    const AgentState& q = b.agents[i];
    if (!(p.active && q.active)) continue;
    AgentState& o = out.agents[i];
    o.x = p.x + w * (q.x - p.x);
    o.y = p.y + w * (q.y - p.y);
    o.yaw = wrap(p.yaw + w * wrap(q.yaw - p.yaw));
    o.v = p.v + w * (q.v - p.v);
  }
  return out;
}

}  // namespace seal::scenarios
