// Dual-view renderer: vehicle front camera and pole-mounted infrastructure camera.
//
// Pinhole cameras (no distortion), DAIR-V2X-like intrinsics (fx = fy = 2180 px, principal point
// at the image centre, at 1920x1080; scaled linearly for other sizes). Camera frame: x right,
// y down, z forward (OpenCV). Rasterisation: painter's algorithm — ground polygons in map order,
// then boxes (buildings, poles, signal heads, agents) far to near by centre distance, each face
// filled with cv::fillConvexPoly after near-plane clipping; per-face Lambert shading; building
// windows; a per-pixel face-id buffer gives exact per-pixel depth (plane equation of the face)
// and semantic / instance masks. Texture and sensor noise come from noise fields precomputed
// once per Renderer and sampled at a per-frame random offset.
// Renderer::render is const and thread-safe (both views render in parallel).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "seal/scenarios/image_io.hpp"
#include "seal/scenarios/spd.hpp"
#include "seal/scenarios/world.hpp"

namespace seal::scenarios {

// Reference resolution of the intrinsics.
inline constexpr int kRefWidth = 1920;
inline constexpr int kRefHeight = 1080;
inline constexpr double kRefFocal = 2180.0;  // [px] at 1920x1080
// Vehicle camera mounting in the ego frame (rear-axle reference): x forward, z up [m], pitch down.
inline constexpr double kVehicleCamX = 1.5;
inline constexpr double kVehicleCamZ = 1.6;
inline constexpr double kVehicleCamPitch = 0.03;  // [rad]
// Vehicle LiDAR height above the ground (the novatel/LiDAR frame origin) [m].
inline constexpr double kLidarHeight = 1.9;

struct PinholeCamera {
  double fx = kRefFocal, fy = kRefFocal, cx = kRefWidth / 2.0, cy = kRefHeight / 2.0;
  int width = kRefWidth, height = kRefHeight;
  RigidTransform local_to_camera;  // simulation local frame -> camera frame

  // Pixel (u, v) and depth z [m] of a local-frame point; nullopt when behind the camera
  // (z <= 0.05 m). Points outside the image are returned too.
  [[nodiscard]] std::optional<std::array<double, 3>> project(
      const std::array<double, 3>& p_local) const;
  [[nodiscard]] CameraIntrinsic intrinsic() const;
};

// Rotation (rows: right, down, forward) of a camera looking along yaw, tilted down by pitch.
[[nodiscard]] RigidTransform camera_pose_to_transform(const std::array<double, 3>& position,
                                                      double yaw, double pitch);
[[nodiscard]] PinholeCamera vehicle_camera(double ego_x, double ego_y, double ego_yaw, int width,
                                           int height);
[[nodiscard]] PinholeCamera infra_camera(const WorldMap& map, int width, int height);

struct AgentVisibility {
  int id = 0;
  int pixels = 0;               // visible pixels of the agent
  double projected_pixels = 0;  // silhouette area inside the image without occlusion
  int xmin = 0, ymin = 0, xmax = -1, ymax = -1;             // bbox of visible pixels
  bool truncated = false;                                   // silhouette crosses the image border
  [[nodiscard]] bool visible(int width, int height) const;  // pixels >= max(12, W*H/10000)
};

struct RenderResult {
  RgbImage rgb;
  DepthMap depth;                           // filled when with_maps
  SemanticMap semantic;                     // filled when with_maps
  std::vector<AgentVisibility> visibility;  // one per agent of the snapshot (same order)
};

// How road users are drawn. kBoxes: each a few coloured boxes (what the shipped planner was
// trained on). kDetailed: body shape a detector trained on photographs recognises: hood, cabin
// and glasshouse with windscreen and side windows, wheels, lights, grille, plate; truck cab and
// cargo box; bus window band and door; cyclist on a bicycle (docs/world.md, "Road users").
// Pedestrians are the same in both.
enum class RoadUserStyle { kBoxes, kDetailed };

class Renderer {
 public:
  // Precomputes noise/texture fields for width x height; seed makes them deterministic.
  Renderer(int width, int height, std::uint64_t seed, RoadUserStyle style = RoadUserStyle::kBoxes);

  // Renders one view. skip_agent: agent id not drawn (the ego in its own camera), -1 none.
  [[nodiscard]] RenderResult render(const WorldMap& map, const WorldSnapshot& snap,
                                    const PinholeCamera& cam, int skip_agent, bool with_maps,
                                    std::uint64_t frame_seed) const;
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] RoadUserStyle style() const { return style_; }

 private:
  int width_, height_;
  RoadUserStyle style_;
  std::vector<std::uint8_t> texture_pos_, texture_neg_;  // (W+pad)x(H+pad)x3 noise, split by sign
  std::vector<std::uint8_t> sensor_pos_, sensor_neg_;
  int pad_ = 64;
};

}  // namespace seal::scenarios
