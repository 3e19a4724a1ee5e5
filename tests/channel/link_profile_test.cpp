// Unit tests: YAML profiles, validation errors (file, line, column, field), shipped profiles and
// their schema.
#include "seal/channel/link_profile.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "seal/channel/link_model.hpp"
#include "seal/channel/random.hpp"

namespace sc = seal::channel;

namespace {

// Parses and expects a ProfileError naming `field` at `line`.
void expect_error(const std::string& yaml, const std::string& field, int line) {
  try {
    (void)sc::parse_profile(yaml, "t.yaml");
    ADD_FAILURE() << "no error for field " << field;
  } catch (const sc::ProfileError& e) {
    EXPECT_EQ(e.file(), "t.yaml");
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find("t.yaml:" + std::to_string(line)), std::string::npos)
        << e.what();
  }
}

}  // namespace

TEST(LinkProfileYaml, ParsesEveryPart) {
  const auto p = sc::parse_profile(R"(
name: all-parts
description: every stage set
sources: ["a", "b"]
rate: {rate_bps: 6.0e6, burst_bytes: 3000, queue_bytes: 100000, queue_packets: 50,
       overhead_bytes: 60, mtu_bytes: 1500}
delay: {delay_ms: 2, jitter_ms: 0.5, distribution: normal, correlation: 0.25,
        speed_penalty: true}
loss: {model: gilbert_elliott, p: 0.01, r: 0.3, loss_bad: 0.8, loss_good: 0.001, max_retries: 2}
prr: [[0, 0.99], [150, 0.9], [300, 0.4]]
duplicate: {probability: 0.01}
reorder: {probability: 0.02, correlation: 0.1, gap: 5}
corrupt: {probability: 0.001}
medium: {name: rsu-air, rate_bps: 6.0e6, queue_bytes: 200000}
)",
                                   "t.yaml");
  EXPECT_EQ(p.name, "all-parts");
  EXPECT_EQ(p.sources.size(), 2u);
  EXPECT_DOUBLE_EQ(p.rate.rate_bps, 6e6);
  EXPECT_EQ(p.rate.burst_bytes, 3000u);
  EXPECT_EQ(p.rate.queue_bytes, 100000u);
  EXPECT_EQ(p.rate.queue_packets, 50u);
  EXPECT_EQ(p.rate.overhead_bytes, 60u);
  EXPECT_EQ(p.rate.mtu_bytes, 1500u);
  EXPECT_EQ(p.delay.distribution, sc::DelayDistribution::kNormal);
  EXPECT_DOUBLE_EQ(p.delay.correlation, 0.25);
  EXPECT_TRUE(p.delay.speed_penalty);
  EXPECT_EQ(p.loss.model, sc::LossModel::kGilbertElliott);
  EXPECT_DOUBLE_EQ(p.loss.loss_bad, 0.8);
  EXPECT_EQ(p.loss.max_retries, 2u);
  ASSERT_EQ(p.prr.points.size(), 3u);
  EXPECT_DOUBLE_EQ(p.prr.points[1].first, 150.0);
  EXPECT_DOUBLE_EQ(p.prr.points[1].second, 0.9);
  EXPECT_EQ(p.reorder.gap, 5u);
  EXPECT_EQ(p.medium.name, "rsu-air");
  EXPECT_FALSE(p.is_ideal());
}

TEST(LinkProfileYaml, DefaultsAreIdeal) {
  const auto p = sc::parse_profile("name: bare\n");
  EXPECT_TRUE(p.is_ideal());
  EXPECT_EQ(p.rate.overhead_bytes, 28u);
  EXPECT_TRUE(sc::LinkProfile{}.is_ideal());
}

TEST(LinkProfileYaml, ErrorsNameFileLineAndField) {
  expect_error("name: x\nrate:\n  rate_bps: -5\n", "rate.rate_bps", 3);
  expect_error("name: x\nloss:\n  model: bernoulli\n  probability: 1.5\n", "loss.probability", 4);
  expect_error("name: x\ndelay:\n  distribution: lognormal\n", "delay.distribution", 3);
  expect_error("name: x\nloss:\n  model: bernoulli\n", "loss.probability", 3);
  expect_error("name: x\nloss:\n  model: burst\n", "loss.model", 3);
  expect_error("name: x\nrate:\n  rate_bsp: 5\n", "rate.rate_bsp", 3);
  expect_error("description: no name\n", "name", 1);
  expect_error("name: x\nprr: [[0, 1.0], [0, 0.5]]\n", "prr[1].distance_m", 2);
  expect_error("name: x\nprr: [[0, 1.2]]\n", "prr[0][1]", 2);
  expect_error("name: x\ndelay: {distribution: gamma, delay_ms: 50, expected_ms: 10}\n",
               "delay.expected_ms", 2);
  expect_error("name: x\ndelay: {distribution: gamma, delay_ms: 50}\n", "delay.expected_ms", 2);
  expect_error("name: x\nrate: {queue_packets: 2.5}\n", "rate.queue_packets", 2);
  expect_error("name: x\nmedium: {name: air}\n", "medium.rate_bps", 2);
  expect_error("name: x\nloss: {model: markov4, p13: 0.6, p31: 0.5, p14: 0.6}\n", "loss.p13", 2);
  try {
    (void)sc::parse_profile("name: x\nrate:\n  rate_bps: fast\n", "t.yaml");
    ADD_FAILURE();
  } catch (const sc::ProfileError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.column(), 13);
    EXPECT_EQ(e.message(), "expected a number, got 'fast'");
  }
}

TEST(LinkProfileYaml, DelaysUpToOneHourAreExactNanosecondsAndLongerAreRefused) {
  // The maximum: 3.6e6 ms = 1 h is exactly 3.6e12 ns on the shim's clock.
  const auto p = sc::parse_profile("name: x\ndelay: {delay_ms: 3600000}\n", "t.yaml");
  EXPECT_EQ(p.delay.delay_ms, 3.6e6);
  sc::SeededUniform u(1);
  EXPECT_EQ(sc::DelaySampler(p.delay).sample(u), 3'600'000'000'000);
  // 1e300 and 1e13 ms overflowed the conversion to integer nanoseconds (the shim then delivered
  // after ~0.07 ms); one millisecond above the maximum is refused too, at the value's line.
  for (const char* v : {"3600001", "1e13", "1e300"}) {
    expect_error(std::string("name: x\ndelay:\n  delay_ms: ") + v + "\n", "delay.delay_ms", 3);
    expect_error(std::string("name: x\ndelay:\n  jitter_ms: ") + v + "\n", "delay.jitter_ms", 3);
    expect_error(std::string("name: x\ndelay:\n  distribution: gamma\n  expected_ms: ") + v + "\n",
                 "delay.expected_ms", 4);
  }
  try {
    (void)sc::parse_profile("name: x\ndelay:\n  delay_ms: 3600001\n", "t.yaml");
  } catch (const sc::ProfileError& e) {
    EXPECT_EQ(std::string(e.what()),
              "t.yaml:3:13: delay.delay_ms: value 3600001 out of range [0, 3600000]");
  }
  // Profiles built in code are held to the same maximum.
  sc::LinkProfile code;
  code.delay.delay_ms = 3.6e6;
  EXPECT_NO_THROW(sc::validate(code));
  code.delay.delay_ms = 3.6e6 + 1;
  try {
    sc::validate(code);
    ADD_FAILURE();
  } catch (const sc::ProfileError& e) {
    EXPECT_EQ(e.field(), "delay.delay_ms");
    EXPECT_NE(std::string(e.what()).find("must be at most 3600000 ms (1 hour)"), std::string::npos)
        << e.what();
  }
}

TEST(LinkProfileYaml, ADeviceIsNoProfileFile) {
  try {
    (void)sc::load_profile_file("/dev/zero");  // read forever before the check
    ADD_FAILURE();
  } catch (const sc::ProfileError& e) {
    EXPECT_EQ(e.file(), "/dev/zero");
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
}

TEST(LinkProfileYaml, SyntaxErrorHasLine) {
  try {
    (void)sc::parse_profile("name: x\nrate: {rate_bps: 5\n", "t.yaml");
    ADD_FAILURE();
  } catch (const sc::ProfileError& e) {
    EXPECT_GT(e.line(), 0);
  }
}

TEST(LinkProfileValidate, CodeBuiltProfilesAreChecked) {
  sc::LinkProfile p;
  p.loss.model = sc::LossModel::kBernoulli;
  p.loss.probability = -0.1;
  EXPECT_THROW(sc::validate(p), sc::ProfileError);
  p.loss.probability = 0.1;
  EXPECT_NO_THROW(sc::validate(p));
  p.delay.jitter_ms = -1;
  try {
    sc::validate(p, "agent config");
    ADD_FAILURE();
  } catch (const sc::ProfileError& e) {
    EXPECT_EQ(e.field(), "delay.jitter_ms");
    EXPECT_EQ(e.file(), "agent config");
  }
}

TEST(ShippedProfiles, AllLoadAndCiteSources) {
  const auto names = sc::list_profiles();
  for (const char* expected :
       {"ideal", "dsrc-6mbps", "dsrc-27mbps", "cv2x-pc5-20mhz", "lte-uu-urban", "lossy-burst"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  }
  for (const auto& n : names) {
    const auto p = sc::load_profile(n);
    EXPECT_EQ(p.name, n);
    EXPECT_FALSE(p.sources.empty()) << n << " cites no source";
  }
  EXPECT_TRUE(sc::load_profile("ideal").is_ideal());
  const auto lte = sc::load_profile("lte-uu-urban");
  EXPECT_EQ(lte.delay.distribution, sc::DelayDistribution::kGamma);
  EXPECT_DOUBLE_EQ(lte.rate.rate_bps, 28e6);
}

TEST(LoadProfile, SearchOrderAndErrors) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("seal-profiles-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  { std::ofstream(dir / "dsrc-6mbps.yaml") << "name: dsrc-6mbps\nrate: {rate_bps: 1.0e6}\n"; }
  EXPECT_DOUBLE_EQ(sc::load_profile("dsrc-6mbps", dir.string()).rate.rate_bps, 1e6);  // dir first
  EXPECT_DOUBLE_EQ(sc::load_profile("dsrc-6mbps").rate.rate_bps, 6e6);                // shipped
  EXPECT_DOUBLE_EQ(sc::load_profile((dir / "dsrc-6mbps.yaml").string()).rate.rate_bps, 1e6);
  EXPECT_THROW((void)sc::load_profile("no-such-profile", dir.string()), sc::ProfileError);
  EXPECT_THROW((void)sc::load_profile_file((dir / "missing.yaml").string()), sc::ProfileError);
  fs::remove_all(dir);
}

namespace {

TEST(LinkProfileYaml, OutagesAreWindowsOfScenarioTimeCheckedAtTheirLine) {
  const auto p = sc::parse_profile(
      "name: x\noutages:\n  - {start_s: 5, end_s: 7.5}\n  - {start_s: 1, end_s: 2}\n", "t.yaml");
  ASSERT_EQ(p.outages.size(), 2u);
  EXPECT_EQ(p.outages[0].start_s, 5.0);
  EXPECT_EQ(p.outages[0].end_s, 7.5);
  EXPECT_EQ(p.outages[1].start_s, 1.0);
  EXPECT_FALSE(p.is_ideal());
  expect_error("name: x\noutages:\n  - {start_s: 1, end_s: 2}\n  - {start_s: 3, end_s: 3}\n",
               "outages[1].end_s", 4);
  expect_error("name: x\noutages:\n  - {start_s: -1, end_s: 2}\n", "outages[0].start_s", 3);
  expect_error("name: x\noutages:\n  - {start_s: 1}\n", "outages[0].end_s", 3);
  sc::LinkProfile code;
  code.outages = {{2.0, 1.0}};
  EXPECT_THROW(sc::validate(code), sc::ProfileError);
}

}  // namespace
