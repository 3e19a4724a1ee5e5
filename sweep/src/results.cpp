#include "seal/sweep/results.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "seal/channel/bandwidth_model.hpp"
#include "seal/metrics/compare.hpp"

namespace seal::sweep {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kWeathers[] = {"normal", "snow", "fog"};

void flatten(const nlohmann::json& j, const std::string& prefix,
             std::map<std::string, double>& out) {
  if (j.is_number()) {
    out[prefix] = j.get<double>();
  } else if (j.is_boolean()) {
    out[prefix] = j.get<bool>() ? 1.0 : 0.0;
  } else if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten(v, prefix.empty() ? k : prefix + "." + k, out);
  }
}

// j[a][b] as a number, `fallback` when absent.
double get(const nlohmann::json& j, const char* a, const char* b, double fallback = 0.0) {
  if (!j.contains(a) || !j[a].is_object() || !j[a].contains(b) || !j[a][b].is_number())
    return fallback;
  return j[a][b].get<double>();
}

// The RSU's egress link counters ("rsu egress default"), if recorded.
const nlohmann::json* rsu_egress(const nlohmann::json& results) {
  if (!results.contains("channel") || !results["channel"].contains("rsu") ||
      !results["channel"]["rsu"].contains("links")) {
    return nullptr;
  }
  const auto& links = results["channel"]["rsu"]["links"];
  if (!links.is_array()) return nullptr;
  for (const auto& l : links) {
    if (l.value("link", "").find("egress") != std::string::npos) return &l;
  }
  return nullptr;
}

std::string fmt(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

int column_rank(const std::string& c) {
  const auto starts = [&](const std::string& p) { return c.rfind(p, 0) == 0; };
  if (starts("cap_mbps") || starts("wire_mbps") || starts("link_wire_mbps") ||
      starts("payload_mbps") || starts("paper_mbps")) {
    return 1;
  }
  if (starts("pred.")) return 2;
  for (int i = 0; i < 3; ++i) {
    if (starts(std::string(kWeathers[i]) + ".")) return 3 + i;
  }
  if (starts("cv.")) return 6;
  if (starts("run.") || starts("launch.") || starts("channel.")) return 7;
  if (starts("cl.")) return -1;  // closed-loop runs have no open-loop figures: theirs come first
  return 0;
}

// Sums of the closed-loop `wire` counters over the episodes (the world's per-episode record of
// what went over DDS), and the share of plans that used an RSU frame.
void flatten_wire(const nlohmann::json& wire, std::map<std::string, double>& out) {
  double plans = 0, timeouts = 0, fallbacks = 0, used = 0, age_sum = 0;
  for (const auto& e : wire) {
    if (!e.is_object()) continue;
    plans += e.value("plans", 0.0);
    timeouts += e.value("timeouts", 0.0);
    fallbacks += e.value("fallbacks", 0.0);
    const double u = e.value("infra_used", 0.0);
    used += u;
    // The episode's mean age weighs as many plans as used a frame (null when none did).
    if (u > 0 && e.contains("infra_age_ms_mean") && e["infra_age_ms_mean"].is_number())
      age_sum += u * e["infra_age_ms_mean"].get<double>();
  }
  out["cl.plans"] = plans;
  out["cl.timeouts"] = timeouts;
  out["cl.fallbacks"] = fallbacks;
  out["cl.infra_used"] = used;
  if (plans > 0) out["cl.infra_used_share"] = used / plans;
  if (used > 0) out["cl.infra_age_ms_mean"] = age_sum / used;
}

// The closed_loop block (seal-world / seal-closedloop results.json) under cl.* columns.
void flatten_closed_loop(const nlohmann::json& cl, std::map<std::string, double>& out) {
  for (const char* k : {"episodes_planned", "episodes_done", "complete", "duration_s", "plan_hz",
                        "world_seed", "hidden_hazards"}) {
    if (cl.contains(k)) flatten(cl[k], std::string("cl.") + k, out);
  }
  if (cl.contains("arms") && cl["arms"].is_array()) {
    for (const auto& a : cl["arms"]) {
      if (a.is_object() && a.contains("arm") && a["arm"].is_string())
        flatten(a, "cl." + a["arm"].get<std::string>(), out);
    }
  }
  if (cl.contains("differences") && cl["differences"].is_array()) {
    for (const auto& d : cl["differences"]) {
      if (!d.is_object() || !d.contains("a") || !d.contains("b") || !d["a"].is_string() ||
          !d["b"].is_string())
        continue;
      flatten(d, "cl.diff." + d["a"].get<std::string>() + "-" + d["b"].get<std::string>(), out);
    }
  }
  if (cl.contains("wire") && cl["wire"].is_array()) flatten_wire(cl["wire"], out);
  if (cl.contains("timing")) flatten(cl["timing"], "cl.timing", out);
}

}  // namespace

double PointRecord::metric(const std::string& key) const {
  const auto it = metrics.find(key);
  return it == metrics.end() ? kNaN : it->second;
}

std::map<std::string, double> flatten_results(const nlohmann::json& r) {
  std::map<std::string, double> out;
  if (!r.is_object()) return out;
  if (r.contains("overall")) flatten(r["overall"], "", out);
  if (r.contains("by_weather")) {
    for (const auto& [w, v] : r["by_weather"].items()) flatten(v, w, out);
  }
  if (r.contains("baselines") && r["baselines"].contains("constant_velocity")) {
    const auto& cv = r["baselines"]["constant_velocity"];
    if (cv.contains("overall")) flatten(cv["overall"], "cv", out);
    if (cv.contains("by_weather")) {
      for (const auto& [w, v] : cv["by_weather"].items()) flatten(v, "cv." + w, out);
    }
  }
  if (r.contains("run")) {
    for (const auto& [k, v] : r["run"].items()) {
      if (k != "channel") flatten(v, "run." + k, out);
    }
  }
  if (r.contains("closed_loop") && r["closed_loop"].is_object())
    flatten_closed_loop(r["closed_loop"], out);
  if (r.contains("launch") && r["launch"].contains("wall_s"))
    out["launch.wall_s"] = r["launch"]["wall_s"].get<double>();
  if (const auto* e = rsu_egress(r)) {
    out["channel.offered_datagrams"] = get(*e, "offered", "datagrams");
    out["channel.offered_bytes"] = get(*e, "offered", "bytes");
    out["channel.delivered_datagrams"] = get(*e, "delivered", "datagrams");
    out["channel.delivered_bytes"] = get(*e, "delivered", "bytes");
    out["channel.delivered_wire_bytes"] = get(*e, "delivered", "wire_bytes");
    double dropped = 0.0;
    if (e->contains("dropped") && (*e)["dropped"].is_object()) {
      for (const auto& [cause, d] : (*e)["dropped"].items()) dropped += d.value("datagrams", 0.0);
    }
    out["channel.dropped_datagrams"] = dropped;
  }
  return out;
}

namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
  return cells;
}

std::ptrdiff_t column_of(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : it - header.begin();
}

}  // namespace

std::map<int, double> read_episode_collisions(const std::filesystem::path& csv) {
  std::map<int, double> out;
  std::ifstream f(csv);
  std::string line;
  if (!f || !std::getline(f, line)) return out;
  const std::vector<std::string> header = split_csv_line(line);
  const std::ptrdiff_t ep = column_of(header, "episode"), arm = column_of(header, "arm"),
                       hit = column_of(header, "collided");
  if (ep < 0 || hit < 0) return out;
  while (std::getline(f, line)) {
    const std::vector<std::string> cells = split_csv_line(line);
    if (cells.size() != header.size()) continue;
    if (arm >= 0 && cells[static_cast<std::size_t>(arm)] == "expert") continue;
    try {
      out[std::stoi(cells[static_cast<std::size_t>(ep)])] =
          std::stod(cells[static_cast<std::size_t>(hit)]) != 0.0 ? 1.0 : 0.0;
    } catch (const std::exception&) {  // not a number: not an episode row
    }
  }
  return out;
}

std::string add_paired_columns(std::vector<PointRecord>& rows) {
  const auto base = std::find_if(rows.begin(), rows.end(), [](const PointRecord& r) {
    return r.status == "ok" && !r.collided.empty();
  });
  if (base == rows.end()) return "";
  const std::map<int, double> first = base->collided;
  for (PointRecord& r : rows) {
    if (r.status != "ok" || r.collided.empty()) continue;
    std::vector<std::vector<double>> d;  // one episode per cluster: a bootstrap over episodes
    for (const auto& [episode, hit] : r.collided) {
      const auto it = first.find(episode);
      if (it != first.end()) d.push_back({hit - it->second});
    }
    if (d.empty()) continue;
    const auto b = seal::metrics::cluster_bootstrap(d, 2000, 0.95, 1);
    r.metrics["cl.paired.collision_rate.mean"] = b.mean;
    r.metrics["cl.paired.collision_rate.lo"] = b.lo;
    r.metrics["cl.paired.collision_rate.hi"] = b.hi;
    r.metrics["cl.paired.episodes"] = static_cast<double>(d.size());
  }
  return base->id;
}

void add_plans_csv_columns(const std::filesystem::path& plans_csv,
                           std::map<std::string, double>& m) {
  std::ifstream f(plans_csv);
  std::string line;
  if (!f || !std::getline(f, line)) return;
  const std::vector<std::string> header = split_csv_line(line);
  const std::ptrdiff_t col = column_of(header, "cpm_age_ms");
  if (col < 0) return;
  const auto k = static_cast<std::size_t>(col);
  double plans = 0, used = 0, age_sum = 0;
  while (std::getline(f, line)) {
    const std::vector<std::string> cells = split_csv_line(line);
    if (cells.size() != header.size()) continue;  // a row cut short by a killed vehicle
    ++plans;
    char* end = nullptr;
    const double age = std::strtod(cells[k].c_str(), &end);
    if (end == cells[k].c_str() || !std::isfinite(age) || age < 0) continue;
    ++used;
    age_sum += age;
  }
  m["cl.objects_used"] = used;
  if (plans > 0) m["cl.objects_used_share"] = used / plans;
  if (used > 0) m["cl.objects_age_ms_mean"] = age_sum / used;
}

void add_scenario_time_columns(const seal::agents::ScenarioConfig& c,
                               std::map<std::string, double>& m) {
  const double t = c.time_scale;
  const double rate = c.rsu_to_vehicle.profile.rate.rate_bps;
  m["cap_mbps"] = rate > 0.0 ? rate / t / 1e6 : std::numeric_limits<double>::infinity();
  if (m.count("bps_wire")) m["wire_mbps"] = m["bps_wire"] / t / 1e6;
  if (m.count("bps_payload")) m["payload_mbps"] = m["bps_payload"] / t / 1e6;
  if (m.count("bps_paper")) m["paper_mbps"] = m["bps_paper"] * 8.0 / 1e6;  // bps_paper is bytes/s
  // The link's own counter: wire bytes the RSU egress delivered per tick window (scenario time).
  if (m.count("channel.delivered_wire_bytes") && m.count("run.ticks_expected") &&
      m["run.ticks_expected"] > 0) {
    m["link_wire_mbps"] =
        m["channel.delivered_wire_bytes"] * 8.0 * c.rate_hz / m["run.ticks_expected"] / 1e6;
  }
}

double received_bytes_per_tick(const std::map<std::string, double>& m) {
  const auto p = m.find("bps_payload"), w = m.find("run.window_s"), t = m.find("run.ticks_planned");
  if (p == m.end() || w == m.end() || t == m.end() || !(t->second > 0.0)) return kNaN;
  return p->second * w->second / 8.0 / t->second;
}

double offered_bytes_per_tick(const nlohmann::json& results) {
  const auto* e = rsu_egress(results);
  if (!e || !results.contains("run")) return kNaN;
  const double ticks = results["run"].value("ticks_expected", 0.0);
  const double bytes = get(*e, "offered", "bytes");
  const double dgrams = get(*e, "offered", "datagrams");
  if (!(ticks > 0.0) || !(bytes > 0.0)) return kNaN;
  return std::max(
      1.0,
      (bytes - static_cast<double>(seal::channel::StreamSpec{}.rtps_frag_overhead_bytes) * dgrams) /
          ticks);
}

void add_prediction(const seal::agents::ScenarioConfig& c, double sample,
                    std::map<std::string, double>& m) {
  if (!(sample > 0.0)) return;
  const double t = c.time_scale;
  seal::channel::StreamSpec s;
  s.sample_bytes = static_cast<std::uint64_t>(std::max<long long>(1, std::llround(sample)));
  s.rate_hz = c.rate_hz * t;
  const auto p = seal::channel::predict(c.rsu_to_vehicle.profile, s);
  m["pred.sample_bytes"] = sample;
  m["pred.wire_mbps"] = p.wire_bps / t / 1e6;
  m["pred.goodput_mbps"] = p.goodput_bps / t / 1e6;
  m["pred.sample_complete"] = p.sample_complete_probability;
  m["pred.delivered_hz"] = p.delivered_sample_rate_hz / t;
  m["pred.utilisation"] = p.utilisation;
  m["pred.saturated"] = p.saturated ? 1.0 : 0.0;
  if (p.latency_known) m["pred.latency_mean_ms"] = p.latency_mean_ms * t;
}

double predicted_wire_mbps(const seal::agents::ScenarioConfig& c, double sample_bytes,
                           double cap_mbps) {
  seal::channel::LinkProfile profile = c.rsu_to_vehicle.profile;
  const double t = c.time_scale;
  profile.rate.rate_bps = std::isfinite(cap_mbps) ? cap_mbps * 1e6 * t : 0.0;
  seal::channel::StreamSpec s;
  s.sample_bytes = static_cast<std::uint64_t>(std::llround(std::max(1.0, sample_bytes)));
  s.rate_hz = c.rate_hz * t;
  return seal::channel::predict(profile, s).wire_bps / t / 1e6;
}

std::vector<std::string> metric_columns(const std::vector<PointRecord>& rows) {
  std::set<std::string> all;
  for (const auto& r : rows) {
    for (const auto& [k, v] : r.metrics) all.insert(k);
  }
  std::vector<std::string> cols(all.begin(), all.end());
  std::stable_sort(cols.begin(), cols.end(), [](const std::string& a, const std::string& b) {
    const int ra = column_rank(a), rb = column_rank(b);
    return ra != rb ? ra < rb : a < b;
  });
  return cols;
}

std::string to_csv(const std::vector<std::string>& axes, const std::vector<PointRecord>& rows) {
  const auto cols = metric_columns(rows);
  std::string out = "index,id,status,exit_code,run_dir";
  for (const auto& a : axes) out.append(",").append(csv_field(a));
  for (const auto& c : cols) out.append(",").append(csv_field(c));
  out += "\n";
  for (const auto& r : rows) {
    out += std::to_string(r.index) + "," + csv_field(r.id) + "," + r.status + "," +
           std::to_string(r.exit_code) + "," + csv_field(r.run_dir);
    for (const auto& a : axes) {
      const auto it = r.axes.find(a);
      out.append(",").append(it == r.axes.end() ? std::string() : csv_field(it->second));
    }
    for (const auto& c : cols) out.append(",").append(fmt(r.metric(c)));
    out += "\n";
  }
  return out;
}

nlohmann::json to_json(const std::string& sweep, const std::vector<std::string>& axes,
                       const std::vector<PointRecord>& rows) {
  nlohmann::json j;
  j["sweep"] = sweep;
  j["axes"] = axes;
  j["points"] = nlohmann::json::array();
  for (const auto& r : rows) {
    nlohmann::json p;
    p["index"] = r.index;
    p["id"] = r.id;
    p["status"] = r.status;
    p["exit_code"] = r.exit_code;
    p["run_dir"] = r.run_dir;
    p["attempts"] = r.attempts;
    p["axes"] = r.axes;
    p["axis_values"] = r.axis_numbers;
    nlohmann::json m = nlohmann::json::object();
    for (const auto& [k, v] : r.metrics) {
      if (std::isfinite(v))
        m[k] = v;
      else
        m[k] = std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v > 0 ? "inf" : "-inf");
    }
    p["metrics"] = m;
    j["points"].push_back(p);
  }
  return j;
}

}  // namespace seal::sweep
