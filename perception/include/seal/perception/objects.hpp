// From detections to tracked road users on the ground, and tracks scored against ground truth.
// Plain C++ (docs/perception.md, "Tracking").
#pragma once

#include <map>
#include <string>
#include <vector>

#include "seal/perception/detector.hpp"
#include "seal/perception/evaluation.hpp"
#include "seal/perception/tracking.hpp"

namespace seal::perception {

// Drops a detection that overlaps a better one of the same kind at IoU >= iou: COCO often scores
// one car as both car and truck. Road users of kind other are dropped. Best first.
[[nodiscard]] std::vector<Detection> suppress_duplicates(const std::vector<Detection>& detections,
                                                         double iou = 0.5);

// The class a measurement and its track carry: one per kind (2 vehicle, 0 pedestrian, 1 cyclist),
// so that a car seen as a truck in the next frame stays one track.
[[nodiscard]] int track_class(RoadUserKind kind);
[[nodiscard]] RoadUserKind kind_of_track_class(int track_class);

// How far beyond the bottom centre of its box a road user's centre lies along the camera's view
// [m]: the box foot is its near edge. Vehicle 2.0 (fitted on seal-gen worlds seen from the pole,
// docs/perception.md), pedestrian 0.15, cyclist 0.4.
[[nodiscard]] double half_depth_m(RoadUserKind kind);

// Each detection's ground position: its box's bottom centre through the camera onto the ground,
// moved away from the camera by half_depth_m. Detections whose ray misses the ground are left out.
[[nodiscard]] std::vector<Measurement> measurements(const std::vector<Detection>& detections,
                                                    const GroundCamera& camera);

// A labelled road user at one frame, on the ground.
struct TruthObject {
  std::string id;  // track id, stable over frames
  RoadUserKind kind = RoadUserKind::kOther;
  double x = 0.0, y = 0.0;  // [m] world centre
  double range_m = 0.0;     // from the sensor
  bool scored = false;      // counts for recall (e.g. taller than 32 px in the image)
};

// Confirmed tracks against truth, frame by frame: each track takes the nearest unmatched truth
// object of its kind within `gate_m`. Position error per range bin; velocity error against the
// truth's own displacement since its previous frame (tracks with >= 5 measurements); recall of
// scored objects; false tracks. Position errors are kept per distance_bin and under "<60" for
// everything within 60 m.
class TrackScore {
 public:
  explicit TrackScore(double gate_m = 3.0) : gate_m_(gate_m) {}
  // A new sequence: forgets the truth's previous positions.
  void start_sequence() { previous_.clear(); }
  void add_frame(double t_s, const std::vector<Track>& tracks,
                 const std::vector<TruthObject>& truth);

  [[nodiscard]] const std::map<std::string, std::vector<double>>& position_errors() const {
    return position_errors_;
  }
  [[nodiscard]] const std::vector<double>& speed_errors() const { return speed_errors_; }
  [[nodiscard]] const Proportion& recall() const { return recall_; }
  [[nodiscard]] long long false_tracks() const { return false_tracks_; }
  [[nodiscard]] long long confirmed_tracks() const { return confirmed_; }

 private:
  struct Seen {
    double t_s, x, y;
  };
  double gate_m_;
  std::map<std::string, Seen> previous_;
  std::map<std::string, std::vector<double>> position_errors_;  // by distance_bin
  std::vector<double> speed_errors_;                            // |v_track - v_truth| [m/s]
  Proportion recall_;
  long long false_tracks_ = 0, confirmed_ = 0;
};

// The q-quantile (0..1) of `values` by nearest rank; NaN when empty.
[[nodiscard]] double quantile(std::vector<double> values, double q);

}  // namespace seal::perception
