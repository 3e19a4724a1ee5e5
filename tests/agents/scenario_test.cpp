// Scenario files: defaults, overrides, and the errors a user gets for malformed input.
#include "seal/agents/scenario.hpp"

#include <fastdds/rtps/common/Locator.h>
#include <fastrtps/utils/IPLocator.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "seal/agents/participant.hpp"
#include "seal/agents/run.hpp"

namespace {

using seal::agents::parse_scenario;
using seal::agents::ScenarioError;

const char* kMinimal = R"(name: t
dataset:
  path: data/x
vehicle:
  model: models/m.pt
)";

// Expects a ScenarioError at `line` naming `field`, whose message contains `words`.
void expect_error(const std::string& yaml, int line, const std::string& field,
                  const std::string& words, const std::vector<std::string>& sets = {}) {
  try {
    (void)parse_scenario(yaml, "s.yaml", sets, "/base");
    FAIL() << "no error for:\n" << yaml;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    if (sets.empty()) {
      EXPECT_EQ(e.file(), "s.yaml");
    }
  }
}

TEST(Scenario, MinimalFileGetsDocumentedDefaults) {
  const auto c = parse_scenario(kMinimal, "s.yaml", {}, "/base");
  EXPECT_EQ(c.name, "t");
  EXPECT_EQ(c.dataset.path, "/base/data/x");
  EXPECT_EQ(c.vehicle.model, "/base/models/m.pt");
  EXPECT_DOUBLE_EQ(c.rate_hz, 2.0);
  EXPECT_EQ(c.rsu.encoding, seal::agents::RsuEncoding::kJpegStored);
  EXPECT_EQ(c.vehicle.policy, seal::agents::StalenessPolicy::kWait);
  EXPECT_EQ(c.dataset.weathers.size(), 3u);
  EXPECT_TRUE(c.rsu_to_vehicle.profile.is_ideal());
  EXPECT_EQ(c.transport, seal::agents::TransportSetting::kShim);
  EXPECT_EQ(c.dataset.hidden_hazards, 0.0);
  const auto h =
      parse_scenario("name: t\ndataset: {path: d, hidden_hazards: 0.7}\nvehicle: {model: m}\n",
                     "s.yaml", {}, "/b");
  EXPECT_DOUBLE_EQ(h.dataset.hidden_hazards, 0.7);
  EXPECT_TRUE(h.dataset.split_file.empty());
  const auto split = parse_scenario(
      "name: t\ndataset: {path: d, split: 'splits/coop.json:val'}\nvehicle: {model: m}\n", "s.yaml",
      {}, "/b");
  EXPECT_EQ(split.dataset.split_file, "/b/splits/coop.json");
  EXPECT_EQ(split.dataset.split_name, "val");
}

TEST(Scenario, ResolvedYamlReadsBackToTheSameConfig) {
  const auto c = parse_scenario(std::string(kMinimal) + "rsu: {encoding: jpeg, scale: 0.5}\n",
                                "s.yaml", {"vehicle.policy=newest"}, "/base");
  const auto again = parse_scenario(c.resolved_yaml, "resolved.yaml", {}, "/elsewhere");
  EXPECT_EQ(again.dataset.path, c.dataset.path);
  EXPECT_EQ(again.vehicle.model, c.vehicle.model);
  EXPECT_EQ(again.vehicle.policy, seal::agents::StalenessPolicy::kNewest);
  EXPECT_DOUBLE_EQ(again.rsu.scale, 0.5);
  EXPECT_EQ(again.resolved_yaml, c.resolved_yaml);
}

TEST(Scenario, SetOverridesApplyBeforeValidation) {
  const auto c = parse_scenario(kMinimal, "s.yaml",
                                {"rate_hz=10", "rsu.encoding=png", "dataset.weathers=[fog]"}, "/b");
  EXPECT_DOUBLE_EQ(c.rate_hz, 10.0);
  EXPECT_EQ(c.rsu.encoding, seal::agents::RsuEncoding::kPng);
  ASSERT_EQ(c.dataset.weathers.size(), 1u);
  EXPECT_EQ(c.dataset.weathers[0], seal::agents::Weather::kFog);
  EXPECT_THROW((void)parse_scenario(kMinimal, "s.yaml", {"rate_hz"}, "/b"), ScenarioError);
  expect_error(kMinimal, 0, "rate_hz", "out of range",
               {"rate_hz=-1"});  // --set values have no line
}

TEST(Scenario, InlineAndNamedLinkProfiles) {
  const auto c =
      parse_scenario(std::string(kMinimal) +
                         "links:\n  rsu_to_vehicle:\n    name: cap\n    rate: {rate_bps: 1000000}\n"
                         "  vehicle_to_rsu: dsrc-6mbps\n",
                     "s.yaml", {}, "/b");
  EXPECT_FALSE(c.rsu_to_vehicle.profile.is_ideal());
  EXPECT_EQ(c.vehicle_to_rsu.profile.name, "dsrc-6mbps");
}

TEST(ScenarioErrors, NameFileLineAndField) {
  expect_error(std::string(kMinimal) + "rate_hz: 0\n", 6, "rate_hz", "out of range");
  expect_error(std::string(kMinimal) + "rate_hz: fast\n", 6, "rate_hz", "expected a number");
  expect_error(std::string(kMinimal) + "vehicel: {}\n", 6, "vehicel", "unknown field");
  expect_error(std::string(kMinimal) + "rsu:\n  encoding: jpg\n", 7, "rsu.encoding",
               "expected one of");
  expect_error(std::string(kMinimal) + "rsu:\n  quality: 101\n", 7, "rsu.quality", "out of range");
  expect_error(std::string(kMinimal) + "rsu:\n  scale: 0.5\n", 7, "rsu.scale", "jpeg-stored");
  expect_error(std::string(kMinimal) + "links:\n  rsu_to_vehicle: no-such-profile\n", 7,
               "links.rsu_to_vehicle", "bad link profile");
  expect_error(std::string(kMinimal) + "links:\n  rsu_to_vehicle:\n    rate: {rate_bps: -5}\n", 8,
               "links.rsu_to_vehicle", "bad link profile");
  expect_error(std::string(kMinimal) + "dataset_extra: 1\n", 6, "dataset_extra", "unknown field");
  expect_error("name: t\nvehicle: {model: m.pt}\n", 1, "dataset", "missing");
  expect_error("name: t\ndataset: {path: d}\n", 1, "vehicle", "missing");
  expect_error("name: t\ndataset:\n  path: d\n  weathers: [rain]\nvehicle: {model: m}\n", 4,
               "dataset.weathers[0]", "unknown value 'rain' (expected one of: normal, snow, fog)");
  expect_error("name: t\ndataset:\n  path: d\n  resolution: 1920-1080\nvehicle: {model: m}\n", 4,
               "dataset.resolution", "WxH");
  expect_error("name: t\ndataset:\n  path: d\n  split: val\nvehicle: {model: m}\n", 4,
               "dataset.split", "does not match FILE:NAME");
  expect_error("name: t\ndataset:\n  path: d\n  hidden_hazards: 1.5\nvehicle: {model: m}\n", 4,
               "dataset.hidden_hazards", "out of range [0, 1]");
  expect_error("name: t\ndataset:\n  path: d\n  hidden_hazards: many\nvehicle: {model: m}\n", 4,
               "dataset.hidden_hazards", "a number");
  expect_error("name: bad name\ndataset: {path: d}\nvehicle: {model: m}\n", 1, "name", "letters");
  expect_error(std::string(kMinimal) + "transport: udp\nlinks: {rsu_to_vehicle: dsrc-6mbps}\n", 6,
               "transport", "need transport: shim");
}

const char* kClosedLoop = R"(name: t
closed_loop:
  episodes: 3
  world_seed: 5
rsu:
  encoding: jpeg
vehicle:
  model: models/m.pt
)";

TEST(ScenarioClosedLoop, BlockReadWithoutADataset) {
  const seal::agents::ScenarioConfig c = parse_scenario(kClosedLoop, "s.yaml", {}, "/base");
  ASSERT_TRUE(c.closed_loop.has_value());
  EXPECT_EQ(c.closed_loop->episodes, 3);
  EXPECT_EQ(c.closed_loop->world_seed, 5u);
  EXPECT_EQ(c.closed_loop->name, "t");
  EXPECT_EQ(c.closed_loop->clock, "lockstep");
  EXPECT_TRUE(c.closed_loop->arms.empty());  // the vehicle process is the arm
  EXPECT_DOUBLE_EQ(c.closed_loop->plan_timeout_s, 30.0);
  // The resolved copy the agents read back keeps the block and adds no dataset.
  const seal::agents::ScenarioConfig back =
      parse_scenario(c.resolved_yaml, "resolved.yaml", {}, "/base");
  ASSERT_TRUE(back.closed_loop.has_value());
  EXPECT_EQ(back.closed_loop->episodes, 3);
  EXPECT_FALSE(parse_scenario(kMinimal, "s.yaml", {}, "/base").closed_loop.has_value());
}

TEST(ScenarioClosedLoop, BadValuesNameTheirField) {
  const std::string k = kClosedLoop;
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = k;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  expect_error(with("  episodes: 3", "  episodes: 0"), 3, "closed_loop.episodes", "");
  expect_error(with("  world_seed: 5", "  world_seed: abc"), 4, "closed_loop.world_seed", "");
  expect_error(with("  episodes: 3", "  episodes: 3\n  clock: sundial"), 4, "closed_loop.clock",
               "");
  expect_error(with("  episodes: 3", "  episodes: 3\n  duration_s: -2"), 4,
               "closed_loop.duration_s", "");
  expect_error(with("  episodes: 3", "  episodes: 3\n  arms: [expert]"), 4, "closed_loop.arms",
               "not used by seal-launch");
  expect_error(with("  encoding: jpeg", "  encoding: tokens-fp16"), 6, "rsu.encoding",
               "closed loop sends the rendered RSU camera");
  expect_error(k, 0, "closed_loop.episodes", "", {"closed_loop.episodes=-4"});
  // Without an rsu block the default encoding (jpeg-stored) is refused at the closed_loop block's
  // first line (this path once indexed the missing block: yaml-cpp's InvalidNode, an abort).
  expect_error(with("rsu:\n  encoding: jpeg\n", ""), 3, "rsu.encoding",
               "closed loop sends the rendered RSU camera");
  expect_error(with("  model: models/m.pt", "  model: models/m.pt\n  safety: cooperative"), 9,
               "vehicle.safety", "needs rsu.objects: true");
  expect_error(std::string(kMinimal) + "  safety: vehicle\n", 6, "vehicle.safety",
               "closed loop only");
  expect_error(k + "transport: shim\nlinks:\n  vehicle_to_rsu: {name: p, outages: [{start_s: 1, "
                   "end_s: 2}]}\n",
               11, "links.vehicle_to_rsu.outages", "replay runs only");
  const seal::agents::ScenarioConfig c =
      parse_scenario(with("  encoding: jpeg", "  encoding: none\n  objects: true"), "s.yaml",
                     {"vehicle.safety=cooperative"}, "/base");
  EXPECT_EQ(c.vehicle.safety, seal::agents::SafetySetting::kCooperative);
}

TEST(ScenarioRecord, OffByDefaultAndReadWithItsTopicFilter) {
  EXPECT_FALSE(parse_scenario(kMinimal, "s.yaml", {}, "/base").record.enabled);
  const auto c = parse_scenario(
      std::string(kMinimal) +
          "record:\n  enabled: true\n  topics: [/seal/infra/camera, /seal/infra/camera, "
          "/seal/run_control]\nfaults: {rsu_start_delay_s: 1}\n",
      "s.yaml", {}, "/base");
  EXPECT_TRUE(c.record.enabled);
  EXPECT_EQ(c.record.topics, (std::vector<std::string>{"/seal/infra/camera", "/seal/run_control"}));
  // resolved.yaml (what the agents read) keeps it; --set turns it on.
  EXPECT_TRUE(parse_scenario(c.resolved_yaml, "resolved.yaml", {}, "/base").record.enabled);
  EXPECT_TRUE(parse_scenario(kMinimal, "s.yaml", {"record.enabled=true"}, "/base").record.enabled);
  // Off, it goes with anything (closed loop included).
  EXPECT_FALSE(
      parse_scenario(std::string(kClosedLoop) + "record: {enabled: false}\n", "s.yaml", {}, "/base")
          .record.enabled);
}

TEST(ScenarioRecord, RefusedWithRestartsAndForUnknownTopics) {
  // Closed loop records too.
  EXPECT_TRUE(parse_scenario(std::string(kClosedLoop) + "record:\n  enabled: true\n  topics: "
                                                        "[/seal/world/vehicle_observation]\n",
                             "s.yaml", {}, "/base")
                  .record.enabled);
  expect_error(std::string(kMinimal) +
                   "faults: {rsu_restarts: [{at_s: 1, down_s: 1}]}\nrecord:\n  enabled: true\n",
               8, "record.enabled", "a killed RSU leaves its bag unfinished");
  expect_error(std::string(kMinimal) + "record:\n  topics: [/seal/infra/camera, rt/seal/x]\n", 7,
               "record.topics[1]", "unknown value 'rt/seal/x'");
  expect_error(std::string(kMinimal) + "record: {enable: true}\n", 6, "record.enable", "");
}

TEST(ScenarioFaults, RestartsAndALateStartAreRead) {
  const auto c = parse_scenario(std::string(kMinimal) +
                                    "faults:\n  rsu_restarts: [{at_s: 1, down_s: 0.5}, "
                                    "{at_s: 1.5, down_s: 2}]\n  rsu_start_delay_s: 4\n",
                                "s.yaml", {}, "/base");
  ASSERT_EQ(c.faults.rsu_restarts.size(), 2u);
  EXPECT_DOUBLE_EQ(c.faults.rsu_restarts[1].at_s, 1.5);
  EXPECT_DOUBLE_EQ(c.faults.rsu_restarts[1].down_s, 2.0);
  EXPECT_DOUBLE_EQ(c.faults.rsu_start_delay_s, 4.0);
  EXPECT_TRUE(c.faults.any());
  EXPECT_FALSE(parse_scenario(kMinimal, "s.yaml", {}, "/base").faults.any());
  // resolved.yaml (what the agents read) keeps them.
  const auto back = parse_scenario(c.resolved_yaml, "resolved.yaml", {}, "/base");
  EXPECT_EQ(back.faults.rsu_restarts.size(), 2u);
  // A clock offset alone is a fault the RSU applies itself: also on an ssh host.
  const auto skew = parse_scenario(
      std::string(kMinimal) + "faults: {rsu_clock_offset_s: -0.25}\nrsu: {host: 'ssh:pole'}\n",
      "s.yaml", {}, "/base");
  EXPECT_DOUBLE_EQ(skew.faults.rsu_clock_offset_s, -0.25);
  EXPECT_TRUE(skew.faults.any());
  EXPECT_FALSE(skew.faults.launched());
  // A server restart needs no RSU.
  const auto server = parse_scenario(
      std::string(kMinimal) +
          "faults: {discovery_server_restarts: [{at_s: 1, down_s: 2}]}\nrsu: {enabled: false}\n"
          "discovery: {mode: server, server: {address: 10.0.0.1}}\n",
      "s.yaml", {}, "/base");
  ASSERT_EQ(server.faults.discovery_server_restarts.size(), 1u);
  EXPECT_DOUBLE_EQ(server.faults.discovery_server_restarts[0].down_s, 2.0);
  EXPECT_TRUE(server.faults.launched());
  EXPECT_FALSE(server.faults.rsu_any());
}

TEST(ScenarioFaults, BadFaultsNameTheirField) {
  const std::string k = kMinimal;
  // The second restart begins while the first RSU is still down (1 + 0.5 > 1.2).
  expect_error(k + "faults:\n  rsu_restarts:\n    - {at_s: 1, down_s: 0.5}\n"
                   "    - {at_s: 1.2, down_s: 1}\n",
               9, "faults.rsu_restarts[1].at_s", "back up (at 1.5 s)");
  expect_error(k + "faults: {rsu_restarts: [{at_s: -1, down_s: 1}]}\n", 6,
               "faults.rsu_restarts[0].at_s", "");
  expect_error(k + "faults: {rsu_restarts: [{at_s: 1}]}\n", 6, "faults.rsu_restarts[0].down_s",
               "missing required field");
  expect_error(k + "faults: {rsu_start_delay_s: 2}\nrsu: {enabled: false}\n", 6, "faults",
               "need an RSU");
  expect_error(k + "faults: {rsu_start_delay_s: 2}\nrsu: {host: 'ssh:pole'}\n", 6, "faults",
               "ssh host");
  expect_error(k + "faults: {rsu_kills: 2}\n", 6, "faults.rsu_kills", "");
  expect_error(k + "faults: {rsu_clock_offset_s: 4000}\n", 6, "faults.rsu_clock_offset_s", "");
  expect_error(k + "faults: {discovery_server_restarts: [{at_s: 1, down_s: 1}]}\n", 6, "faults",
               "discovery.mode: server");
  expect_error(k + "faults: {discovery_server_restarts: [{at_s: 1, down_s: 1}, {at_s: 1.5, "
                   "down_s: 1}]}\ndiscovery: {mode: server, server: {address: 10.0.0.1}}\n",
               6, "faults.discovery_server_restarts[1].at_s", "back up (at 2 s)");
  expect_error(k + "faults: {rsu_clock_offset_s: 0.5}\nclosed_loop: {episodes: 2, world_seed: 5}\n"
                   "rsu: {encoding: jpeg}\n",
               6, "faults", "replay runs only");
  expect_error(k, 0, "faults", "need an RSU", {"faults.rsu_start_delay_s=1", "rsu.enabled=false"});
  // World stalls: closed loop only, in time order.
  expect_error(k + "faults: {world_stalls: [{at_s: 1, down_s: 1}]}\n", 6, "faults",
               "world_stalls need the world process: a closed_loop block");
  expect_error(std::string(kClosedLoop) +
                   "faults: {world_stalls: [{at_s: 1, down_s: 2}, {at_s: 2, down_s: 1}]}\n",
               9, "faults.world_stalls[1].at_s", "back up (at 3 s)");
  const auto stalled = parse_scenario(
      std::string(kClosedLoop) + "faults: {world_stalls: [{at_s: 0.5, down_s: 2}]}\n", "s.yaml", {},
      "/base");
  ASSERT_EQ(stalled.faults.world_stalls.size(), 1u);
  EXPECT_DOUBLE_EQ(stalled.faults.world_stalls[0].down_s, 2.0);
  EXPECT_TRUE(stalled.faults.launched());
}

// Every scenario file the repository ships passes the schema and the reader.
TEST(ScenarioSchema, ShippedScenariosValidate) {
  const seal::common::Schema schema(seal::agents::scenario_schema_text());
  const std::filesystem::path dir = std::filesystem::path(SEAL_SOURCE_DIR) / "scenarios";
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    ++files;
    const YAML::Node doc = seal::common::load_yaml_file(e.path());
    EXPECT_NO_THROW(schema.validate(doc, e.path().string())) << e.path();
    EXPECT_NO_THROW((void)seal::agents::load_scenario(e.path(), {}, SEAL_SOURCE_DIR)) << e.path();
  }
  EXPECT_GE(files, 5);
}

// The schema's defaults (what docs/scenarios.md shows) are what a file without the field gets.
TEST(ScenarioSchema, DefaultsAreTheReadersDefaults) {
  const auto c = parse_scenario(kMinimal, "s.yaml", {}, "/base");
  const auto schema = nlohmann::json::parse(seal::agents::scenario_schema_text());
  const auto& props = schema["properties"];
  const auto def = [&](const std::string& section, const std::string& key) {
    const auto& p = section.empty() ? props[key] : props[section]["properties"][key];
    EXPECT_TRUE(p.contains("default")) << section << "." << key;
    return p.value("default", nlohmann::json());
  };
  EXPECT_EQ(def("", "seed"), c.seed);
  EXPECT_EQ(def("", "frames"), c.frames);
  EXPECT_EQ(def("", "rate_hz"), c.rate_hz);
  EXPECT_EQ(def("", "time_scale"), c.time_scale);
  EXPECT_EQ(def("", "timeout_s"), c.timeout_s);
  EXPECT_EQ(def("", "domain_id"), c.domain_id);
  EXPECT_EQ(def("", "transport"), seal::agents::transport_setting_name(c.transport));
  EXPECT_EQ(def("dds", "profile"), c.dds.profile);
  EXPECT_EQ(def("discovery", "mode"), seal::agents::discovery_setting_name(c.discovery.mode));
  const auto& server = props["discovery"]["properties"]["server"]["properties"];
  EXPECT_EQ(server["port"]["default"], c.discovery.server_port);
  EXPECT_EQ(server["id"]["default"], c.discovery.server_id);
  EXPECT_EQ(server["start"]["default"], c.discovery.start_server);
  EXPECT_EQ(server["host"]["default"], c.discovery.server_host.text());
  EXPECT_EQ(def("security", "enabled"), c.security.enabled);
  EXPECT_EQ(def("dataset", "generate"), c.dataset.generate);
  EXPECT_EQ(def("dataset", "sequences"), c.dataset.sequences);
  EXPECT_EQ(def("dataset", "frames_per_sequence"), c.dataset.frames_per_sequence);
  EXPECT_EQ(def("dataset", "resolution"),
            std::to_string(c.dataset.width) + "x" + std::to_string(c.dataset.height));
  EXPECT_EQ(def("dataset", "seed"), c.dataset.seed);
  EXPECT_EQ(def("dataset", "hidden_hazards"), c.dataset.hidden_hazards);
  std::vector<std::string> weathers;
  for (auto w : c.dataset.weathers) weathers.push_back(seal::agents::weather_name(w));
  EXPECT_EQ(def("dataset", "weathers"), weathers);
  EXPECT_EQ(def("rsu", "enabled"), c.rsu.enabled);
  EXPECT_EQ(def("rsu", "encoding"), seal::agents::encoding_name(c.rsu.encoding));
  EXPECT_EQ(def("rsu", "scale"), c.rsu.scale);
  EXPECT_EQ(def("rsu", "quality"), c.rsu.quality);
  EXPECT_EQ(def("rsu", "descriptor"), c.rsu.descriptor);
  EXPECT_EQ(def("rsu", "objects"), c.rsu.objects);
  EXPECT_EQ(def("vehicle", "device"), c.vehicle.device);
  EXPECT_EQ(def("vehicle", "threads"), c.vehicle.threads);
  EXPECT_EQ(def("vehicle", "label_source"),
            seal::agents::label_source_name(c.vehicle.label_source));
  EXPECT_EQ(def("vehicle", "policy"), seal::agents::policy_name(c.vehicle.policy));
  EXPECT_EQ(def("vehicle", "staleness_ms"), c.vehicle.staleness_ms);
  EXPECT_EQ(def("vehicle", "wait_ms"), c.vehicle.wait_ms);
  EXPECT_EQ(def("vehicle", "fallback"), seal::agents::fallback_name(c.vehicle.fallback));
  EXPECT_EQ(def("vehicle", "max_waypoint_m"), c.vehicle.max_waypoint_m);
  EXPECT_EQ(def("vehicle", "barrier_timeout_s"), c.vehicle.barrier_timeout_s);
  EXPECT_EQ(def("record", "enabled"), c.record.enabled);
  EXPECT_EQ(def("record", "topics"), c.record.topics);
  const auto& defs = schema["definitions"];
  EXPECT_EQ(defs["host"]["default"], c.vehicle.placement.host.text());
  EXPECT_EQ(defs["link"]["default"], c.rsu_to_vehicle.profile.name);
}

// Every field the schema declares says what it is.
TEST(ScenarioSchema, EveryFieldHasADescription) {
  const auto schema = nlohmann::json::parse(seal::agents::scenario_schema_text());
  std::function<void(const nlohmann::json&, const std::string&)> walk = [&](const nlohmann::json& s,
                                                                            const std::string& at) {
    if (!s.contains("properties")) return;
    for (const auto& [key, p] : s["properties"].items()) {
      const bool described = p.contains("description") || p.contains("$ref");
      EXPECT_TRUE(described) << at << key;
      walk(p, at + key + ".");
    }
  };
  walk(schema, "");
  for (const auto& [key, d] : schema["definitions"].items())
    EXPECT_TRUE(d.contains("description")) << key;
}

TEST(Scenario, DeploymentFieldsDefaultToOneHostWithoutSecurity) {
  const auto c = parse_scenario(kMinimal, "s.yaml", {}, "/base");
  EXPECT_EQ(c.rsu.placement.host.kind, seal::agents::HostSpec::Kind::kLocal);
  EXPECT_EQ(c.vehicle.placement.host.text(), "local");
  EXPECT_EQ(c.discovery.mode, seal::agents::DiscoverySetting::kAuto);
  EXPECT_FALSE(c.security.enabled);
  EXPECT_TRUE(c.dds.profiles_file.empty());
  const auto o = seal::agents::agent_participant_options(c, seal::agents::Role::kVehicle);
  EXPECT_TRUE(o.initial_peers.empty());
  EXPECT_TRUE(o.interface_whitelist.empty());
  EXPECT_FALSE(o.security.has_value());
  EXPECT_EQ(o.discovery, seal::agents::DiscoveryMode::kAuto);
}

TEST(Scenario, HostsAddressesPeersServerAndSecurity) {
  const auto c = parse_scenario(
      std::string(kMinimal) +
          "rsu: {host: 'netns:seal-h2', address: 198.18.0.2, identity: rsu-east}\n"
          "discovery:\n  mode: peers\n  peers: ['10.1.2.3:7410']\n"
          "security: {enabled: true, pki: pki}\n"
          "dds: {profiles_file: deploy/profiles/unicast.xml, profile: seal-unicast}\n",
      "s.yaml", {"vehicle.host=ssh:seal@car1", "vehicle.address=198.18.0.3"}, "/base");
  EXPECT_EQ(c.rsu.placement.host.kind, seal::agents::HostSpec::Kind::kNetns);
  EXPECT_EQ(c.rsu.placement.host.name, "seal-h2");
  EXPECT_EQ(c.vehicle.placement.host.kind, seal::agents::HostSpec::Kind::kSsh);
  EXPECT_EQ(c.vehicle.placement.host.name, "seal@car1");
  EXPECT_EQ(c.security.pki, "/base/pki");
  EXPECT_EQ(c.dds.profiles_file, "/base/deploy/profiles/unicast.xml");
  const auto v = seal::agents::agent_participant_options(c, seal::agents::Role::kVehicle);
  // Peers: discovery.peers + the RSU's address; interface: the vehicle's own address.
  EXPECT_EQ(v.initial_peers, (std::vector<std::string>{"10.1.2.3:7410", "198.18.0.2"}));
  EXPECT_EQ(v.interface_whitelist, std::vector<std::string>{"198.18.0.3"});
  ASSERT_TRUE(v.security.has_value());
  EXPECT_EQ(v.security->identity_certificate, "/base/pki/vehicle/cert.pem");
  EXPECT_EQ(v.security->governance, "/base/pki/governance.p7s");
  EXPECT_EQ(v.profile, "seal-unicast");
  const auto r = seal::agents::agent_participant_options(c, seal::agents::Role::kRsu, {"10.9.9.9"});
  EXPECT_EQ(r.initial_peers, (std::vector<std::string>{"10.9.9.9", "10.1.2.3:7410", "198.18.0.3"}));
  EXPECT_EQ(r.security->permissions, "/base/pki/rsu-east/permissions.p7s");
  // The resolved copy keeps every deployment field.
  const auto again = parse_scenario(c.resolved_yaml, "resolved.yaml", {}, "/elsewhere");
  EXPECT_EQ(again.vehicle.placement.host.text(), "ssh:seal@car1");
  EXPECT_EQ(again.security.pki, "/base/pki");
  EXPECT_EQ(again.rsu.placement.identity, "rsu-east");

  const auto s = parse_scenario(
      std::string(kMinimal) + "discovery: {mode: server, server: {address: 198.18.0.1, id: 3}}\n",
      "s.yaml", {}, "/b");
  const auto so = seal::agents::agent_participant_options(s, seal::agents::Role::kRsu);
  EXPECT_EQ(so.discovery, seal::agents::DiscoveryMode::kServer);
  ASSERT_EQ(so.discovery_servers.size(), 1u);
  EXPECT_EQ(so.discovery_servers[0].address, "198.18.0.1");
  EXPECT_EQ(so.discovery_servers[0].port, 11811);
  EXPECT_EQ(so.discovery_servers[0].id, 3);
}

TEST(ScenarioErrors, DeploymentFields) {
  expect_error(std::string(kMinimal) + "rsu:\n  host: docker:x\n", 7, "rsu.host", "netns:NAME");
  expect_error(std::string(kMinimal) + "rsu:\n  host: 'netns:a b'\n", 7, "rsu.host", "not allowed");
  expect_error(std::string(kMinimal) + "rsu:\n  address: 10.0.0\n", 7, "rsu.address", "IPv4");
  expect_error(std::string(kMinimal) + "rsu:\n  address: '10.0.0.1:80'\n", 7, "rsu.address",
               "without a port");
  expect_error(std::string(kMinimal) + "discovery: {mode: peers}\n", 6, "discovery.mode",
               "rsu.address");
  expect_error(std::string(kMinimal) + "discovery: {mode: server}\n", 6, "discovery.server.address",
               "missing");
  expect_error(std::string(kMinimal) + "discovery:\n  mode: broadcast\n", 7, "discovery.mode",
               "expected one of");
  expect_error(std::string(kMinimal) + "discovery:\n  peers: [nowhere]\n", 7, "discovery.peers[0]",
               "IPv4");
  expect_error(std::string(kMinimal) + "discovery:\n  server: {address: 1.2.3.4, id: 300}\n", 7,
               "discovery.server.id", "out of range");
  expect_error(std::string(kMinimal) + "security: {enabled: true}\n", 6, "security.pki",
               "make-pki.sh");
  expect_error(std::string(kMinimal) + "security: {enable: true}\n", 6, "security.enable",
               "unknown field");
  expect_error(std::string(kMinimal) + "rsu:\n  identity: 'a/b'\n", 7, "rsu.identity", "letters");
}

// The scenario's addresses are checked without DDS; they must mean what Fast DDS reads.
TEST(Deployment, Ipv4EndpointsAreWhatFastDdsAccepts) {
  using eprosima::fastrtps::rtps::IPLocator;
  for (const std::string text :
       {"1.2.3.4",   "01.2.3.4", "255.255.255.255", "1.2.3.04",  "+1.2.3.4",
        " 1.2.3.4",  "1.2.3.4x", "1.2.3.256",       "1.2.3.4 ",  "1..2.3",
        "1.2.3",     "a.b.c.d",  "1.2.3.-4",        "1.2.3.4.5", "1x2y3z4",
        "localhost", "-1.2.3.4", "1.2.3.4/24",      "0x1.2.3.4", ".1.2.3",
        ""}) {
    eprosima::fastrtps::rtps::Locator_t probe;
    const bool dds = !text.empty() && IPLocator::setIPv4(probe, text) &&
                     std::count(text.begin(), text.end(), '.') == 3;
    bool ours = true;
    try {
      (void)seal::agents::parse_ipv4_endpoint(text);
    } catch (const std::invalid_argument&) {
      ours = false;
    }
    EXPECT_EQ(ours, dds) << "'" << text << "'";
  }
  const auto e = seal::agents::parse_ipv4_endpoint("10.0.0.2:7412");
  EXPECT_EQ(e.address, "10.0.0.2");
  EXPECT_EQ(e.port, 7412);
  for (const char* bad : {"10.0.0.2:0", "10.0.0.2:70000", "10.0.0.2:x", "10.0.0.2:"}) {
    EXPECT_THROW((void)seal::agents::parse_ipv4_endpoint(bad), std::invalid_argument) << bad;
  }
}

TEST(ParticipantSecurity, PropertiesNameEveryPluginAndRejectMissingFiles) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("seal-sec-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "vehicle");
  for (const char* f : {"ca.pem", "governance.p7s", "vehicle/cert.pem", "vehicle/key.pem",
                        "vehicle/permissions.p7s"}) {
    std::ofstream(dir / f) << "x";
  }
  const auto props =
      seal::agents::security_properties(seal::agents::security_files_in(dir, "vehicle"));
  auto value = [&](const std::string& name) {
    for (const auto& [n, v] : props) {
      if (n == name) return v;
    }
    return std::string("<missing>");
  };
  EXPECT_EQ(value("dds.sec.auth.plugin"), "builtin.PKI-DH");
  EXPECT_EQ(value("dds.sec.access.plugin"), "builtin.Access-Permissions");
  EXPECT_EQ(value("dds.sec.crypto.plugin"), "builtin.AES-GCM-GMAC");
  EXPECT_EQ(value("dds.sec.auth.builtin.PKI-DH.identity_certificate"),
            "file://" + (dir / "vehicle/cert.pem").string());
  EXPECT_EQ(value("dds.sec.auth.builtin.PKI-DH.private_key"),
            "file://" + (dir / "vehicle/key.pem").string());
  EXPECT_EQ(value("dds.sec.auth.builtin.PKI-DH.identity_ca"),
            "file://" + (dir / "ca.pem").string());
  EXPECT_EQ(value("dds.sec.access.builtin.Access-Permissions.permissions_ca"),
            "file://" + (dir / "ca.pem").string());
  EXPECT_EQ(value("dds.sec.access.builtin.Access-Permissions.governance"),
            "file://" + (dir / "governance.p7s").string());
  EXPECT_EQ(value("dds.sec.access.builtin.Access-Permissions.permissions"),
            "file://" + (dir / "vehicle/permissions.p7s").string());
  try {
    (void)seal::agents::security_properties(seal::agents::security_files_in(dir, "rsu"));
    FAIL() << "missing rsu files accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "rsu/cert.pem").string()), std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

// Runs a script with arguments; its exit status (output to stderr of the test on failure).
int run_script(const std::string& script, const std::vector<std::string>& args) {
  std::string cmd = std::string(SEAL_SOURCE_DIR) + "/" + script;
  for (const auto& a : args) cmd += " '" + a + "'";
  return std::system((cmd + " > /dev/null").c_str());
}

// Real make-pki.sh material, then one flaw at a time: each is found and named with its file.
TEST(ParticipantSecurity, ProblemsNameTheFileAndTheFlaw) {
  namespace fs = std::filesystem;
  using seal::agents::security_files_in;
  using seal::agents::security_problems;
  const fs::path dir = fs::temp_directory_path() / ("seal-secp-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ASSERT_EQ(run_script("deploy/security/make-pki.sh", {"--out", (dir / "pki").string()}), 0);
  ASSERT_EQ(run_script("deploy/security/make-pki.sh",
                       {"--out", (dir / "rogue").string(), "--agent", "rsu:rsu"}),
            0);
  ASSERT_EQ(run_script("tests/multihost/make-bad-identities.sh",
                       {(dir / "pki").string(), (dir / "tampered").string()}),
            0);
  auto problems = [](const seal::agents::SecurityFiles& f) {
    std::string all;
    for (const auto& p : security_problems(f)) all += p + "\n";
    return all;
  };
  EXPECT_EQ(problems(security_files_in(dir / "pki", "rsu")), "");
  EXPECT_EQ(problems(security_files_in(dir / "pki", "zoned")), "");  // its limit is the grant's
  const std::string expired = problems(security_files_in(dir / "pki", "expired"));
  EXPECT_EQ(expired, "identity certificate " + (dir / "pki/expired/cert.pem").string() +
                         " has expired: it was valid until 2020-02-01 00:00:00 UTC\n");
  const std::string tampered = problems(security_files_in(dir / "tampered", "rsu"));
  EXPECT_NE(tampered.find("governance " + (dir / "tampered/governance.p7s").string() +
                          ": its signature does not verify with the permissions CA"),
            std::string::npos)
      << tampered;
  EXPECT_EQ(tampered.find("identity"), std::string::npos) << tampered;  // only the governance
  // The rogue CA's rsu against the deployment's CA: issuer and both signatures fail.
  seal::agents::SecurityFiles rogue = security_files_in(dir / "rogue", "rsu");
  rogue.identity_ca = rogue.permissions_ca = dir / "pki/ca.pem";
  const std::string r = problems(rogue);
  EXPECT_NE(r.find("was not issued by the identity CA " + (dir / "pki/ca.pem").string()),
            std::string::npos)
      << r;
  EXPECT_NE(r.find("permissions " + (dir / "rogue/rsu/permissions.p7s").string() +
                   ": its signature does not verify"),
            std::string::npos)
      << r;
  seal::agents::SecurityFiles swapped = security_files_in(dir / "pki", "rsu");
  swapped.private_key = dir / "pki/vehicle/key.pem";
  EXPECT_EQ(problems(swapped), "private key " + (dir / "pki/vehicle/key.pem").string() +
                                   " does not belong to identity certificate " +
                                   (dir / "pki/rsu/cert.pem").string() + "\n");
  std::ofstream(dir / "pki/garbage.pem") << "not a certificate\n";
  seal::agents::SecurityFiles garbage = security_files_in(dir / "pki", "rsu");
  garbage.identity_certificate = dir / "pki/garbage.pem";
  EXPECT_EQ(problems(garbage).rfind("identity certificate " + (dir / "pki/garbage.pem").string() +
                                        " is not a PEM X.509 certificate",
                                    0),
            0u)
      << problems(garbage);
  // Revoking zoned: its own check says so; the others in the folder stay clean and every
  // participant's properties carry the list.
  ASSERT_EQ(run_script("deploy/security/revoke.sh", {"--pki", (dir / "pki").string(), "zoned"}), 0);
  const std::string revoked = problems(security_files_in(dir / "pki", "zoned"));
  EXPECT_EQ(
      revoked.rfind("identity certificate " + (dir / "pki/zoned/cert.pem").string() +
                        " is revoked: listed in " + (dir / "pki/crl.pem").string() + " since ",
                    0),
      0u)
      << revoked;
  EXPECT_EQ(problems(security_files_in(dir / "pki", "rsu")), "");
  bool has_crl = false;
  for (const auto& [name, value] :
       seal::agents::security_properties(security_files_in(dir / "pki", "rsu")))
    has_crl |= name == "dds.sec.auth.builtin.PKI-DH.identity_crl" &&
               value == "file://" + (dir / "pki/crl.pem").string();
  EXPECT_TRUE(has_crl);
  // A list from another CA is refused.
  seal::agents::SecurityFiles foreign = security_files_in(dir / "pki", "rsu");
  ASSERT_EQ(run_script("deploy/security/revoke.sh", {"--pki", (dir / "rogue").string(), "rsu"}), 0);
  foreign.identity_crl = dir / "rogue/crl.pem";
  EXPECT_EQ(problems(foreign), "revocation list " + (dir / "rogue/crl.pem").string() +
                                   " is not signed by the identity CA " +
                                   (dir / "pki/ca.pem").string() + "\n");
  fs::remove_all(dir);
}

TEST(ParticipantQos, ProfileDiscoveryAndTransportPrecedence) {
  const auto xml =
      std::filesystem::temp_directory_path() / ("seal-prof-" + std::to_string(::getpid()) + ".xml");
  std::ofstream(xml) << R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <participant profile_name="seal-test-prof">
    <rtps><name>from-xml</name><builtin><discovery_config><leaseDuration><sec>77</sec></leaseDuration></discovery_config>
    <initialPeersList><locator><udpv4><address>10.4.4.4</address></udpv4></locator></initialPeersList></builtin></rtps>
  </participant></profiles></dds>)";
  seal::agents::ParticipantOptions o;
  o.name = "code-name";
  o.profiles_file = xml;
  o.profile = "seal-test-prof";
  auto qos = seal::agents::participant_qos(o);
  EXPECT_EQ(std::string(qos.name()), "code-name");  // code wins
  EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.leaseDuration.seconds,
            77);                                                       // profile kept
  EXPECT_EQ(qos.wire_protocol().builtin.initialPeersList.size(), 1u);  // auto keeps peers
  EXPECT_FALSE(qos.transport().use_builtin_transports);                // code's UDP
  EXPECT_EQ(qos.transport().user_transports.size(), 1u);
  o.discovery = seal::agents::DiscoveryMode::kServer;
  o.discovery_servers = {{"198.18.0.1", 11811, 0}};
  qos = seal::agents::participant_qos(o);
  const auto& dc = qos.wire_protocol().builtin.discovery_config;
  EXPECT_EQ(dc.discoveryProtocol, eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT);
  ASSERT_EQ(dc.m_DiscoveryServers.size(), 1u);
  std::ostringstream prefix;
  prefix << dc.m_DiscoveryServers.front().guidPrefix;
  EXPECT_EQ(prefix.str(), "44.53.00.5f.45.50.52.4f.53.49.4d.41");
  o.profile = "no-such-profile";
  EXPECT_THROW((void)seal::agents::participant_qos(o), std::invalid_argument);
  o.profile.clear();
  o.discovery = seal::agents::DiscoveryMode::kPeers;
  EXPECT_THROW((void)seal::agents::participant_qos(o), std::invalid_argument);  // no peers
  std::filesystem::remove(xml);
}

TEST(ScenarioErrors, YamlSyntaxAndMissingFile) {
  try {
    (void)parse_scenario("name: t\ndataset: [unclosed\n", "s.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "s.yaml");
    EXPECT_GE(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("YAML syntax"), std::string::npos);
  }
  EXPECT_THROW((void)seal::agents::load_scenario("/no/such/scenario.yaml"), ScenarioError);
  // A device is not read (it never ends), nor a folder.
  try {
    (void)seal::agents::load_scenario("/dev/zero");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "/dev/zero");
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
}

// check_run_inputs' error for a scenario with `model` and `dataset` paths (relative to `dir`).
std::string run_input_error(const std::filesystem::path& dir, const std::string& model,
                            const std::string& dataset, const std::vector<std::string>& sets = {}) {
  const std::string yaml =
      "name: t\ndataset:\n  path: " + dataset + "\nvehicle:\n  model: " + model + "\n";
  try {
    seal::agents::check_run_inputs(parse_scenario(yaml, "s.yaml", sets, dir));
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioInputs, CheckpointAndDatasetPathAreCheckedAtTheirLine) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("seal-run-inputs-" + std::to_string(getpid()));
  fs::create_directories(dir / "data");
  std::ofstream(dir / "notes.txt") << "not a checkpoint\n";
  std::ofstream(dir / "m.pt") << "PK\x03\x04rest of a zip archive";
  // A checkpoint that starts like one and a dataset folder (or one still to generate) pass.
  EXPECT_EQ(run_input_error(dir, "m.pt", "data"), "");
  EXPECT_EQ(run_input_error(dir, "m.pt", "to-generate"), "");
  EXPECT_EQ(run_input_error(dir, "missing.pt", "data"),
            "s.yaml:5:10: vehicle.model: no such checkpoint: " + (dir / "missing.pt").string() +
                " (train one with seal-train or point at one)");
  EXPECT_NE(run_input_error(dir, "notes.txt", "data")
                .find("s.yaml:5:10: vehicle.model: " + (dir / "notes.txt").string() +
                      " is not a LibTorch checkpoint"),
            std::string::npos);
  EXPECT_NE(run_input_error(dir, "data", "data").find("vehicle.model: not a regular file"),
            std::string::npos);
  EXPECT_NE(run_input_error(dir, "m.pt", "notes.txt")
                .find("s.yaml:3:9: dataset.path: " + (dir / "notes.txt").string() +
                      " exists and is not a folder"),
            std::string::npos);
  // A vehicle on an ssh host reads its checkpoint there: not checked here.
  EXPECT_EQ(run_input_error(dir, "missing.pt", "data", {"vehicle.host=ssh:car"}), "");
  // A value given with --set is reported against --set.
  EXPECT_NE(run_input_error(dir, "m.pt", "data", {"vehicle.model=notes.txt"})
                .find("--set:0:0: vehicle.model:"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(ScenarioErrors, LinkDelaysAboveAnHourAreRefused) {
  // 1e300 ms overflowed the shim's nanosecond clock into a ~0 ms delay.
  for (const char* v : {"1e300", "1e13", "3600001"}) {
    expect_error(kMinimal, 0, "links.rsu_to_vehicle", "delay.delay_ms",
                 {std::string("links.rsu_to_vehicle={name: x, delay: {delay_ms: ") + v + "}}"});
  }
  const auto c = parse_scenario(kMinimal, "s.yaml",
                                {"links.rsu_to_vehicle={name: x, delay: {delay_ms: 3600000}}"});
  EXPECT_EQ(c.rsu_to_vehicle.profile.delay.delay_ms, 3.6e6);
}

}  // namespace

namespace {

// seal-launch and seal-sweep build their datasets through dataset_commands.
TEST(DatasetCommands, GenerationThenWeatherWithEveryDatasetKey) {
  seal::agents::DatasetConfig d;
  d.sequences = 3;
  d.frames_per_sequence = 12;
  d.width = 640;
  d.height = 360;
  d.seed = 41;
  d.hidden_hazards = 0.7;
  using W = seal::agents::Weather;
  const auto cmds = seal::agents::dataset_commands(
      d, "/tmp/x", {W::kFog, W::kNormal, W::kSnow, W::kFog}, "/opt/bin");
  ASSERT_EQ(cmds.size(), 2u);
  const std::vector<std::string> gen = {"/opt/bin/seal-gen",
                                        "--out",
                                        "/tmp/x",
                                        "--sequences",
                                        "3",
                                        "--frames-per-sequence",
                                        "12",
                                        "--seed",
                                        "41",
                                        "--resolution",
                                        "640x360",
                                        "--hidden-hazards",
                                        "0.7"};
  EXPECT_EQ(cmds[0], gen);
  const std::vector<std::string> weather = {"/opt/bin/seal-weather",
                                            "--in",
                                            "/tmp/x",
                                            "--out",
                                            "/tmp/x",
                                            "--weather",
                                            "snow,fog",
                                            "--seed",
                                            "41"};
  EXPECT_EQ(cmds[1], weather);
  // No hidden hazards: no flag; only normal weather: no seal-weather run; fog alone.
  d.hidden_hazards = 0.0;
  const auto plain = seal::agents::dataset_commands(d, "/tmp/y", {W::kNormal}, "bin");
  ASSERT_EQ(plain.size(), 1u);
  EXPECT_EQ(std::find(plain[0].begin(), plain[0].end(), "--hidden-hazards"), plain[0].end());
  const auto fog = seal::agents::dataset_commands(d, "/tmp/y", {W::kFog}, "bin");
  ASSERT_EQ(fog.size(), 2u);
  EXPECT_EQ(fog[1][6], "fog");
}

}  // namespace
