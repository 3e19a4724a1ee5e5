// Scenario files (scenarios/*.yaml): what seal-launch runs, and what seal-rsu / seal-vehicle
// read from the resolved copy in the run folder.
//
// The format is declared once, in schemas/scenario.schema.json (every field's type, range,
// default and description; docs/scenarios.md is generated from it). Parsing is strict: `--set
// a.b=value` overrides are applied to the YAML tree, the tree is validated against the schema,
// then read; what the schema cannot say (cross-field rules, link profiles and hosts that must
// exist, addresses) is checked by the reader. Every error is a ScenarioError naming the file,
// line, column and field path ("vehicle.staleness_ms") and what was expected.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "seal/channel/link_profile.hpp"
#include "seal/closedloop/config.hpp"
#include "seal/common/config.hpp"

namespace seal::agents {

// Every scenario error: "file:line:col: field: message" (the file "--set" for overridden values).
using ScenarioError = seal::common::LocatedError;

// How the RSU shares its view.
enum class RsuEncoding {
  kJpegStored,      // the stored JPEG bytes, unchanged
  kJpeg,            // re-encoded JPEG at `scale`, `quality`
  kPng,             // PNG at `scale`
  kRaw,             // packed rgb8 at `scale`
  kTokensFp16,      // frozen-encoder VisualTokens, fp16
  kTokensInt8,      // frozen-encoder VisualTokens, int8 + scale
  kDescriptorOnly,  // SceneDescriptor only, no image
  kNone,            // nothing
};
[[nodiscard]] const char* encoding_name(RsuEncoding e);

// How the vehicle pairs a planning tick with infrastructure data.
enum class StalenessPolicy {
  kWait,         // wait up to wait_ms for the frame captured for this tick, else newest fresh
  kNewest,       // newest frame received so far if no older than staleness_ms
  kVehicleOnly,  // never use infrastructure data
};
[[nodiscard]] const char* policy_name(StalenessPolicy p);

// What the vehicle does with an invalid (NaN / out-of-range) plan.
enum class FallbackPolicy { kUseLastValid, kStop, kPublish };
[[nodiscard]] const char* fallback_name(FallbackPolicy p);

// Closed loop: the safety layer on the vehicle's trajectory (seal::closedloop::safety_check).
enum class SafetySetting { kNone, kVehicle, kCooperative };
[[nodiscard]] const char* safety_name(SafetySetting s);

enum class LabelSourceSetting { kDescriptor, kPredicted, kOracle };
[[nodiscard]] const char* label_source_name(LabelSourceSetting s);

enum class Weather { kNormal = 0, kSnow = 1, kFog = 2 };
[[nodiscard]] const char* weather_name(Weather w);

struct DatasetConfig {
  std::filesystem::path path;         // SPD root (absolute after load)
  seal::common::Location path_given;  // where dataset.path was given (check_run_inputs' errors)
  bool generate = true;               // generate with seal-gen (+ seal-weather) when missing
  int sequences = 6;                  // seal-gen --sequences (normal sequences)
  int frames_per_sequence = 20;       // seal-gen --frames-per-sequence
  int width = 1920;                   // [px] seal-gen --resolution
  int height = 1080;
  std::uint64_t seed = 7;       // seal-gen --seed
  double hidden_hazards = 0.0;  // seal-gen --hidden-hazards (share of four-way worlds)
  std::vector<Weather> weathers = {Weather::kNormal, Weather::kSnow, Weather::kFog};
  // dataset.split FILE:NAME: only the sequences of list NAME of an official split file
  // (cooperative-split-data-spd.json, docs/world.md); empty file = every sequence.
  std::filesystem::path split_file;  // absolute after load
  std::string split_name;
};

// Where seal-launch starts a process: this host, inside a network namespace
// (`ip netns exec NAME ...`), or on another host over ssh (`ssh DEST ...`).
struct HostSpec {
  enum class Kind { kLocal, kNetns, kSsh };
  Kind kind = Kind::kLocal;
  std::string name;  // namespace name (kNetns) or ssh destination [user@]host (kSsh)
  // "local", "netns:NAME" or "ssh:DEST" (the YAML spelling).
  [[nodiscard]] std::string text() const;
};
// Parses the YAML spelling above; throws std::invalid_argument saying what was expected.
[[nodiscard]] HostSpec parse_host(const std::string& text);

// Placement of one agent on the deployment network (multi-host runs).
struct AgentPlacement {
  HostSpec host;         // where seal-launch starts it
  std::string address;   // its IPv4 there: UDP interface whitelist and the other agent's peer
  std::string identity;  // DDS Security identity in security.pki (empty = the role: rsu / vehicle)
};

struct RsuConfig {
  bool enabled = true;  // false: no RSU process (vehicle-only runs)
  RsuEncoding encoding = RsuEncoding::kJpegStored;
  double scale = 1.0;        // (0, 1] for jpeg / png / raw
  int quality = 90;          // JPEG quality 1..100
  bool descriptor = true;    // publish SceneDescriptor (label + text)
  bool objects = false;      // include the object list in the descriptor
  AgentPlacement placement;  // rsu.host / rsu.address / rsu.identity
};

struct VehicleConfig {
  std::filesystem::path model;         // checkpoint (absolute after load)
  seal::common::Location model_given;  // where vehicle.model was given (check_run_inputs' errors)
  std::string device = "auto";         // auto | cpu | cuda
  int threads = 1;                     // LibTorch intra-op threads
  LabelSourceSetting label_source = LabelSourceSetting::kDescriptor;
  StalenessPolicy policy = StalenessPolicy::kWait;
  double staleness_ms = 500.0;  // [ms] oldest infrastructure data counted as fresh
  double wait_ms = 300.0;       // [ms] kWait: longest wait for this tick's frame
  FallbackPolicy fallback = FallbackPolicy::kUseLastValid;
  SafetySetting safety = SafetySetting::kNone;  // closed loop only
  double max_waypoint_m = 80.0;                 // [m] a waypoint farther than this is invalid
  double barrier_timeout_s = 20.0;  // [s] wait this long for the RSU's START, then plan alone
  AgentPlacement placement;         // vehicle.host / vehicle.address / vehicle.identity
};

struct LinkConfig {
  seal::channel::LinkProfile profile;  // "ideal" unless set
};

// profile: the transports of the dds.profile XML participant profile (no shim, no bps_wire).
enum class TransportSetting { kShim, kUdp, kShm, kProfile };
[[nodiscard]] const char* transport_setting_name(TransportSetting t);

// Fast DDS XML profiles (see participant.hpp for how they compose with the code's settings).
struct DdsConfig {
  std::filesystem::path profiles_file;  // loaded by every agent (absolute after load; empty = none)
  std::string profile;                  // participant profile name (empty = the XML default)
};

// auto: the profile's discovery (multicast SIMPLE unless the profile says otherwise) plus any
// --peer; peers: unicast initial peers only (the other agent's address, discovery.peers,
// --peer), multicast off; server: clients of a Fast DDS discovery server.
enum class DiscoverySetting { kAuto, kPeers, kServer };
[[nodiscard]] const char* discovery_setting_name(DiscoverySetting d);

struct DiscoveryConfig {
  DiscoverySetting mode = DiscoverySetting::kAuto;
  std::vector<std::string> peers;  // extra initial peers IPv4[:port] for every agent
  std::string server_address;      // server: IPv4 it listens on (required)
  int server_port = 11811;         // server: UDP port
  int server_id = 0;  // server: id 0..255 (GUID prefix 44.53.<id>.5f.45.50.52.4f.53.49.4d.41)
  bool start_server = true;  // seal-launch starts `fastdds discovery` for the run
  HostSpec server_host;      // where seal-launch starts it
};

// DDS Security: PKI-DH authentication, Access-Permissions, AES-GCM-GMAC encryption.
struct SecurityConfig {
  bool enabled = false;
  std::filesystem::path pki;  // deploy/security/make-pki.sh output folder (absolute after load)
};

// faults: what seal-launch injects into a run (docs/reliability.md, "Fault injection"): the RSU
// and discovery-server faults in replay runs, world stalls in closed loop.
struct RsuRestart {
  double at_s = 0.0;    // [s] scenario time after t0 when the process is killed (SIGKILL)
  double down_s = 0.0;  // [s] scenario time from the kill until seal-launch starts it again
};

struct FaultsConfig {
  std::vector<RsuRestart> rsu_restarts;               // in time order, not overlapping
  std::vector<RsuRestart> discovery_server_restarts;  // likewise, of seal-launch's server
  // Closed loop: the world stopped (SIGSTOP) at at_s for down_s, wall seconds after it starts
  // playing.
  std::vector<RsuRestart> world_stalls;
  double rsu_start_delay_s = 0.0;   // [s] wall time after the vehicle's start
  double rsu_clock_offset_s = 0.0;  // [s] added to every wall-clock reading of the RSU
  // Closed loop, rsu.objects: every Nth object list the RSU sends is absurd (0: none), sealed
  // with a valid checksum; the vehicle must refuse it (cpm_check.hpp).
  int absurd_object_lists_every = 0;
  // Faults of the RSU process that seal-launch injects (kills, starts).
  [[nodiscard]] bool rsu_launched() const { return !rsu_restarts.empty() || rsu_start_delay_s > 0; }
  // Faults seal-launch injects; the clock offset the RSU applies itself.
  [[nodiscard]] bool launched() const {
    return rsu_launched() || !discovery_server_restarts.empty() || !world_stalls.empty();
  }
  [[nodiscard]] bool rsu_any() const { return rsu_launched() || rsu_clock_offset_s != 0.0; }
  [[nodiscard]] bool any() const {
    return launched() || rsu_clock_offset_s != 0.0 || absurd_object_lists_every > 0;
  }
};

// record: the agents record their DDS traffic into ROS 2 bags (docs/bag.md, "Recording a run").
struct RecordConfig {
  bool enabled = false;
  std::vector<std::string> topics;  // ROS names to keep; empty: every topic the agent handles
};

struct ScenarioConfig {
  std::string name;
  std::filesystem::path source_file;  // the YAML file read
  std::uint64_t seed = 1;             // channel randomness
  int frames = 0;                     // planning ticks; 0 = every sample
  double rate_hz = 2.0;               // [Hz] planning ticks / RSU publications
  double time_scale = 1.0;            // scenario seconds per wall second
  double timeout_s = 900.0;           // [s] seal-launch kills the run after this
  int domain_id = -1;                 // -1: seal-launch picks a free-looking one
  TransportSetting transport = TransportSetting::kShim;
  DdsConfig dds;
  DiscoveryConfig discovery;
  SecurityConfig security;
  DatasetConfig dataset;
  RsuConfig rsu;
  VehicleConfig vehicle;
  LinkConfig rsu_to_vehicle;
  LinkConfig vehicle_to_rsu;
  FaultsConfig faults;
  RecordConfig record;
  // closed_loop: the world process (seal-world) plays these episodes with the vehicle as the
  // planner (docs/closed-loop.md); absent: the agents replay the dataset's samples.
  std::optional<seal::closedloop::ClosedLoopConfig> closed_loop;
  std::vector<std::string> set_overrides;  // "--set" values applied, for the record
  // The validated tree as YAML (overrides applied, paths absolute): the run folder's
  // resolved.yaml, which load_scenario reads back to the same configuration.
  std::string resolved_yaml;
};

// Loads and validates a scenario file; `overrides` are "a.b.c=value" strings (value in YAML
// syntax). Relative paths (dataset.path, vehicle.model, link profile files) are resolved
// against `base_dir` (default: the current directory). Throws ScenarioError.
[[nodiscard]] ScenarioConfig load_scenario(const std::filesystem::path& file,
                                           const std::vector<std::string>& overrides = {},
                                           const std::filesystem::path& base_dir = {});

// The files a run reads, checked before anything starts (seal-launch, also with --dry-run):
// vehicle.model is a readable regular file that starts like a LibTorch checkpoint (a zip
// archive, "PK\x03\x04"; the planner checks the rest when it loads it; not checked for a vehicle
// on an ssh host, which reads it there), and dataset.path (replay runs) is a folder or does not
// exist yet (then it is generated). Throws ScenarioError at the field's location.
void check_run_inputs(const ScenarioConfig& c);

// The scenario schema (JSON Schema draft 7 text).
[[nodiscard]] std::string_view scenario_schema_text();

// Same, from YAML text (`file` names it in errors).
[[nodiscard]] ScenarioConfig parse_scenario(const std::string& yaml_text, const std::string& file,
                                            const std::vector<std::string>& overrides = {},
                                            const std::filesystem::path& base_dir = {});

// The command lines (argv, programs from `bin_dir`) that write the dataset `d` describes into
// `out`: seal-gen with d's sequences, frames, seed, resolution and hidden-hazard share, then
// seal-weather in place when `weathers` holds snow and/or fog (in that order, each once).
// seal-launch passes d.path and d.weathers; seal-sweep a temporary folder and the union of the
// weathers of every point sharing the dataset.
[[nodiscard]] std::vector<std::vector<std::string>> dataset_commands(
    const DatasetConfig& d, const std::filesystem::path& out, const std::vector<Weather>& weathers,
    const std::filesystem::path& bin_dir);

}  // namespace seal::agents
