// Camera geometry: a known 3D point through both cameras against hand computation; depth map.
#include "seal/scenarios/renderer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <utility>

namespace seal::scenarios {
namespace {

TEST(Camera, VehicleCameraProjectsKnownPoint) {
  // Ego at the origin heading +x. Camera at (1.5, 0, 1.6), pitched down 0.03 rad.
  // Point 20 m ahead of the camera, 2 m to the left, on the ground: (21.5, 2, 0).
  const PinholeCamera cam = vehicle_camera(0, 0, 0, 1920, 1080);
  const auto p = cam.project({21.5, 2.0, 0.0});
  ASSERT_TRUE(p);
  // Hand computation: camera axes right=(0,-1,0), forward=(cos a,0,-sin a), down=(-sin a,0,-cos a).
  const double a = kVehicleCamPitch;
  const double dx = 20.0, dy = 2.0, dz = -1.6;
  const double xc = -dy;
  const double yc = -std::sin(a) * dx - std::cos(a) * dz;
  const double zc = std::cos(a) * dx - std::sin(a) * dz;
  EXPECT_NEAR((*p)[0], 2180.0 * xc / zc + 960.0, 1e-9);
  EXPECT_NEAR((*p)[1], 2180.0 * yc / zc + 540.0, 1e-9);
  EXPECT_NEAR((*p)[2], zc, 1e-12);
  // Numbers: zc = 20*cos(0.03) + 1.6*sin(0.03) = 20.039, u = 960 - 2180*2/20.039 = 742.42.
  EXPECT_NEAR((*p)[0], 742.42, 0.01);
  EXPECT_GT((*p)[1], 540.0);
  // Behind the camera -> nullopt. Scaled resolution scales pixels.
  EXPECT_FALSE(cam.project({-5.0, 0.0, 1.0}));
  const auto q = vehicle_camera(0, 0, 0, 640, 360).project({21.5, 2.0, 0.0});
  EXPECT_NEAR((*q)[0], (*p)[0] / 3.0, 1e-9);
  EXPECT_NEAR((*q)[1], (*p)[1] / 3.0, 1e-9);
}

TEST(Camera, InfraCameraProjectsKnownPoint) {
  WorldMap m;
  m.infra_position = {10.0, -10.0, 7.0};
  m.infra_yaw = M_PI / 2;  // looking along +y
  m.infra_pitch = 0.0;
  const PinholeCamera cam = infra_camera(m, 1920, 1080);
  // A point 30 m in front (+y), 3 m to the right (+x), 7 m below the camera (ground).
  const auto p = cam.project({13.0, 20.0, 0.0});
  ASSERT_TRUE(p);
  EXPECT_NEAR((*p)[0], 960.0 + 2180.0 * 3.0 / 30.0, 1e-9);
  EXPECT_NEAR((*p)[1], 540.0 + 2180.0 * 7.0 / 30.0, 1e-9);
  EXPECT_NEAR((*p)[2], 30.0, 1e-12);
}

// A world with the ego alone on the road.
WorldConfig empty_world() {
  WorldConfig c;
  c.vehicles = 0;
  c.cyclists = 0;
  c.pedestrians = 0;
  c.occluders = 0;
  return c;
}

TEST(Renderer, DepthOfGroundPixelMatchesGeometry) {
  World w(empty_world(), 3);
  const Renderer r(320, 180, 1);
  const auto snap = w.snapshot();
  const auto& ego = snap.agents[0];
  const PinholeCamera cam = vehicle_camera(ego.x, ego.y, ego.yaw, 320, 180);
  const RenderResult out = r.render(w.map(), snap, cam, 0, true, 7);
  ASSERT_EQ(out.depth.cm.size(), 320u * 180u);
  // Bottom-centre pixel sees flat road: depth along the optical axis from the ray/ground hit.
  const int u = 160, v = 170;
  const double yn = (v + 0.5 - cam.cy) / cam.fy;
  const double a = kVehicleCamPitch;
  // Ray in ego axes: forward*1 + right*xn + down*yn; z component (up) must reach -1.6.
  const double up = -std::sin(a) * 1.0 + (-std::cos(a)) * yn;
  const double z = kVehicleCamZ / -up;
  EXPECT_NEAR(out.depth.cm[static_cast<std::size_t>(v) * 320 + u] / 100.0, z, 0.02);
  EXPECT_EQ(out.semantic.ids[static_cast<std::size_t>(v) * 320 + u],
            static_cast<std::uint8_t>(SemanticClass::kRoad));
  // Sky pixels carry the sky code; every other pixel a finite depth.
  int sky = 0;
  for (std::size_t i = 0; i < out.depth.cm.size(); ++i) {
    const bool is_sky = out.semantic.ids[i] == static_cast<std::uint8_t>(SemanticClass::kSky);
    sky += is_sky;
    if (is_sky) {
      EXPECT_EQ(out.depth.cm[i], kDepthSky);
    }
  }
  EXPECT_GT(sky, 0);
}

// One dark-red car crossing 12 m ahead of the ego's camera, its left side to the camera, drawn
// in both styles on the same road with the same noise.
struct CrossingCar {
  World world{empty_world(), 3};
  WorldSnapshot snap = world.snapshot();
  PinholeCamera cam;
  AgentState car{};
  CrossingCar() {
    const auto& ego = snap.agents[0];
    cam = vehicle_camera(ego.x, ego.y, ego.yaw, 640, 360);
    car.id = 7;
    car.cls = seal::geometry::ObstacleClass::kCar;
    car.length = 4.5, car.width = 1.8, car.height = 1.5;
    const double ahead = kVehicleCamX + 12.0;
    car.x = ego.x + ahead * std::cos(ego.yaw);
    car.y = ego.y + ahead * std::sin(ego.yaw);
    car.yaw = ego.yaw + M_PI / 2;
    car.active = true;
    car.rgb = {150, 20, 20};
    snap.agents.push_back(car);
  }
  // The pixel of a point in the car's body frame (x forward, y left, z up).
  std::pair<int, int> pixel(double x, double y, double z) const {
    const double c = std::cos(car.yaw), s = std::sin(car.yaw);
    const auto p = cam.project({car.x + x * c - y * s, car.y + x * s + y * c, z});
    EXPECT_TRUE(p);
    return {static_cast<int>((*p)[0]), static_cast<int>((*p)[1])};
  }
  RenderResult render(RoadUserStyle style) const {
    return Renderer(640, 360, 1, style).render(world.map(), snap, cam, 0, true, 7);
  }
};

const std::uint8_t* rgb_at(const RenderResult& r, std::pair<int, int> px) {
  return &r.rgb.data[(static_cast<std::size_t>(px.second) * r.rgb.width + px.first) * 3];
}
std::uint8_t class_at(const RenderResult& r, std::pair<int, int> px) {
  return r.semantic.ids[static_cast<std::size_t>(px.second) * r.semantic.width + px.first];
}

TEST(Renderer, DetailedCarsHaveWheelsAndAShadowOutsideTheirLabel) {
  const CrossingCar s;
  const RenderResult boxes = s.render(RoadUserStyle::kBoxes);
  const RenderResult detailed = s.render(RoadUserStyle::kDetailed);
  const auto car = static_cast<std::uint8_t>(SemanticClass::kCar);
  // Front wheel centre on the near side: a grey rim in the detailed style, red body in boxes.
  const auto wheel = s.pixel(2.25 - 0.8, 0.93, 0.32);
  ASSERT_EQ(class_at(detailed, wheel), car);
  ASSERT_EQ(class_at(boxes, wheel), car);
  const std::uint8_t* d = rgb_at(detailed, wheel);
  const std::uint8_t* b = rgb_at(boxes, wheel);
  EXPECT_LT(std::abs(d[0] - d[2]), 30) << +d[0] << " " << +d[1] << " " << +d[2];
  EXPECT_GT(d[1], 70);
  EXPECT_GT(b[0] - b[2], 60) << +b[0] << " " << +b[2];
  // The contact shadow 0.15 m in front of the car's side: road, darker than without it.
  const auto ground = s.pixel(0.0, 0.9 + 0.15, 0.0);
  EXPECT_EQ(class_at(detailed, ground), static_cast<std::uint8_t>(SemanticClass::kRoad));
  const auto lum = [](const std::uint8_t* p) { return p[0] + p[1] + p[2]; };
  EXPECT_LT(lum(rgb_at(detailed, ground)) + 60, lum(rgb_at(boxes, ground)));
  // The label box is the car's pixels only: the bounding box of the car class, shadow excluded.
  const AgentVisibility& v = detailed.visibility.back();
  ASSERT_GT(v.pixels, 500);
  int x0 = 9999, y0 = 9999, x1 = -1, y1 = -1, n = 0;
  for (int r = 0; r < 360; ++r)
    for (int c = 0; c < 640; ++c)
      if (detailed.semantic.ids[static_cast<std::size_t>(r) * 640 + c] == car)
        x0 = std::min(x0, c), y0 = std::min(y0, r), x1 = std::max(x1, c), y1 = std::max(y1, r), ++n;
  EXPECT_EQ(v.pixels, n);
  const std::array<int, 4> label{v.xmin, v.ymin, v.xmax, v.ymax}, pixels{x0, y0, x1, y1};
  EXPECT_EQ(label, pixels);
  EXPECT_LT(v.ymax, ground.second);
  // Unoccluded, the car covers most of the hull of its own model (seal-gen's occluded_state 0
  // needs > 0.9). The box style divides by its bounding box hull: 0.81 for this car.
  EXPECT_GT(v.pixels / v.projected_pixels, 0.9) << v.pixels << " / " << v.projected_pixels;
}

}  // namespace
}  // namespace seal::scenarios
