// Road users with body shape (road_user_models.hpp). Body frame: x forward, y left, z up [m],
// origin at the centre of the footprint on the ground.
#include "road_user_models.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "seal/geometry/box.hpp"

namespace seal::scenarios::detail {
namespace {

using seal::geometry::ObstacleClass;
using P2 = std::array<double, 2>;  // (x, z) of a side profile

constexpr Rgb kTyre{22, 22, 24}, kRim{150, 152, 158}, kGlass{58, 70, 84}, kUnder{30, 30, 33},
    kHeadlight{238, 236, 218}, kTaillight{190, 28, 26}, kGrille{34, 34, 38}, kPlate{222, 222, 212},
    kSkin{200, 160, 130}, kTrousers{45, 45, 55};

Rgb scaled(const Rgb& c, double f) {
  return {static_cast<std::uint8_t>(std::clamp(c[0] * f, 0.0, 255.0)),
          static_cast<std::uint8_t>(std::clamp(c[1] * f, 0.0, 255.0)),
          static_cast<std::uint8_t>(std::clamp(c[2] * f, 0.0, 255.0))};
}

// Builds faces in the body frame of one road user and places them in the local frame.
class Builder {
 public:
  explicit Builder(const AgentState& a) : c_(std::cos(a.yaw)), s_(std::sin(a.yaw)) {
    const double off = a.id == 0 ? seal::geometry::kEgoCentreOffset : 0.0;
    x_ = a.x + off * c_;
    y_ = a.y + off * s_;
  }

  V3 at(double x, double y, double z) const {
    return {x_ + x * c_ - y * s_, y_ + x * s_ + y * c_, z};
  }
  V3 dir(double x, double y, double z) const { return {x * c_ - y * s_, x * s_ + y * c_, z}; }

  // A profile (counter-clockwise in x-z, x right, z up) extruded over y in [y0, y1]. edge_rgb[i]
  // colours the face of the edge from profile[i] to profile[i + 1]; side_rgb both ends.
  void prism(const std::vector<P2>& profile, double y0, double y1, const Rgb& side_rgb,
             const std::vector<Rgb>& edge_rgb, int layer) {
    Part p;
    p.layer = layer;
    Face left{{}, dir(0, 1, 0), side_rgb}, right{{}, dir(0, -1, 0), side_rgb};
    double cx = 0, cz = 0;
    for (const auto& q : profile) {
      left.pts.push_back(at(q[0], y1, q[1]));
      right.pts.push_back(at(q[0], y0, q[1]));
      cx += q[0] / static_cast<double>(profile.size());
      cz += q[1] / static_cast<double>(profile.size());
    }
    p.faces.push_back(std::move(left));
    p.faces.push_back(std::move(right));
    for (std::size_t i = 0; i < profile.size(); ++i) {
      const P2& a = profile[i];
      const P2& b = profile[(i + 1) % profile.size()];
      const double dx = b[0] - a[0], dz = b[1] - a[1], n = std::hypot(dx, dz);
      if (n <= 0) continue;
      p.faces.push_back(
          {{at(a[0], y0, a[1]), at(b[0], y0, b[1]), at(b[0], y1, b[1]), at(a[0], y1, a[1])},
           dir(dz / n, 0, -dx / n),
           edge_rgb[std::min(i, edge_rgb.size() - 1)]});
    }
    p.centre = at(cx, (y0 + y1) / 2, cz);
    parts_.push_back(std::move(p));
  }

  void box(double x0, double x1, double y0, double y1, double z0, double z1, const Rgb& rgb,
           int layer) {
    prism({{x0, z0}, {x1, z0}, {x1, z1}, {x0, z1}}, y0, y1, rgb, {rgb}, layer);
  }

  // A decal on the side plane y = y (normal +y when y > 0, else -y): polygon of (x, z).
  void side_decal(const std::vector<P2>& pts, double y, const Rgb& rgb) {
    Face f{{}, dir(0, y > 0 ? 1 : -1, 0), rgb};
    for (const auto& q : pts) f.pts.push_back(at(q[0], y, q[1]));
    decals_.push_back(std::move(f));
  }
  // A decal on the plane x = x (normal +x when front, else -x): rectangle y0..y1, z0..z1.
  void end_decal(double x, bool front, double y0, double y1, double z0, double z1, const Rgb& rgb) {
    decals_.push_back({{at(x, y0, z0), at(x, y1, z0), at(x, y1, z1), at(x, y0, z1)},
                       dir(front ? 1 : -1, 0, 0),
                       rgb});
  }
  // Both sides' mirror decals: a pair of lights, a pair of windows.
  void end_decal_pair(double x, bool front, double y_in, double y_out, double z0, double z1,
                      const Rgb& rgb) {
    end_decal(x, front, y_in, y_out, z0, z1, rgb);
    end_decal(x, front, -y_out, -y_in, z0, z1, rgb);
  }

  // A wheel on both sides at x: tyre disc and rim, radius r, on the planes y = +-half_width.
  void wheels(double x, double r, double half_width) {
    for (const double side : {1.0, -1.0}) {
      std::vector<P2> tyre, rim;
      for (int k = 0; k < 12; ++k) {
        const double t = k * M_PI / 6;
        tyre.push_back({x + r * std::cos(t), r + r * std::sin(t)});
        rim.push_back({x + 0.58 * r * std::cos(t), r + 0.58 * r * std::sin(t)});
      }
      side_decal(tyre, side * (half_width + 0.02), kTyre);
      side_decal(rim, side * (half_width + 0.03), kRim);
    }
  }

  // The polygon shrunk towards its centroid by fx along x and fz along z.
  static std::vector<P2> inset(const std::vector<P2>& poly, double fx, double fz) {
    double cx = 0, cz = 0;
    for (const auto& p : poly) cx += p[0] / poly.size(), cz += p[1] / poly.size();
    std::vector<P2> out;
    for (const auto& p : poly) out.push_back({cx + fx * (p[0] - cx), cz + fz * (p[1] - cz)});
    return out;
  }

  // A dark contact shadow on the ground, margin m around the footprint (drawn first).
  void shadow(double hl, double hw, double m) {
    Part p;
    p.layer = -1;
    p.faces.push_back({{at(-hl - m, -hw - m, 0.02), at(hl + m, -hw - m, 0.02),
                        at(hl + m, hw + m, 0.02), at(-hl - m, hw + m, 0.02)},
                       {0, 0, 1},
                       {38, 38, 40},
                       true});
    p.centre = at(0, 0, 0);
    parts_.push_back(std::move(p));
  }

  RoadUserModel take() { return {std::move(parts_), std::move(decals_)}; }

 private:
  double c_, s_, x_ = 0, y_ = 0;
  std::vector<Part> parts_;
  std::vector<Face> decals_;
};

// Sedan / hatchback (car) or minivan (van): underbody, body with a sloped hood, glasshouse with
// windscreen, rear window and side windows split by a B pillar; wheels, lights, grille, plate.
void car(const AgentState& a, Builder& b) {
  const bool van = a.cls == ObstacleClass::kVan;
  const double L = a.length, W = a.width, H = a.height, hl = L / 2, hw = W / 2;
  const double zb = 0.28, bt = H * (van ? 0.5 : 0.56), r = van ? 0.35 : 0.32;
  b.box(-hl * 0.9, hl * 0.9, -hw * 0.85, hw * 0.85, 0.0, zb + 0.05, kUnder, 0);
  const Rgb body = a.rgb, top = scaled(a.rgb, 1.05);
  b.prism({{-hl, zb}, {hl, zb}, {hl, zb + 0.34}, {hl - 0.4, bt}, {-hl + 0.2, bt}, {-hl, bt - 0.15}},
          -hw, hw, body, {body, body, body, top, body, body}, 1);
  const double xf = van ? hl - 0.95 : hl - 0.3 * L;  // windscreen base
  const double roof_f = xf - (van ? 0.65 : 0.8), roof_r = van ? -hl + 0.08 : -hl + 0.26 * L;
  const double xr = van ? -hl + 0.05 : -hl + 0.4;  // rear window base
  const std::vector<P2> cabin{{xr, bt}, {xf, bt}, {roof_f, H}, {roof_r, H}};
  const double cw = hw * 0.9;
  b.prism(cabin, -cw, cw, body, {body, kGlass, top, kGlass}, 2);
  const auto window = Builder::inset(cabin, 0.86, 0.7);
  const double pillar_x = (roof_f + roof_r) / 2 + (van ? 0.4 : 0.0);
  for (const double y : {cw + 0.01, -cw - 0.01}) {
    b.side_decal(window, y, kGlass);
    b.side_decal(
        {{pillar_x - 0.06, bt}, {pillar_x + 0.06, bt}, {pillar_x + 0.06, H}, {pillar_x - 0.06, H}},
        y > 0 ? y + 0.005 : y - 0.005, body);
  }
  for (const double x : {hl - 0.8, -hl + 0.85}) b.wheels(x, r, hw);
  b.end_decal_pair(hl + 0.01, true, hw - 0.48, hw - 0.1, zb + 0.2, zb + 0.32, kHeadlight);
  b.end_decal(hl + 0.01, true, -0.36, 0.36, zb + 0.04, zb + 0.22, kGrille);
  b.end_decal(hl + 0.015, true, -0.22, 0.22, zb + 0.05, zb + 0.16, kPlate);
  const double rear_top = bt - 0.15;
  b.end_decal_pair(-hl - 0.01, false, hw - 0.45, hw - 0.08, rear_top - 0.2, rear_top - 0.05,
                   kTaillight);
  b.end_decal(-hl - 0.01, false, -0.22, 0.22, zb + 0.06, zb + 0.18, kPlate);
}

// Truck: chassis, cab with a raked windscreen over a body-coloured front, bumper, grille and
// lights, side window and door line; a cargo box with its floor frame, rear doors and lights;
// three axles.
void truck(const AgentState& a, Builder& b) {
  const double L = a.length, W = a.width, H = a.height, hl = L / 2, hw = W / 2;
  const double cab_l = 2.2, ch = std::min(H * 0.82, 3.0), x0 = hl - cab_l;
  b.box(-hl * 0.95, hl * 0.95, -hw * 0.8, hw * 0.8, 0.35, 1.0, kUnder, 0);
  const double ws = ch * 0.58;  // windscreen base
  const std::vector<P2> cab{{x0, 0.6}, {hl, 0.6}, {hl, ws}, {hl - 0.25, ch}, {x0, ch}};
  b.prism(cab, -hw, hw, a.rgb, {a.rgb, a.rgb, kGlass, scaled(a.rgb, 1.05), a.rgb}, 1);
  const Rgb cargo{205, 205, 198}, frame{70, 70, 74};
  const double xb = x0 - 0.12;
  b.box(-hl, xb, -hw, hw, 1.0, H, cargo, 1);
  for (const double y : {hw + 0.01, -hw - 0.01}) {
    b.side_decal({{x0 + 0.3, ws}, {hl - 0.3, ws}, {hl - 0.4, ch * 0.92}, {x0 + 0.3, ch * 0.92}}, y,
                 kGlass);
    b.side_decal(
        {{x0 + 0.25, 0.65}, {x0 + 0.3, 0.65}, {x0 + 0.3, ch * 0.92}, {x0 + 0.25, ch * 0.92}},
        y > 0 ? y + 0.005 : y - 0.005, scaled(a.rgb, 0.6));  // door line
    b.side_decal({{-hl, 1.0}, {xb, 1.0}, {xb, 1.18}, {-hl, 1.18}}, y, frame);
  }
  b.end_decal(hl + 0.01, true, -hw, hw, 0.6, 0.85, frame);  // bumper
  b.end_decal(hl + 0.015, true, -0.55, 0.55, 0.95, ws - 0.15, kGrille);
  b.end_decal_pair(hl + 0.01, true, hw - 0.42, hw - 0.08, 0.95, 1.12, kHeadlight);
  b.end_decal(-hl - 0.01, false, -0.03, 0.03, 1.2, H - 0.1, frame);  // rear door gap
  b.end_decal(-hl - 0.01, false, -hw, hw, 1.0, 1.18, frame);
  b.end_decal_pair(-hl - 0.015, false, hw - 0.35, hw - 0.08, 1.25, 1.45, kTaillight);
  for (const double x : {hl - 1.1, -hl + 2.6, -hl + 1.3}) b.wheels(x, 0.52, hw);
}

// Bus: one body with a light roof, a window band split by pillars, a door, a large windscreen
// over a dark bumper, a destination sign, lights, two axles.
void bus(const AgentState& a, Builder& b) {
  const double L = a.length, W = a.width, H = a.height, hl = L / 2, hw = W / 2;
  b.box(-hl * 0.95, hl * 0.95, -hw * 0.85, hw * 0.85, 0.0, 0.4, kUnder, 0);
  const Rgb roof{228, 228, 224}, bumper{45, 45, 48};
  b.prism({{-hl, 0.35}, {hl, 0.35}, {hl, H - 0.25}, {hl - 0.15, H}, {-hl, H}}, -hw, hw, a.rgb,
          {a.rgb, a.rgb, a.rgb, roof, roof}, 1);
  const double z0 = 1.15, z1 = H - 0.35;
  for (const double y : {hw + 0.01, -hw - 0.01}) {
    const double y2 = y > 0 ? y + 0.005 : y - 0.005;
    b.side_decal({{-hl + 0.4, z0}, {hl - 0.3, z0}, {hl - 0.3, z1}, {-hl + 0.4, z1}}, y, kGlass);
    for (double x = -hl + 1.7; x < hl - 1.0; x += 1.5)
      b.side_decal({{x, z0}, {x + 0.1, z0}, {x + 0.1, z1}, {x, z1}}, y2, a.rgb);
    b.side_decal({{-hl, 0.35}, {hl, 0.35}, {hl, 0.55}, {-hl, 0.55}}, y2, bumper);  // skirt
  }
  b.side_decal({{hl - 1.35, 0.55}, {hl - 0.35, 0.55}, {hl - 0.35, z0}, {hl - 1.35, z0}},
               -hw - 0.015, kGlass);  // front door, kerb side
  b.end_decal(hl + 0.01, true, -hw + 0.08, hw - 0.08, 1.0, H - 0.5, kGlass);
  b.end_decal(hl + 0.01, true, -hw + 0.2, hw - 0.2, H - 0.45, H - 0.15, {30, 30, 30});
  b.end_decal(hl + 0.015, true, -hw * 0.6, hw * 0.6, H - 0.4, H - 0.22, {235, 150, 40});
  b.end_decal(hl + 0.01, true, -hw, hw, 0.35, 0.6, bumper);
  b.end_decal_pair(hl + 0.015, true, hw - 0.45, hw - 0.12, 0.65, 0.85, kHeadlight);
  b.end_decal(-hl - 0.01, false, -hw + 0.3, hw - 0.3, 1.6, H - 0.5, kGlass);
  b.end_decal(-hl - 0.01, false, -hw, hw, 0.35, 0.6, bumper);
  b.end_decal_pair(-hl - 0.015, false, hw - 0.35, hw - 0.12, 0.7, 1.2, kTaillight);
  for (const double x : {hl - 2.4, -hl + 2.8}) b.wheels(x, 0.5, hw);
}

// Cyclist: two wheels and a frame, legs, a torso leaning forward, head.
void cyclist(const AgentState& a, Builder& b) {
  const double H = a.height;
  const double s = H / 1.75;  // rider scale
  b.box(-0.5, 0.5, -0.03, 0.03, 0.38, 0.72, scaled(a.rgb, 0.8), 1);
  b.box(-0.12, 0.14, -0.16, 0.16, 0.5, 0.98 * s, kTrousers, 1);
  b.prism({{-0.22, 0.95 * s}, {0.12, 0.95 * s}, {0.36, 1.42 * s}, {0.08, 1.52 * s}}, -0.2, 0.2,
          a.rgb, {a.rgb}, 2);
  b.box(0.18, 0.4, -0.11, 0.11, 1.48 * s, H, kSkin, 2);
  for (const double x : {0.55, -0.55}) {
    std::vector<P2> tyre, hub;
    for (int k = 0; k < 12; ++k) {
      const double t = k * M_PI / 6;
      tyre.push_back({x + 0.34 * std::cos(t), 0.34 + 0.34 * std::sin(t)});
      hub.push_back({x + 0.26 * std::cos(t), 0.34 + 0.26 * std::sin(t)});
    }
    for (const double y : {0.04, -0.04}) {
      b.side_decal(tyre, y, kTyre);
      b.side_decal(hub, y > 0 ? y + 0.005 : y - 0.005, {120, 122, 128});
    }
  }
}

}  // namespace

RoadUserModel road_user_model(const AgentState& a) {
  Builder b(a);
  if (a.cls != ObstacleClass::kPedestrian) b.shadow(a.length / 2, a.width / 2, 0.25);
  switch (a.cls) {
    case ObstacleClass::kCar:
    case ObstacleClass::kVan: car(a, b); break;
    case ObstacleClass::kTruck: truck(a, b); break;
    case ObstacleClass::kBus: bus(a, b); break;
    case ObstacleClass::kCyclist: cyclist(a, b); break;
    case ObstacleClass::kPedestrian: break;
  }
  return b.take();
}

}  // namespace seal::scenarios::detail
