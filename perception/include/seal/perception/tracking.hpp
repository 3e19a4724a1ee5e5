// RSU perception after the detector: image detections to ground-plane positions through the
// camera's calibration, and tracks of them (nearest-neighbour association within a gate, a
// constant-velocity Kalman filter per track). Plain C++ (docs/perception.md, "Tracking").
#pragma once

#include <array>
#include <optional>
#include <vector>

namespace seal::perception {

// A pinhole camera over a flat ground: intrinsics K (row-major 3x3, pixels) and the camera's pose
// in the world (x_world = R * x_camera + t; camera axes x right, y down, z forward, as in SPD
// calibrations), ground plane z_world = ground_z.
struct GroundCamera {
  std::array<double, 9> K{};
  std::array<double, 9> R{};  // row-major camera -> world rotation
  std::array<double, 3> t{};  // camera centre in the world [m]
  double ground_z = 0.0;      // [m]
};

// Where the ray through pixel (u, v) meets the ground, as world (x, y) [m]; nullopt when the ray
// does not point below the horizon (parallel or upwards) or the camera is below the ground.
[[nodiscard]] std::optional<std::array<double, 2>> ground_point(const GroundCamera& camera,
                                                                double u, double v);

// One detection on the ground at time t_s.
struct Measurement {
  int class_id = 0;         // the detector's class (COCO index)
  float score = 0.0f;       // the detector's confidence
  double x = 0.0, y = 0.0;  // [m] world ground position (ground_point of the box's bottom centre)
};

struct TrackerOptions {
  double gate_m = 3.0;                // a measurement further from a track's prediction is not it
  double measurement_sigma_m = 0.5;   // position noise of a measurement (1 sigma)
  double accel_sigma = 2.0;           // [m/s^2] white-noise acceleration of the motion model
  double initial_speed_sigma = 10.0;  // [m/s] velocity uncertainty of a new track
  int confirm_hits = 2;               // measurements before a track is reported confirmed
  double max_coast_s = 1.0;           // a track without measurement this long is dropped
  double heading_min_speed = 0.5;     // [m/s] below this the heading is kept, not re-estimated
};

struct Track {
  int id = 0;  // unique per Tracker, from 1
  int class_id = 0;
  double x = 0.0, y = 0.0;    // [m] filtered position at t_s
  double vx = 0.0, vy = 0.0;  // [m/s]
  double heading = 0.0;       // [rad] of the velocity (kept while slower than heading_min_speed)
  float confidence = 0.0f;    // score of its last measurement
  double t_s = 0.0;           // time of the state
  double last_measured_s = 0.0;
  int hits = 0;  // measurements associated so far
  bool confirmed = false;
  std::array<double, 16> P{};  // row-major covariance of (x, y, vx, vy)
};

// Tracks of one camera's measurements, frame by frame in time order.
class Tracker {
 public:
  explicit Tracker(TrackerOptions options = {}) : options_(options) {}

  // Predicts every track to t_s, associates `measurements` (same class, nearest first, within the
  // gate; each measurement and track used once), updates the associated tracks, starts a track
  // for each measurement left, drops tracks not measured for max_coast_s. Returns the tracks
  // after the update. Throws std::invalid_argument when t_s is before the previous frame.
  const std::vector<Track>& update(double t_s, const std::vector<Measurement>& measurements);

  [[nodiscard]] const std::vector<Track>& tracks() const { return tracks_; }

 private:
  void predict(Track& track, double t_s) const;
  void correct(Track& track, const Measurement& m) const;
  [[nodiscard]] Track start(double t_s, const Measurement& m);

  TrackerOptions options_;
  std::vector<Track> tracks_;
  int next_id_ = 1;
  std::optional<double> last_t_s_;
};

}  // namespace seal::perception
