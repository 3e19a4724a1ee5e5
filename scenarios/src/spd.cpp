// V2X-Seq-SPD records, reader and checker (spd.hpp).
#include "seal/scenarios/spd.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>
#include <string_view>

#include "seal/scenarios/image_io.hpp"
#include "spd_json.hpp"

namespace seal::scenarios {
namespace fs = std::filesystem;
using detail::json;
using seal::geometry::Box2;
using seal::geometry::boxes_overlap;
using seal::geometry::ego_box;
using seal::geometry::kEgoCentreOffset;
using seal::geometry::kEgoLength;
using seal::geometry::kEgoWidth;
using seal::geometry::kNumWaypoints;
using seal::geometry::ObstacleClass;
using seal::geometry::Pose2;
using seal::geometry::relative_pose;
using seal::geometry::wrap_angle;

SpdError::SpdError(fs::path file, std::string field, const std::string& message)
    : std::runtime_error(file.string() + (field.empty() ? "" : ": " + field) + ": " + message),
      file_(std::move(file)),
      field_(std::move(field)) {}

const char* side_folder(Side side) {
  return side == Side::kVehicle ? "vehicle-side" : "infrastructure-side";
}
const char* side_short(Side side) { return side == Side::kVehicle ? "vehicle" : "infrastructure"; }

std::array<double, 3> RigidTransform::apply(const std::array<double, 3>& p) const {
  const auto& r = rotation;
  return {r[0] * p[0] + r[1] * p[1] + r[2] * p[2] + translation[0],
          r[3] * p[0] + r[4] * p[1] + r[5] * p[2] + translation[1],
          r[6] * p[0] + r[7] * p[1] + r[8] * p[2] + translation[2]};
}

RigidTransform RigidTransform::compose(const RigidTransform& o) const {
  RigidTransform out;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += rotation[a * 3 + k] * o.rotation[k * 3 + b];
      out.rotation[a * 3 + b] = s;
    }
  const auto t = apply(o.translation);
  out.translation = t;
  return out;
}

RigidTransform RigidTransform::inverse() const {
  RigidTransform out;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) out.rotation[a * 3 + b] = rotation[b * 3 + a];
  for (int a = 0; a < 3; ++a) {
    double s = 0;
    for (int k = 0; k < 3; ++k) s += out.rotation[a * 3 + k] * translation[k];
    out.translation[a] = -s;
  }
  return out;
}

double RigidTransform::yaw() const { return std::atan2(rotation[3], rotation[0]); }

RigidTransform RigidTransform::from_yaw(double yaw, double x, double y, double z) {
  RigidTransform t;
  const double c = std::cos(yaw), s = std::sin(yaw);
  t.rotation = {c, -s, 0, s, c, 0, 0, 0, 1};
  t.translation = {x, y, z};
  return t;
}

RigidTransform SpdFrame::sensor_pose_world() const {
  return side == Side::kVehicle ? sensor_to_world.compose(lidar_to_novatel) : sensor_to_world;
}

std::optional<ObstacleClass> obstacle_class_of(const std::string& type) {
  std::string t;
  for (char ch : type) t.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(ch))));
  if (t == "car") return ObstacleClass::kCar;
  if (t == "truck") return ObstacleClass::kTruck;
  if (t == "bus") return ObstacleClass::kBus;
  if (t == "van") return ObstacleClass::kVan;
  if (t == "cyclist" || t == "motorcyclist" || t == "tricyclist" || t == "barrowlist")
    return ObstacleClass::kCyclist;
  if (t == "pedestrian") return ObstacleClass::kPedestrian;
  return std::nullopt;
}

const char* dair_type_name(ObstacleClass cls) {
  switch (cls) {
    case ObstacleClass::kCar: return "Car";
    case ObstacleClass::kTruck: return "Truck";
    case ObstacleClass::kBus: return "Bus";
    case ObstacleClass::kVan: return "Van";
    case ObstacleClass::kCyclist: return "Cyclist";
    case ObstacleClass::kPedestrian: return "Pedestrian";
  }
  return "Car";
}

std::string format_frame_id(long n) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06ld", n);
  return buf;
}

std::string format_sequence_id(long n) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%04ld", n);
  return buf;
}

namespace {

// Whether a sidecar file is there to be read: anything at the path (a dangling symlink or one
// that cannot be stat'ed included, so reading it reports the problem) but nothing at all.
bool present(const fs::path& p) {
  std::error_code ec;
  return fs::symlink_status(p, ec).type() != fs::file_type::not_found;
}

// Path of a data_info key: the dataset's value (kept in extra) or the default layout.
std::string frame_rel_path(const SpdFrame& f, const std::string& key, const std::string& fallback) {
  auto it = f.extra.find(key);
  if (it != f.extra.end()) return json::parse(it->second).get<std::string>();
  return fallback;
}

// Frame id order: numeric when both ids are digits (ids of different widths), else by text.
bool frame_id_less(const std::string& a, const std::string& b) {
  const auto digits = [](const std::string& x) {
    return !x.empty() &&
           std::all_of(x.begin(), x.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
  };
  if (!digits(a) || !digits(b)) return a < b;
  const auto strip = [](const std::string& x) {
    const auto p = x.find_first_not_of('0');
    return p == std::string::npos ? std::string_view() : std::string_view(x).substr(p);
  };
  const std::string_view x = strip(a), y = strip(b);
  return x.size() != y.size() ? x.size() < y.size() : x < y;
}

std::vector<SpdFrame> read_index(const fs::path& root, Side side) {
  const fs::path file = root / side_folder(side) / "data_info.json";
  const json j = detail::read_json_file(file);
  if (!j.is_array()) throw SpdError(file, "", "expected a list of frames");
  std::vector<SpdFrame> out;
  out.reserve(j.size());
  std::set<std::string> ids;
  for (std::size_t i = 0; i < j.size(); ++i) {
    out.push_back(detail::parse_frame_info(j[i], side, file, i));
    if (!ids.insert(out.back().frame_id).second) {
      throw SpdError(file, "[" + std::to_string(i) + "].frame_id",
                     "duplicate frame id " + out.back().frame_id);
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const SpdFrame& a, const SpdFrame& b) {
    if (a.sequence_id != b.sequence_id) return a.sequence_id < b.sequence_id;
    return frame_id_less(a.frame_id, b.frame_id);
  });
  return out;
}

// 2D pose of a frame (sensor frame projected on the ground).
Pose2 pose_of(const RigidTransform& t) { return {t.translation[0], t.translation[1], t.yaw()}; }

struct WorldBox {
  Box2 box;  // world frame
  std::string track_id;
};

// system_error_offset (dx, dy) is added in the vehicle LiDAR frame of `vf` (SPD devkit): as a
// shift of world points that is R (dx, dy, 0), R the rotation of vf's LiDAR-to-world pose.
std::array<double, 2> world_offset(const SpdFrame& vf, double dx, double dy) {
  if (dx == 0.0 && dy == 0.0) return {0.0, 0.0};
  const auto& r = vf.sensor_pose_world().rotation;
  return {r[0] * dx + r[1] * dy, r[3] * dx + r[4] * dy};
}

// The infrastructure's label of the ego itself: a box centred inside the ego footprint.
bool inside_ego(const Pose2& ego_w, const Box2& b) {
  const Pose2 r = relative_pose(ego_w, {b.x, b.y, 0});
  return r.x > kEgoCentreOffset - kEgoLength / 2 && r.x < kEgoCentreOffset + kEgoLength / 2 &&
         std::abs(r.y) < kEgoWidth / 2;
}

// Labels of a frame -> world boxes; (dx, dy) shifts infrastructure boxes (world_offset).
std::vector<WorldBox> world_boxes(const SpdFrame& f, bool camera, double dx, double dy) {
  std::vector<WorldBox> out;
  const RigidTransform pose = f.sensor_pose_world();
  const double yaw0 = pose.yaw();
  for (const auto& l : camera ? f.camera_labels : f.lidar_labels) {
    const auto cls = obstacle_class_of(l.type);
    if (!cls) continue;
    const auto p = pose.apply({l.x, l.y, l.z});
    WorldBox w;
    w.box = {p[0] + (f.side == Side::kInfrastructure ? dx : 0.0),
             p[1] + (f.side == Side::kInfrastructure ? dy : 0.0),
             l.l,
             l.w,
             wrap_angle(l.rotation + yaw0),
             *cls};
    w.track_id = l.track_id;
    out.push_back(w);
  }
  return out;
}

Box2 to_ego(const Pose2& ego, const Box2& b) {
  const Pose2 p = relative_pose(ego, {b.x, b.y, b.yaw});
  Box2 o = b;
  o.x = p.x;
  o.y = p.y;
  o.yaw = p.yaw;
  return o;
}

// Union of two box sets; a box of `extra` within 1.0 m of a same-family box already present
// is the same object seen from both sides.
void merge_into(std::vector<WorldBox>& base, const std::vector<WorldBox>& extra) {
  const std::size_t n = base.size();
  for (const auto& e : extra) {
    bool dup = false;
    for (std::size_t i = 0; i < n && !dup; ++i) {
      const bool same_family = (base[i].box.cls == ObstacleClass::kPedestrian) ==
                               (e.box.cls == ObstacleClass::kPedestrian);
      dup = same_family && std::hypot(base[i].box.x - e.box.x, base[i].box.y - e.box.y) < 1.0;
    }
    if (!dup) base.push_back(e);
  }
}

std::string templated_description(const std::vector<Box2>& boxes, double speed, bool infra) {
  int vehicles = 0, peds = 0, cyclists = 0;
  double nearest = std::numeric_limits<double>::infinity();
  const Box2* near_box = nullptr;
  for (const auto& b : boxes) {
    const double d = std::hypot(b.x, b.y);
    if (d > kRelevantRange) continue;
    if (b.cls == ObstacleClass::kPedestrian)
      ++peds;
    else if (b.cls == ObstacleClass::kCyclist)
      ++cyclists;
    else
      ++vehicles;
    if (d < nearest) {
      nearest = d;
      near_box = &b;
    }
  }
  std::ostringstream os;
  os.precision(0);
  os << std::fixed;
  if (infra)
    os << "Roadside view: ";
  else
    os << "Ego driving at " << speed * 3.6 << " km/h. ";
  os << vehicles << " vehicles, " << cyclists << " cyclists and " << peds << " pedestrians within "
     << kRelevantRange << " m.";
  if (near_box) {
    os << " Nearest " << dair_type_name(near_box->cls) << " " << nearest << " m "
       << (near_box->x >= 0 ? "ahead" : "behind")
       << (near_box->y > 1.5    ? " on the left"
           : near_box->y < -1.5 ? " on the right"
                                : "")
       << ".";
  }
  return os.str();
}

}  // namespace

SpdReader::SpdReader(fs::path root, ReaderOptions options)
    : root_(std::move(root)), options_(std::move(options)) {
  if (!fs::is_directory(root_)) throw SpdError(root_, "", "dataset root is not a directory");
  vehicle_ = read_index(root_, Side::kVehicle);
  infra_ = read_index(root_, Side::kInfrastructure);
  for (std::size_t i = 0; i < vehicle_.size(); ++i) vehicle_by_id_[vehicle_[i].frame_id] = i;
  for (std::size_t i = 0; i < infra_.size(); ++i) infra_by_id_[infra_[i].frame_id] = i;
  const fs::path coop_file = root_ / "cooperative" / "data_info.json";
  const json cj = detail::read_json_file(coop_file);
  if (!cj.is_array()) throw SpdError(coop_file, "", "expected a list of frame pairs");
  // No pairs at all while there are infrastructure frames: a broken or partial download; every
  // pair would silently be guessed from timestamps, so only on request.
  if (cj.empty() && !infra_.empty() && !options_.pair_by_timestamp)
    throw SpdError(coop_file, "",
                   "lists no frame pairs, but infrastructure-side/data_info.json lists " +
                       std::to_string(infra_.size()) +
                       " frames (pairing every frame by timestamp needs "
                       "ReaderOptions::pair_by_timestamp)");
  for (std::size_t i = 0; i < cj.size(); ++i) {
    coop_.push_back(detail::parse_coop(cj[i], coop_file, i));
    const auto& c = coop_.back();
    if (!vehicle_by_id_.count(c.vehicle_frame))
      throw SpdError(coop_file, "[" + std::to_string(i) + "].vehicle_frame",
                     "unknown vehicle frame " + c.vehicle_frame);
    if (!infra_by_id_.count(c.infrastructure_frame))
      throw SpdError(coop_file, "[" + std::to_string(i) + "].infrastructure_frame",
                     "unknown infrastructure frame " + c.infrastructure_frame);
  }
  const fs::path seq_file = root_ / "seal" / "sequences.json";
  if (options_.use_sidecar && present(seq_file)) {
    sidecar_sequences_ = detail::parse_sequences(detail::read_json_file(seq_file), seq_file);
  }
}

const std::vector<SpdFrame>& SpdReader::index(Side side) const {
  return side == Side::kVehicle ? vehicle_ : infra_;
}

SpdFrame SpdReader::read_frame(Side side, const std::string& frame_id, bool with_image) const {
  const auto& by_id = side == Side::kVehicle ? vehicle_by_id_ : infra_by_id_;
  const auto it = by_id.find(frame_id);
  const fs::path info_file = root_ / side_folder(side) / "data_info.json";
  if (it == by_id.end()) throw SpdError(info_file, "frame_id", "no frame " + frame_id);
  SpdFrame f = index(side)[it->second];
  const fs::path base = root_ / side_folder(side);
  const auto path_of = [&](const std::string& key, const std::string& fallback) {
    return base / frame_rel_path(f, key, fallback);
  };
  {
    const fs::path p = path_of("calib_camera_intrinsic_path",
                               detail::calib_path(side, "camera_intrinsic", frame_id));
    f.intrinsic = detail::parse_intrinsic(detail::read_json_file(p), p);
  }
  auto read_tf = [&](const std::string& key, const char* kind) {
    const fs::path p = path_of(key, detail::calib_path(side, kind, frame_id));
    RigidTransform t = detail::parse_transform(detail::read_json_file(p), p);
    const std::string problem = detail::rotation_problem(t);
    if (!problem.empty()) throw SpdError(p, "rotation", problem);
    return t;
  };
  if (side == Side::kVehicle) {
    f.sensor_to_camera = read_tf("calib_lidar_to_camera_path", "lidar_to_camera");
    f.lidar_to_novatel = read_tf("calib_lidar_to_novatel_path", "lidar_to_novatel");
    f.sensor_to_world = read_tf("calib_novatel_to_world_path", "novatel_to_world");
  } else {
    f.sensor_to_camera = read_tf("calib_virtuallidar_to_camera_path", "virtuallidar_to_camera");
    f.sensor_to_world = read_tf("calib_virtuallidar_to_world_path", "virtuallidar_to_world");
  }
  {
    const fs::path p = path_of("label_camera_std_path", detail::label_path(side, true, frame_id));
    f.camera_labels = detail::parse_labels(detail::read_json_file(p), p);
  }
  {
    const fs::path p = path_of("label_lidar_std_path", detail::label_path(side, false, frame_id));
    f.lidar_labels = detail::parse_labels(detail::read_json_file(p), p);
  }
  if (with_image) {
    const fs::path p = base / f.image_path;
    auto bytes = read_image_file(p);
    if (!bytes.ok()) throw SpdError(p, "image_path", bytes.error);
    f.image_bytes = std::move(bytes.bytes);
  }
  return f;
}

std::optional<SidecarFrame> SpdReader::read_sidecar_frame(
    const std::string& vehicle_frame_id) const {
  const fs::path p = root_ / "seal" / "frames" / (vehicle_frame_id + ".json");
  if (!present(p)) return std::nullopt;
  SidecarFrame f = detail::parse_sidecar_frame(detail::read_json_file(p), p);
  if (f.vehicle_frame_id != vehicle_frame_id)
    throw SpdError(p, "vehicle_frame_id",
                   "does not match the file name (" + f.vehicle_frame_id + ")");
  return f;
}

std::optional<std::string> SpdReader::read_infra_description(
    const std::string& infra_frame_id) const {
  const fs::path p = root_ / "seal" / "infra_frames" / (infra_frame_id + ".json");
  if (!present(p)) return std::nullopt;
  return detail::parse_infra_description(detail::read_json_file(p), p);
}

namespace detail {

// SpdReader::load_samples: the samples of one vehicle sequence after another (split where a
// timestamp goes backwards), each frame's infrastructure frame, future, ego motion, obstacles,
// descriptions and collision flag.
struct SampleLoader {
  // A vehicle frame's infrastructure frame and the system error offset of the pair.
  struct Pairing {
    std::optional<std::size_t> infra;
    double dx = 0, dy = 0;
    std::optional<ContradictedPair> contradicted;
  };

  SampleLoader(const SpdReader& r, LoadReport& rep)
      : reader(r),
        options(r.options_),
        vehicle(r.vehicle_),
        infra(r.infra_),
        report(rep),
        tol_us(static_cast<std::int64_t>(options.match_tolerance_ms * 1000.0)) {
    // Vehicle sequence -> infrastructure sequence and system error offset (most common pairing).
    for (const auto& c : r.coop_) {
      const std::string vs = c.vehicle_sequence.empty()
                                 ? vehicle[r.vehicle_by_id_.at(c.vehicle_frame)].sequence_id
                                 : c.vehicle_sequence;
      const std::string is = c.infrastructure_sequence.empty()
                                 ? infra[r.infra_by_id_.at(c.infrastructure_frame)].sequence_id
                                 : c.infrastructure_sequence;
      ++seq_votes[vs][is];
      pair_of.emplace(c.vehicle_frame, static_cast<std::size_t>(&c - r.coop_.data()));
      paired_sequences.insert(vehicle[r.vehicle_by_id_.at(c.vehicle_frame)].sequence_id);
    }
    for (std::size_t i = 0; i < infra.size(); ++i) infra_by_seq[infra[i].sequence_id].push_back(i);
  }

  // Parsed frames, cached for the label-based path.
  const SpdFrame& vframe(const std::string& id) {
    auto it = vcache.find(id);
    if (it == vcache.end())
      it = vcache.emplace(id, reader.read_frame(Side::kVehicle, id, false)).first;
    return it->second;
  }
  const SpdFrame& iframe(const std::string& id) {
    auto it = icache.find(id);
    if (it == icache.end())
      it = icache.emplace(id, reader.read_frame(Side::kInfrastructure, id, false)).first;
    return it->second;
  }

  std::vector<Sample> load() {
    std::vector<Sample> samples;
    const std::set<std::string> filter(options.sequences.begin(), options.sequences.end());
    std::size_t first = 0;
    while (first < vehicle.size()) {
      std::size_t last = first;
      while (last < vehicle.size() && vehicle[last].sequence_id == vehicle[first].sequence_id)
        ++last;
      seq = vehicle[first].sequence_id;
      if (filter.empty() || filter.count(seq)) {
        begin_sequence();
        load_sequence(first, last, samples);
      }
      first = last;
    }
    report.samples = samples.size();
    return samples;
  }

  // The vehicle frames [first, last) of one sequence in runs of rising timestamps [start, end);
  // the frames between runs go backwards (not after the run's last frame): dropped, reported.
  void load_sequence(std::size_t first, std::size_t last, std::vector<Sample>& samples) {
    std::size_t a = first;
    while (a < last) {
      std::size_t b = a + 1;
      while (b < last && vehicle[b].image_timestamp_us > vehicle[b - 1].image_timestamp_us) ++b;
      start = a;
      end = b;
      for (std::size_t i = start; i < end; ++i)
        if (auto s = sample(i)) samples.push_back(std::move(*s));
      const SpdFrame& kept = vehicle[b - 1];
      for (a = b; a < last && vehicle[a].image_timestamp_us <= kept.image_timestamp_us; ++a) {
        ++report.vehicle_frames;
        report.backwards.push_back({Side::kVehicle, seq, vehicle[a].frame_id,
                                    vehicle[a].image_timestamp_us, kept.frame_id,
                                    kept.image_timestamp_us});
      }
    }
  }

  // Infra candidates and sidecar entry of the sequence [start, end).
  void begin_sequence() {
    cands.clear();
    if (auto it = seq_votes.find(seq); it != seq_votes.end()) {
      const auto best =
          std::max_element(it->second.begin(), it->second.end(),
                           [](const auto& a, const auto& b) { return a.second < b.second; });
      cands = infra_by_seq[best->first];
    } else {
      for (std::size_t i = 0; i < infra.size(); ++i) cands.push_back(i);
    }
    sseq = nullptr;
    if (auto it = reader.sidecar_sequences_.find(seq); it != reader.sidecar_sequences_.end())
      sseq = &it->second;
  }

  // The infrastructure frame of vehicle frame `vidx`: its listed pair unless the timestamps
  // contradict it; in a sequence without pairs the nearest in time within the tolerance.
  Pairing pairing(std::size_t vidx) const {
    const SpdFrame& v = vehicle[vidx];
    Pairing p;
    if (const auto it = pair_of.find(v.frame_id); it != pair_of.end()) {
      const SpdCoopInfo& c = reader.coop_[it->second];
      const std::size_t ii = reader.infra_by_id_.at(c.infrastructure_frame);
      const double age_ms =
          static_cast<double>(infra[ii].image_timestamp_us - v.image_timestamp_us) / 1000.0;
      if (std::abs(age_ms) > options.pair_tolerance_ms) {
        p.contradicted =
            ContradictedPair{it->second, c.vehicle_frame, c.infrastructure_frame, age_ms};
      } else {
        p.infra = ii;
        p.dx = c.delta_x;
        p.dy = c.delta_y;
      }
    } else if (!paired_sequences.count(v.sequence_id)) {
      p.infra = match_infra(v.image_timestamp_us, nullptr);
    }
    return p;
  }

  // Infrastructure frame nearest to t among the candidates, within the tolerance.
  std::optional<std::size_t> match_infra(std::int64_t t, double* nearest_ms) const {
    std::optional<std::size_t> best;
    std::int64_t bd = std::numeric_limits<std::int64_t>::max();
    for (std::size_t i : cands) {
      const std::int64_t d = std::llabs(infra[i].image_timestamp_us - t);
      if (d < bd) {
        bd = d;
        best = i;
      }
    }
    if (nearest_ms) *nearest_ms = best ? static_cast<double>(bd) / 1000.0 : -1.0;
    if (best && bd <= tol_us) return best;
    return std::nullopt;
  }

  // Vehicle frame nearest to t within 50 ms.
  std::optional<std::size_t> at_time(std::int64_t t) const {
    std::optional<std::size_t> best;
    std::int64_t bd = 50000;
    for (std::size_t i = start; i < end; ++i) {
      const std::int64_t d = std::llabs(vehicle[i].image_timestamp_us - t);
      if (d <= bd) {
        bd = d;
        best = i;
      }
    }
    return best;
  }

  Pose2 pose_at(std::size_t j) { return pose_of(vframe(vehicle[j].frame_id).sensor_pose_world()); }

  // The infrastructure boxes of vehicle frame `vidx`'s pair, world frame, with the pair's
  // system error offset, without the ego (the infrastructure labels it too).
  std::vector<WorldBox> infra_boxes_at(std::size_t vidx, bool camera) {
    const Pairing pr = pairing(vidx);
    if (!pr.infra) return {};
    const SpdFrame& vf = vframe(vehicle[vidx].frame_id);
    const Pose2 ego_w = pose_of(vf.sensor_pose_world());
    const auto off = world_offset(vf, pr.dx, pr.dy);
    std::vector<WorldBox> out;
    for (const auto& b : world_boxes(iframe(infra[*pr.infra].frame_id), camera, off[0], off[1]))
      if (!inside_ego(ego_w, b.box)) out.push_back(b);
    return out;
  }

  // Boxes at a vehicle frame index (both sides merged), world frame.
  std::vector<WorldBox> boxes_at(std::size_t vidx, bool camera) {
    std::vector<WorldBox> w = world_boxes(vframe(vehicle[vidx].frame_id), camera, 0, 0);
    merge_into(w, infra_boxes_at(vidx, camera));
    return w;
  }

  std::optional<Sample> sample(std::size_t i) {
    const SpdFrame& vi = vehicle[i];
    ++report.vehicle_frames;
    side = options.use_sidecar ? reader.read_sidecar_frame(vi.frame_id) : std::nullopt;
    Sample s;
    s.sequence_id = seq;
    s.vehicle_frame_id = vi.frame_id;
    s.vehicle_timestamp_us = vi.image_timestamp_us;
    s.vehicle_image = reader.root() / side_folder(Side::kVehicle) / vi.image_path;
    if (sseq) {
      s.scenario_label = sseq->scenario_label;
      s.weather_preset = sseq->weather_preset;
      s.intention = sseq->intention;
    }
    const Pairing pr = pairing(i);
    if (pr.contradicted) report.contradicted_pairs.push_back(*pr.contradicted);
    inf = pr.infra;
    if (inf) {
      s.infra_frame_id = infra[*inf].frame_id;
      s.infra_timestamp_us = infra[*inf].image_timestamp_us;
      s.infra_image = reader.root() / side_folder(Side::kInfrastructure) / infra[*inf].image_path;
    } else {
      double nearest_ms = -1;
      (void)match_infra(vi.image_timestamp_us, &nearest_ms);
      report.unmatched.push_back({seq, vi.frame_id, vi.image_timestamp_us, nearest_ms});
      if (options.drop_unmatched) return std::nullopt;
    }
    if (!future(i, s)) return std::nullopt;
    ego_motion(i, s);
    obstacles_and_visibility(i, s);
    image_sizes(i, s);
    infra_description(i, s);
    s.gt_collides = future_collides(s);
    return s;
  }

  // Future poses and obstacles: from the sidecar, else from the vehicle frames 0.5 ... 5 s later
  // (false when one is missing).
  bool future(std::size_t i, Sample& s) {
    const SpdFrame& vi = vehicle[i];
    if (side && side->future && side->future_obstacles) {
      s.future = *side->future;
      for (std::size_t k = 0; k < s.future.size(); ++k)
        for (const auto& t : (*side->future_obstacles)[k]) s.future_obstacles[k].push_back(t.box);
      s.future_from_sidecar = true;
      ++report.sidecar_futures;
      return true;
    }
    const Pose2 ego = pose_at(i);
    std::array<std::size_t, kNumWaypoints> idx{};
    bool ok = true;
    for (std::size_t k = 0; k < idx.size() && ok; ++k) {
      const auto j = at_time(vi.image_timestamp_us + static_cast<std::int64_t>((k + 1) * 500000));
      ok = j.has_value();
      if (ok) idx[k] = *j;
    }
    if (!ok) {
      ++report.without_future;
      return false;
    }
    for (std::size_t k = 0; k < idx.size(); ++k) {
      s.future[k] = relative_pose(ego, pose_at(idx[k]));
      for (const auto& w : boxes_at(idx[k], false))
        s.future_obstacles[k].push_back(to_ego(ego, w.box));
    }
    return true;
  }

  // Ego state, history and descriptions: from the sidecar, else finite differences over
  // neighbouring frames.
  void ego_motion(std::size_t i, Sample& s) {
    const SpdFrame& vi = vehicle[i];
    if (side) {
      s.ego_speed = side->ego_speed;
      s.ego_accel = side->ego_accel;
      s.ego_yaw_rate = side->ego_yaw_rate;
      s.history = side->history;
      if (static_cast<int>(s.history.size()) > options.history_steps)
        s.history.erase(s.history.begin(), s.history.end() - options.history_steps);
      s.description = side->description;
      s.infra_description = side->infra_description;
      if (!side->intention.empty()) s.intention = side->intention;
      s.future_yield_hidden = side->future_yield_hidden;
      return;
    }
    const Pose2 ego = pose_at(i);
    const std::size_t a = i > start ? i - 1 : i, b = i + 1 < end ? i + 1 : i;
    if (b > a) {
      const double dt =
          static_cast<double>(vehicle[b].image_timestamp_us - vehicle[a].image_timestamp_us) / 1e6;
      const Pose2 pa = relative_pose(ego, pose_at(a)), pb = relative_pose(ego, pose_at(b));
      s.ego_speed = std::hypot(pb.x - pa.x, pb.y - pa.y) / dt;
      s.ego_yaw_rate = wrap_angle(pb.yaw - pa.yaw) / dt;
      s.ego_accel = 0.0;
      if (a < i && b > i) {
        const double dt1 =
            static_cast<double>(vi.image_timestamp_us - vehicle[a].image_timestamp_us) / 1e6;
        const double dt2 =
            static_cast<double>(vehicle[b].image_timestamp_us - vi.image_timestamp_us) / 1e6;
        const double v1 = std::hypot(pa.x, pa.y) / dt1, v2 = std::hypot(pb.x, pb.y) / dt2;
        s.ego_accel = (v2 - v1) / (0.5 * (dt1 + dt2));
      }
    }
    for (int k = options.history_steps; k >= 1; --k) {
      if (const auto j = at_time(vi.image_timestamp_us - static_cast<std::int64_t>(k) * 500000))
        s.history.push_back(relative_pose(ego, pose_at(*j)));
    }
  }

  // Obstacles now, the RSU boxes of the hidden hazards, infra-only agents and (when the sidecar
  // has none) the templated vehicle description from the vehicle's own camera labels: these
  // need the labels of this frame.
  void obstacles_and_visibility(std::size_t i, Sample& s) {
    const SpdFrame& vf = vframe(vehicle[i].frame_id);
    const Pose2 ego_now = pose_of(vf.sensor_pose_world());
    for (const auto& w : boxes_at(i, false)) s.obstacles_now.push_back(to_ego(ego_now, w.box));
    if (side && side->future_yield_hidden_ids_known && inf) {
      const SpdFrame& f = iframe(infra[*inf].frame_id);
      const double w = f.intrinsic.width, h = f.intrinsic.height;
      if (w > 0 && h > 0) {
        s.infra_hazard_known = true;
        for (std::size_t k = 0; k < f.camera_labels.size(); ++k) {
          const SpdLabel& l = f.camera_labels[k];
          const auto& ids = side->future_yield_hidden_ids;
          if (std::find(ids.begin(), ids.end(), l.track_id) == ids.end()) continue;
          if (l.box_2d_missing)  // a 0-size box would silently mark no hazard cell
            throw SpdError(reader.root() / side_folder(Side::kInfrastructure) /
                               frame_rel_path(f, "label_camera_std_path",
                                              detail::label_path(f.side, true, f.frame_id)),
                           "[" + std::to_string(k) + "].2d_box",
                           "missing, but track " + l.track_id +
                               " is a hidden hazard of the sidecar (future_yield_hidden_ids)");
          auto frac = [](double v, double size) { return std::clamp(v / size, 0.0, 1.0); };
          s.infra_hazard_boxes.push_back(
              {frac(std::min(l.xmin, l.xmax), w), frac(std::min(l.ymin, l.ymax), h),
               frac(std::max(l.xmin, l.xmax), w), frac(std::max(l.ymin, l.ymax), h)});
        }
      }
    }
    if (side && side->infra_only_agents >= 0) {
      s.infra_only_agents = side->infra_only_agents;
    } else if (inf) {
      const auto vcam = world_boxes(vf, true, 0, 0);
      for (const auto& ib : infra_boxes_at(i, true)) {
        if (std::hypot(ib.box.x - ego_now.x, ib.box.y - ego_now.y) > kRelevantRange) continue;
        bool seen = false;
        for (const auto& vb : vcam)
          seen = seen || std::hypot(vb.box.x - ib.box.x, vb.box.y - ib.box.y) < 1.5;
        if (!seen) ++s.infra_only_agents;
      }
    }
    if (s.description.empty()) {
      std::vector<Box2> own;
      for (const auto& w : world_boxes(vf, true, 0, 0)) own.push_back(to_ego(ego_now, w.box));
      s.description = templated_description(own, s.ego_speed, false);
    }
  }

  // The image sizes the calibrations give (Sample::vehicle_image_width, ...).
  void image_sizes(std::size_t i, Sample& s) {
    const CameraIntrinsic& vk = vframe(vehicle[i].frame_id).intrinsic;
    s.vehicle_image_width = vk.width;
    s.vehicle_image_height = vk.height;
    if (!inf) return;
    const CameraIntrinsic& ik = iframe(infra[*inf].frame_id).intrinsic;
    s.infra_image_width = ik.width;
    s.infra_image_height = ik.height;
  }

  // The RSU description: the frame sidecar's, else seal/infra_frames, else templated from the
  // infrastructure labels. The seal/infra_frames file is read (and so refused when malformed)
  // whenever it is there, also when the frame sidecar already gives the text.
  void infra_description(std::size_t i, Sample& s) {
    if (!inf) return;
    const auto d =
        options.use_sidecar ? reader.read_infra_description(s.infra_frame_id) : std::nullopt;
    if (!s.infra_description.empty()) return;
    if (d) {
      s.infra_description = *d;
      return;
    }
    const Pose2 ego_now = pose_of(vframe(vehicle[i].frame_id).sensor_pose_world());
    std::vector<Box2> ib;
    for (const auto& w : infra_boxes_at(i, false)) ib.push_back(to_ego(ego_now, w.box));
    s.infra_description = templated_description(ib, s.ego_speed, true);
  }

  // The ground-truth future overlaps a vehicle / cyclist.
  static bool future_collides(const Sample& s) {
    for (std::size_t k = 0; k < s.future.size(); ++k) {
      const Box2 egob = ego_box(s.future[k]);
      for (const auto& b : s.future_obstacles[k]) {
        if (b.cls == ObstacleClass::kPedestrian) continue;
        if (boxes_overlap(egob, b)) return true;
      }
    }
    return false;
  }

  const SpdReader& reader;
  const ReaderOptions& options;
  const std::vector<SpdFrame>& vehicle;
  const std::vector<SpdFrame>& infra;
  LoadReport& report;
  const std::int64_t tol_us;
  std::map<std::string, std::map<std::string, int>> seq_votes;
  std::map<std::string, std::size_t> pair_of;  // vehicle frame -> its (first) cooperative entry
  std::set<std::string> paired_sequences;      // vehicle sequences with at least one pair
  std::map<std::string, std::vector<std::size_t>> infra_by_seq;
  std::map<std::string, SpdFrame> vcache, icache;
  // The sequence being loaded: vehicle frames [start, end).
  std::size_t start = 0, end = 0;
  std::string seq;
  std::vector<std::size_t> cands;  // its infrastructure frames
  const SidecarSequence* sseq = nullptr;
  // The frame being loaded.
  std::optional<SidecarFrame> side;
  std::optional<std::size_t> inf;  // its infrastructure frame
};

}  // namespace detail

std::vector<Sample> SpdReader::load_samples(LoadReport* report_out) const {
  LoadReport report;
  std::vector<Sample> samples = detail::SampleLoader(*this, report).load();
  if (report_out) *report_out = std::move(report);
  return samples;
}

std::vector<Sample> load_samples(const fs::path& root, const ReaderOptions& options,
                                 LoadReport* report) {
  return SpdReader(root, options).load_samples(report);
}

namespace {

// "16-bit 3-channel" for an OpenCV type.
std::string pixel_type(int type) {
  return std::to_string(CV_ELEM_SIZE1(type) * 8) + "-bit " + std::to_string(CV_MAT_CN(type)) +
         "-channel";
}

// The PNG of a sidecar map decoded unchanged; SpdError when it is not one within the caps of
// the expected size.
cv::Mat decode_map_png(const fs::path& p, SourceSize expected) {
  const FileBytes file = read_image_file(p);
  if (!file.ok()) throw SpdError(p, "", file.error);
  const auto h = probe_image(file.bytes);
  if (!h || h->format != ImageFormat::kPng)
    throw SpdError(p, "", "not a PNG (or its header is truncated)");
  if (const auto why = dimensions_problem(h->width, h->height); !why.empty())
    throw SpdError(p, "", why);
  if ((expected.width > 0 && h->width != expected.width) ||
      (expected.height > 0 && h->height != expected.height))
    throw SpdError(p, "size",
                   std::to_string(h->width) + "x" + std::to_string(h->height) + ", the image is " +
                       std::to_string(expected.width) + "x" + std::to_string(expected.height));
  const cv::Mat buf(1, static_cast<int>(file.bytes.size()), CV_8UC1,
                    const_cast<std::uint8_t*>(file.bytes.data()));
  cv::Mat m;
  try {
    m = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw SpdError(p, "", std::string("cannot decode the PNG: ") + e.what());
  }
  if (m.empty()) throw SpdError(p, "", "cannot decode the PNG (corrupt or truncated)");
  return m;
}

// A sidecar map PNG (seal/<kind>/<side>/<frame>.png) of one OpenCV type as row-major pixels.
template <class Map, class Pixel>
std::optional<Map> read_map(const fs::path& root, const char* kind, Side side,
                            const std::string& frame_id, int type, SourceSize expected,
                            std::vector<Pixel> Map::*pixels) {
  const fs::path p = root / "seal" / kind / side_short(side) / (frame_id + ".png");
  if (!present(p)) return std::nullopt;
  const cv::Mat m = decode_map_png(p, expected);
  if (m.type() != type)
    throw SpdError(
        p, "", "expected a PNG of " + pixel_type(type) + " pixels, got " + pixel_type(m.type()));
  Map out;
  out.width = m.cols;
  out.height = m.rows;
  std::vector<Pixel>& px = out.*pixels;
  px.resize(static_cast<std::size_t>(m.cols) * m.rows);
  for (int r = 0; r < m.rows; ++r)
    std::copy_n(m.ptr<Pixel>(r), m.cols, px.data() + static_cast<std::size_t>(r) * m.cols);
  return out;
}

}  // namespace

std::optional<DepthMap> read_depth(const fs::path& root, Side side, const std::string& frame_id,
                                   SourceSize expected) {
  return read_map(root, "depth", side, frame_id, CV_16UC1, expected, &DepthMap::cm);
}

std::optional<SemanticMap> read_semantic(const fs::path& root, Side side,
                                         const std::string& frame_id, SourceSize expected) {
  return read_map(root, "semantic", side, frame_id, CV_8UC1, expected, &SemanticMap::ids);
}

std::string describe(const ContradictedPair& p, double tolerance_ms) {
  std::ostringstream os;
  os.precision(1);
  os << std::fixed << "pair " << p.index << " (vehicle frame " << p.vehicle_frame
     << ", infrastructure frame " << p.infrastructure_frame << "): timestamps "
     << std::abs(p.age_ms) << " ms apart (more than " << tolerance_ms << " ms)";
  return os.str();
}

std::string describe(const BackwardsFrame& b) {
  std::ostringstream os;
  os.precision(1);
  os << std::fixed << side_short(b.side) << " frame " << b.frame_id << " (sequence "
     << b.sequence_id << "): timestamp " << b.timestamp_us;
  if (b.timestamp_us == b.previous_timestamp_us)
    os << " is the same as frame " << b.previous_frame_id << "'s";
  else
    os << " is " << static_cast<double>(b.previous_timestamp_us - b.timestamp_us) / 1000.0
       << " ms before frame " << b.previous_frame_id << "'s";
  return os.str();
}

std::vector<BackwardsFrame> backwards_frames(const std::vector<SpdFrame>& index) {
  std::vector<BackwardsFrame> out;
  const SpdFrame* kept = nullptr;  // the last frame of the sequence whose timestamp rose
  for (const auto& f : index) {
    if (kept && kept->sequence_id == f.sequence_id &&
        f.image_timestamp_us <= kept->image_timestamp_us) {
      out.push_back({f.side, f.sequence_id, f.frame_id, f.image_timestamp_us, kept->frame_id,
                     kept->image_timestamp_us});
      continue;
    }
    kept = &f;
  }
  return out;
}

SplitSpec parse_split_spec(const std::string& arg) {
  const auto colon = arg.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == arg.size())
    throw std::invalid_argument(
        "expected FILE:NAME (e.g. cooperative-split-data-spd.json:val), got '" + arg + "'");
  return {arg.substr(0, colon), arg.substr(colon + 1)};
}

std::vector<std::string> read_split(const fs::path& file, const std::string& name) {
  const json j = detail::read_json_file(file);
  if (!j.is_object() || !j.contains("batch_split") || !j["batch_split"].is_object())
    throw SpdError(file, "batch_split",
                   "missing (an official split file has batch_split: {train, val, test, ...})");
  const json& b = j["batch_split"];
  if (!b.contains(name)) {
    std::string names;
    for (auto it = b.begin(); it != b.end(); ++it) names += (names.empty() ? "" : ", ") + it.key();
    throw SpdError(file, "batch_split." + name, "no such split (the file has: " + names + ")");
  }
  const json& list = b[name];
  if (!list.is_array())
    throw SpdError(file, "batch_split." + name, "expected a list of sequence ids");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < list.size(); ++i)
    out.push_back(detail::get_string(json{{"id", list[i]}}, "id", file,
                                     "batch_split." + name + "[" + std::to_string(i) + "]"));
  return out;
}

namespace {

// check_dataset: pairs the timestamps contradict, vehicle frames paired twice, timestamps that
// go backwards on either side.
void check_timing(const fs::path& root, const SpdReader& reader, const ReaderOptions& options,
                  CheckReport& rep) {
  const fs::path coop_file = root / "cooperative" / "data_info.json";
  std::map<std::string, std::int64_t> vt, it;
  for (const auto& f : reader.index(Side::kVehicle)) vt[f.frame_id] = f.image_timestamp_us;
  for (const auto& f : reader.index(Side::kInfrastructure)) it[f.frame_id] = f.image_timestamp_us;
  std::map<std::string, std::size_t> first_pair;
  const auto& coop = reader.cooperative();
  for (std::size_t k = 0; k < coop.size(); ++k) {
    const auto& c = coop[k];
    const std::string field = std::string("[").append(std::to_string(k)).append("]");
    if (const auto [at, fresh] = first_pair.emplace(c.vehicle_frame, k); !fresh)
      rep.errors.push_back(SpdError(coop_file, field + ".vehicle_frame",
                                    "vehicle frame " + c.vehicle_frame +
                                        " is already paired by entry " + std::to_string(at->second))
                               .what());
    const double age_ms =
        static_cast<double>(it.at(c.infrastructure_frame) - vt.at(c.vehicle_frame)) / 1000.0;
    if (std::abs(age_ms) > options.pair_tolerance_ms)
      rep.errors.push_back(
          SpdError(coop_file, field,
                   describe(ContradictedPair{k, c.vehicle_frame, c.infrastructure_frame, age_ms},
                            options.pair_tolerance_ms))
              .what());
  }
  for (Side side : {Side::kVehicle, Side::kInfrastructure})
    for (const auto& b : backwards_frames(reader.index(side)))
      rep.errors.push_back(
          SpdError(root / side_folder(side) / "data_info.json", "image_timestamp",
                   describe(b) + (side == Side::kVehicle ? " (the reader drops it)" : ""))
              .what());
}

}  // namespace

namespace {

// check_dataset: one frame's calibrations, labels and image header (size against the
// intrinsic and the caps, principal point inside the image).
void check_frame(const fs::path& root, const SpdReader& reader, Side side,
                 const std::string& frame_id) {
  const SpdFrame f = reader.read_frame(side, frame_id, false);
  const fs::path img = root / side_folder(side) / f.image_path;
  const FileBytes file = read_image_file(img);
  if (!file.ok()) throw SpdError(img, "image_path", file.error);
  const auto h = probe_image(file.bytes);
  if (!h) throw SpdError(img, "image", "not a JPEG/PNG or corrupt header");
  if (const auto why = dimensions_problem(h->width, h->height); !why.empty())
    throw SpdError(img, "image", why);
  if ((f.intrinsic.width > 0 && f.intrinsic.width != h->width) ||
      (f.intrinsic.height > 0 && f.intrinsic.height != h->height)) {
    throw SpdError(img, "calib_camera_intrinsic.width/height",
                   "image is " + std::to_string(h->width) + "x" + std::to_string(h->height) +
                       " but the intrinsic says " + std::to_string(f.intrinsic.width) + "x" +
                       std::to_string(f.intrinsic.height));
  }
  const double cx = f.intrinsic.cam_K[2], cy = f.intrinsic.cam_K[5];
  if (cx <= 0 || cy <= 0 || cx >= h->width || cy >= h->height) {
    throw SpdError(
        root / side_folder(side) / detail::calib_path(side, "camera_intrinsic", frame_id), "cam_K",
        "principal point outside the image");
  }
}

// check_dataset: every seal/infra_frames/*.json parses and names an infrastructure frame.
void check_infra_descriptions(const fs::path& root, const SpdReader& reader, CheckReport& rep) {
  const fs::path dir = root / "seal" / "infra_frames";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  std::set<std::string> known;
  for (const auto& f : reader.index(Side::kInfrastructure)) known.insert(f.frame_id);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir, ec)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& p : files) {
    try {
      if (p.extension() != ".json" || !known.count(p.stem().string()))
        throw SpdError(p, "",
                       "names no infrastructure frame of infrastructure-side/data_info.json");
      (void)detail::parse_infra_description(detail::read_json_file(p), p);
    } catch (const SpdError& e) {
      rep.errors.push_back(e.what());
    }
  }
}

// Runs one check step; its error (an SpdError, or anything else, named by `what`) is recorded
// and the check goes on.
template <class Step>
void checked(CheckReport& rep, const std::string& what, Step&& step) {
  try {
    step();
  } catch (const SpdError& e) {
    rep.errors.push_back(e.what());
  } catch (const std::exception& e) {
    rep.errors.push_back(what + ": " + e.what());
  }
}

}  // namespace

CheckReport check_dataset(const fs::path& root, const ReaderOptions& options) {
  CheckReport rep;
  std::unique_ptr<SpdReader> reader;
  checked(rep, root.string(), [&] { reader = std::make_unique<SpdReader>(root, options); });
  if (!reader) return rep;
  rep.vehicle_frames = reader->index(Side::kVehicle).size();
  rep.infra_frames = reader->index(Side::kInfrastructure).size();
  rep.coop_pairs = reader->cooperative().size();
  check_timing(root, *reader, options, rep);
  for (Side side : {Side::kVehicle, Side::kInfrastructure})
    for (const auto& entry : reader->index(side))
      checked(rep, std::string(side_short(side)) + " frame " + entry.frame_id,
              [&] { check_frame(root, *reader, side, entry.frame_id); });
  for (const auto& entry : reader->index(Side::kVehicle))
    checked(rep, "seal/frames/" + entry.frame_id + ".json", [&] {
      if (reader->read_sidecar_frame(entry.frame_id)) ++rep.sidecar_frames;
    });
  if (options.use_sidecar) check_infra_descriptions(root, *reader, rep);
  if (rep.errors.empty())
    checked(rep, root.string(), [&] {
      LoadReport lr;
      const auto samples = reader->load_samples(&lr);
      rep.samples = samples.size();
      rep.unmatched = lr.unmatched.size();
    });
  return rep;
}

}  // namespace seal::scenarios
