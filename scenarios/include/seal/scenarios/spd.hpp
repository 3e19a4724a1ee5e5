// DAIR-V2X V2X-Seq-SPD folders: records, reader (-> Sample), writer (create / append), checker.
//
// SPD layout (field names as in the released dataset):
//   <root>/cooperative/data_info.json      [{vehicle_frame, infrastructure_frame, vehicle_sequence,
//                                            infrastructure_sequence,
//                                            system_error_offset{delta_x, delta_y}}]
//   <root>/vehicle-side/data_info.json      [{frame_id, sequence_id, image_path, pointcloud_path,
//        calib_camera_intrinsic_path, calib_lidar_to_camera_path, calib_lidar_to_novatel_path,
//        calib_novatel_to_world_path, label_camera_std_path, label_lidar_std_path,
//        image_timestamp, pointcloud_timestamp (microsecond strings), intersection_loc, ...}]
//   <root>/vehicle-side/{image,calib/{camera_intrinsic,lidar_to_camera,lidar_to_novatel,
//        novatel_to_world},label/{camera,lidar}}/<frame_id>.{jpg,json}
//   <root>/infrastructure-side/data_info.json  same, with calib_virtuallidar_to_camera_path,
//        calib_virtuallidar_to_world_path; label/{camera,virtuallidar}
//   calib JSON: camera_intrinsic {cam_K[9], cam_D[5], (height, width)}; transforms
//        {rotation[[3x3]], translation[[x],[y],[z]]}; lidar_to_novatel wraps it in "transform".
//   label JSON: [{type, track_id, truncated_state, occluded_state, alpha, 2d_box{xmin,ymin,xmax,
//        ymax}, 3d_dimensions{h,w,l}, 3d_location{x,y,z}, rotation}] in the LiDAR (vehicle) or
//        virtual-LiDAR (infrastructure) frame; rotation = yaw about z [rad].
//   Numbers may be JSON numbers or numeric strings (both occur in DAIR-V2X releases).
//   Pairing: a vehicle frame's infrastructure frame is the one its cooperative entry lists
//   (timestamps only give the age); a pair whose timestamps differ by more than
//   ReaderOptions::pair_tolerance_ms is contradicted (not used, reported). Only a vehicle
//   sequence no entry lists is matched by nearest timestamp (match_tolerance_ms).
//   system_error_offset: added in the vehicle LiDAR frame after the full infrastructure-to-
//   vehicle transform, as the SPD devkit does (point_cloud_i2v_spd.py): a virtual-LiDAR point p
//   is inv(V) I p + (delta_x, delta_y, 0) in the paired vehicle frame's LiDAR frame (V, I: the
//   LiDAR-to-world poses of the two frames). (DAIR-V2X-C's relative_error instead shifts the
//   virtuallidar-to-world translation; docs/world.md.)
//   Order: a side's frames are ordered by frame id within a sequence; a frame whose timestamp
//   is not after the previous kept frame's goes backwards: the reader drops it and splits the
//   sequence there (no sample, future, history or speed spans it), and reports it.
//   Official splits: cooperative-split-data-spd.json {"batch_split": {"train"|"val"|"test"|
//   "test_A": [sequence ids]}, "vehicle_split": {...: [frame ids]}, ...}; read_split gives a
//   split's sequence ids (batch_split) for ReaderOptions::sequences.
//
// Project sidecar (optional for the reader; a real DAIR-V2X folder has none):
//   <root>/seal/sequences.json  {"sequences": {"<vehicle_sequence>": {"scenario_label": 0|1|2,
//        "source_sequence": "<id it was derived from (a weather copy's original, a hazard
//        twin's original: seal-gen --hazard-twins), or itself>", "weather_preset": "" | name,
//        "layout": "4way"|"tjunction"|"straight", "intention": "left"|"straight"|"right"}}}
//   <root>/seal/frames/<vehicle_frame_id>.json   SidecarFrame: descriptions, ego speed/accel/yaw
//        rate, history, future (10 poses, ego frame), future_obstacles (10 lists of boxes),
//        infra_only_agents, future_yield_hidden (0|1|2) and future_yield_hidden_ids (track
//        ids of the road users behind class 2; the RSU camera labels' track_id).
//        seal-gen writes one for EVERY vehicle frame, so every rendered frame yields a sample
//        (the world is simulated 5 s beyond the last recorded frame).
//   <root>/seal/infra_frames/<infra_frame_id>.json  {"description": "..."} (RSU descriptor text;
//        read for every paired frame when present, a malformed one is an SpdError)
//   <root>/seal/depth/{vehicle,infrastructure}/<frame_id>.png   uint16 PNG, depth along the
//        optical axis in centimetres, 65535 = sky / beyond 655.34 m. Same size as the image.
//   <root>/seal/semantic/{vehicle,infrastructure}/<frame_id>.png uint8 PNG of SemanticClass ids.
// A weather tool appends a derived sequence with SpdWriter(root, kAppend): read a frame with
// SpdReader::read_frame, give it writer.next_frame_id()/next_sequence_id(), replace the image
// bytes, add_frame(); copy the SidecarFrame (read_sidecar_frame) with the new id; add the
// cooperative pairs; set_sequence(label 1/2, source_sequence, preset); finish().
//
// Errors: malformed input throws SpdError naming the file and the field. Reading is
// single-threaded per object; SpdWriter methods are thread-safe.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "seal/geometry/trajectory.hpp"
#include "seal/scenarios/image_io.hpp"
#include "seal/scenarios/sample.hpp"

namespace seal::scenarios {

// Bad dataset content: which file, which field, what is wrong.
class SpdError : public std::runtime_error {
 public:
  SpdError(std::filesystem::path file, std::string field, const std::string& message);
  [[nodiscard]] const std::filesystem::path& file() const { return file_; }
  [[nodiscard]] const std::string& field() const { return field_; }

 private:
  std::filesystem::path file_;
  std::string field_;
};

enum class Side { kVehicle, kInfrastructure };
[[nodiscard]] const char* side_folder(Side side);  // "vehicle-side" / "infrastructure-side"
[[nodiscard]] const char* side_short(Side side);   // "vehicle" / "infrastructure" (sidecar)

// Rigid transform y = R x + t; R row-major.
struct RigidTransform {
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::array<double, 3> translation{0, 0, 0};

  [[nodiscard]] std::array<double, 3> apply(const std::array<double, 3>& p) const;
  // (this * other)(x) = this(other(x)).
  [[nodiscard]] RigidTransform compose(const RigidTransform& other) const;
  [[nodiscard]] RigidTransform inverse() const;
  // Yaw of the rotated +x axis in the xy plane [rad].
  [[nodiscard]] double yaw() const;
  [[nodiscard]] static RigidTransform from_yaw(double yaw, double x, double y, double z);
};

struct CameraIntrinsic {
  std::array<double, 9> cam_K{};  // row-major 3x3
  std::vector<double> cam_D;      // distortion (0 in synthetic data)
  int width = 0;                  // 0 when the file does not say
  int height = 0;
};

// One object label (SPD label JSON entry).
struct SpdLabel {
  std::string type;  // Car, Truck, Van, Bus, Cyclist, Pedestrian, ... (DAIR-V2X names)
  std::string track_id;
  int truncated_state = 0;                        // 0 none, 1 horizontal, 2 vertical
  int occluded_state = 0;                         // 0 none, 1 0-50 %, 2 50-100 %, 3 unknown
  double alpha = 0.0;                             // [rad] observation angle
  double xmin = 0, ymin = 0, xmax = 0, ymax = 0;  // [px] 2d_box
  bool box_2d_missing = false;                    // the file has no 2d_box (the four are 0)
  double h = 0, w = 0, l = 0;                     // [m] 3d_dimensions
  double x = 0, y = 0, z = 0;                     // [m] 3d_location (box centre)
  double rotation = 0.0;                          // [rad] yaw about z
};

// Maps a DAIR-V2X type name to an obstacle class; nullopt for classes that are not obstacles
// of the planning metrics (TrafficCone, ...). Motorcyclist/Tricyclist/Barrowlist -> kCyclist.
[[nodiscard]] std::optional<seal::geometry::ObstacleClass> obstacle_class_of(
    const std::string& type);
[[nodiscard]] const char* dair_type_name(seal::geometry::ObstacleClass cls);

// One entry of <side>/data_info.json plus the parsed files it points to.
struct SpdFrame {
  Side side = Side::kVehicle;
  std::string frame_id;
  std::string sequence_id;
  std::int64_t image_timestamp_us = 0;
  std::int64_t pointcloud_timestamp_us = 0;  // synthetic data: equal to image_timestamp_us
  std::string intersection_loc;
  std::string image_path;       // relative to the side folder, e.g. "image/000012.jpg"
  std::string pointcloud_path;  // "" when the dataset has none (synthetic data)
  CameraIntrinsic intrinsic;
  // Vehicle: lidar_to_camera, lidar_to_novatel, novatel_to_world.
  // Infrastructure: sensor_to_camera = virtuallidar_to_camera, sensor_to_world =
  // virtuallidar_to_world (lidar_to_novatel unused).
  RigidTransform sensor_to_camera;
  RigidTransform lidar_to_novatel;
  RigidTransform sensor_to_world;       // vehicle: novatel_to_world
  std::vector<SpdLabel> camera_labels;  // objects fitted to the image
  std::vector<SpdLabel> lidar_labels;   // objects in the (virtual) LiDAR sweep
  // Unknown data_info keys, kept for a field-for-field round trip: key -> JSON text.
  std::map<std::string, std::string> extra;
  // Image bytes (writer input; reader fills it only when asked).
  std::vector<std::uint8_t> image_bytes;

  // LiDAR (vehicle) / virtual LiDAR (infrastructure) -> world.
  [[nodiscard]] RigidTransform sensor_pose_world() const;
};

struct SpdCoopInfo {
  std::string vehicle_frame;
  std::string infrastructure_frame;
  std::string vehicle_sequence;
  std::string infrastructure_sequence;
  double delta_x = 0.0;  // [m] system_error_offset
  double delta_y = 0.0;
};

// seal/sequences.json entry.
struct SidecarSequence {
  std::string sequence_id;  // vehicle_sequence
  int scenario_label = 0;
  std::string source_sequence;
  std::string weather_preset;
  std::string layout;
  std::string intention;
};

// An obstacle box with its identity (sidecar future_obstacles).
struct TrackedBox {
  seal::geometry::Box2 box;
  std::string track_id;
};

// seal/frames/<vehicle_frame_id>.json.
struct SidecarFrame {
  std::string vehicle_frame_id;
  std::string infra_frame_id;
  std::string description;
  std::string infra_description;
  std::string intention;
  double ego_speed = 0.0, ego_accel = 0.0, ego_yaw_rate = 0.0;
  std::vector<seal::geometry::Pose2> history;  // oldest first, 0.5 s steps, without "now"
  std::optional<std::array<seal::geometry::Pose2, seal::geometry::kNumWaypoints>> future;
  std::optional<std::array<std::vector<TrackedBox>, seal::geometry::kNumWaypoints>>
      future_obstacles;
  int infra_only_agents = -1;  // -1: not stored
  // Whom the expert yields to (not the signal) over the 5 s future: 0 only road users the
  // vehicle camera sees now (or nobody), 1 someone neither camera sees now, 2 someone only the
  // RSU camera sees now (the frames the infrastructure view can decide). -1: not stored.
  int future_yield_hidden = -1;
  // Track ids (camera-label track_id) of the road users behind future_yield_hidden == 2: those
  // the expert yields to that only the RSU camera sees now. Stored with future_yield_hidden
  // (empty list when it is 0 or 1); future_yield_hidden_ids_known false when the file has no list.
  std::vector<std::string> future_yield_hidden_ids;
  bool future_yield_hidden_ids_known = false;
};

// Semantic class ids of seal/semantic/*.png.
enum class SemanticClass : std::uint8_t {
  kSky = 0,
  kRoad = 1,
  kLaneMarking = 2,
  kSidewalk = 3,
  kKerb = 4,
  kBuilding = 5,
  kPole = 6,
  kTrafficLight = 7,
  kVegetation = 8,
  kCar = 10,
  kTruck = 11,
  kBus = 12,
  kVan = 13,
  kCyclist = 14,
  kPedestrian = 15,
  kUnknown = 255
};

// seal/depth/*.png content.
struct DepthMap {
  int width = 0, height = 0;
  std::vector<std::uint16_t> cm;  // row-major; 65535 = sky / out of range
};
inline constexpr std::uint16_t kDepthSky = 65535;
struct SemanticMap {
  int width = 0, height = 0;
  std::vector<std::uint8_t> ids;  // SemanticClass values, row-major
};

struct ReaderOptions {
  // A vehicle sequence without cooperative pairs: the nearest infrastructure frame counts when
  // it is this close in time.
  double match_tolerance_ms = 60.0;
  // A listed pair whose timestamps differ by more is contradicted by them: not used, reported.
  double pair_tolerance_ms = 100.0;
  int history_steps = 4;               // 0.5 s steps of Sample::history
  std::vector<std::string> sequences;  // vehicle_sequence filter; empty = all
  bool use_sidecar = true;             // read seal/ when present
  bool drop_unmatched = false;         // drop samples without an infrastructure frame
  // An empty cooperative/data_info.json with infrastructure frames present is refused (a
  // broken download would otherwise be paired silently by timestamp); true pairs every vehicle
  // frame by nearest timestamp (match_tolerance_ms) instead.
  bool pair_by_timestamp = false;
};

struct UnmatchedFrame {
  std::string sequence_id;
  std::string vehicle_frame_id;
  std::int64_t timestamp_us = 0;
  double nearest_ms = -1.0;  // time to the nearest infrastructure frame; -1 when none at all
};

// A cooperative pair whose timestamps are further apart than ReaderOptions::pair_tolerance_ms.
struct ContradictedPair {
  std::size_t index = 0;  // entry of cooperative/data_info.json
  std::string vehicle_frame, infrastructure_frame;
  double age_ms = 0.0;  // infrastructure timestamp - vehicle timestamp
};

// A frame whose timestamp is not after that of the frame before it (frame id order, same
// sequence, the frames it follows kept).
struct BackwardsFrame {
  Side side = Side::kVehicle;
  std::string sequence_id;
  std::string frame_id;
  std::int64_t timestamp_us = 0;
  std::string previous_frame_id;
  std::int64_t previous_timestamp_us = 0;
};

// One line naming the frames: "pair 3 (vehicle frame 000123, infrastructure frame 010722):
// timestamps 1712.0 ms apart (more than 100 ms)" / "vehicle frame 000129 (sequence 0010):
// timestamp 1626155227000000 is 300.0 ms before frame 000128's".
[[nodiscard]] std::string describe(const ContradictedPair& p, double tolerance_ms);
[[nodiscard]] std::string describe(const BackwardsFrame& b);

struct LoadReport {
  std::size_t vehicle_frames = 0;  // after the sequence filter
  std::size_t samples = 0;
  std::size_t without_future = 0;   // vehicle frames dropped: no full 5 s future
  std::size_t sidecar_futures = 0;  // samples whose future came from the sidecar
  std::vector<UnmatchedFrame> unmatched;
  std::vector<ContradictedPair> contradicted_pairs;  // of the vehicle frames read
  std::vector<BackwardsFrame> backwards;  // vehicle frames dropped (sequence split there)
};

// Reads an SPD root. The constructor parses the three data_info.json files and the sidecar
// indexes (throws SpdError); per-frame files are parsed on demand.
namespace detail {
struct SampleLoader;
}

class SpdReader {
 public:
  explicit SpdReader(std::filesystem::path root, ReaderOptions options = {});

  [[nodiscard]] const std::filesystem::path& root() const { return root_; }
  // data_info entries of one side (calib/labels not parsed), sorted by sequence, then frame id
  // (numerically when both are digits).
  [[nodiscard]] const std::vector<SpdFrame>& index(Side side) const;
  [[nodiscard]] const std::vector<SpdCoopInfo>& cooperative() const { return coop_; }
  [[nodiscard]] const std::map<std::string, SidecarSequence>& sidecar_sequences() const {
    return sidecar_sequences_;
  }
  // Full frame: calibrations and labels parsed, image bytes read when with_image.
  [[nodiscard]] SpdFrame read_frame(Side side, const std::string& frame_id, bool with_image) const;
  [[nodiscard]] std::optional<SidecarFrame> read_sidecar_frame(
      const std::string& vehicle_frame_id) const;
  [[nodiscard]] std::optional<std::string> read_infra_description(
      const std::string& infra_frame_id) const;
  // Builds the samples (see sample.hpp); fills the report.
  [[nodiscard]] std::vector<Sample> load_samples(LoadReport* report = nullptr) const;

 private:
  friend struct detail::SampleLoader;  // load_samples' steps (spd.cpp)
  std::filesystem::path root_;
  ReaderOptions options_;
  std::vector<SpdFrame> vehicle_;
  std::vector<SpdFrame> infra_;
  std::map<std::string, std::size_t> vehicle_by_id_;
  std::map<std::string, std::size_t> infra_by_id_;
  std::vector<SpdCoopInfo> coop_;
  std::map<std::string, SidecarSequence> sidecar_sequences_;
};

// Convenience: SpdReader(root, options).load_samples(report).
[[nodiscard]] std::vector<Sample> load_samples(const std::filesystem::path& root,
                                               const ReaderOptions& options = {},
                                               LoadReport* report = nullptr);

// Sidecar maps; nullopt when the file does not exist. SpdError naming the file, what it is and
// what was expected when it is not a regular file (or over kMaxImageFileBytes), not a PNG,
// over the image caps (image_io.hpp), not of the pixel type (depth: 16-bit single-channel;
// semantic: 8-bit single-channel), undecodable, or not `expected` in size (the frame's image
// size; 0 = not checked).
[[nodiscard]] std::optional<DepthMap> read_depth(const std::filesystem::path& root, Side side,
                                                 const std::string& frame_id,
                                                 SourceSize expected = {});
[[nodiscard]] std::optional<SemanticMap> read_semantic(const std::filesystem::path& root, Side side,
                                                       const std::string& frame_id,
                                                       SourceSize expected = {});

// Writes SPD folders. kCreate: root must not exist or be empty. kAppend: root must hold an SPD
// dataset; its indexes are loaded and new entries appended. Files are written immediately by
// each add_*; the index files (data_info.json x3, seal/sequences.json) by finish(), atomically
// (temp file + rename). finish() must be called; the destructor writes nothing.
class SpdWriter {
 public:
  enum class Mode { kCreate, kAppend };
  SpdWriter(std::filesystem::path root, Mode mode);
  ~SpdWriter();
  SpdWriter(const SpdWriter&) = delete;
  SpdWriter& operator=(const SpdWriter&) = delete;

  // Fresh ids: 6-digit frame ids per side, 4-digit sequence ids, above every id seen so far.
  [[nodiscard]] std::string next_frame_id(Side side);
  [[nodiscard]] std::string next_sequence_id();

  // Writes image (image_bytes, extension from image_path), calib and label files of the frame.
  // image_path/calib paths are derived from frame_id when image_path is empty ("image/<id>.jpg").
  void add_frame(const SpdFrame& frame);
  void add_cooperative(const SpdCoopInfo& info);
  void set_sequence(const SidecarSequence& seq);
  void add_sidecar_frame(const SidecarFrame& frame);
  void add_infra_description(const std::string& infra_frame_id, const std::string& text);
  void write_depth(Side side, const std::string& frame_id, const DepthMap& depth);
  void write_semantic(Side side, const std::string& frame_id, const SemanticMap& semantic);
  void finish();

  [[nodiscard]] const std::filesystem::path& root() const { return root_; }

 private:
  std::filesystem::path root_;
  std::mutex mutex_;
  std::vector<SpdFrame> vehicle_;  // index entries only (no labels/images kept)
  std::vector<SpdFrame> infra_;
  std::vector<SpdCoopInfo> coop_;
  std::map<std::string, SidecarSequence> sequences_;
  long next_vehicle_frame_ = 0;
  long next_infra_frame_ = 0;
  long next_sequence_ = 0;
  bool finished_ = false;
};

// Validation of a whole dataset (seal-gen --check). Parses every data_info entry, calibration
// and label file, probes every image header (size vs intrinsic), checks cooperative references,
// pairs the timestamps contradict, vehicle frames listed in two pairs, timestamps that go
// backwards (either side), rotation orthonormality and intrinsics; reads the sidecar when present.
struct CheckReport {
  std::size_t vehicle_frames = 0, infra_frames = 0, coop_pairs = 0, sidecar_frames = 0;
  std::size_t samples = 0;
  std::vector<std::string> errors;  // "file: field: message"
  std::size_t unmatched = 0;
};
[[nodiscard]] CheckReport check_dataset(const std::filesystem::path& root,
                                        const ReaderOptions& options = {});

// Frames of one side whose timestamps go backwards (see BackwardsFrame), index order.
[[nodiscard]] std::vector<BackwardsFrame> backwards_frames(const std::vector<SpdFrame>& index);

// `--split FILE:NAME` (split at the last ':'); throws std::invalid_argument when either is empty.
struct SplitSpec {
  std::filesystem::path file;
  std::string name;
};
[[nodiscard]] SplitSpec parse_split_spec(const std::string& arg);
// The sequence ids of split `name` (batch_split) of an official split file
// (cooperative-split-data-spd.json). SpdError naming the file and field when the file, its
// batch_split or the name is missing (the message lists the names there are).
[[nodiscard]] std::vector<std::string> read_split(const std::filesystem::path& file,
                                                  const std::string& name);

// Serialisation helpers (shared by the writer and tests).
[[nodiscard]] std::string format_frame_id(long n);     // 6 digits
[[nodiscard]] std::string format_sequence_id(long n);  // 4 digits

}  // namespace seal::scenarios
