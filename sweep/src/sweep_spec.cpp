#include "seal/sweep/sweep_spec.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "seal/agents/run_files.hpp"
#include "seal/channel/link_profile.hpp"
#include "seal/common/config.hpp"
#include "seal_embedded/sweep_schema.hpp"

namespace seal::sweep {

namespace fs = std::filesystem;

const char* axis_kind_name(AxisKind k) {
  switch (k) {
    case AxisKind::kBandwidth: return "bandwidth_mbps";
    case AxisKind::kLoss: return "loss";
    case AxisKind::kDelay: return "delay_ms";
    case AxisKind::kProfile: return "profile";
    case AxisKind::kEncoding: return "encoding";
    case AxisKind::kWeather: return "weather";
    case AxisKind::kSeed: return "seed";
    case AxisKind::kScenarioField: return "<scenario field>";
  }
  return "?";
}

const AxisValue* Point::value(const std::string& axis) const {
  for (const auto& v : values) {
    if (v.axis == axis) return &v;
  }
  return nullptr;
}

namespace {

std::string flow(const YAML::Node& n) {
  YAML::Emitter out;
  out.SetMapFormat(YAML::Flow);
  out.SetSeqFormat(YAML::Flow);
  out.SetDoublePrecision(12);
  out << n;
  return out.c_str();
}

std::string fmt_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

// Keeps [A-Za-z0-9._-]; everything else becomes '-'.
std::string sanitize(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
    out += ok ? c : '-';
  }
  for (auto pos = out.find("--"); pos != std::string::npos; pos = out.find("--")) out.erase(pos, 1);
  if (!out.empty() && out.front() == '-') out.erase(0, 1);
  if (!out.empty() && out.back() == '-') out.pop_back();
  return out.empty() ? "x" : out;
}

// Deep merge: keys of `over` replace / extend `base` (mappings merged recursively).
YAML::Node merge(const YAML::Node& base, const YAML::Node& over) {
  if (!over.IsMap() || !base.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    const std::string k = kv.first.as<std::string>();
    out[k] =
        out[k].IsDefined() && out[k].IsMap() ? merge(out[k], kv.second) : YAML::Clone(kv.second);
  }
  return out;
}

const seal::common::Schema& sweep_schema() {
  static const seal::common::Schema schema(seal::embedded::sweep_schema);
  return schema;
}

// Cartesian product of the axes' value lists, first axis slowest.
std::vector<std::vector<AxisValue>> grid(const std::vector<std::vector<AxisValue>>& lists) {
  std::vector<std::vector<AxisValue>> rows(1);
  for (const auto& list : lists) {
    std::vector<std::vector<AxisValue>> next;
    for (const auto& r : rows) {
      for (const auto& v : list) {
        auto n = r;
        n.push_back(v);
        next.push_back(std::move(n));
      }
    }
    rows = std::move(next);
  }
  return rows;
}

// Reads a sweep file: the schema checks types, ranges and field names; this class converts the
// values and checks what the schema cannot (names that must exist, cross-field rules, points as
// scenarios).
class Parser {
 public:
  Parser(fs::path file, LoadOptions options)
      : file_(std::move(file)), options_(std::move(options)) {
    dir_ = file_.has_parent_path() ? file_.parent_path() : fs::path(".");
  }

  [[noreturn]] void fail(const YAML::Node& node, const std::string& field,
                         const std::string& what) const {
    seal::common::fail_at(node, file_.string(), field, what);
  }

  SweepSpec parse(const std::string& text) {
    YAML::Node root = seal::common::parse_yaml(text, file_.string());
    if (!root.IsMap()) throw SweepError(file_.string(), 1, 1, "", "a sweep file is a YAML mapping");
    sweep_schema().validate(root, file_.string());
    SweepSpec spec;
    spec.file = file_;
    spec.name = root["name"].Scalar();
    if (sanitize(spec.name) != spec.name)
      fail(root["name"], "name", "use letters, digits, '-', '_' or '.' only");
    if (root["description"] && !root["description"].IsNull())
      spec.description = root["description"].Scalar();
    const std::string scenario = root["scenario"].Scalar();
    spec.scenario = fs::path(scenario).is_absolute() ? fs::path(scenario)
                                                     : (dir_ / scenario).lexically_normal();
    if (spec.scenario.is_relative()) spec.scenario = fs::absolute(spec.scenario).lexically_normal();
    if (!fs::exists(spec.scenario))
      fail(root["scenario"], "scenario", "no such file: " + spec.scenario.string());
    if (root["concurrency"]) spec.concurrency = root["concurrency"].as<int>();
    if (root["report"] && root["report"]["knee_min_distance"]) {
      spec.knee_min_distance = root["report"]["knee_min_distance"].as<double>();
    }
    parse_set(root["set"], spec);
    spec.set.insert(spec.set.end(), options_.extra_set.begin(), options_.extra_set.end());
    load_base(root, spec);
    parse_link(root["link"]);
    const std::vector<std::vector<AxisValue>> rows = point_values(root, spec);
    make_points(rows, spec);
    if (options_.validate_points) validate_points(spec);
    return spec;
  }

 private:
  [[noreturn]] void fail_at(const AxisValue& v, const std::string& what) const {
    throw SweepError(file_.string(), v.line, v.column, v.field, what);
  }

  // A finite number (the schema has checked it is a number in range).
  double finite(const YAML::Node& n, const std::string& field) const {
    const double v = n.as<double>();
    if (!std::isfinite(v)) fail(n, field, "expected a finite number, got '" + n.Scalar() + "'");
    return v;
  }

  void parse_set(const YAML::Node& set, SweepSpec& spec) {
    if (!set.IsDefined() || set.IsNull()) return;
    for (const auto& kv : set) {
      const std::string key = kv.first.as<std::string>();
      if (key.empty() ||
          key.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_.") != std::string::npos) {
        fail(kv.first, "set." + key, "expected a scenario field path such as vehicle.model");
      }
      spec.set.push_back(key + "=" + flow(kv.second));
      set_nodes_.emplace_back(key, kv.first);
    }
  }

  YAML::Node set_node(const std::string& field) const {
    for (const auto& [k, n] : set_nodes_) {
      if (field == k || field.rfind(k + ".", 0) == 0 || k.rfind(field, 0) == 0) return n;
    }
    return YAML::Node();
  }

  // The base scenario with `set` applied: its time scale converts axis values to the wall clock.
  void load_base(const YAML::Node& root, SweepSpec& spec) {
    try {
      spec.base = seal::agents::load_scenario(spec.scenario, spec.set, options_.base_dir);
    } catch (const seal::agents::ScenarioError& e) {
      const YAML::Node at = e.file() == "--set" ? set_node(e.field()) : root["scenario"];
      fail(at, e.file() == "--set" ? "set." + e.field() : "scenario",
           "the base scenario with `set` applied is invalid: " + std::string(e.what()));
    }
    time_scale_ = spec.base.time_scale;
  }

  // The link template (and the profile it extends), checked on its own.
  void parse_link(const YAML::Node& link) {
    link_template_ = link;
    if (!link_template_.IsDefined() || link_template_.IsNull()) return;
    if (link_template_["from"].IsDefined())
      link_from_ = profile_yaml(link_template_["from"], "link.from");
    for (const char* part : {"rate", "medium"}) {
      const YAML::Node& tmpl = link_template_;
      const YAML::Node r = tmpl.IsMap() ? tmpl[part] : YAML::Node();
      const YAML::Node n = r && r.IsMap() ? r["rate_bps"] : YAML::Node();
      double bps = 0.0;  // not a number: the profile check below says so
      if (n && n.IsScalar() && YAML::convert<double>::decode(n, bps))
        check_wall_rate(n, std::string("link.") + part + ".rate_bps", bps, 1.0, "bit/s");
    }
    YAML::Node t = build_link(nullptr, nullptr, nullptr, nullptr, "template");
    check_profile(t, link_template_, "link");
  }

  // Every point's axis values: the grid of `axes` or the list of `points`.
  std::vector<std::vector<AxisValue>> point_values(const YAML::Node& root, SweepSpec& spec) const {
    const YAML::Node axes = root["axes"];
    const YAML::Node points = root["points"];
    if (axes.IsDefined() && points.IsDefined())
      fail(points, "points", "give either axes (a full grid) or points (a list), not both");
    if (axes.IsDefined()) {
      if (axes.size() == 0) fail(axes, "axes", "expected a mapping of axis name -> list of values");
      check_grid_size(axes);
      std::vector<std::vector<AxisValue>> lists;
      for (const auto& kv : axes) {
        const std::string name = kv.first.as<std::string>();
        check_axis_name(kv.first, name, "axes." + name);
        spec.axes.push_back(name);
        std::vector<AxisValue> vals;
        for (std::size_t i = 0; i < kv.second.size(); ++i) {
          vals.push_back(
              axis_value(name, kv.second[i], "axes." + name + "[" + std::to_string(i) + "]"));
        }
        lists.push_back(std::move(vals));
      }
      return grid(lists);
    }
    if (!points.IsDefined())
      fail(root, "axes", "missing: give axes (a full grid) or points (a list)");
    if (points.size() > kMaxSweepPoints) {
      fail(points, "points",
           std::to_string(points.size()) + " points, above the limit of " +
               std::to_string(kMaxSweepPoints) + " points per sweep");
    }
    std::vector<std::vector<AxisValue>> rows;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const YAML::Node p = points[i];
      const std::string pf = "points[" + std::to_string(i) + "]";
      if (p.size() == 0) fail(p, pf, "expected a non-empty mapping of axis: value");
      std::vector<AxisValue> row;
      for (const auto& kv : p) {
        const std::string name = kv.first.as<std::string>();
        check_axis_name(kv.first, name, pf + "." + name);
        if (std::find(spec.axes.begin(), spec.axes.end(), name) == spec.axes.end())
          spec.axes.push_back(name);
        row.push_back(axis_value(name, kv.second, pf + "." + name));
      }
      rows.push_back(std::move(row));
    }
    return rows;
  }

  // The grid's number of points (the product of the axis sizes, overflow-checked) is at most
  // kMaxSweepPoints; checked before any value is read or any point built.
  void check_grid_size(const YAML::Node& axes) const {
    std::uint64_t count = 1;
    bool overflow = false;
    std::string sizes;
    for (const auto& kv : axes) {
      const std::uint64_t n = kv.second.IsSequence() ? kv.second.size() : 1;
      sizes += (sizes.empty() ? "" : " x ") + std::to_string(n);
      overflow = overflow || __builtin_mul_overflow(count, n, &count);
    }
    if (!overflow && count <= kMaxSweepPoints) return;
    const std::string total = overflow ? "more than 2^64" : std::to_string(count);
    fail(axes, "axes",
         "the grid has " + sizes + " = " + total + " points, above the limit of " +
             std::to_string(kMaxSweepPoints) +
             " points per sweep (split the sweep, or list the combinations needed under `points`)");
  }

  // Points in order, their values in axis order, ids unique.
  void make_points(const std::vector<std::vector<AxisValue>>& rows, SweepSpec& spec) const {
    std::set<std::string> ids;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      Point p;
      p.index = i;
      for (const auto& a : spec.axes) {
        for (const auto& v : rows[i]) {
          if (v.axis == a) p.values.push_back(v);
        }
      }
      for (const auto& v : p.values) p.id += (p.id.empty() ? "" : "_") + v.slug;
      // The id names the point's run folder (runs/<id>, runs/<id>.attempt-N): keep it well
      // inside the file system's 255-byte limit on a name.
      constexpr std::size_t kMaxIdChars = 200;
      if (p.id.size() > kMaxIdChars) {
        fail_at(p.values.back(), "point id '" + p.id.substr(0, 40) + "...' is " +
                                     std::to_string(p.id.size()) +
                                     " characters; ids name run folders and are limited to " +
                                     std::to_string(kMaxIdChars) + " (use shorter labels)");
      }
      if (!ids.insert(p.id).second) {
        fail_at(p.values.front(),
                "duplicate point '" + p.id + "' (two points with the same axis values)");
      }
      p.overrides = overrides_of(p);
      spec.points.push_back(std::move(p));
    }
  }

  void validate_points(const SweepSpec& spec) const {
    for (const auto& p : spec.points) {
      auto all = spec.set;
      all.insert(all.end(), p.overrides.begin(), p.overrides.end());
      try {
        (void)seal::agents::load_scenario(spec.scenario, all, options_.base_dir);
      } catch (const seal::agents::ScenarioError& e) {
        fail_at(blame(p, e.field()),
                "point '" + p.id + "' is not a valid scenario: " + std::string(e.what()));
      }
    }
  }

  void check_axis_name(const YAML::Node& key_node, const std::string& name,
                       const std::string& field) const {
    static const std::set<std::string> known = {"bandwidth_mbps", "loss",    "delay_ms", "profile",
                                                "encoding",       "weather", "seed"};
    if (known.count(name)) return;
    if (name.find('.') != std::string::npos &&
        name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_.") == std::string::npos) {
      if (name.rfind("links.", 0) == 0 || name == "time_scale") {
        fail(key_node, field,
             "use the bandwidth_mbps / loss / delay_ms / profile axes for the link");
      }
      return;
    }
    fail(
        key_node, field,
        "unknown axis '" + name +
            "' (expected one of: bandwidth_mbps, loss, delay_ms, profile, encoding, weather, seed, "
            "or a scenario field path such as vehicle.staleness_ms)");
  }

  static AxisKind kind_of(const std::string& name) {
    if (name == "bandwidth_mbps") return AxisKind::kBandwidth;
    if (name == "loss") return AxisKind::kLoss;
    if (name == "delay_ms") return AxisKind::kDelay;
    if (name == "profile") return AxisKind::kProfile;
    if (name == "encoding") return AxisKind::kEncoding;
    if (name == "weather") return AxisKind::kWeather;
    if (name == "seed") return AxisKind::kSeed;
    return AxisKind::kScenarioField;
  }

  // A mapping value may carry `label`; returns it (and removes it from `out`).
  static std::string take_label(YAML::Node& out) {
    std::string label;
    if (out.IsMap() && out["label"].IsDefined()) {
      label = out["label"].as<std::string>();
      out.remove("label");
    }
    return label;
  }

  AxisValue axis_value(const std::string& axis, const YAML::Node& n,
                       const std::string& field) const {
    AxisValue v;
    v.axis = axis;
    v.kind = kind_of(axis);
    v.field = field;
    if (!n.Mark().is_null()) {
      v.line = n.Mark().line + 1;
      v.column = n.Mark().column + 1;
    }
    if (!n.IsDefined() || n.IsNull()) fail(n, field, "missing value");
    switch (v.kind) {
      case AxisKind::kBandwidth: bandwidth_value(n, v); break;
      case AxisKind::kLoss: loss_value(n, v); break;
      case AxisKind::kDelay: delay_value(n, v); break;
      case AxisKind::kProfile:
        (void)profile_yaml(n, field);
        v.label = n.Scalar();
        v.slug = sanitize(fs::path(n.Scalar()).stem().string());
        v.yaml = n.Scalar();
        break;
      case AxisKind::kEncoding: encoding_value(n, v); break;
      case AxisKind::kWeather:
        v.label = n.Scalar();
        v.slug = v.label;
        v.yaml = v.label;
        break;
      case AxisKind::kSeed: {
        const long long s = n.as<long long>();
        v.number = static_cast<double>(s);
        v.label = std::to_string(s);
        v.slug = "seed" + std::to_string(s);
        v.yaml = std::to_string(s);
        break;
      }
      case AxisKind::kScenarioField: field_value(axis, n, v); break;
    }
    return v;
  }

  void bandwidth_value(const YAML::Node& n, AxisValue& v) const {
    if (n.Scalar() == "unlimited") {
      v.label = "unlimited";
      v.slug = "bw-unlimited";
      v.yaml = "unlimited";
      return;
    }
    const double mbps = finite(n, v.field);
    check_wall_rate(n, v.field, mbps, 1e6, "Mbit/s");
    numbered(v, mbps, "bw");
    v.yaml = v.label;
  }

  // A rate `value` in `unit` (`to_bps` bit/s each) becomes value * to_bps * time_scale bit/s on
  // the wall clock; that product must be a finite double (it overflowed to inf, which the link
  // profile then refused as "not finite" without saying why).
  void check_wall_rate(const YAML::Node& n, const std::string& field, double value, double to_bps,
                       const char* unit) const {
    if (std::isfinite(value * to_bps * time_scale_)) return;
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "%g %s is too large: times %g bit/s per %s and time_scale %g it is past the "
                  "largest number a double holds; at most %.6g %s here",
                  value, unit, to_bps, unit, time_scale_,
                  std::numeric_limits<double>::max() / to_bps / time_scale_, unit);
    fail(n, field, buf);
  }

  // A probability (Bernoulli loss) or a profile `loss` mapping.
  void loss_value(const YAML::Node& n, AxisValue& v) const {
    if (n.IsScalar()) {
      const double p = finite(n, v.field);
      numbered(v, p, "loss");
      YAML::Node m;
      m["model"] = p > 0.0 ? "bernoulli" : "none";
      if (p > 0.0) m["probability"] = p;
      v.yaml = flow(m);
      return;
    }
    const YAML::Node m = profile_part("loss", n, v);
    if (v.label.empty()) {
      v.label = m["model"].IsDefined() ? m["model"].as<std::string>() : "loss";
      if (m["probability"].IsDefined()) v.label += " " + m["probability"].as<std::string>();
    }
    if (m["probability"].IsDefined() && m["probability"].IsScalar())
      v.number = m["probability"].as<double>();
    v.slug = "loss-" + sanitize(v.label);
  }

  // A delay in ms or a profile `delay` mapping.
  void delay_value(const YAML::Node& n, AxisValue& v) const {
    if (n.IsScalar()) {
      const double d = finite(n, v.field);
      numbered(v, d, "delay");
      YAML::Node m;
      m["delay_ms"] = d;
      v.yaml = flow(m);
      return;
    }
    const YAML::Node m = profile_part("delay", n, v);
    if (m["delay_ms"].IsDefined()) v.number = m["delay_ms"].as<double>();
    if (v.label.empty()) v.label = v.number ? fmt_number(*v.number) + " ms" : "delay";
    v.slug = "delay-" + sanitize(v.label);
  }

  // A numeric value: its number, label and slug (`prefix` + the number).
  static void numbered(AxisValue& v, double x, const std::string& prefix) {
    v.number = x;
    v.label = fmt_number(x);
    v.slug = prefix + fmt_number(x);
  }

  // A loss or delay mapping, checked as the only part of a profile: the mapping without its
  // label (v.label takes it, v.yaml the rest).
  YAML::Node profile_part(const char* part, const YAML::Node& n, AxisValue& v) const {
    YAML::Node m = YAML::Clone(n);
    v.label = take_label(m);
    YAML::Node probe;
    probe["name"] = "probe";
    probe[part] = m;
    check_profile(probe, n, v.field);
    v.yaml = flow(m);
    return m;
  }

  // An encoding name or {encoding, scale, quality, descriptor, objects, label}.
  void encoding_value(const YAML::Node& n, AxisValue& v) const {
    YAML::Node m;
    std::string label;
    if (n.IsScalar()) {
      m["encoding"] = n.Scalar();
    } else {
      m = YAML::Clone(n);
      label = take_label(m);
    }
    const std::string e = m["encoding"].Scalar();
    std::string auto_label = e;
    if (m["scale"].IsDefined()) {
      const double s = finite(m["scale"], v.field + ".scale");
      if (e == "jpeg-stored" && s != 1.0)
        fail(n["scale"], v.field + ".scale",
             "jpeg-stored sends the stored bytes; use encoding: jpeg to rescale");
      auto_label += " s" + fmt_number(s);
    }
    if (m["quality"].IsDefined()) auto_label += " q" + std::to_string(m["quality"].as<long long>());
    v.label = label.empty() ? auto_label : label;
    v.slug = sanitize(v.label);
    v.yaml = flow(m);
  }

  // Any scenario field: the raw value.
  static void field_value(const std::string& axis, const YAML::Node& n, AxisValue& v) {
    v.yaml = flow(n);
    v.label = n.IsScalar() ? n.Scalar() : v.yaml;
    if (n.IsScalar()) {
      try {
        v.number = n.as<double>();
      } catch (const YAML::Exception&) {
      }
    }
    const auto dot = axis.rfind('.');
    v.slug = sanitize(axis.substr(dot + 1) + "-" + v.label);
  }

  // YAML of a link profile given by name or path (relative to the sweep file).
  YAML::Node profile_yaml(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar() || n.Scalar().empty()) fail(n, field, "expected a link profile name or file");
    const std::string v = n.Scalar();
    std::vector<fs::path> candidates;
    if (v.find('/') != std::string::npos || v.ends_with(".yaml")) {
      candidates.push_back(fs::path(v).is_absolute() ? fs::path(v) : dir_ / v);
    } else {
      if (const char* env = std::getenv("SEAL_CHANNEL_PROFILES"); env && *env)
        candidates.push_back(fs::path(env) / (v + ".yaml"));
      candidates.push_back(fs::path(seal::channel::shipped_profiles_dir()) / (v + ".yaml"));
    }
    for (const auto& c : candidates) {
      if (!fs::exists(c)) continue;
      try {
        (void)seal::channel::load_profile_file(c.string());
        YAML::Node y = YAML::LoadFile(c.string());
        y.remove("sources");
        y.remove("description");
        return y;
      } catch (const std::exception& e) {
        fail(n, field, "link profile " + c.string() + " is invalid: " + e.what());
      }
    }
    if (v == "ideal") {
      YAML::Node y;
      y["name"] = "ideal";
      return y;
    }
    std::string tried;
    for (const auto& c : candidates) tried += (tried.empty() ? "" : ", ") + c.string();
    fail(n, field, "no such link profile '" + v + "' (looked for " + tried + ")");
  }

  void check_profile(const YAML::Node& profile, const YAML::Node& at,
                     const std::string& field) const {
    try {
      (void)seal::channel::parse_profile(flow(profile), "<" + field + ">");
    } catch (const seal::channel::ProfileError& e) {
      fail(at, field, std::string("not a valid link profile: ") + e.what());
    }
  }

  // Scales a profile's rates by the time scale and its delays by its inverse (scenario -> wall).
  void to_wall_clock(YAML::Node& p) const {
    const double t = time_scale_;
    if (t == 1.0) return;
    auto scale = [&](YAML::Node parent, const char* key, double f) {
      if (parent.IsDefined() && parent.IsMap() && parent[key].IsDefined() &&
          parent[key].IsScalar()) {
        parent[key] = parent[key].as<double>() * f;
      }
    };
    scale(p["rate"], "rate_bps", t);
    scale(p["medium"], "rate_bps", t);
    scale(p["delay"], "delay_ms", 1.0 / t);
    scale(p["delay"], "jitter_ms", 1.0 / t);
    scale(p["delay"], "expected_ms", 1.0 / t);
  }

  // The RSU->vehicle profile of a point: profile axis (or link.from), the template, then the
  // bandwidth / loss / delay values, converted to the wall clock.
  YAML::Node build_link(const AxisValue* profile, const AxisValue* bw, const AxisValue* loss,
                        const AxisValue* delay, const std::string& name) const {
    YAML::Node p;
    if (profile) {
      YAML::Node key(profile->yaml);
      p = profile_yaml(key, profile->field);
    } else if (link_from_.IsDefined()) {
      p = YAML::Clone(link_from_);
    }
    if (link_template_.IsDefined() && link_template_.IsMap()) {
      YAML::Node t = YAML::Clone(link_template_);
      t.remove("from");
      p = p.IsDefined() && p.IsMap() ? merge(p, t) : t;
    }
    if (!p.IsDefined() || !p.IsMap()) p = YAML::Node(YAML::NodeType::Map);
    if (delay) {
      const YAML::Node d = YAML::Load(delay->yaml);
      p["delay"] = p["delay"].IsDefined() && p["delay"].IsMap() ? merge(p["delay"], d) : d;
    }
    if (loss) p["loss"] = YAML::Load(loss->yaml);
    if (bw) {
      if (!p["rate"].IsDefined() || !p["rate"].IsMap()) p["rate"] = YAML::Node(YAML::NodeType::Map);
      p["rate"]["rate_bps"] = bw->number ? *bw->number * 1e6 : 0.0;
    }
    to_wall_clock(p);
    p["name"] = name;
    return p;
  }

  std::vector<std::string> overrides_of(const Point& pt) const {
    std::vector<std::string> out;
    const AxisValue *profile = nullptr, *bw = nullptr, *loss = nullptr, *delay = nullptr;
    for (const auto& v : pt.values) {
      switch (v.kind) {
        case AxisKind::kBandwidth: bw = &v; break;
        case AxisKind::kLoss: loss = &v; break;
        case AxisKind::kDelay: delay = &v; break;
        case AxisKind::kProfile: profile = &v; break;
        case AxisKind::kEncoding: {
          const YAML::Node m = YAML::Load(v.yaml);
          const std::string e = m["encoding"].as<std::string>();
          if (e == "no-rsu") {
            out.push_back("rsu.enabled=false");
            break;
          }
          out.push_back("rsu.enabled=true");
          out.push_back("rsu.encoding=" + e);
          out.push_back("rsu.scale=" +
                        (m["scale"].IsDefined() ? m["scale"].Scalar() : std::string("1.0")));
          for (const char* k : {"quality", "descriptor", "objects"}) {
            if (m[k].IsDefined()) out.push_back(std::string("rsu.") + k + "=" + m[k].Scalar());
          }
          break;
        }
        case AxisKind::kWeather: out.push_back("dataset.weathers=[" + v.yaml + "]"); break;
        case AxisKind::kSeed: out.push_back("seed=" + v.yaml); break;
        case AxisKind::kScenarioField: out.push_back(v.axis + "=" + v.yaml); break;
      }
    }
    const bool has_template = link_template_.IsDefined() && link_template_.IsMap();
    if (profile || bw || loss || delay || has_template) {
      const YAML::Node link = build_link(profile, bw, loss, delay, "sweep-" + pt.id);
      const AxisValue* at = bw ? bw : loss ? loss : delay ? delay : profile;
      try {
        (void)seal::channel::parse_profile(flow(link), "<link of point " + pt.id + ">");
      } catch (const seal::channel::ProfileError& e) {
        if (at) fail_at(*at, std::string("the point's link profile is invalid: ") + e.what());
        throw SweepError(file_.string(), 0, 0, "link",
                         std::string("the point's link profile is invalid: ") + e.what());
      }
      out.push_back("links.rsu_to_vehicle=" + flow(link));
    }
    return out;
  }

  // The axis value a scenario error on `field` most likely comes from.
  static const AxisValue& blame(const Point& p, const std::string& field) {
    for (const auto& v : p.values) {
      const bool link = v.kind == AxisKind::kBandwidth || v.kind == AxisKind::kLoss ||
                        v.kind == AxisKind::kDelay || v.kind == AxisKind::kProfile;
      if ((link && field.rfind("links", 0) == 0) ||
          (v.kind == AxisKind::kEncoding && field.rfind("rsu", 0) == 0) ||
          (v.kind == AxisKind::kWeather && field.rfind("dataset.weathers", 0) == 0) ||
          (v.kind == AxisKind::kSeed && field == "seed") ||
          (v.kind == AxisKind::kScenarioField && field.rfind(v.axis, 0) == 0)) {
        return v;
      }
    }
    return p.values.front();
  }

  fs::path file_;
  fs::path dir_;
  LoadOptions options_;
  double time_scale_ = 1.0;
  YAML::Node link_template_;
  YAML::Node link_from_;
  std::vector<std::pair<std::string, YAML::Node>> set_nodes_;
};

}  // namespace

SweepSpec parse_sweep(const std::string& yaml_text, const fs::path& file,
                      const LoadOptions& options) {
  Parser p(file, options);
  return p.parse(yaml_text);
}

SweepSpec load_sweep(const fs::path& file, const LoadOptions& options) {
  std::ifstream in(file);
  if (!in) throw SweepError(file.string(), 0, 0, "", "cannot open sweep file");
  return parse_sweep(seal::common::read_config_file(file), file, options);
}

std::vector<std::string> point_overrides(const SweepSpec& spec, const Point& point) {
  std::vector<std::string> out = spec.set;
  out.insert(out.end(), point.overrides.begin(), point.overrides.end());
  return out;
}

std::string point_config_sha256(const SweepSpec& spec, const Point& point) {
  std::string text = spec.scenario.string() + "\n";
  for (const auto& o : point_overrides(spec, point)) text += o + "\n";
  return seal::agents::sha256_hex(text);
}

}  // namespace seal::sweep
