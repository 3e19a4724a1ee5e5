// Dual-view painter's-algorithm renderer (renderer.hpp).
#include "seal/scenarios/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "road_user_models.hpp"

namespace seal::scenarios {
using seal::geometry::ObstacleClass;

namespace {

using V3 = std::array<double, 3>;
constexpr double kNear = 0.3;  // [m] near plane

V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot3(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 cross3(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
V3 rotate(const RigidTransform& t, const V3& v) {
  const auto& r = t.rotation;
  return {r[0] * v[0] + r[1] * v[1] + r[2] * v[2], r[3] * v[0] + r[4] * v[1] + r[5] * v[2],
          r[6] * v[0] + r[7] * v[1] + r[8] * v[2]};
}

struct FaceInfo {
  SemanticClass cls = SemanticClass::kSky;
  int instance = -1;                  // index in snapshot agents
  double a = 0, b = 0, c = 0, d = 0;  // depth: z = d / (a*u + b*v + c)
};

struct Box3 {
  double cx, cy, yaw, l, w, z0, z1;
  std::array<std::uint8_t, 3> rgb;
  SemanticClass cls;
  int instance;
  bool windows;
  int signal_arm;
  int model = -1;  // index of its detailed road-user model (then l, w: the footprint only)
};

SemanticClass agent_class(ObstacleClass c) {
  switch (c) {
    case ObstacleClass::kCar: return SemanticClass::kCar;
    case ObstacleClass::kTruck: return SemanticClass::kTruck;
    case ObstacleClass::kBus: return SemanticClass::kBus;
    case ObstacleClass::kVan: return SemanticClass::kVan;
    case ObstacleClass::kCyclist: return SemanticClass::kCyclist;
    case ObstacleClass::kPedestrian: return SemanticClass::kPedestrian;
  }
  return SemanticClass::kCar;
}

// Decomposes an agent into coloured boxes (body parts).
void agent_boxes(const AgentState& a, int instance, std::vector<Box3>& out) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  const double off = a.id == 0 ? seal::geometry::kEgoCentreOffset : 0.0;
  const double x = a.x + off * c, y = a.y + off * s;
  const SemanticClass cls = agent_class(a.cls);
  auto at = [&](double fwd) { return std::pair<double, double>{x + fwd * c, y + fwd * s}; };
  const std::array<std::uint8_t, 3> dark{25, 25, 28}, glass{45, 55, 65};
  auto add = [&](double fwd, double l, double w, double z0, double z1,
                 std::array<std::uint8_t, 3> rgb) {
    const auto [px, py] = at(fwd);
    out.push_back({px, py, a.yaw, l, w, z0, z1, rgb, cls, instance, false, -1});
  };
  switch (a.cls) {
    case ObstacleClass::kCar:
    case ObstacleClass::kVan: {
      add(0, a.length * 0.92, a.width * 0.9, 0.0, 0.35, dark);
      const double body_top = a.cls == ObstacleClass::kCar ? a.height * 0.58 : a.height * 0.5;
      add(0, a.length, a.width, 0.3, body_top, a.rgb);
      const double cab_l = a.cls == ObstacleClass::kCar ? a.length * 0.5 : a.length * 0.75;
      add(a.cls == ObstacleClass::kCar ? -a.length * 0.08 : -a.length * 0.1, cab_l, a.width * 0.88,
          body_top, a.height, glass);
      break;
    }
    case ObstacleClass::kTruck: {
      add(0, a.length * 0.95, a.width * 0.9, 0.0, 0.6, dark);
      add(a.length / 2 - 1.1, 2.2, a.width, 0.55, a.height * 0.8, a.rgb);
      add(a.length / 2 - 1.1 + 0.6, 1.0, a.width * 0.95, a.height * 0.45, a.height * 0.75, glass);
      add(-1.2, a.length - 2.4, a.width, 0.8, a.height, {200, 200, 195});
      break;
    }
    case ObstacleClass::kBus: {
      add(0, a.length * 0.95, a.width * 0.92, 0.0, 0.45, dark);
      add(0, a.length, a.width, 0.4, a.height * 0.5, a.rgb);
      add(0, a.length * 0.98, a.width * 0.98, a.height * 0.5, a.height * 0.82, glass);
      add(0, a.length, a.width, a.height * 0.82, a.height, a.rgb);
      break;
    }
    case ObstacleClass::kCyclist: {
      add(0, a.length, 0.12, 0.0, 0.9, dark);
      add(-0.1, 0.5, 0.45, 0.9, a.height * 0.86, a.rgb);
      add(-0.05, 0.25, 0.22, a.height * 0.86, a.height, {200, 160, 130});
      break;
    }
    case ObstacleClass::kPedestrian: {
      add(0, 0.3, 0.35, 0.0, a.height * 0.47, {45, 45, 55});
      add(0, 0.32, 0.5, a.height * 0.47, a.height * 0.85, a.rgb);
      add(0, 0.22, 0.22, a.height * 0.85, a.height, {200, 160, 130});
      break;
    }
  }
}

// Clips a camera-frame polygon to z >= kNear (Sutherland-Hodgman).
void clip_near(const std::vector<V3>& in, std::vector<V3>& out) {
  out.clear();
  const std::size_t n = in.size();
  for (std::size_t i = 0; i < n; ++i) {
    const V3& p = in[i];
    const V3& q = in[(i + 1) % n];
    const bool pin = p[2] >= kNear, qin = q[2] >= kNear;
    if (pin) out.push_back(p);
    if (pin != qin) {
      const double t = (kNear - p[2]) / (q[2] - p[2]);
      out.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), kNear});
    }
  }
}

class Raster {
 public:
  Raster(const PinholeCamera& cam, cv::Mat& img, cv::Mat& ids, std::vector<FaceInfo>& faces)
      : cam_(cam), img_(img), ids_(ids), faces_(faces) {}

  // Draws a local-frame convex polygon; returns false when nothing was drawn.
  bool draw(const std::vector<V3>& local, const std::array<std::uint8_t, 3>& rgb, SemanticClass cls,
            int instance, double shade) {
    cam_pts_.clear();
    for (const auto& p : local) cam_pts_.push_back(cam_.local_to_camera.apply(p));
    clip_near(cam_pts_, clipped_);
    if (clipped_.size() < 3) return false;
    px_.clear();
    // Sub-pixel precision: 4 fractional bits.
    constexpr int kShift = 4;
    constexpr double kScale = 1 << kShift;
    double umin = 1e18, umax = -1e18, vmin = 1e18, vmax = -1e18;
    for (const auto& p : clipped_) {
      const double u = cam_.fx * p[0] / p[2] + cam_.cx, v = cam_.fy * p[1] / p[2] + cam_.cy;
      umin = std::min(umin, u), umax = std::max(umax, u), vmin = std::min(vmin, v),
      vmax = std::max(vmax, v);
      const double cu = std::clamp(u, -1e6, 1e6), cv_ = std::clamp(v, -1e6, 1e6);
      px_.emplace_back(static_cast<int>(std::lround(cu * kScale)),
                       static_cast<int>(std::lround(cv_ * kScale)));
    }
    if (umax < 0 || vmax < 0 || umin > cam_.width || vmin > cam_.height) return false;
    const std::size_t id = faces_.size();
    if (id >= 65535) return false;
    FaceInfo f;
    f.cls = cls;
    f.instance = instance;
    // Plane through the clipped polygon: n . X = d (camera frame).
    const V3 n = cross3(sub(clipped_[1], clipped_[0]), sub(clipped_[2], clipped_[0]));
    const double dd = dot3(n, clipped_[0]);
    f.a = n[0] / cam_.fx;
    f.b = n[1] / cam_.fy;
    f.c = n[2] - n[0] * cam_.cx / cam_.fx - n[1] * cam_.cy / cam_.fy;
    f.d = dd;
    faces_.push_back(f);
    const cv::Scalar colour(std::clamp(rgb[2] * shade, 0.0, 255.0),
                            std::clamp(rgb[1] * shade, 0.0, 255.0),
                            std::clamp(rgb[0] * shade, 0.0, 255.0));
    cv::fillConvexPoly(img_, px_.data(), static_cast<int>(px_.size()), colour, cv::LINE_8, kShift);
    cv::fillConvexPoly(ids_, px_.data(), static_cast<int>(px_.size()),
                       cv::Scalar(static_cast<double>(id)), cv::LINE_8, kShift);
    return true;
  }

 private:
  const PinholeCamera& cam_;
  cv::Mat& img_;
  cv::Mat& ids_;
  std::vector<FaceInfo>& faces_;
  std::vector<V3> cam_pts_, clipped_;
  std::vector<cv::Point> px_;
};

const V3 kSun = [] {
  const double n = std::sqrt(0.35 * 0.35 + 0.25 * 0.25 + 0.9 * 0.9);
  return V3{0.35 / n, 0.25 / n, 0.9 / n};
}();

double lambert(const V3& normal) { return 0.6 + 0.45 * std::max(0.0, dot3(normal, kSun)); }

// Fills value noise at several octaves into a float image (zero mean, ~unit amplitude).
cv::Mat octave_noise(int w, int h, std::mt19937_64& rng,
                     const std::vector<std::pair<int, double>>& octaves) {
  cv::Mat acc = cv::Mat::zeros(h, w, CV_32F);
  for (const auto& [cell, amp] : octaves) {
    const int gw = std::max(2, w / cell + 2), gh = std::max(2, h / cell + 2);
    cv::Mat g(gh, gw, CV_32F);
    std::normal_distribution<float> nd(0.f, 1.f);
    for (int r = 0; r < gh; ++r)
      for (int c = 0; c < gw; ++c) g.at<float>(r, c) = nd(rng);
    cv::Mat up;
    cv::resize(g, up, cv::Size(gw * cell, gh * cell), 0, 0,
               cell > 1 ? cv::INTER_CUBIC : cv::INTER_NEAREST);
    acc += static_cast<float>(amp) * up(cv::Rect(0, 0, w, h));
  }
  return acc;
}

void split_signed(const cv::Mat& f3, std::vector<std::uint8_t>& pos,
                  std::vector<std::uint8_t>& neg) {
  cv::Mat p, n;
  cv::Mat clipped;
  cv::max(f3, 0.0, p);
  cv::max(-f3, 0.0, n);
  cv::Mat p8, n8;
  p.convertTo(p8, CV_8UC3);
  n.convertTo(n8, CV_8UC3);
  pos.assign(p8.datastart, p8.dataend);
  neg.assign(n8.datastart, n8.dataend);
}

}  // namespace

std::optional<std::array<double, 3>> PinholeCamera::project(
    const std::array<double, 3>& p_local) const {
  const auto p = local_to_camera.apply(p_local);
  if (p[2] <= 0.05) return std::nullopt;
  return std::array<double, 3>{fx * p[0] / p[2] + cx, fy * p[1] / p[2] + cy, p[2]};
}

CameraIntrinsic PinholeCamera::intrinsic() const {
  CameraIntrinsic k;
  k.cam_K = {fx, 0, cx, 0, fy, cy, 0, 0, 1};
  k.cam_D = {0, 0, 0, 0, 0};
  k.width = width;
  k.height = height;
  return k;
}

RigidTransform camera_pose_to_transform(const std::array<double, 3>& position, double yaw,
                                        double pitch) {
  const V3 f{std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), -std::sin(pitch)};
  const V3 r{std::sin(yaw), -std::cos(yaw), 0.0};
  const V3 d = cross3(f, r);
  RigidTransform t;
  t.rotation = {r[0], r[1], r[2], d[0], d[1], d[2], f[0], f[1], f[2]};
  const V3 rp = rotate(t, position);
  t.translation = {-rp[0], -rp[1], -rp[2]};
  return t;
}

namespace {
PinholeCamera scaled_camera(int width, int height) {
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fx = kRefFocal * width / kRefWidth;
  c.fy = kRefFocal * height / kRefHeight;
  c.cx = width / 2.0;
  c.cy = height / 2.0;
  return c;
}
}  // namespace

PinholeCamera vehicle_camera(double ego_x, double ego_y, double ego_yaw, int width, int height) {
  PinholeCamera c = scaled_camera(width, height);
  const std::array<double, 3> pos{ego_x + kVehicleCamX * std::cos(ego_yaw),
                                  ego_y + kVehicleCamX * std::sin(ego_yaw), kVehicleCamZ};
  c.local_to_camera = camera_pose_to_transform(pos, ego_yaw, kVehicleCamPitch);
  return c;
}

PinholeCamera infra_camera(const WorldMap& map, int width, int height) {
  PinholeCamera c = scaled_camera(width, height);
  c.fx *= map.infra_zoom;
  c.fy *= map.infra_zoom;
  c.local_to_camera = camera_pose_to_transform(map.infra_position, map.infra_yaw, map.infra_pitch);
  return c;
}

bool AgentVisibility::visible(int width, int height) const {
  return pixels >= std::max(12, width * height / 10000);
}

Renderer::Renderer(int width, int height, std::uint64_t seed, RoadUserStyle style)
    : width_(width), height_(height), style_(style) {
  std::mt19937_64 rng(seed);
  const int w = width + pad_, h = height + pad_;
  const double scale = std::max(1.0, width / 640.0);
  // Texture: grain at several scales (resolution-relative), luminance with slight chroma.
  const int c1 = std::max(1, static_cast<int>(std::lround(1 * scale)));
  const int c2 = std::max(2, static_cast<int>(std::lround(3 * scale)));
  const int c3 = std::max(4, static_cast<int>(std::lround(12 * scale)));
  // No finer grain than c1: a per-pixel grain of 4 DN on top of the 2.5 DN sensor noise made
  // 1920x1080 q90 JPEGs 550-600 KiB, the top of the range of real road images (390-440 KiB
  // without; docs/world.md).
  cv::Mat lum = octave_noise(w, h, rng, {{c1, 5.0}, {c2, 5.0}, {c3, 6.0}});
  std::vector<cv::Mat> ch(3);
  for (int k = 0; k < 3; ++k) ch[k] = lum + octave_noise(w, h, rng, {{c2, 1.5}});
  cv::Mat tex;
  cv::merge(ch, tex);
  split_signed(tex, texture_pos_, texture_neg_);
  // Sensor noise: per-pixel, per-channel Gaussian (sigma 2.5 DN).
  std::vector<cv::Mat> sn(3);
  for (int k = 0; k < 3; ++k) sn[k] = octave_noise(w, h, rng, {{1, 2.5}});
  cv::Mat sensor;
  cv::merge(sn, sensor);
  split_signed(sensor, sensor_pos_, sensor_neg_);
}

namespace {

// Static boxes (signal heads coloured by their signal's state) and the agents' boxes; in the
// detailed style a road user other than a pedestrian is one footprint box pointing at its model.
std::vector<Box3> scene_boxes(const WorldMap& map, const WorldSnapshot& snap, int skip_agent,
                              RoadUserStyle style, std::vector<detail::RoadUserModel>& models) {
  std::vector<Box3> boxes;
  boxes.reserve(map.boxes.size() + snap.agents.size() * 4);
  for (const auto& b : map.boxes) {
    std::array<std::uint8_t, 3> rgb = b.rgb;
    if (b.cls == SemanticClass::kTrafficLight && b.signal_arm >= 0 &&
        static_cast<std::size_t>(b.signal_arm) < snap.signal_state.size()) {
      const int st = snap.signal_state[b.signal_arm];
      rgb = st == 2   ? std::array<std::uint8_t, 3>{40, 230, 90}
            : st == 1 ? std::array<std::uint8_t, 3>{240, 190, 30}
                      : std::array<std::uint8_t, 3>{240, 40, 30};
    }
    boxes.push_back({b.centre.x, b.centre.y, b.yaw, b.length, b.width, b.z0, b.z0 + b.height, rgb,
                     b.cls, -1, b.windows, b.signal_arm});
  }
  for (std::size_t i = 0; i < snap.agents.size(); ++i) {
    const auto& a = snap.agents[i];
    if (!a.active || a.id == skip_agent) continue;
    if (style == RoadUserStyle::kDetailed && a.cls != ObstacleClass::kPedestrian) {
      const double off = a.id == 0 ? seal::geometry::kEgoCentreOffset : 0.0;
      boxes.push_back({a.x + off * std::cos(a.yaw), a.y + off * std::sin(a.yaw), a.yaw, a.length,
                       a.width, 0.0, a.height, a.rgb, agent_class(a.cls), static_cast<int>(i),
                       false, -1, static_cast<int>(models.size())});
      models.push_back(detail::road_user_model(a));
      continue;
    }
    agent_boxes(a, static_cast<int>(i), boxes);
  }
  return boxes;
}

// Lit window panes on a building side face near the camera.
void draw_windows(Raster& raster, const Box3& b, const V3& n, const std::array<V3, 4>& p,
                  std::vector<V3>& poly) {
  const V3 u_dir = sub(p[1], p[0]);
  const double flen = std::sqrt(dot3(u_dir, u_dir));
  const V3 u{u_dir[0] / flen, u_dir[1] / flen, 0};
  const int cols = static_cast<int>((flen - 1.0) / 3.0);
  const double margin = (flen - cols * 3.0) / 2;
  for (double z = b.z0 + 1.2; z + 1.8 < b.z1; z += 3.2) {
    for (int k = 0; k < cols; ++k) {
      const double u0 = margin + k * 3.0 + 0.8;
      const V3 base{p[0][0] + n[0] * 0.03 + u[0] * u0, p[0][1] + n[1] * 0.03 + u[1] * u0, z};
      poly = {base,
              {base[0] + u[0] * 1.4, base[1] + u[1] * 1.4, z},
              {base[0] + u[0] * 1.4, base[1] + u[1] * 1.4, z + 1.7},
              {base[0], base[1], z + 1.7}};
      const std::uint8_t g =
          static_cast<std::uint8_t>(60 + (static_cast<int>(z * 7 + k * 13) % 5) * 12);
      raster.draw(poly, {g, static_cast<std::uint8_t>(g + 10), static_cast<std::uint8_t>(g + 25)},
                  b.cls, -1, lambert(n));
    }
  }
}

// One box's front faces (and windows), onto what is drawn already.
void draw_box(Raster& raster, const Box3& b, double dist, const std::array<double, 3>& cam_pos,
              std::vector<V3>& poly) {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  const V3 ax{c, s, 0}, ay{-s, c, 0};
  auto corner = [&](double u, double v, double z) {
    return V3{b.cx + u * ax[0] + v * ay[0], b.cy + u * ax[1] + v * ay[1], z};
  };
  const double hl = b.l / 2, hw = b.w / 2;
  struct F {
    V3 n;
    std::array<V3, 4> p;
    double len;
  };
  const std::array<F, 5> fs = {{
      {ax,
       {corner(hl, -hw, b.z0), corner(hl, hw, b.z0), corner(hl, hw, b.z1), corner(hl, -hw, b.z1)},
       b.w},
      {V3{-ax[0], -ax[1], 0},
       {corner(-hl, hw, b.z0), corner(-hl, -hw, b.z0), corner(-hl, -hw, b.z1),
        corner(-hl, hw, b.z1)},
       b.w},
      {ay,
       {corner(hl, hw, b.z0), corner(-hl, hw, b.z0), corner(-hl, hw, b.z1), corner(hl, hw, b.z1)},
       b.l},
      {V3{-ay[0], -ay[1], 0},
       {corner(-hl, -hw, b.z0), corner(hl, -hw, b.z0), corner(hl, -hw, b.z1),
        corner(-hl, -hw, b.z1)},
       b.l},
      {V3{0, 0, 1},
       {corner(hl, -hw, b.z1), corner(hl, hw, b.z1), corner(-hl, hw, b.z1), corner(-hl, -hw, b.z1)},
       b.l},
  }};
  for (const auto& f : fs) {
    V3 centre{0, 0, 0};
    for (const auto& p : f.p)
      centre = {centre[0] + p[0] / 4, centre[1] + p[1] / 4, centre[2] + p[2] / 4};
    if (dot3(f.n, sub(cam_pos, centre)) <= 0) continue;  // back face
    poly.assign(f.p.begin(), f.p.end());
    if (!raster.draw(poly, b.rgb, b.cls, b.instance, lambert(f.n))) continue;
    // Windows on building side faces near the camera.
    if (b.windows && f.n[2] == 0 && dist < 90) draw_windows(raster, b, f.n, f.p, poly);
  }
}

// A detailed road user: parts by layer, far to near within one, then the decals; front faces only.
void draw_model(Raster& raster, const detail::RoadUserModel& m, const Box3& b, const V3& cam_pos,
                std::vector<V3>& poly) {
  std::vector<std::pair<double, const detail::Part*>> order;
  for (const auto& p : m.parts) {
    const V3 d = sub(cam_pos, p.centre);
    order.emplace_back(p.layer * 1e6 - std::sqrt(dot3(d, d)), &p);
  }
  std::sort(order.begin(), order.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  auto draw_face = [&](const detail::Face& f) {
    if (dot3(f.normal, sub(cam_pos, f.pts[0])) <= 0) return;  // back face
    poly.assign(f.pts.begin(), f.pts.end());
    if (f.ground)
      raster.draw(poly, f.rgb, SemanticClass::kRoad, -1, 1.0);
    else
      raster.draw(poly, f.rgb, b.cls, b.instance, lambert(f.normal));
  };
  for (const auto& [key, part] : order)
    for (const auto& f : part->faces) draw_face(f);
  for (const auto& f : m.decals) draw_face(f);
}

// Boxes far to near (by the distance to the nearest point of their footprint).
void draw_boxes(Raster& raster, const std::vector<Box3>& boxes,
                const std::vector<detail::RoadUserModel>& models, const PinholeCamera& cam,
                std::vector<V3>& poly) {
  const auto cam_pos = cam.local_to_camera.inverse().translation;
  std::vector<std::pair<double, std::size_t>> order;
  order.reserve(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const auto& b = boxes[i];
    // Distance to the nearest point of the box footprint (better ordering for large boxes).
    const double c = std::cos(b.yaw), s = std::sin(b.yaw);
    const double dx = cam_pos[0] - b.cx, dy = cam_pos[1] - b.cy;
    const double lx = std::clamp(c * dx + s * dy, -b.l / 2, b.l / 2),
                 ly = std::clamp(-s * dx + c * dy, -b.w / 2, b.w / 2);
    const double nx = b.cx + c * lx - s * ly, ny = b.cy + s * lx + c * ly;
    const double d = std::hypot(cam_pos[0] - nx, cam_pos[1] - ny) + 0.01 * std::hypot(dx, dy);
    if (d > 250) continue;
    order.emplace_back(d, i);
  }
  std::sort(order.begin(), order.end(),
            [](const auto& x, const auto& y) { return x.first > y.first; });
  for (const auto& [dist, bi] : order) {
    const Box3& b = boxes[bi];
    if (b.model >= 0)
      draw_model(raster, models[static_cast<std::size_t>(b.model)], b, cam_pos, poly);
    else
      draw_box(raster, b, dist, cam_pos, poly);
  }
}

// Visible pixels and bounding box of each agent, from the face ids.
void count_visible_pixels(const cv::Mat& ids, const std::vector<FaceInfo>& faces,
                          std::vector<AgentVisibility>& vis) {
  std::vector<int> inst(faces.size());
  for (std::size_t k = 0; k < faces.size(); ++k) inst[k] = faces[k].instance;
  for (int r = 0; r < ids.rows; ++r) {
    const std::uint16_t* row = ids.ptr<std::uint16_t>(r);
    for (int c = 0; c < ids.cols; ++c) {
      const int a = inst[row[c]];
      if (a < 0) continue;
      AgentVisibility& v = vis[static_cast<std::size_t>(a)];
      if (v.pixels == 0) {
        v.xmin = v.xmax = c;
        v.ymin = v.ymax = r;
      }
      ++v.pixels;
      v.xmin = std::min(v.xmin, c);
      v.xmax = std::max(v.xmax, c);
      v.ymin = std::min(v.ymin, r);
      v.ymax = std::max(v.ymax, r);
    }
  }
}

// The local-frame points whose convex hull is an agent's silhouette: its model's vertices in the
// detailed style (shadow excluded), else the corners of its box.
void silhouette_points(const AgentState& a, const detail::RoadUserModel* model,
                       std::vector<V3>& pts) {
  pts.clear();
  if (model) {
    for (const auto& p : model->parts)
      for (const auto& f : p.faces)
        if (!f.ground) pts.insert(pts.end(), f.pts.begin(), f.pts.end());
    for (const auto& f : model->decals) pts.insert(pts.end(), f.pts.begin(), f.pts.end());
    return;
  }
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  const double off = a.id == 0 ? seal::geometry::kEgoCentreOffset : 0.0;
  for (int k = 0; k < 8; ++k) {
    const double u = (k & 1 ? 0.5 : -0.5) * a.length + off, v = (k & 2 ? 0.5 : -0.5) * a.width,
                 z = k & 4 ? a.height : 0.0;
    pts.push_back({a.x + u * c - v * s, a.y + u * s + v * c, z});
  }
}

// Unoccluded silhouettes: project each agent's hull alone (projected_pixels, truncated).
// model_of[i]: index in models of agent i's detailed model, -1 for a box-style agent.
void project_silhouettes(const WorldSnapshot& snap, const PinholeCamera& cam, int skip_agent, int W,
                         int H, const std::vector<detail::RoadUserModel>& models,
                         const std::vector<int>& model_of, std::vector<AgentVisibility>& vis) {
  std::vector<V3> local;
  for (std::size_t i = 0; i < snap.agents.size(); ++i) {
    const auto& a = snap.agents[i];
    if (!a.active || a.id == skip_agent) continue;
    silhouette_points(
        a, model_of[i] >= 0 ? &models[static_cast<std::size_t>(model_of[i])] : nullptr, local);
    std::vector<cv::Point2f> pts;
    bool behind = false;
    for (const auto& q : local) {
      const auto p = cam.project(q);
      if (!p) {
        behind = true;
        break;
      }
      pts.emplace_back(static_cast<float>((*p)[0]), static_cast<float>((*p)[1]));
    }
    if (behind || pts.empty()) continue;
    std::vector<cv::Point2f> hull;
    cv::convexHull(pts, hull);
    const cv::Rect2f br = cv::boundingRect(hull);
    const double full_area = cv::contourArea(hull);
    const cv::Rect2f in = br & cv::Rect2f(0, 0, static_cast<float>(W), static_cast<float>(H));
    const double frac = br.area() > 0 ? in.area() / br.area() : 0.0;
    vis[i].projected_pixels = full_area * frac;
    vis[i].truncated = frac < 0.999 && frac > 0;
  }
}

// Depth [cm] and semantic class maps from the face ids.
void fill_maps(const cv::Mat& ids, const std::vector<FaceInfo>& faces, RenderResult& out) {
  const int W = ids.cols, H = ids.rows;
  out.depth.width = out.semantic.width = W;
  out.depth.height = out.semantic.height = H;
  out.depth.cm.resize(static_cast<std::size_t>(W) * H);
  out.semantic.ids.resize(static_cast<std::size_t>(W) * H);
  for (int r = 0; r < H; ++r) {
    const std::uint16_t* row = ids.ptr<std::uint16_t>(r);
    std::uint16_t* drow = out.depth.cm.data() + static_cast<std::size_t>(r) * W;
    std::uint8_t* srow = out.semantic.ids.data() + static_cast<std::size_t>(r) * W;
    for (int c = 0; c < W; ++c) {
      const FaceInfo& f = faces[row[c]];
      srow[c] = static_cast<std::uint8_t>(f.cls);
      if (row[c] == 0) {
        drow[c] = kDepthSky;
        continue;
      }
      const double den = f.a * (c + 0.5) + f.b * (r + 0.5) + f.c;
      const double z = den != 0 ? f.d / den : 1e9;
      const double cm = z * 100.0;
      drow[c] = (cm > 0 && cm < 65534.0) ? static_cast<std::uint16_t>(cm) : kDepthSky;
    }
  }
}

}  // namespace

RenderResult Renderer::render(const WorldMap& map, const WorldSnapshot& snap,
                              const PinholeCamera& cam, int skip_agent, bool with_maps,
                              std::uint64_t frame_seed) const {
  const int W = width_, H = height_;
  cv::Mat img(H, W, CV_8UC3);
  // Sky gradient.
  for (int r = 0; r < H; ++r) {
    const double t = static_cast<double>(r) / H;
    img.row(r).setTo(cv::Scalar(215 - 40 * (1 - t), 190 - 40 * (1 - t), 160 - 50 * (1 - t)));
  }
  cv::Mat ids(H, W, CV_16UC1, cv::Scalar(0));
  std::vector<FaceInfo> faces(1);  // 0 = sky
  Raster raster(cam, img, ids, faces);

  // Ground in map order.
  std::vector<V3> poly;
  for (const auto& g : map.ground) {
    poly.clear();
    for (const auto& p : g.pts) poly.push_back({p.x, p.y, g.z});
    raster.draw(poly, g.rgb, g.cls, -1, 1.0);
  }
  std::vector<detail::RoadUserModel> models;
  const auto boxes = scene_boxes(map, snap, skip_agent, style_, models);
  draw_boxes(raster, boxes, models, cam, poly);

  // Texture and sensor noise at per-frame offsets.
  std::mt19937_64 frng(frame_seed);
  auto roi = [&](const std::vector<std::uint8_t>& buf, int ox, int oy) {
    const cv::Mat full(H + pad_, W + pad_, CV_8UC3, const_cast<std::uint8_t*>(buf.data()));
    return full(cv::Rect(ox, oy, W, H));
  };
  {
    const int ox = std::uniform_int_distribution<int>(0, pad_ - 1)(frng),
              oy = std::uniform_int_distribution<int>(0, pad_ - 1)(frng);
    cv::add(img, roi(texture_pos_, ox, oy), img);
    cv::subtract(img, roi(texture_neg_, ox, oy), img);
    const int sx = std::uniform_int_distribution<int>(0, pad_ - 1)(frng),
              sy = std::uniform_int_distribution<int>(0, pad_ - 1)(frng);
    cv::add(img, roi(sensor_pos_, sx, sy), img);
    cv::subtract(img, roi(sensor_neg_, sx, sy), img);
  }

  RenderResult out;
  out.rgb.width = W;
  out.rgb.height = H;
  out.rgb.data.resize(static_cast<std::size_t>(W) * H * 3);
  cv::Mat rgb(H, W, CV_8UC3, out.rgb.data.data());
  cv::cvtColor(img, rgb, cv::COLOR_BGR2RGB);

  // Visibility per agent.
  out.visibility.resize(snap.agents.size());
  for (std::size_t i = 0; i < snap.agents.size(); ++i) out.visibility[i].id = snap.agents[i].id;
  count_visible_pixels(ids, faces, out.visibility);
  std::vector<int> model_of(snap.agents.size(), -1);
  for (const auto& b : boxes)
    if (b.model >= 0) model_of[static_cast<std::size_t>(b.instance)] = b.model;
  project_silhouettes(snap, cam, skip_agent, W, H, models, model_of, out.visibility);
  if (with_maps) fill_maps(ids, faces, out);
  return out;
}

}  // namespace seal::scenarios
