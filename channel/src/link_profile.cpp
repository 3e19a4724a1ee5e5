#include "seal/channel/link_profile.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#ifndef SEAL_CHANNEL_PROFILES_DIR
#error "SEAL_CHANNEL_PROFILES_DIR must be defined by the build (channel/CMakeLists.txt)"
#endif

namespace seal::channel {

namespace {

std::string format_error(const std::string& file, int line, const std::string& field,
                         const std::string& value, const std::string& message) {
  std::ostringstream os;
  os << file;
  if (line > 0) os << ':' << line;
  os << ": ";
  if (!field.empty()) os << "field '" << field << "'";
  if (!value.empty()) os << " = '" << value << "'";
  if (!field.empty() || !value.empty()) os << ": ";
  os << message;
  return os.str();
}

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// Range checks shared by validate() and the YAML reader (which knows the line).
struct Checker {
  std::string file;
  int line = 0;
  [[noreturn]] void fail(const std::string& field, const std::string& value,
                         const std::string& message) const {
    throw ProfileError(file, line, field, value, message);
  }
  void probability(const std::string& field, double v) const {
    if (!(v >= 0.0 && v <= 1.0)) fail(field, num(v), "probability must be in [0, 1]");
  }
  void non_negative(const std::string& field, double v) const {
    if (!(v >= 0.0) || !std::isfinite(v)) fail(field, num(v), "must be a finite value >= 0");
  }
};

void check_profile(const LinkProfile& p, const Checker& c) {
  c.non_negative("rate.rate_bps", p.rate.rate_bps);
  if (p.rate.mtu_bytes != 0 && p.rate.mtu_bytes < 64) {
    c.fail("rate.mtu_bytes", num(p.rate.mtu_bytes), "must be 0 (off) or >= 64");
  }
  c.non_negative("delay.delay_ms", p.delay.delay_ms);
  c.non_negative("delay.jitter_ms", p.delay.jitter_ms);
  c.probability("delay.correlation", p.delay.correlation);
  if (p.delay.distribution == DelayDistribution::kGamma) {
    c.non_negative("delay.expected_ms", p.delay.expected_ms);
    if (p.delay.expected_ms < p.delay.delay_ms) {
      c.fail("delay.expected_ms", num(p.delay.expected_ms),
             "gamma delay needs expected_ms >= delay_ms (the minimum)");
    }
  }
  c.probability("loss.probability", p.loss.probability);
  c.probability("loss.correlation", p.loss.correlation);
  c.probability("loss.p", p.loss.p);
  c.probability("loss.r", p.loss.r);
  c.probability("loss.loss_bad", p.loss.loss_bad);
  c.probability("loss.loss_good", p.loss.loss_good);
  c.probability("loss.p13", p.loss.p13);
  c.probability("loss.p31", p.loss.p31);
  c.probability("loss.p32", p.loss.p32);
  c.probability("loss.p23", p.loss.p23);
  c.probability("loss.p14", p.loss.p14);
  if (p.loss.model == LossModel::kMarkov4) {
    if (p.loss.p13 + p.loss.p14 > 1.0) c.fail("loss.p14", num(p.loss.p14), "p13 + p14 must be <= 1");
    if (p.loss.p31 + p.loss.p32 > 1.0) c.fail("loss.p32", num(p.loss.p32), "p31 + p32 must be <= 1");
  }
  if (p.loss.max_retries > 16) c.fail("loss.max_retries", num(p.loss.max_retries), "must be <= 16");
  double last = -1.0;
  for (std::size_t i = 0; i < p.prr.points.size(); ++i) {
    const auto& [d, prr] = p.prr.points[i];
    const std::string f = "prr[" + std::to_string(i) + "]";
    c.non_negative(f + ".distance_m", d);
    c.probability(f + ".prr", prr);
    if (d <= last) c.fail(f + ".distance_m", num(d), "distances must be strictly increasing");
    last = d;
  }
  c.probability("duplicate.probability", p.duplicate.probability);
  c.probability("duplicate.correlation", p.duplicate.correlation);
  c.probability("reorder.probability", p.reorder.probability);
  c.probability("reorder.correlation", p.reorder.correlation);
  if (p.reorder.gap < 1) c.fail("reorder.gap", num(p.reorder.gap), "must be >= 1");
  c.probability("corrupt.probability", p.corrupt.probability);
  c.probability("corrupt.correlation", p.corrupt.correlation);
  if (!p.medium.name.empty() && !(p.medium.rate_bps > 0.0 && std::isfinite(p.medium.rate_bps))) {
    c.fail("medium.rate_bps", num(p.medium.rate_bps), "a named medium needs rate_bps > 0");
  }
}

// YAML reading with line-aware errors.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& n, const std::string& field,
                         const std::string& message) const {
    const int line = n.IsDefined() ? n.Mark().line + 1 : 0;
    std::string value;
    if (n.IsDefined() && n.IsScalar()) value = n.Scalar();
    throw ProfileError(file_, line, field, value, message);
  }

  void only_keys(const YAML::Node& map, const std::string& path,
                 std::initializer_list<const char*> keys) const {
    if (!map.IsMap()) fail(map, path, "must be a mapping");
    std::set<std::string> allowed(keys.begin(), keys.end());
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>();
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        throw ProfileError(file_, kv.first.Mark().line + 1, join(path, k), k,
                           "unknown key (allowed: " + list + ")");
      }
    }
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  double number(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(n, field, "must be a number");
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, field, "must be a number");
    }
  }
  double number_in(const YAML::Node& n, const std::string& field, double lo, double hi,
                   const char* what) const {
    const double v = number(n, field);
    if (!(v >= lo && v <= hi) || !std::isfinite(v)) fail(n, field, what);
    return v;
  }
  double probability(const YAML::Node& n, const std::string& field) const {
    return number_in(n, field, 0.0, 1.0, "probability must be in [0, 1]");
  }
  double non_negative(const YAML::Node& n, const std::string& field) const {
    return number_in(n, field, 0.0, 1e300, "must be a finite value >= 0");
  }
  std::uint64_t count(const YAML::Node& n, const std::string& field, std::uint64_t max) const {
    const double v = number(n, field);
    if (!(v >= 0.0) || v != std::floor(v) || v > static_cast<double>(max)) {
      fail(n, field, "must be a whole number in [0, " + std::to_string(max) + "]");
    }
    return static_cast<std::uint64_t>(v);
  }
  std::string text(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(n, field, "must be a string");
    return n.Scalar();
  }
  bool boolean(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(n, field, "must be true or false");
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n, field, "must be true or false");
    }
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

DelayDistribution parse_distribution(const Reader& rd, const YAML::Node& n) {
  const std::string s = rd.text(n, "delay.distribution");
  if (s == "uniform") return DelayDistribution::kUniform;
  if (s == "normal") return DelayDistribution::kNormal;
  if (s == "pareto") return DelayDistribution::kPareto;
  if (s == "paretonormal") return DelayDistribution::kParetoNormal;
  if (s == "gamma") return DelayDistribution::kGamma;
  rd.fail(n, "delay.distribution",
          "unknown distribution (allowed: uniform, normal, pareto, paretonormal, gamma)");
}

LossModel parse_loss_model(const Reader& rd, const YAML::Node& n) {
  const std::string s = rd.text(n, "loss.model");
  if (s == "none") return LossModel::kNone;
  if (s == "bernoulli") return LossModel::kBernoulli;
  if (s == "gilbert_elliott") return LossModel::kGilbertElliott;
  if (s == "markov4") return LossModel::kMarkov4;
  rd.fail(n, "loss.model", "unknown loss model (allowed: none, bernoulli, gilbert_elliott, markov4)");
}

LinkProfile parse_root(const YAML::Node& root, const Reader& rd) {
  LinkProfile p;
  if (!root.IsDefined() || root.IsNull()) rd.fail(root, "", "empty profile");
  rd.only_keys(root, "", {"name", "description", "sources", "rate", "delay", "loss", "prr",
                          "duplicate", "reorder", "corrupt", "medium"});
  if (!root["name"]) {
    throw ProfileError(rd.file(), root.Mark().line + 1, "name", "", "missing required field");
  }
  p.name = rd.text(root["name"], "name");
  if (root["description"]) p.description = rd.text(root["description"], "description");
  if (const auto s = root["sources"]) {
    if (!s.IsSequence()) rd.fail(s, "sources", "must be a list of strings");
    for (std::size_t i = 0; i < s.size(); ++i) {
      p.sources.push_back(rd.text(s[i], "sources[" + std::to_string(i) + "]"));
    }
  }
  if (const auto r = root["rate"]) {
    rd.only_keys(r, "rate", {"rate_bps", "burst_bytes", "queue_bytes", "queue_packets",
                             "overhead_bytes", "mtu_bytes"});
    if (r["rate_bps"]) p.rate.rate_bps = rd.non_negative(r["rate_bps"], "rate.rate_bps");
    if (r["burst_bytes"]) p.rate.burst_bytes = rd.count(r["burst_bytes"], "rate.burst_bytes", 1ULL << 40);
    if (r["queue_bytes"]) p.rate.queue_bytes = rd.count(r["queue_bytes"], "rate.queue_bytes", 1ULL << 40);
    if (r["queue_packets"]) {
      p.rate.queue_packets = static_cast<std::uint32_t>(rd.count(r["queue_packets"], "rate.queue_packets", 1u << 30));
    }
    if (r["overhead_bytes"]) {
      p.rate.overhead_bytes = static_cast<std::uint32_t>(rd.count(r["overhead_bytes"], "rate.overhead_bytes", 65535));
    }
    if (r["mtu_bytes"]) {
      p.rate.mtu_bytes = static_cast<std::uint32_t>(rd.count(r["mtu_bytes"], "rate.mtu_bytes", 1u << 20));
      if (p.rate.mtu_bytes != 0 && p.rate.mtu_bytes < 64) rd.fail(r["mtu_bytes"], "rate.mtu_bytes", "must be 0 (off) or >= 64");
    }
  }
  if (const auto d = root["delay"]) {
    rd.only_keys(d, "delay", {"delay_ms", "jitter_ms", "distribution", "correlation", "expected_ms",
                              "speed_penalty", "speed_a", "speed_b", "speed_c"});
    if (d["delay_ms"]) p.delay.delay_ms = rd.non_negative(d["delay_ms"], "delay.delay_ms");
    if (d["jitter_ms"]) p.delay.jitter_ms = rd.non_negative(d["jitter_ms"], "delay.jitter_ms");
    if (d["distribution"]) p.delay.distribution = parse_distribution(rd, d["distribution"]);
    if (d["correlation"]) p.delay.correlation = rd.probability(d["correlation"], "delay.correlation");
    if (d["expected_ms"]) p.delay.expected_ms = rd.non_negative(d["expected_ms"], "delay.expected_ms");
    if (p.delay.distribution == DelayDistribution::kGamma) {
      if (!d["expected_ms"]) {
        throw ProfileError(rd.file(), d.Mark().line + 1, "delay.expected_ms", "",
                           "missing required field (gamma delay needs expected_ms)");
      }
      if (p.delay.expected_ms < p.delay.delay_ms) {
        rd.fail(d["expected_ms"], "delay.expected_ms", "gamma delay needs expected_ms >= delay_ms (the minimum)");
      }
    }
    if (d["speed_penalty"]) p.delay.speed_penalty = rd.boolean(d["speed_penalty"], "delay.speed_penalty");
    if (d["speed_a"]) p.delay.speed_a = rd.number(d["speed_a"], "delay.speed_a");
    if (d["speed_b"]) p.delay.speed_b = rd.number(d["speed_b"], "delay.speed_b");
    if (d["speed_c"]) p.delay.speed_c = rd.number(d["speed_c"], "delay.speed_c");
  }
  if (const auto l = root["loss"]) {
    rd.only_keys(l, "loss", {"model", "probability", "correlation", "p", "r", "loss_bad",
                             "loss_good", "p13", "p31", "p32", "p23", "p14", "max_retries"});
    if (!l["model"]) {
      throw ProfileError(rd.file(), l.Mark().line + 1, "loss.model", "", "missing required field");
    }
    p.loss.model = parse_loss_model(rd, l["model"]);
    auto need = [&](const char* key) {
      if (!l[key]) {
        throw ProfileError(rd.file(), l.Mark().line + 1, std::string("loss.") + key, "",
                           std::string("missing required field for loss model ") + to_string(p.loss.model));
      }
      return rd.probability(l[key], std::string("loss.") + key);
    };
    auto opt = [&](const char* key, double& out) {
      if (l[key]) out = rd.probability(l[key], std::string("loss.") + key);
    };
    switch (p.loss.model) {
      case LossModel::kNone:
        break;
      case LossModel::kBernoulli:
        p.loss.probability = need("probability");
        opt("correlation", p.loss.correlation);
        break;
      case LossModel::kGilbertElliott:
        p.loss.p = need("p");
        p.loss.r = need("r");
        opt("loss_bad", p.loss.loss_bad);
        opt("loss_good", p.loss.loss_good);
        break;
      case LossModel::kMarkov4:
        p.loss.p13 = need("p13");
        p.loss.p31 = need("p31");
        opt("p32", p.loss.p32);
        opt("p23", p.loss.p23);
        opt("p14", p.loss.p14);
        if (p.loss.p13 + p.loss.p14 > 1.0) rd.fail(l["p13"], "loss.p13", "p13 + p14 must be <= 1");
        if (p.loss.p31 + p.loss.p32 > 1.0) rd.fail(l["p31"], "loss.p31", "p31 + p32 must be <= 1");
        break;
    }
    if (l["max_retries"]) {
      p.loss.max_retries = static_cast<std::uint32_t>(rd.count(l["max_retries"], "loss.max_retries", 16));
    }
  }
  if (const auto prr = root["prr"]) {
    if (!prr.IsSequence()) rd.fail(prr, "prr", "must be a list of [distance_m, prr] pairs");
    double last = -1.0;
    for (std::size_t i = 0; i < prr.size(); ++i) {
      const std::string f = "prr[" + std::to_string(i) + "]";
      const auto pt = prr[i];
      if (!pt.IsSequence() || pt.size() != 2) rd.fail(pt, f, "must be a pair [distance_m, prr]");
      const double d = rd.non_negative(pt[0], f + ".distance_m");
      const double v = rd.probability(pt[1], f + ".prr");
      if (d <= last) rd.fail(pt[0], f + ".distance_m", "distances must be strictly increasing");
      last = d;
      p.prr.points.emplace_back(d, v);
    }
  }
  auto prob_block = [&](const char* key, double& prob, double& corr) {
    if (const auto b = root[key]) {
      const std::string k(key);
      if (k == "reorder") {
        rd.only_keys(b, k, {"probability", "correlation", "gap"});
      } else {
        rd.only_keys(b, k, {"probability", "correlation"});
      }
      if (!b["probability"]) {
        throw ProfileError(rd.file(), b.Mark().line + 1, k + ".probability", "", "missing required field");
      }
      prob = rd.probability(b["probability"], k + ".probability");
      if (b["correlation"]) corr = rd.probability(b["correlation"], k + ".correlation");
    }
  };
  prob_block("duplicate", p.duplicate.probability, p.duplicate.correlation);
  prob_block("reorder", p.reorder.probability, p.reorder.correlation);
  if (const auto b = root["reorder"]; b && b["gap"]) {
    p.reorder.gap = static_cast<std::uint32_t>(rd.count(b["gap"], "reorder.gap", 1u << 20));
    if (p.reorder.gap < 1) rd.fail(b["gap"], "reorder.gap", "must be >= 1");
  }
  prob_block("corrupt", p.corrupt.probability, p.corrupt.correlation);
  if (const auto m = root["medium"]) {
    rd.only_keys(m, "medium", {"name", "rate_bps", "queue_bytes"});
    if (!m["name"]) throw ProfileError(rd.file(), m.Mark().line + 1, "medium.name", "", "missing required field");
    if (!m["rate_bps"]) throw ProfileError(rd.file(), m.Mark().line + 1, "medium.rate_bps", "", "missing required field");
    p.medium.name = rd.text(m["name"], "medium.name");
    p.medium.rate_bps = rd.number_in(m["rate_bps"], "medium.rate_bps", 1e-9, 1e300, "must be > 0");
    if (m["queue_bytes"]) p.medium.queue_bytes = rd.count(m["queue_bytes"], "medium.queue_bytes", 1ULL << 40);
  }
  check_profile(p, Checker{rd.file(), root.Mark().line + 1});
  return p;
}

}  // namespace

ProfileError::ProfileError(std::string file, int line, std::string field, std::string value,
                           const std::string& message)
    : std::runtime_error(format_error(file, line, field, value, message)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      value_(std::move(value)) {}

bool LinkProfile::is_ideal() const {
  return rate.rate_bps == 0.0 && delay.delay_ms == 0.0 &&
         (delay.jitter_ms == 0.0 || delay.distribution == DelayDistribution::kGamma) &&
         (delay.distribution != DelayDistribution::kGamma || delay.expected_ms == 0.0) &&
         loss.model == LossModel::kNone && prr.points.empty() && duplicate.probability == 0.0 &&
         corrupt.probability == 0.0 && medium.name.empty() && rate.queue_bytes == 0 &&
         rate.queue_packets == 0;
}

void validate(const LinkProfile& profile, const std::string& file) {
  check_profile(profile, Checker{file, 0});
}

LinkProfile parse_profile(const std::string& yaml_text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ProfileError(file, e.mark.line + 1, "", "", "YAML syntax error: " + e.msg);
  }
  return parse_root(root, Reader(file));
}

LinkProfile load_profile_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ProfileError(path, 0, "", "", "cannot open profile file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_profile(ss.str(), path);
}

std::string shipped_profiles_dir() { return SEAL_CHANNEL_PROFILES_DIR; }

LinkProfile load_profile(const std::string& name_or_path, const std::string& search_dir) {
  namespace fs = std::filesystem;
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       (name_or_path.size() > 5 &&
                        name_or_path.compare(name_or_path.size() - 5, 5, ".yaml") == 0);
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
  throw ProfileError(name_or_path, 0, "profile", name_or_path, "no such profile (searched: " + tried + ")");
}

std::vector<std::string> list_profiles(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path d = dir.empty() ? fs::path(shipped_profiles_dir()) : fs::path(dir);
  std::vector<std::string> out;
  if (!fs::is_directory(d)) return out;
  for (const auto& e : fs::directory_iterator(d)) {
    if (e.is_regular_file() && e.path().extension() == ".yaml") out.push_back(e.path().stem().string());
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
