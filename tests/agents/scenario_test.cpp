// Scenario files: defaults, overrides, and the errors a user gets for malformed input.
#include "seal/agents/scenario.hpp"

#include <gtest/gtest.h>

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
void expect_error(const std::string& yaml, int line, const std::string& field, const std::string& words,
                  const std::vector<std::string>& sets = {}) {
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
}

TEST(Scenario, ResolvedYamlReadsBackToTheSameConfig) {
  const auto c = parse_scenario(std::string(kMinimal) + "rsu: {encoding: jpeg, scale: 0.5}\n", "s.yaml",
                                {"vehicle.policy=newest"}, "/base");
  const auto again = parse_scenario(c.resolved_yaml, "resolved.yaml", {}, "/elsewhere");
  EXPECT_EQ(again.dataset.path, c.dataset.path);
  EXPECT_EQ(again.vehicle.model, c.vehicle.model);
  EXPECT_EQ(again.vehicle.policy, seal::agents::StalenessPolicy::kNewest);
  EXPECT_DOUBLE_EQ(again.rsu.scale, 0.5);
  EXPECT_EQ(again.resolved_yaml, c.resolved_yaml);
}

TEST(Scenario, SetOverridesApplyBeforeValidation) {
  const auto c = parse_scenario(kMinimal, "s.yaml", {"rate_hz=10", "rsu.encoding=png", "dataset.weathers=[fog]"}, "/b");
  EXPECT_DOUBLE_EQ(c.rate_hz, 10.0);
  EXPECT_EQ(c.rsu.encoding, seal::agents::RsuEncoding::kPng);
  ASSERT_EQ(c.dataset.weathers.size(), 1u);
  EXPECT_EQ(c.dataset.weathers[0], seal::agents::Weather::kFog);
  EXPECT_THROW((void)parse_scenario(kMinimal, "s.yaml", {"rate_hz"}, "/b"), ScenarioError);
  expect_error(kMinimal, 1, "rate_hz", "out of range", {"rate_hz=-1"});
}

TEST(Scenario, InlineAndNamedLinkProfiles) {
  const auto c = parse_scenario(std::string(kMinimal) +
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
  expect_error(std::string(kMinimal) + "rsu:\n  encoding: jpg\n", 7, "rsu.encoding", "expected one of");
  expect_error(std::string(kMinimal) + "rsu:\n  quality: 101\n", 7, "rsu.quality", "out of range");
  expect_error(std::string(kMinimal) + "rsu:\n  scale: 0.5\n", 7, "rsu.scale", "jpeg-stored");
  expect_error(std::string(kMinimal) + "links:\n  rsu_to_vehicle: no-such-profile\n", 7, "links.rsu_to_vehicle",
               "bad link profile");
  expect_error(std::string(kMinimal) + "links:\n  rsu_to_vehicle:\n    rate: {rate_bps: -5}\n", 8,
               "links.rsu_to_vehicle", "bad link profile");
  expect_error(std::string(kMinimal) + "dataset_extra: 1\n", 6, "dataset_extra", "unknown field");
  expect_error("name: t\nvehicle: {model: m.pt}\n", 1, "dataset", "missing");
  expect_error("name: t\ndataset: {path: d}\n", 1, "vehicle", "missing");
  expect_error("name: t\ndataset:\n  path: d\n  weathers: [rain]\nvehicle: {model: m}\n", 4, "dataset.weathers[0]",
               "unknown weather");
  expect_error("name: t\ndataset:\n  path: d\n  resolution: 1920-1080\nvehicle: {model: m}\n", 4,
               "dataset.resolution", "WxH");
  expect_error("name: bad name\ndataset: {path: d}\nvehicle: {model: m}\n", 1, "name", "letters");
  expect_error(std::string(kMinimal) + "transport: udp\nlinks: {rsu_to_vehicle: dsrc-6mbps}\n", 6, "transport",
               "need transport: shim");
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
}

}  // namespace
