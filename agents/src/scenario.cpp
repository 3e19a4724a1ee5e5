#include "seal/agents/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include "seal/agents/deployment.hpp"
#include "seal_embedded/scenario_schema.hpp"

namespace seal::agents {

namespace {

// Each setting's YAML / results.json spelling, in one table per enum: the name functions and the
// reader both use them.
template <class E>
using Names = std::initializer_list<std::pair<E, const char*>>;

const Names<RsuEncoding> kEncodings = {{RsuEncoding::kJpegStored, "jpeg-stored"},
                                       {RsuEncoding::kJpeg, "jpeg"},
                                       {RsuEncoding::kPng, "png"},
                                       {RsuEncoding::kRaw, "raw"},
                                       {RsuEncoding::kTokensFp16, "tokens-fp16"},
                                       {RsuEncoding::kTokensInt8, "tokens-int8"},
                                       {RsuEncoding::kDescriptorOnly, "descriptor-only"},
                                       {RsuEncoding::kNone, "none"}};
const Names<StalenessPolicy> kPolicies = {{StalenessPolicy::kWait, "wait"},
                                          {StalenessPolicy::kNewest, "newest"},
                                          {StalenessPolicy::kVehicleOnly, "vehicle-only"}};
const Names<FallbackPolicy> kFallbacks = {{FallbackPolicy::kUseLastValid, "use_last_valid"},
                                          {FallbackPolicy::kStop, "stop"},
                                          {FallbackPolicy::kPublish, "publish"}};
const Names<SafetySetting> kSafety = {{SafetySetting::kNone, "none"},
                                      {SafetySetting::kVehicle, "vehicle"},
                                      {SafetySetting::kCooperative, "cooperative"}};
const Names<LabelSourceSetting> kLabelSources = {{LabelSourceSetting::kDescriptor, "descriptor"},
                                                 {LabelSourceSetting::kPredicted, "predicted"},
                                                 {LabelSourceSetting::kOracle, "oracle"}};
const Names<Weather> kWeathers = {
    {Weather::kNormal, "normal"}, {Weather::kSnow, "snow"}, {Weather::kFog, "fog"}};
const Names<TransportSetting> kTransports = {{TransportSetting::kShim, "shim"},
                                             {TransportSetting::kUdp, "udp"},
                                             {TransportSetting::kShm, "shm"},
                                             {TransportSetting::kProfile, "profile"}};
const Names<DiscoverySetting> kDiscoveries = {{DiscoverySetting::kAuto, "auto"},
                                              {DiscoverySetting::kPeers, "peers"},
                                              {DiscoverySetting::kServer, "server"}};

template <class E>
const char* name_in(const Names<E>& names, E value) {
  for (const auto& [e, name] : names) {
    if (e == value) return name;
  }
  return "?";
}

}  // namespace

const char* encoding_name(RsuEncoding e) { return name_in(kEncodings, e); }
const char* policy_name(StalenessPolicy p) { return name_in(kPolicies, p); }
const char* fallback_name(FallbackPolicy p) { return name_in(kFallbacks, p); }
const char* safety_name(SafetySetting s) { return name_in(kSafety, s); }
const char* label_source_name(LabelSourceSetting s) { return name_in(kLabelSources, s); }
const char* weather_name(Weather w) { return name_in(kWeathers, w); }
const char* transport_setting_name(TransportSetting t) { return name_in(kTransports, t); }
const char* discovery_setting_name(DiscoverySetting d) { return name_in(kDiscoveries, d); }

std::string HostSpec::text() const {
  switch (kind) {
    case Kind::kLocal: return "local";
    case Kind::kNetns: return "netns:" + name;
    case Kind::kSsh: return "ssh:" + name;
  }
  return "?";
}

HostSpec parse_host(const std::string& text) {
  HostSpec h;
  if (text == "local" || text.empty()) return h;
  const auto colon = text.find(':');
  const std::string kind = colon == std::string::npos ? "" : text.substr(0, colon);
  const std::string name = colon == std::string::npos ? "" : text.substr(colon + 1);
  const auto bad = [&](const std::string& why) {
    throw std::invalid_argument("bad host '" + text + "': " + why +
                                " (expected local, netns:NAME or ssh:[USER@]HOST)");
  };
  if (kind == "netns")
    h.kind = HostSpec::Kind::kNetns;
  else if (kind == "ssh")
    h.kind = HostSpec::Kind::kSsh;
  else
    bad("unknown kind");
  if (name.empty()) bad("empty name");
  for (char ch : name) {
    const bool ok = std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' ||
                    ch == '.' || (h.kind == HostSpec::Kind::kSsh && ch == '@');
    if (!ok) bad(std::string("character '") + ch + "' not allowed");
  }
  if (name.front() == '-') bad("a name cannot start with '-'");
  h.name = name;
  return h;
}

namespace {

// Reads a tree that passed the schema: values are converted, never re-checked; what the schema
// cannot say (names that must exist, cross-field rules) fails here, at the offending node.
// Absent fields keep ScenarioConfig's defaults (equal to the schema's, which a test checks).
class Reader {
 public:
  Reader(std::string file, std::filesystem::path base, std::set<std::string> from_set)
      : file_(std::move(file)), base_(std::move(base)), from_set_(std::move(from_set)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& field,
                         const std::string& what) const {
    seal::common::fail_at(node, file_, field, what, from_set_);
  }
  [[nodiscard]] const std::set<std::string>& from_set() const { return from_set_; }

  // `map[key]` when present and not null.
  static std::optional<YAML::Node> child(const YAML::Node& map, const std::string& key) {
    if (!map.IsDefined() || !map.IsMap()) return std::nullopt;
    YAML::Node n = map[key];
    if (!n.IsDefined() || n.IsNull()) return std::nullopt;
    return n;
  }

  // The deepest node present along `keys` from `map` (`map` itself when the first is absent):
  // where an error about that field points, without indexing a missing node (which throws).
  static YAML::Node deepest(const YAML::Node& map, std::initializer_list<const char*> keys) {
    YAML::Node at;
    at.reset(map);  // reset rebinds; operator= would overwrite the tree's node
    for (const char* key : keys) {
      const auto n = child(at, key);
      if (!n) break;
      at.reset(*n);
    }
    return at;
  }

  template <class T>
  static void get(const YAML::Node& map, const std::string& key, T& out) {
    if (const auto n = child(map, key)) out = n->as<T>();
  }

  // An enum by its name in `names`.
  template <class E>
  static void get(const YAML::Node& map, const std::string& key, E& out, const Names<E>& names) {
    if (const auto n = child(map, key)) {
      for (const auto& [e, name] : names) {
        if (n->Scalar() == name) out = e;
      }
    }
  }

  // A path relative to the base folder; `given` (when not null) receives where it was given.
  void path(const YAML::Node& map, const std::string& key, std::filesystem::path& out,
            const std::string& field = "", seal::common::Location* given = nullptr) const {
    if (const auto n = child(map, key)) {
      std::filesystem::path p(n->Scalar());
      if (p.is_relative()) p = base_ / p;
      out = p.lexically_normal();
      if (given) *given = seal::common::locate(*n, file_, field, from_set_);
    }
  }

  void host(const YAML::Node& map, const std::string& path, const std::string& key,
            HostSpec& out) const {
    if (const auto n = child(map, key)) {
      try {
        out = parse_host(n->Scalar());
      } catch (const std::invalid_argument& e) {
        fail(*n, seal::common::join_field(path, key), e.what());
      }
    }
  }

  // IPv4 (with an optional :port when `port_ok`), "" when absent.
  void address(const YAML::Node& map, const std::string& path, const std::string& key, bool port_ok,
               std::string& out) const {
    const auto n = child(map, key);
    if (!n || n->Scalar().empty()) return;
    const std::string field = seal::common::join_field(path, key);
    try {
      const Ipv4Endpoint e = parse_ipv4_endpoint(n->Scalar());
      if (!port_ok && e.port != 0)
        fail(*n, field, "expected an IPv4 address without a port, got '" + n->Scalar() + "'");
    } catch (const std::invalid_argument& e) {
      fail(*n, field, e.what());
    }
    out = n->Scalar();
  }

  void placement(const YAML::Node& map, const std::string& path, AgentPlacement& out) const {
    host(map, path, "host", out.host);
    address(map, path, "address", false, out.address);
    get(map, "identity", out.identity);
  }

  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::filesystem::path& base() const { return base_; }

 private:
  std::string file_;
  std::filesystem::path base_;
  std::set<std::string> from_set_;
};

const seal::common::Schema& scenario_schema() {
  static const seal::common::Schema schema(seal::embedded::scenario_schema);
  return schema;
}

seal::channel::LinkProfile link_profile(const Reader& r, const YAML::Node& links,
                                        const std::string& key) {
  const std::string field = "links." + key;
  const auto n = Reader::child(links, key);
  if (!n) return seal::channel::LinkProfile{};
  try {
    if (n->IsScalar()) {
      const std::string v = n->Scalar();
      if (v.find('/') != std::string::npos || v.ends_with(".yaml")) {
        std::filesystem::path p(v);
        if (p.is_relative()) p = r.base() / p;
        return seal::channel::load_profile(p.lexically_normal().string());
      }
      return seal::channel::load_profile(v);
    }
    YAML::Emitter out;
    out << *n;
    return seal::channel::parse_profile(out.c_str(),
                                        r.file() + " (" + field + ", lines relative to it)");
  } catch (const seal::channel::ProfileError& e) {
    r.fail(*n, field, std::string("bad link profile: ") + e.what());
  }
}

void read_top_level(const Reader& r, const YAML::Node& root, ScenarioConfig& c) {
  Reader::get(root, "name", c.name);
  Reader::get(root, "seed", c.seed);
  Reader::get(root, "frames", c.frames);
  Reader::get(root, "rate_hz", c.rate_hz);
  Reader::get(root, "time_scale", c.time_scale);
  Reader::get(root, "timeout_s", c.timeout_s);
  Reader::get(root, "domain_id", c.domain_id);
  Reader::get(root, "transport", c.transport, kTransports);
  const YAML::Node dds = root["dds"];
  r.path(dds, "profiles_file", c.dds.profiles_file);
  Reader::get(dds, "profile", c.dds.profile);
  if (c.transport == TransportSetting::kProfile && c.dds.profiles_file.empty() &&
      c.dds.profile.empty() && std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE") == nullptr) {
    r.fail(root["transport"], "transport",
           "'profile' needs dds.profiles_file / dds.profile or FASTRTPS_DEFAULT_PROFILES_FILE");
  }
}

void read_discovery(const Reader& r, const YAML::Node& root, ScenarioConfig& c) {
  const YAML::Node disc = root["discovery"];
  Reader::get(disc, "mode", c.discovery.mode, kDiscoveries);
  if (const auto peers = Reader::child(disc, "peers")) {
    for (std::size_t i = 0; i < peers->size(); ++i) {
      try {
        (void)parse_ipv4_endpoint((*peers)[i].Scalar());
      } catch (const std::invalid_argument& e) {
        r.fail((*peers)[i], "discovery.peers[" + std::to_string(i) + "]", e.what());
      }
      c.discovery.peers.push_back((*peers)[i].Scalar());
    }
  }
  const YAML::Node server =
      Reader::child(disc, "server").value_or(YAML::Node(YAML::NodeType::Undefined));
  r.address(server, "discovery.server", "address", false, c.discovery.server_address);
  Reader::get(server, "port", c.discovery.server_port);
  Reader::get(server, "id", c.discovery.server_id);
  Reader::get(server, "start", c.discovery.start_server);
  r.host(server, "discovery.server", "host", c.discovery.server_host);
  if (c.discovery.mode == DiscoverySetting::kServer && c.discovery.server_address.empty()) {
    r.fail(server.IsDefined() ? server : disc, "discovery.server.address",
           "missing: mode server needs the server's IPv4 address");
  }
  const YAML::Node sec = root["security"];
  Reader::get(sec, "enabled", c.security.enabled);
  r.path(sec, "pki", c.security.pki);
  if (c.security.enabled && c.security.pki.empty()) {
    r.fail(sec, "security.pki",
           "missing: enabled security needs the folder written by deploy/security/make-pki.sh");
  }
}

void read_dataset(const Reader& r, const YAML::Node& root, ScenarioConfig& c) {
  const YAML::Node ds = root["dataset"];
  if (!ds && !root["closed_loop"])
    r.fail(root, "dataset", "missing: a replay plays a dataset (only closed_loop runs need none)");
  r.path(ds, "path", c.dataset.path, "dataset.path", &c.dataset.path_given);
  Reader::get(ds, "generate", c.dataset.generate);
  Reader::get(ds, "sequences", c.dataset.sequences);
  Reader::get(ds, "frames_per_sequence", c.dataset.frames_per_sequence);
  Reader::get(ds, "seed", c.dataset.seed);
  Reader::get(ds, "hidden_hazards", c.dataset.hidden_hazards);
  if (const auto res = Reader::child(ds, "resolution")) {
    int w = 0, h = 0;
    char x = 0;
    std::istringstream is(res->Scalar());
    if (!(is >> w >> x >> h) || x != 'x' || w < 64 || h < 36 || w > 7680 || h > 4320 || !is.eof()) {
      r.fail(*res, "dataset.resolution",
             "expected WxH between 64x36 and 7680x4320, got '" + res->Scalar() + "'");
    }
    c.dataset.width = w;
    c.dataset.height = h;
  }
  if (const auto list = Reader::child(ds, "weathers")) {
    c.dataset.weathers.clear();
    for (const auto& item : *list) {
      for (const auto& [w, name] : kWeathers) {
        if (item.Scalar() == name) c.dataset.weathers.push_back(w);
      }
    }
  }
  if (const auto split = Reader::child(ds, "split")) {  // FILE:NAME (the schema checked the form)
    const std::string text = split->Scalar();
    const auto colon = text.rfind(':');
    c.dataset.split_file = text.substr(0, colon);
    if (c.dataset.split_file.is_relative()) c.dataset.split_file = r.base() / c.dataset.split_file;
    c.dataset.split_file = c.dataset.split_file.lexically_normal();
    c.dataset.split_name = text.substr(colon + 1);
  }
}

void read_agents(const Reader& r, const YAML::Node& root, ScenarioConfig& c) {
  const YAML::Node rsu = root["rsu"];
  Reader::get(rsu, "enabled", c.rsu.enabled);
  Reader::get(rsu, "encoding", c.rsu.encoding, kEncodings);
  Reader::get(rsu, "scale", c.rsu.scale);
  Reader::get(rsu, "quality", c.rsu.quality);
  Reader::get(rsu, "descriptor", c.rsu.descriptor);
  Reader::get(rsu, "objects", c.rsu.objects);
  r.placement(rsu, "rsu", c.rsu.placement);
  if (const auto scale = Reader::child(rsu, "scale");
      scale && c.rsu.encoding == RsuEncoding::kJpegStored && c.rsu.scale != 1.0) {
    r.fail(*scale, "rsu.scale",
           "jpeg-stored sends the stored bytes unchanged; use encoding: jpeg to rescale");
  }
  const YAML::Node v = root["vehicle"];
  r.path(v, "model", c.vehicle.model, "vehicle.model", &c.vehicle.model_given);
  Reader::get(v, "device", c.vehicle.device);
  Reader::get(v, "threads", c.vehicle.threads);
  Reader::get(v, "label_source", c.vehicle.label_source, kLabelSources);
  Reader::get(v, "policy", c.vehicle.policy, kPolicies);
  Reader::get(v, "staleness_ms", c.vehicle.staleness_ms);
  Reader::get(v, "wait_ms", c.vehicle.wait_ms);
  Reader::get(v, "fallback", c.vehicle.fallback, kFallbacks);
  Reader::get(v, "safety", c.vehicle.safety, kSafety);
  Reader::get(v, "max_waypoint_m", c.vehicle.max_waypoint_m);
  Reader::get(v, "barrier_timeout_s", c.vehicle.barrier_timeout_s);
  r.placement(v, "vehicle", c.vehicle.placement);
  if (c.discovery.mode == DiscoverySetting::kPeers && c.discovery.peers.empty() &&
      (c.vehicle.placement.address.empty() || (c.rsu.enabled && c.rsu.placement.address.empty()))) {
    r.fail(root["discovery"], "discovery.mode",
           "mode peers needs rsu.address and vehicle.address (each agent's peer is the other) or "
           "discovery.peers");
  }
}

void read_links(const Reader& r, const YAML::Node& root, ScenarioConfig& c) {
  const YAML::Node links = root["links"];
  c.rsu_to_vehicle.profile = link_profile(r, links, "rsu_to_vehicle");
  c.vehicle_to_rsu.profile = link_profile(r, links, "vehicle_to_rsu");
  if (c.transport != TransportSetting::kShim &&
      (!c.rsu_to_vehicle.profile.is_ideal() || !c.vehicle_to_rsu.profile.is_ideal())) {
    r.fail(root["transport"], "transport",
           "link profiles need transport: shim (udp / shm bypass the channel)");
  }
}

// closed_loop: the episodes, and what the agents can do in closed loop (the world renders the RSU
// camera: there is no stored frame to send, and the token encoder is not wired in yet).
void read_closed_loop(const Reader& r, const YAML::Node& root, ScenarioConfig& c) {
  const YAML::Node block = root["closed_loop"];
  if (!block) {
    if (c.vehicle.safety != SafetySetting::kNone)
      r.fail(Reader::deepest(root, {"vehicle", "safety"}), "vehicle.safety",
             "the safety layer acts in closed loop only (a closed_loop block)");
    return;
  }
  c.closed_loop = seal::closedloop::scenario_closed_loop(block, r.file(), c.name, r.from_set());
  const auto rsu_block = Reader::child(root, "rsu");
  const auto enc = rsu_block ? Reader::child(*rsu_block, "encoding") : std::nullopt;
  const bool supported =
      c.rsu.encoding == RsuEncoding::kJpeg || c.rsu.encoding == RsuEncoding::kPng ||
      c.rsu.encoding == RsuEncoding::kRaw || c.rsu.encoding == RsuEncoding::kNone;
  if (c.vehicle.safety == SafetySetting::kCooperative && !(c.rsu.enabled && c.rsu.objects)) {
    r.fail(Reader::deepest(root, {"vehicle", "safety"}), "vehicle.safety",
           "cooperative safety acts on the RSU's object list: it needs rsu.objects: true");
  }
  if (c.rsu.enabled && !supported) {
    r.fail(enc ? *enc : block, "rsu.encoding",
           "closed loop sends the rendered RSU camera: jpeg, png, raw or none (not " +
               std::string(encoding_name(c.rsu.encoding)) + ")");
  }
  for (const char* key : {"rsu_to_vehicle", "vehicle_to_rsu"}) {
    const auto& link = key[0] == 'r' ? c.rsu_to_vehicle : c.vehicle_to_rsu;
    if (!link.profile.outages.empty())
      r.fail(Reader::deepest(root, {"links", key}), std::string("links.") + key + ".outages",
             "link outages act in replay runs only (the closed-loop agents have no shared "
             "scenario clock yet)");
  }
}

// faults.<key>: restarts in time order without overlap.
std::vector<RsuRestart> read_restarts(const Reader& r, const YAML::Node& block,
                                      const std::string& key) {
  std::vector<RsuRestart> out;
  const auto list = Reader::child(block, key);
  if (!list) return out;
  double free_from = 0.0;  // the end of the previous restart
  for (std::size_t i = 0; i < list->size(); ++i) {
    const YAML::Node item = (*list)[i];
    RsuRestart f;
    f.at_s = item["at_s"].as<double>();
    f.down_s = item["down_s"].as<double>();
    if (i > 0 && f.at_s < free_from) {
      char back[32];
      std::snprintf(back, sizeof back, "%g", free_from);
      r.fail(item["at_s"], "faults." + key + "[" + std::to_string(i) + "].at_s",
             std::string("restarts are in time order and do not overlap: this one starts "
                         "before the one before it is back up (at ") +
                 back + " s)");
    }
    free_from = f.at_s + f.down_s;
    out.push_back(f);
  }
  return out;
}

// faults: what they act on must be there, and seal-launch must be able to inject them.
void read_faults(const Reader& r, const YAML::Node& root, ScenarioConfig& c) {
  const YAML::Node block = root["faults"];
  if (!block || block.IsNull()) return;
  Reader::get(block, "rsu_start_delay_s", c.faults.rsu_start_delay_s);
  Reader::get(block, "rsu_clock_offset_s", c.faults.rsu_clock_offset_s);
  Reader::get(block, "absurd_object_lists_every", c.faults.absurd_object_lists_every);
  c.faults.rsu_restarts = read_restarts(r, block, "rsu_restarts");
  c.faults.discovery_server_restarts = read_restarts(r, block, "discovery_server_restarts");
  c.faults.world_stalls = read_restarts(r, block, "world_stalls");
  if (!c.faults.any()) return;
  const auto refuse = [&](const std::string& why) { r.fail(block, "faults", why); };
  const bool replay_faults = c.faults.rsu_any() || !c.faults.discovery_server_restarts.empty();
  if (c.closed_loop && replay_faults)
    refuse(
        "RSU and discovery-server faults act in replay runs only (not with a closed_loop block); "
        "closed loop has world_stalls");
  if (!c.closed_loop && !c.faults.world_stalls.empty())
    refuse("world_stalls need the world process: a closed_loop block");
  if (c.faults.absurd_object_lists_every > 0 && !(c.closed_loop && c.rsu.objects))
    refuse(
        "absurd_object_lists_every needs the RSU's object lists: a closed_loop block with "
        "rsu.objects true");
  if (!c.faults.world_stalls.empty() && c.closed_loop &&
      c.vehicle.placement.host.kind == HostSpec::Kind::kSsh)
    refuse("seal-launch cannot stop the world on an ssh host (the world runs beside the vehicle)");
  if (c.faults.rsu_any() && !c.rsu.enabled)
    refuse("RSU faults need an RSU: rsu.enabled is false (set it to true or remove faults)");
  if (c.faults.rsu_launched() && c.rsu.placement.host.kind == HostSpec::Kind::kSsh)
    refuse("seal-launch cannot kill or start an RSU on an ssh host (rsu.host)");
  if (!c.faults.discovery_server_restarts.empty() &&
      (c.discovery.mode != DiscoverySetting::kServer || !c.discovery.start_server))
    refuse(
        "discovery_server_restarts need the discovery server seal-launch starts "
        "(discovery.mode: server with server.start: true)");
  if (!c.faults.discovery_server_restarts.empty() &&
      c.discovery.server_host.kind == HostSpec::Kind::kSsh)
    refuse("seal-launch cannot kill or start a discovery server on an ssh host");
}

// record: not where a killed RSU would leave an unfinished bag.
void read_record(const Reader& r, const YAML::Node& root, ScenarioConfig& c) {
  const YAML::Node block = root["record"];
  if (!block || block.IsNull()) return;
  Reader::get(block, "enabled", c.record.enabled);
  if (const auto list = Reader::child(block, "topics")) {
    for (const auto& t : *list) {
      const auto name = t.as<std::string>();
      if (std::find(c.record.topics.begin(), c.record.topics.end(), name) == c.record.topics.end())
        c.record.topics.push_back(name);
    }
  }
  if (!c.record.enabled) return;
  const YAML::Node at = Reader::deepest(root, {"record", "enabled"});
  if (!c.faults.rsu_restarts.empty())
    r.fail(at, "record.enabled",
           "recording and faults.rsu_restarts do not go together: a killed RSU leaves its bag "
           "unfinished and its restart cannot open the same bag again");
}

// The validated tree with absolute paths: what the agents read back from the run folder.
std::string resolved_yaml(const YAML::Node& root, const ScenarioConfig& c) {
  YAML::Node resolved = YAML::Clone(root);
  if (root["dataset"]) resolved["dataset"]["path"] = c.dataset.path.string();
  resolved["vehicle"]["model"] = c.vehicle.model.string();
  if (!c.dds.profiles_file.empty()) resolved["dds"]["profiles_file"] = c.dds.profiles_file.string();
  if (!c.security.pki.empty()) resolved["security"]["pki"] = c.security.pki.string();
  YAML::Emitter out;
  out << resolved;
  return std::string(out.c_str()) + "\n";
}

}  // namespace

std::string_view scenario_schema_text() { return seal::embedded::scenario_schema; }

namespace {

[[noreturn]] void fail_input(const seal::common::Location& at, const std::string& field,
                             const std::string& message) {
  throw ScenarioError(at.file, at.line, at.column, field, message);
}

// vehicle.model: a regular file this process can read whose first bytes are a zip archive's,
// as every LibTorch archive (seal-train's checkpoints) is; no LibTorch needed to tell.
void check_model_file(const VehicleConfig& v) {
  const std::string what = v.model.string();
  std::error_code ec;
  const auto st = std::filesystem::status(v.model, ec);
  if (!std::filesystem::exists(st))
    fail_input(v.model_given, "vehicle.model",
               "no such checkpoint: " + what + " (train one with seal-train or point at one)");
  if (!std::filesystem::is_regular_file(st))
    fail_input(v.model_given, "vehicle.model", "not a regular file: " + what);
  std::ifstream in(v.model, std::ios::binary);
  if (!in) fail_input(v.model_given, "vehicle.model", "cannot read " + what);
  char magic[4] = {};
  in.read(magic, 4);
  if (!in || magic[0] != 'P' || magic[1] != 'K' || magic[2] != 3 || magic[3] != 4) {
    fail_input(v.model_given, "vehicle.model",
               what +
                   " is not a LibTorch checkpoint (those are zip archives starting with "
                   "PK\\x03\\x04; e.g. models/seal-base.pt)");
  }
}

}  // namespace

void check_run_inputs(const ScenarioConfig& c) {
  // A vehicle on an ssh host reads its checkpoint there: not checkable from here.
  if (c.vehicle.placement.host.kind != HostSpec::Kind::kSsh) check_model_file(c.vehicle);
  if (c.closed_loop) return;  // closed loop renders its worlds: no dataset
  std::error_code ec;
  const auto st = std::filesystem::status(c.dataset.path, ec);
  if (std::filesystem::exists(st) && !std::filesystem::is_directory(st)) {
    fail_input(c.dataset.path_given, "dataset.path",
               c.dataset.path.string() +
                   " exists and is not a folder (expected an SPD dataset folder, or a path that "
                   "does not exist yet, where the dataset is generated)");
  }
}

ScenarioConfig parse_scenario(const std::string& yaml_text, const std::string& file,
                              const std::vector<std::string>& overrides,
                              const std::filesystem::path& base_dir) {
  YAML::Node root = seal::common::parse_yaml(yaml_text, file);
  if (!root.IsMap()) throw ScenarioError(file, 1, 1, "", "a scenario file is a YAML mapping");
  const std::set<std::string> from_set = seal::common::apply_overrides(root, overrides);
  scenario_schema().validate(root, file, from_set);
  const Reader r(file, base_dir.empty() ? std::filesystem::current_path() : base_dir, from_set);
  ScenarioConfig c;
  c.source_file = file;
  c.set_overrides = overrides;
  // The cross-field rules need the sections read before them (vehicle: discovery and rsu).
  read_top_level(r, root, c);
  read_discovery(r, root, c);
  read_dataset(r, root, c);
  read_agents(r, root, c);
  read_links(r, root, c);
  read_closed_loop(r, root, c);
  read_faults(r, root, c);
  read_record(r, root, c);
  c.resolved_yaml = resolved_yaml(root, c);
  return c;
}

ScenarioConfig load_scenario(const std::filesystem::path& file,
                             const std::vector<std::string>& overrides,
                             const std::filesystem::path& base_dir) {
  std::ifstream in(file);
  if (!in) throw ScenarioError(file.string(), 0, 0, "", "cannot open scenario file");
  return parse_scenario(seal::common::read_config_file(file), file.string(), overrides, base_dir);
}

}  // namespace seal::agents
