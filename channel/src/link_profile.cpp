#include "seal/channel/link_profile.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include "seal_embedded/link_profile_schema.hpp"

#ifndef SEAL_CHANNEL_PROFILES_DIR
#error "SEAL_CHANNEL_PROFILES_DIR must be defined by the build (channel/CMakeLists.txt)"
#endif

namespace seal::channel {

namespace {

using seal::common::fail_at;

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// Range and cross-field checks of a profile built in code (and the last check of a parsed one).
struct Checker {
  std::string file;
  int line = 0;
  [[noreturn]] void fail(const std::string& field, const std::string& value,
                         const std::string& message) const {
    throw ProfileError(file, line, 0, field, message + " (got " + value + ")");
  }
  void probability(const std::string& field, double v) const {
    if (!(v >= 0.0 && v <= 1.0)) fail(field, num(v), "probability must be in [0, 1]");
  }
  void non_negative(const std::string& field, double v) const {
    if (!(v >= 0.0) || !std::isfinite(v)) fail(field, num(v), "must be a finite value >= 0");
  }
  // A delay setting [ms]: in [0, kMaxDelayMs].
  void delay(const std::string& field, double v) const {
    non_negative(field, v);
    if (v > kMaxDelayMs) fail(field, num(v), "must be at most 3600000 ms (1 hour)");
  }
  void chance(const std::string& part, double probability, double correlation) const {
    this->probability(part + ".probability", probability);
    this->probability(part + ".correlation", correlation);
  }
};

void check_loss(const LossConfig& l, const Checker& c) {
  c.probability("loss.probability", l.probability);
  c.probability("loss.correlation", l.correlation);
  const std::pair<const char*, double> probabilities[] = {{"loss.p", l.p},
                                                          {"loss.r", l.r},
                                                          {"loss.loss_bad", l.loss_bad},
                                                          {"loss.loss_good", l.loss_good},
                                                          {"loss.p13", l.p13},
                                                          {"loss.p31", l.p31},
                                                          {"loss.p32", l.p32},
                                                          {"loss.p23", l.p23},
                                                          {"loss.p14", l.p14}};
  for (const auto& [field, v] : probabilities) c.probability(field, v);
  if (l.model == LossModel::kMarkov4) {
    if (l.p13 + l.p14 > 1.0) c.fail("loss.p14", num(l.p14), "p13 + p14 must be <= 1");
    if (l.p31 + l.p32 > 1.0) c.fail("loss.p32", num(l.p32), "p31 + p32 must be <= 1");
  }
  if (l.max_retries > 16) c.fail("loss.max_retries", num(l.max_retries), "must be <= 16");
}

void check_profile(const LinkProfile& p, const Checker& c) {
  c.non_negative("rate.rate_bps", p.rate.rate_bps);
  if (p.rate.mtu_bytes != 0 && p.rate.mtu_bytes < 64) {
    c.fail("rate.mtu_bytes", num(p.rate.mtu_bytes), "must be 0 (off) or >= 64");
  }
  c.delay("delay.delay_ms", p.delay.delay_ms);
  c.delay("delay.jitter_ms", p.delay.jitter_ms);
  c.probability("delay.correlation", p.delay.correlation);
  if (p.delay.distribution == DelayDistribution::kGamma) {
    c.delay("delay.expected_ms", p.delay.expected_ms);
    if (p.delay.expected_ms < p.delay.delay_ms) {
      c.fail("delay.expected_ms", num(p.delay.expected_ms),
             "gamma delay needs expected_ms >= delay_ms (the minimum)");
    }
  }
  check_loss(p.loss, c);
  double last = -1.0;
  for (std::size_t i = 0; i < p.prr.points.size(); ++i) {
    const auto& [d, prr] = p.prr.points[i];
    const std::string f = "prr[" + std::to_string(i) + "]";
    c.non_negative(f + ".distance_m", d);
    c.probability(f + ".prr", prr);
    if (d <= last) c.fail(f + ".distance_m", num(d), "distances must be strictly increasing");
    last = d;
  }
  c.chance("duplicate", p.duplicate.probability, p.duplicate.correlation);
  c.chance("reorder", p.reorder.probability, p.reorder.correlation);
  if (p.reorder.gap < 1) c.fail("reorder.gap", num(p.reorder.gap), "must be >= 1");
  c.chance("corrupt", p.corrupt.probability, p.corrupt.correlation);
  if (!p.medium.name.empty() && !(p.medium.rate_bps > 0.0 && std::isfinite(p.medium.rate_bps))) {
    c.fail("medium.rate_bps", num(p.medium.rate_bps), "a named medium needs rate_bps > 0");
  }
  for (std::size_t i = 0; i < p.outages.size(); ++i) {
    const auto& o = p.outages[i];
    const std::string f = "outages[" + std::to_string(i) + "]";
    if (!(o.start_s >= 0.0 && o.start_s <= kMaxOutageS))
      c.fail(f + ".start_s", num(o.start_s), "must be in [0, 8.64e7] s");
    if (!(o.end_s > o.start_s && o.end_s <= kMaxOutageS))
      c.fail(f + ".end_s", num(o.end_s), "must be after start_s and at most 8.64e7 s");
  }
}

const seal::common::Schema& profile_schema() {
  static const seal::common::Schema schema(seal::embedded::link_profile_schema);
  return schema;
}

// Sets `out` from map[key] when present (types and ranges are the schema's).
template <typename T>
void read(const YAML::Node& map, const char* key, T& out) {
  if (!map || !map.IsMap()) return;  // an absent part is an invalid node: test before IsMap
  if (const YAML::Node n = map[key]) out = n.as<T>();
}

DelayDistribution distribution_of(const std::string& s) {
  if (s == "normal") return DelayDistribution::kNormal;
  if (s == "pareto") return DelayDistribution::kPareto;
  if (s == "paretonormal") return DelayDistribution::kParetoNormal;
  if (s == "gamma") return DelayDistribution::kGamma;
  return DelayDistribution::kUniform;
}

LossModel loss_model_of(const std::string& s) {
  if (s == "bernoulli") return LossModel::kBernoulli;
  if (s == "gilbert_elliott") return LossModel::kGilbertElliott;
  if (s == "markov4") return LossModel::kMarkov4;
  return LossModel::kNone;
}

// A parsed profile's rules beyond the schema fail at their node.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  LinkProfile profile(const YAML::Node& root) const {
    if (!root.IsDefined() || root.IsNull()) fail_at(root, file_, "", "empty profile");
    profile_schema().validate(root, file_);
    LinkProfile p;
    p.name = root["name"].as<std::string>();
    read(root, "description", p.description);
    read(root, "sources", p.sources);
    rate(root["rate"], p.rate);
    delay(root["delay"], p.delay);
    loss(root["loss"], p.loss);
    prr(root["prr"], p.prr);
    chance(root["duplicate"], p.duplicate.probability, p.duplicate.correlation);
    chance(root["reorder"], p.reorder.probability, p.reorder.correlation);
    read(root["reorder"], "gap", p.reorder.gap);
    chance(root["corrupt"], p.corrupt.probability, p.corrupt.correlation);
    if (const YAML::Node m = root["medium"]) {
      read(m, "name", p.medium.name);
      read(m, "rate_bps", p.medium.rate_bps);
      read(m, "queue_bytes", p.medium.queue_bytes);
    }
    outages(root["outages"], p.outages);
    check_profile(p, Checker{file_, root.Mark().line + 1});
    return p;
  }

 private:
  void rate(const YAML::Node& r, RateConfig& out) const {
    read(r, "rate_bps", out.rate_bps);
    read(r, "burst_bytes", out.burst_bytes);
    read(r, "queue_bytes", out.queue_bytes);
    read(r, "queue_packets", out.queue_packets);
    read(r, "overhead_bytes", out.overhead_bytes);
    read(r, "mtu_bytes", out.mtu_bytes);
    if (out.mtu_bytes != 0 && out.mtu_bytes < 64)
      fail_at(r["mtu_bytes"], file_, "rate.mtu_bytes", "must be 0 (off) or >= 64");
  }

  void delay(const YAML::Node& d, DelayConfig& out) const {
    read(d, "delay_ms", out.delay_ms);
    read(d, "jitter_ms", out.jitter_ms);
    if (d && d["distribution"])
      out.distribution = distribution_of(d["distribution"].as<std::string>());
    read(d, "correlation", out.correlation);
    read(d, "expected_ms", out.expected_ms);
    if (out.distribution == DelayDistribution::kGamma) {
      if (!d["expected_ms"])
        fail_at(d, file_, "delay.expected_ms",
                "missing required field (gamma delay needs expected_ms)");
      if (out.expected_ms < out.delay_ms) {
        fail_at(d["expected_ms"], file_, "delay.expected_ms",
                "gamma delay needs expected_ms >= delay_ms (the minimum)");
      }
    }
    read(d, "speed_penalty", out.speed_penalty);
    read(d, "speed_a", out.speed_a);
    read(d, "speed_b", out.speed_b);
    read(d, "speed_c", out.speed_c);
  }

  void loss(const YAML::Node& l, LossConfig& out) const {
    if (!l) return;
    out.model = loss_model_of(l["model"].as<std::string>());
    // Per model: the fields it needs, then those it may have.
    using Field = std::pair<const char*, double LossConfig::*>;
    struct Fields {
      std::vector<Field> required, optional;
    };
    static const std::map<LossModel, Fields> kFields = {
        {LossModel::kNone, {}},
        {LossModel::kBernoulli,
         {{{"probability", &LossConfig::probability}},
          {{"correlation", &LossConfig::correlation}}}},
        {LossModel::kGilbertElliott,
         {{{"p", &LossConfig::p}, {"r", &LossConfig::r}},
          {{"loss_bad", &LossConfig::loss_bad}, {"loss_good", &LossConfig::loss_good}}}},
        {LossModel::kMarkov4,
         {{{"p13", &LossConfig::p13}, {"p31", &LossConfig::p31}},
          {{"p32", &LossConfig::p32}, {"p23", &LossConfig::p23}, {"p14", &LossConfig::p14}}}},
    };
    const Fields& f = kFields.at(out.model);
    for (const auto& [key, member] : f.required) {
      if (!l[key]) {
        fail_at(l, file_, std::string("loss.") + key,
                std::string("missing required field for loss model ") + to_string(out.model));
      }
      out.*member = l[key].as<double>();
    }
    for (const auto& [key, member] : f.optional) read(l, key, out.*member);
    if (out.model == LossModel::kMarkov4) {
      if (out.p13 + out.p14 > 1.0) fail_at(l["p13"], file_, "loss.p13", "p13 + p14 must be <= 1");
      if (out.p31 + out.p32 > 1.0) fail_at(l["p31"], file_, "loss.p31", "p31 + p32 must be <= 1");
    }
    read(l, "max_retries", out.max_retries);
  }

  void prr(const YAML::Node& points, PrrCurve& out) const {
    if (!points) return;
    double last = -1.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double d = points[i][0].as<double>();
      if (d <= last)
        fail_at(points[i][0], file_, "prr[" + std::to_string(i) + "].distance_m",
                "distances must be strictly increasing");
      last = d;
      out.points.emplace_back(d, points[i][1].as<double>());
    }
  }

  void outages(const YAML::Node& list, std::vector<Outage>& out) const {
    if (!list) return;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Outage o{list[i]["start_s"].as<double>(), list[i]["end_s"].as<double>()};
      if (o.end_s <= o.start_s)
        fail_at(list[i]["end_s"], file_, "outages[" + std::to_string(i) + "].end_s",
                "must be after start_s");
      out.push_back(o);
    }
  }

  static void chance(const YAML::Node& b, double& probability, double& correlation) {
    read(b, "probability", probability);
    read(b, "correlation", correlation);
  }

  std::string file_;
};

}  // namespace

bool LinkProfile::is_ideal() const {
  return rate.rate_bps == 0.0 && delay.delay_ms == 0.0 &&
         (delay.jitter_ms == 0.0 || delay.distribution == DelayDistribution::kGamma) &&
         (delay.distribution != DelayDistribution::kGamma || delay.expected_ms == 0.0) &&
         loss.model == LossModel::kNone && prr.points.empty() && duplicate.probability == 0.0 &&
         corrupt.probability == 0.0 && medium.name.empty() && rate.queue_bytes == 0 &&
         rate.queue_packets == 0 && outages.empty();
}

void validate(const LinkProfile& profile, const std::string& file) {
  check_profile(profile, Checker{file, 0});
}

LinkProfile parse_profile(const std::string& yaml_text, const std::string& file) {
  return Reader(file).profile(seal::common::parse_yaml(yaml_text, file));
}

LinkProfile load_profile_file(const std::string& path) {
  return Reader(path).profile(seal::common::load_yaml_file(path));
}

std::string shipped_profiles_dir() { return SEAL_CHANNEL_PROFILES_DIR; }

LinkProfile load_profile(const std::string& name_or_path, const std::string& search_dir) {
  namespace fs = std::filesystem;
  const bool is_path =
      name_or_path.find('/') != std::string::npos ||
      (name_or_path.size() > 5 && name_or_path.compare(name_or_path.size() - 5, 5, ".yaml") == 0);
  if (is_path) return load_profile_file(name_or_path);
  std::vector<std::string> dirs;
  if (!search_dir.empty()) dirs.push_back(search_dir);
  if (const char* env = std::getenv("SEAL_CHANNEL_PROFILES"); env && *env) dirs.emplace_back(env);
  dirs.push_back(shipped_profiles_dir());
  for (const auto& d : dirs) {
    const fs::path f = fs::path(d) / (name_or_path + ".yaml");
    if (fs::exists(f)) return load_profile_file(f.string());
  }
  if (name_or_path == "ideal") return LinkProfile{};
  std::string tried;
  for (const auto& d : dirs) tried += (tried.empty() ? "" : ", ") + d;
  throw ProfileError(name_or_path, 0, 0, "profile",
                     "no such profile '" + name_or_path + "' (searched: " + tried + ")");
}

std::vector<std::string> list_profiles(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path d = dir.empty() ? fs::path(shipped_profiles_dir()) : fs::path(dir);
  std::vector<std::string> out;
  if (!fs::is_directory(d)) return out;
  for (const auto& e : fs::directory_iterator(d)) {
    if (e.is_regular_file() && e.path().extension() == ".yaml")
      out.push_back(e.path().stem().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

const char* to_string(DelayDistribution d) {
  switch (d) {
    case DelayDistribution::kUniform: return "uniform";
    case DelayDistribution::kNormal: return "normal";
    case DelayDistribution::kPareto: return "pareto";
    case DelayDistribution::kParetoNormal: return "paretonormal";
    case DelayDistribution::kGamma: return "gamma";
  }
  return "unknown";
}

const char* to_string(LossModel m) {
  switch (m) {
    case LossModel::kNone: return "none";
    case LossModel::kBernoulli: return "bernoulli";
    case LossModel::kGilbertElliott: return "gilbert_elliott";
    case LossModel::kMarkov4: return "markov4";
  }
  return "unknown";
}

}  // namespace seal::channel
