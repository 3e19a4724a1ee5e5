// One cooperative planning sample: what the V2X-Seq-SPD reader (spd.hpp) hands to training,
// seal-eval and the agents. One Sample per vehicle frame that has a full 5 s future.
//
// Frames and units:
// - "ego frame" = the vehicle LiDAR frame of DAIR-V2X projected on the ground plane: x forward,
//   y left [m], yaw counter-clockwise from +x [rad]. In data written by seal-gen its origin is
//   the rear-axle reference point of seal::geometry (the ego box centre is kEgoCentreOffset ahead).
// - All poses and boxes are in the ego frame at the sample's planning time (the vehicle frame).
// - Timestamps are microseconds (the SPD image_timestamp strings, parsed).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "seal/geometry/trajectory.hpp"

namespace seal::scenarios {

// Scenario labels (DESIGN.md): 0 normal, 1 snow, 2 fog.
enum class ScenarioLabel : int { kNormal = 0, kSnow = 1, kFog = 2 };

// Name used in results ("normal", "snow", "fog"); "unknown" for other values.
[[nodiscard]] const char* scenario_label_name(int label);

struct Sample {
  std::string sequence_id;       // vehicle_sequence of the SPD
  std::string vehicle_frame_id;  // SPD frame_id (vehicle side)
  std::string infra_frame_id;    // matched infrastructure frame; empty when unmatched
  std::int64_t vehicle_timestamp_us = 0;
  std::int64_t infra_timestamp_us = 0;  // 0 when unmatched
  std::filesystem::path vehicle_image;  // absolute path of the vehicle JPEG/PNG
  std::filesystem::path infra_image;    // absolute path; empty when unmatched
  int scenario_label = 0;               // ScenarioLabel as int
  std::string description;              // scene text from the vehicle's own knowledge
  std::string infra_description;        // what the roadside unit sees (its "descriptor")
  double ego_speed = 0.0;               // [m/s] at planning time
  double ego_accel = 0.0;               // [m/s^2] longitudinal
  double ego_yaw_rate = 0.0;            // [rad/s]
  // Image sizes the calibration gives (camera_intrinsic width / height); 0 when it does not
  // say. The decoders refuse an image whose header differs (image_io.hpp SourceSize).
  int vehicle_image_width = 0, vehicle_image_height = 0;
  int infra_image_width = 0, infra_image_height = 0;
  // Past poses at 0.5 s steps, oldest first, ending with the pose 0.5 s ago (the current pose
  // (0,0,0) is not included). Up to ReaderOptions::history_steps entries; fewer near the start
  // of a sequence that has no sidecar history.
  std::vector<seal::geometry::Pose2> history;
  // Ground-truth future poses at t = 0.5, 1.0, ... 5.0 s.
  std::array<seal::geometry::Pose2, seal::geometry::kNumWaypoints> future{};
  // Obstacle footprints at each future step (ground truth of vehicle AND infrastructure side,
  // merged by track id), ego frame at planning time.
  seal::geometry::FutureObstacles future_obstacles{};
  // Obstacle footprints now (both sides merged).
  std::vector<seal::geometry::Box2> obstacles_now;
  bool gt_collides =
      false;  // the ground-truth future itself overlaps an obstacle (vehicle/cyclist)
  // Relevant agents (within kRelevantRange of the ego, vehicles, cyclists, pedestrians) seen by
  // the infrastructure camera but not by the vehicle camera (from the camera labels).
  int infra_only_agents = 0;
  // Whom the expert yields to over the 5 s future (sidecar frame,
  // SidecarFrame::future_yield_hidden): 0 road users the vehicle camera sees now (or nobody), 1
  // someone neither camera sees now, 2 someone only the RSU camera sees now; -1 when the sidecar
  // does not store it.
  int future_yield_hidden = -1;
  // RSU camera boxes of the road users behind future_yield_hidden == 2 (the sidecar's
  // future_yield_hidden_ids, looked up in the matched infrastructure frame's camera labels), as
  // fractions of that image's width and height; empty when there are none.
  // infra_hazard_known: the sidecar names them and the frame's intrinsic gives the image size.
  struct ImageBox {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [0,1], x0 <= x1, y0 <= y1
  };
  std::vector<ImageBox> infra_hazard_boxes;
  bool infra_hazard_known = false;
  // Extras.
  std::string weather_preset;        // sidecar sequences.json; empty when absent
  std::string intention;             // "left" / "straight" / "right" when known (sidecar), else ""
  bool future_from_sidecar = false;  // future/future_obstacles came from seal/frames/<id>.json
};

// Range [m] around the ego within which an agent counts as relevant for infra_only_agents.
inline constexpr double kRelevantRange = 60.0;

}  // namespace seal::scenarios
