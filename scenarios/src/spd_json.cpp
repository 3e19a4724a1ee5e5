// JSON <-> SPD records (spd_json.hpp).
#include "spd_json.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "seal/common/files.hpp"

namespace seal::scenarios::detail {
namespace fs = std::filesystem;

namespace {

// A DOM builder (nlohmann's own) that also tracks where in the document the parser is, so a
// parse error names the JSON pointer of the value it stopped in, and the byte where it stopped.
class PointerSax : public nlohmann::detail::json_sax_dom_parser<json> {
  using Base = nlohmann::detail::json_sax_dom_parser<json>;
  struct Level {
    bool array = false;
    std::size_t next = 0;  // array: index of the next element
    std::string key;       // object: the last key read
  };

 public:
  explicit PointerSax(json& out) : Base(out, /*allow_exceptions=*/false) {}

  bool null() { return element() && Base::null(); }
  bool boolean(bool v) { return element() && Base::boolean(v); }
  bool number_integer(json::number_integer_t v) { return element() && Base::number_integer(v); }
  bool number_unsigned(json::number_unsigned_t v) { return element() && Base::number_unsigned(v); }
  bool number_float(json::number_float_t v, const std::string& s) {
    return element() && Base::number_float(v, s);
  }
  bool string(std::string& v) { return element() && Base::string(v); }
  bool binary(json::binary_t& v) { return element() && Base::binary(v); }
  bool start_object(std::size_t n) {
    element();
    levels_.push_back({});
    return Base::start_object(n);
  }
  bool key(std::string& k) {
    levels_.back().key = k;
    return Base::key(k);
  }
  bool end_object() {
    levels_.pop_back();
    return Base::end_object();
  }
  bool start_array(std::size_t n) {
    element();
    levels_.push_back({true, 0, {}});
    return Base::start_array(n);
  }
  bool end_array() {
    levels_.pop_back();
    return Base::end_array();
  }
  template <class Exception>
  bool parse_error(std::size_t position, const std::string& /*token*/, const Exception& ex) {
    position_ = position;
    message_ = ex.what();
    // An enclosing array is inside its element next - 1; the innermost one failed at element
    // `next` (the failing value had no event yet).
    pointer_.clear();
    for (std::size_t i = 0; i < levels_.size(); ++i) {
      const Level& l = levels_[i];
      const bool last = i + 1 == levels_.size();
      pointer_ += '/';
      pointer_ += escape(l.array ? std::to_string(last ? l.next : l.next - 1) : l.key);
    }
    return false;
  }

  [[nodiscard]] std::size_t position() const { return position_; }
  [[nodiscard]] const std::string& pointer() const { return pointer_; }
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  // A value starts: in an array it is the next element.
  bool element() {
    if (!levels_.empty() && levels_.back().array)
      levels_.back().key = std::to_string(levels_.back().next++);
    return true;
  }
  static std::string escape(const std::string& k) {  // RFC 6901: ~ -> ~0, / -> ~1
    std::string out;
    for (const char c : k) out += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
    return out;
  }

  std::vector<Level> levels_;
  std::size_t position_ = 0;
  std::string pointer_, message_;
};

// "line L, column C" of byte `position` (1-based, as the parser counts it) of `text`.
std::string line_column(const std::string& text, std::size_t position) {
  std::size_t line = 1, column = 0;
  for (std::size_t i = 0; i < text.size() && i < position; ++i) {
    column = text[i] == '\n' ? 0 : column + 1;
    if (text[i] == '\n') ++line;
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

}  // namespace

json parse_json_text(const std::string& text, const fs::path& file) {
  json out;
  PointerSax sax(out);
  if (json::sax_parse(text, &sax, json::input_format_t::json, /*strict=*/true)) return out;
  // nlohmann's messages are "[json.exception.<kind>] <reason>", a parse error's reason starting
  // "parse error at line L, column C: " (said once, below).
  std::string why = sax.message();
  if (const auto p = why.find("] "); p != std::string::npos) why = why.substr(p + 2);
  if (why.rfind("parse error", 0) == 0)
    if (const auto p = why.find(": "); p != std::string::npos) why = why.substr(p + 2);
  throw SpdError(file, sax.pointer(),
                 "malformed JSON at " + line_column(text, sax.position()) + ": " + why);
}

json read_json_file(const fs::path& file) {
  std::error_code ec;
  const auto st = fs::status(file, ec);
  if (ec || !fs::exists(st)) throw SpdError(file, "", "file missing or unreadable");
  if (!fs::is_regular_file(st)) throw SpdError(file, "", "not a regular file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SpdError(file, "", "file missing or unreadable");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_json_text(text.str(), file);
}

void write_bytes_file(const fs::path& file, const void* data, std::size_t size) {
  try {
    seal::common::write_file_atomic(file, std::string(static_cast<const char*>(data), size));
  } catch (const std::runtime_error& e) {
    throw SpdError(file, "", e.what());
  }
}

void write_json_file(const fs::path& file, const json& j, int indent) {
  const std::string text = j.dump(indent);
  write_bytes_file(file, text.data(), text.size());
}

namespace {
std::string ctx_field(const std::string& ctx, const char* key) {
  return ctx.empty() ? std::string(key) : ctx + "." + key;
}

double as_number(const json& v, const fs::path& file, const std::string& field) {
  if (v.is_number()) return v.get<double>();
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    char* end = nullptr;
    const double d = std::strtod(s.c_str(), &end);
    if (!s.empty() && end == s.c_str() + s.size() && std::isfinite(d)) return d;
    throw SpdError(file, field, "not a number: \"" + s + "\"");
  }
  throw SpdError(file, field,
                 "expected a number, got " + std::string(v.type_name()) + " " + v.dump());
}

const json& member(const json& j, const char* key, const fs::path& file, const std::string& ctx) {
  if (!j.is_object()) throw SpdError(file, ctx.empty() ? key : ctx, "expected an object");
  auto it = j.find(key);
  if (it == j.end()) throw SpdError(file, ctx_field(ctx, key), "missing");
  return *it;
}

// Accepts [[a,b,c],[d,e,f],[g,h,i]] or a flat list of 9.
std::array<double, 9> parse_matrix3(const json& v, const fs::path& file, const std::string& field) {
  std::array<double, 9> m{};
  if (v.is_array() && v.size() == 3 && v[0].is_array()) {
    for (int r = 0; r < 3; ++r) {
      if (!v[r].is_array() || v[r].size() != 3)
        throw SpdError(file, field, "expected a 3x3 matrix");
      for (int c = 0; c < 3; ++c) m[r * 3 + c] = as_number(v[r][c], file, field);
    }
    return m;
  }
  if (v.is_array() && v.size() == 9) {
    for (int i = 0; i < 9; ++i) m[i] = as_number(v[i], file, field);
    return m;
  }
  throw SpdError(file, field, "expected a 3x3 matrix");
}

// Accepts [[x],[y],[z]] or [x,y,z].
std::array<double, 3> parse_vector3(const json& v, const fs::path& file, const std::string& field) {
  std::array<double, 3> t{};
  if (!v.is_array() || v.size() != 3) throw SpdError(file, field, "expected 3 values");
  for (int i = 0; i < 3; ++i) {
    const json& e = v[i];
    if (e.is_array()) {
      if (e.size() != 1) throw SpdError(file, field, "expected [[x],[y],[z]]");
      t[i] = as_number(e[0], file, field);
    } else {
      t[i] = as_number(e, file, field);
    }
  }
  return t;
}

// An integer within int range (a double outside it would not convert).
int as_int(const json& v, const fs::path& file, const std::string& field) {
  const double d = as_number(v, file, field);
  if (std::floor(d) != d || std::abs(d) > std::numeric_limits<int>::max())
    throw SpdError(file, field, "expected an integer, got " + v.dump());
  return static_cast<int>(d);
}

json pose_json(const seal::geometry::Pose2& p) { return json::array({p.x, p.y, p.yaw}); }

seal::geometry::Pose2 parse_pose(const json& v, const fs::path& file, const std::string& field) {
  if (!v.is_array() || v.size() != 3) throw SpdError(file, field, "expected [x, y, yaw]");
  return {as_number(v[0], file, field), as_number(v[1], file, field), as_number(v[2], file, field)};
}
}  // namespace

double get_number(const json& j, const char* key, const fs::path& file, const std::string& ctx) {
  return as_number(member(j, key, file, ctx), file, ctx_field(ctx, key));
}

std::string get_string(const json& j, const char* key, const fs::path& file,
                       const std::string& ctx) {
  const json& v = member(j, key, file, ctx);
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  throw SpdError(file, ctx_field(ctx, key), "expected a string, got " + std::string(v.type_name()));
}

std::string get_string_or(const json& j, const char* key, const fs::path& file,
                          const std::string& ctx) {
  return j.contains(key) ? get_string(j, key, file, ctx) : std::string();
}

std::int64_t parse_timestamp(const json& j, const char* key, const fs::path& file,
                             const std::string& ctx) {
  const json& v = member(j, key, file, ctx);
  const std::string field = ctx_field(ctx, key);
  if (v.is_number_integer()) return v.get<std::int64_t>();
  if (v.is_number_float()) return static_cast<std::int64_t>(std::llround(v.get<double>()));
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    std::size_t pos = 0;
    try {
      // Microsecond integer strings; a decimal string in seconds is also accepted.
      if (s.find('.') != std::string::npos) {
        const double sec = std::stod(s, &pos);
        if (pos == s.size()) return static_cast<std::int64_t>(std::llround(sec * 1e6));
      } else {
        const long long us = std::stoll(s, &pos);
        if (pos == s.size()) return us;
      }
    } catch (const std::logic_error&) {
      // fall through to the error below
    }
    throw SpdError(file, field, "not a timestamp: \"" + s + "\"");
  }
  throw SpdError(file, field, "expected a timestamp string");
}

RigidTransform parse_transform(const json& j0, const fs::path& file) {
  const json* j = &j0;
  std::string ctx;
  if (j0.is_object() && j0.contains("transform")) {
    j = &j0["transform"];
    ctx = "transform";
  }
  RigidTransform t;
  t.rotation = parse_matrix3(member(*j, "rotation", file, ctx), file, ctx_field(ctx, "rotation"));
  t.translation =
      parse_vector3(member(*j, "translation", file, ctx), file, ctx_field(ctx, "translation"));
  return t;
}

json transform_json(const RigidTransform& t) {
  const auto& r = t.rotation;
  return json{
      {"rotation", json::array({json::array({r[0], r[1], r[2]}), json::array({r[3], r[4], r[5]}),
                                json::array({r[6], r[7], r[8]})})},
      {"translation", json::array({json::array({t.translation[0]}), json::array({t.translation[1]}),
                                   json::array({t.translation[2]})})}};
}

CameraIntrinsic parse_intrinsic(const json& j, const fs::path& file) {
  CameraIntrinsic k;
  if (j.is_object() && j.contains("cam_K")) {
    k.cam_K = parse_matrix3(j["cam_K"], file, "cam_K");
  } else if (j.is_object() && j.contains("P")) {  // some releases give a 3x4 projection
    const json& p = j["P"];
    if (!p.is_array() || p.size() != 12) throw SpdError(file, "P", "expected 12 values");
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) k.cam_K[r * 3 + c] = as_number(p[r * 4 + c], file, "P");
  } else {
    throw SpdError(file, "cam_K", "missing");
  }
  if (j.contains("cam_D")) {
    const json& d = j["cam_D"];
    if (!d.is_array()) throw SpdError(file, "cam_D", "expected a list");
    for (const auto& v : d) k.cam_D.push_back(as_number(v, file, "cam_D"));
  }
  if (j.contains("width")) k.width = as_int(j["width"], file, "width");
  if (j.contains("height")) k.height = as_int(j["height"], file, "height");
  if (!(k.cam_K[0] > 0) || !(k.cam_K[4] > 0) || k.cam_K[6] != 0 || k.cam_K[7] != 0 ||
      k.cam_K[8] != 1) {
    throw SpdError(file, "cam_K", "not a camera matrix (fx, fy > 0, last row 0 0 1)");
  }
  return k;
}

json intrinsic_json(const CameraIntrinsic& k) {
  json j{{"cam_K", json::array()}, {"cam_D", k.cam_D}};
  for (double v : k.cam_K) j["cam_K"].push_back(v);
  if (k.width > 0) j["width"] = k.width;
  if (k.height > 0) j["height"] = k.height;
  return j;
}

std::vector<SpdLabel> parse_labels(const json& j, const fs::path& file) {
  if (!j.is_array()) throw SpdError(file, "", "expected a list of labels");
  std::vector<SpdLabel> out;
  out.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) {
    const json& e = j[i];
    const std::string c = "[" + std::to_string(i) + "]";
    SpdLabel l;
    l.type = get_string(e, "type", file, c);
    l.track_id = e.contains("track_id") ? get_string(e, "track_id", file, c) : std::string();
    l.truncated_state = e.contains("truncated_state")
                            ? as_int(e["truncated_state"], file, c + ".truncated_state")
                            : 0;
    l.occluded_state =
        e.contains("occluded_state") ? as_int(e["occluded_state"], file, c + ".occluded_state") : 0;
    l.alpha = e.contains("alpha") ? as_number(e["alpha"], file, c + ".alpha") : 0.0;
    if (e.contains("2d_box")) {
      const json& b = e["2d_box"];
      const std::string bc = c + ".2d_box";
      l.xmin = get_number(b, "xmin", file, bc);
      l.ymin = get_number(b, "ymin", file, bc);
      l.xmax = get_number(b, "xmax", file, bc);
      l.ymax = get_number(b, "ymax", file, bc);
    } else {
      l.box_2d_missing = true;  // refused where a box is needed (the RSU hazard boxes)
    }
    const json& d = member(e, "3d_dimensions", file, c);
    const std::string dc = c + ".3d_dimensions";
    l.h = get_number(d, "h", file, dc);
    l.w = get_number(d, "w", file, dc);
    l.l = get_number(d, "l", file, dc);
    const json& p = member(e, "3d_location", file, c);
    const std::string pc = c + ".3d_location";
    l.x = get_number(p, "x", file, pc);
    l.y = get_number(p, "y", file, pc);
    l.z = get_number(p, "z", file, pc);
    l.rotation = get_number(e, "rotation", file, c);
    if (l.h < 0 || l.w < 0 || l.l < 0) throw SpdError(file, dc, "negative dimension");
    out.push_back(std::move(l));
  }
  return out;
}

json labels_json(const std::vector<SpdLabel>& labels) {
  json a = json::array();
  for (const auto& l : labels) {
    json e{{"type", l.type},
           {"track_id", l.track_id},
           {"truncated_state", l.truncated_state},
           {"occluded_state", l.occluded_state},
           {"alpha", l.alpha},
           {"3d_dimensions", {{"h", l.h}, {"w", l.w}, {"l", l.l}}},
           {"3d_location", {{"x", l.x}, {"y", l.y}, {"z", l.z}}},
           {"rotation", l.rotation}};
    if (!l.box_2d_missing)
      e["2d_box"] = {{"xmin", l.xmin}, {"ymin", l.ymin}, {"xmax", l.xmax}, {"ymax", l.ymax}};
    a.push_back(std::move(e));
  }
  return a;
}

std::string calib_path(Side side, const char* kind, const std::string& frame_id) {
  (void)side;
  return std::string("calib/") + kind + "/" + frame_id + ".json";
}

std::string label_path(Side side, bool camera, const std::string& frame_id) {
  const char* kind = camera ? "camera" : (side == Side::kVehicle ? "lidar" : "virtuallidar");
  return std::string("label/") + kind + "/" + frame_id + ".json";
}

namespace {
const char* kKnownVehicleKeys[] = {"frame_id",
                                   "sequence_id",
                                   "image_path",
                                   "pointcloud_path",
                                   "calib_camera_intrinsic_path",
                                   "calib_lidar_to_camera_path",
                                   "calib_lidar_to_novatel_path",
                                   "calib_novatel_to_world_path",
                                   "label_camera_std_path",
                                   "label_lidar_std_path",
                                   "image_timestamp",
                                   "pointcloud_timestamp",
                                   "intersection_loc"};
const char* kKnownInfraKeys[] = {"frame_id",
                                 "sequence_id",
                                 "image_path",
                                 "pointcloud_path",
                                 "calib_camera_intrinsic_path",
                                 "calib_virtuallidar_to_camera_path",
                                 "calib_virtuallidar_to_world_path",
                                 "label_camera_std_path",
                                 "label_lidar_std_path",
                                 "image_timestamp",
                                 "pointcloud_timestamp",
                                 "intersection_loc"};
}  // namespace

// The calib/label paths of a data_info entry are kept in SpdFrame::extra under their key so a
// dataset with non-default paths reads and round-trips; the defaults are used when absent.
SpdFrame parse_frame_info(const json& j, Side side, const fs::path& file, std::size_t index) {
  const std::string c = "[" + std::to_string(index) + "]";
  if (!j.is_object()) throw SpdError(file, c, "expected an object");
  SpdFrame f;
  f.side = side;
  f.frame_id = get_string(j, "frame_id", file, c);
  f.sequence_id = j.contains("sequence_id") ? get_string(j, "sequence_id", file, c) : std::string();
  f.image_path = get_string(j, "image_path", file, c);
  f.pointcloud_path = get_string_or(j, "pointcloud_path", file, c);
  f.image_timestamp_us = parse_timestamp(j, "image_timestamp", file, c);
  f.pointcloud_timestamp_us = j.contains("pointcloud_timestamp")
                                  ? parse_timestamp(j, "pointcloud_timestamp", file, c)
                                  : f.image_timestamp_us;
  f.intersection_loc = get_string_or(j, "intersection_loc", file, c);
  std::vector<std::string> known;
  if (side == Side::kVehicle)
    known.assign(std::begin(kKnownVehicleKeys), std::end(kKnownVehicleKeys));
  else
    known.assign(std::begin(kKnownInfraKeys), std::end(kKnownInfraKeys));
  for (auto it = j.begin(); it != j.end(); ++it) {
    const bool is_path = it.key().rfind("calib_", 0) == 0 || it.key().rfind("label_", 0) == 0;
    if (is_path && !it.value().is_string())
      throw SpdError(file, c + "." + it.key(), "expected a path string");
    bool k = false;
    for (const auto& s : known) k = k || s == it.key();
    if (!k || is_path) f.extra[it.key()] = it.value().dump();
  }
  return f;
}

json frame_info_json(const SpdFrame& f) {
  json j;
  j["frame_id"] = f.frame_id;
  j["sequence_id"] = f.sequence_id;
  j["image_path"] = f.image_path;
  if (!f.pointcloud_path.empty()) j["pointcloud_path"] = f.pointcloud_path;
  const bool v = f.side == Side::kVehicle;
  j["calib_camera_intrinsic_path"] = calib_path(f.side, "camera_intrinsic", f.frame_id);
  if (v) {
    j["calib_lidar_to_camera_path"] = calib_path(f.side, "lidar_to_camera", f.frame_id);
    j["calib_lidar_to_novatel_path"] = calib_path(f.side, "lidar_to_novatel", f.frame_id);
    j["calib_novatel_to_world_path"] = calib_path(f.side, "novatel_to_world", f.frame_id);
  } else {
    j["calib_virtuallidar_to_camera_path"] =
        calib_path(f.side, "virtuallidar_to_camera", f.frame_id);
    j["calib_virtuallidar_to_world_path"] = calib_path(f.side, "virtuallidar_to_world", f.frame_id);
  }
  j["label_camera_std_path"] = label_path(f.side, true, f.frame_id);
  j["label_lidar_std_path"] = label_path(f.side, false, f.frame_id);
  j["image_timestamp"] = std::to_string(f.image_timestamp_us);
  j["pointcloud_timestamp"] = std::to_string(f.pointcloud_timestamp_us);
  j["intersection_loc"] = f.intersection_loc;
  for (const auto& [k, text] : f.extra) j[k] = json::parse(text);
  return j;
}

SpdCoopInfo parse_coop(const json& j, const fs::path& file, std::size_t index) {
  const std::string c = "[" + std::to_string(index) + "]";
  SpdCoopInfo x;
  x.vehicle_frame = get_string(j, "vehicle_frame", file, c);
  x.infrastructure_frame = get_string(j, "infrastructure_frame", file, c);
  x.vehicle_sequence = get_string_or(j, "vehicle_sequence", file, c);
  x.infrastructure_sequence = get_string_or(j, "infrastructure_sequence", file, c);
  if (j.contains("system_error_offset")) {
    const json& o = j["system_error_offset"];
    x.delta_x = get_number(o, "delta_x", file, c + ".system_error_offset");
    x.delta_y = get_number(o, "delta_y", file, c + ".system_error_offset");
  }
  return x;
}

json coop_json(const SpdCoopInfo& x) {
  return json{{"vehicle_frame", x.vehicle_frame},
              {"infrastructure_frame", x.infrastructure_frame},
              {"vehicle_sequence", x.vehicle_sequence},
              {"infrastructure_sequence", x.infrastructure_sequence},
              {"system_error_offset", {{"delta_x", x.delta_x}, {"delta_y", x.delta_y}}}};
}

SidecarFrame parse_sidecar_frame(const json& j, const fs::path& file) {
  if (!j.is_object()) throw SpdError(file, "", "expected an object");
  SidecarFrame f;
  f.vehicle_frame_id = get_string(j, "vehicle_frame_id", file, "");
  f.infra_frame_id = get_string_or(j, "infra_frame_id", file, "");
  f.description = get_string_or(j, "description", file, "");
  f.infra_description = get_string_or(j, "infra_description", file, "");
  f.intention = get_string_or(j, "intention", file, "");
  {  // required: the sample's ego state comes from here, 0 would be a silent stand-still
    const json& e = member(j, "ego", file, "");
    f.ego_speed = get_number(e, "speed", file, "ego");
    f.ego_accel = get_number(e, "accel", file, "ego");
    f.ego_yaw_rate = get_number(e, "yaw_rate", file, "ego");
  }
  if (j.contains("history")) {
    const json& h = j["history"];
    if (!h.is_array()) throw SpdError(file, "history", "expected a list");
    for (std::size_t i = 0; i < h.size(); ++i)
      f.history.push_back(parse_pose(h[i], file, "history"));
  }
  if (j.contains("future")) {
    const json& fu = j["future"];
    if (!fu.is_array() || fu.size() != seal::geometry::kNumWaypoints)
      throw SpdError(file, "future", "expected 10 poses");
    std::array<seal::geometry::Pose2, seal::geometry::kNumWaypoints> a{};
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = parse_pose(fu[i], file, "future");
    f.future = a;
  }
  if (j.contains("future_obstacles")) {
    const json& fo = j["future_obstacles"];
    if (!fo.is_array() || fo.size() != seal::geometry::kNumWaypoints)
      throw SpdError(file, "future_obstacles", "expected 10 lists");
    std::array<std::vector<TrackedBox>, seal::geometry::kNumWaypoints> a;
    for (std::size_t s = 0; s < a.size(); ++s) {
      if (!fo[s].is_array()) throw SpdError(file, "future_obstacles", "expected a list per step");
      for (std::size_t i = 0; i < fo[s].size(); ++i) {
        const json& b = fo[s][i];
        const std::string c =
            "future_obstacles[" + std::to_string(s) + "][" + std::to_string(i) + "]";
        TrackedBox t;
        t.box.x = get_number(b, "x", file, c);
        t.box.y = get_number(b, "y", file, c);
        t.box.length = get_number(b, "l", file, c);
        t.box.width = get_number(b, "w", file, c);
        t.box.yaw = get_number(b, "yaw", file, c);
        const int cls = as_int(member(b, "cls", file, c), file, c + ".cls");
        if (cls < 0 || cls > 5) throw SpdError(file, c + ".cls", "class out of range 0..5");
        t.box.cls = static_cast<seal::geometry::ObstacleClass>(cls);
        t.track_id = get_string_or(b, "track_id", file, c);
        a[s].push_back(t);
      }
    }
    f.future_obstacles = std::move(a);
  }
  if (j.contains("infra_only_agents")) {
    f.infra_only_agents = as_int(j["infra_only_agents"], file, "infra_only_agents");
    if (f.infra_only_agents < 0)
      throw SpdError(file, "infra_only_agents",
                     "must be a count >= 0, got " + std::to_string(f.infra_only_agents));
  }
  if (j.contains("future_yield_hidden")) {
    f.future_yield_hidden = as_int(j["future_yield_hidden"], file, "future_yield_hidden");
    if (f.future_yield_hidden < 0 || f.future_yield_hidden > 2)
      throw SpdError(file, "future_yield_hidden",
                     "must be 0, 1 or 2, got " + std::to_string(f.future_yield_hidden));
  }
  if (j.contains("future_yield_hidden_ids")) {
    const json& ids = j.at("future_yield_hidden_ids");
    if (!ids.is_array())
      throw SpdError(file, "future_yield_hidden_ids", "must be an array of track id strings");
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (!ids[i].is_string())
        throw SpdError(file, "future_yield_hidden_ids[" + std::to_string(i) + "]",
                       "must be a track id string, got " + ids[i].dump());
      f.future_yield_hidden_ids.push_back(ids[i].get<std::string>());
    }
    f.future_yield_hidden_ids_known = true;
  }
  return f;
}

json sidecar_frame_json(const SidecarFrame& f) {
  json j{{"vehicle_frame_id", f.vehicle_frame_id},
         {"infra_frame_id", f.infra_frame_id},
         {"description", f.description},
         {"infra_description", f.infra_description},
         {"intention", f.intention},
         {"ego", {{"speed", f.ego_speed}, {"accel", f.ego_accel}, {"yaw_rate", f.ego_yaw_rate}}}};
  j["history"] = json::array();
  for (const auto& p : f.history) j["history"].push_back(pose_json(p));
  if (f.future) {
    j["future"] = json::array();
    for (const auto& p : *f.future) j["future"].push_back(pose_json(p));
  }
  if (f.future_obstacles) {
    json fo = json::array();
    for (const auto& step : *f.future_obstacles) {
      json s = json::array();
      for (const auto& t : step) {
        s.push_back(json{{"x", t.box.x},
                         {"y", t.box.y},
                         {"l", t.box.length},
                         {"w", t.box.width},
                         {"yaw", t.box.yaw},
                         {"cls", static_cast<int>(t.box.cls)},
                         {"track_id", t.track_id}});
      }
      fo.push_back(std::move(s));
    }
    j["future_obstacles"] = std::move(fo);
  }
  if (f.infra_only_agents >= 0) j["infra_only_agents"] = f.infra_only_agents;
  if (f.future_yield_hidden >= 0) j["future_yield_hidden"] = f.future_yield_hidden;
  if (f.future_yield_hidden_ids_known) j["future_yield_hidden_ids"] = f.future_yield_hidden_ids;
  return j;
}

std::string parse_infra_description(const json& j, const fs::path& file) {
  if (!j.is_object())
    throw SpdError(
        file, "",
        "expected an object {\"description\": \"...\"}, got " + std::string(j.type_name()));
  const json& d = member(j, "description", file, "");
  if (!d.is_string())
    throw SpdError(file, "description",
                   "expected a string, got " + std::string(d.type_name()) + " " + d.dump());
  return d.get<std::string>();
}

std::map<std::string, SidecarSequence> parse_sequences(const json& j, const fs::path& file) {
  std::map<std::string, SidecarSequence> out;
  const json& seqs = member(j, "sequences", file, "");
  if (!seqs.is_object())
    throw SpdError(file, "sequences", "expected an object keyed by sequence id");
  for (auto it = seqs.begin(); it != seqs.end(); ++it) {
    const std::string c = "sequences." + it.key();
    SidecarSequence s;
    s.sequence_id = it.key();
    const double label = get_number(it.value(), "scenario_label", file, c);
    if (label != 0 && label != 1 && label != 2)
      throw SpdError(file, c + ".scenario_label", "must be 0, 1 or 2");
    s.scenario_label = static_cast<int>(label);
    const json& v = it.value();
    s.source_sequence =
        v.contains("source_sequence") ? get_string(v, "source_sequence", file, c) : it.key();
    s.weather_preset = get_string_or(v, "weather_preset", file, c);
    s.layout = get_string_or(v, "layout", file, c);
    s.intention = get_string_or(v, "intention", file, c);
    out[s.sequence_id] = s;
  }
  return out;
}

json sequences_json(const std::map<std::string, SidecarSequence>& seqs) {
  json j{{"sequences", json::object()}};
  for (const auto& [id, s] : seqs) {
    j["sequences"][id] = json{{"scenario_label", s.scenario_label},
                              {"source_sequence", s.source_sequence},
                              {"weather_preset", s.weather_preset},
                              {"layout", s.layout},
                              {"intention", s.intention}};
  }
  return j;
}

std::string rotation_problem(const RigidTransform& t) {
  const auto& r = t.rotation;
  double err = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      double d = 0;
      for (int k = 0; k < 3; ++k) d += r[a * 3 + k] * r[b * 3 + k];
      err = std::max(err, std::abs(d - (a == b ? 1.0 : 0.0)));
    }
  const double det = r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6]) +
                     r[2] * (r[3] * r[7] - r[4] * r[6]);
  if (!std::isfinite(err) || err > 1e-3) {
    std::ostringstream os;
    os << "rotation is not orthonormal (max |R R^T - I| = " << err << ")";
    return os.str();
  }
  if (det <= 0) return "rotation has a non-positive determinant";
  for (double v : t.translation)
    if (!std::isfinite(v)) return "translation is not finite";
  return "";
}

}  // namespace seal::scenarios::detail
