// Sweep files: grid and list expansion, point ids and overrides, scenario-time conversion, and
// errors naming the sweep file, line and field for invalid axis values.
#include "seal/sweep/sweep_spec.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "seal/common/config.hpp"

namespace {

namespace fs = std::filesystem;
using seal::sweep::SweepError;
using seal::sweep::SweepSpec;

class SweepSpecTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("seal-sweep-spec-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "base.yaml") << "name: base\nrate_hz: 2\ntime_scale: 1\n"
                                         "dataset: {path: data/x, resolution: 320x180}\n"
                                         "vehicle: {model: m.pt}\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  SweepSpec parse(const std::string& body, bool validate = true) const {
    seal::sweep::LoadOptions o;
    o.base_dir = dir_;
    o.validate_points = validate;
    return seal::sweep::parse_sweep("name: t\nscenario: base.yaml\n" + body, dir_ / "t.yaml", o);
  }

  // Expects a SweepError at `line` naming `field`, whose message contains `text`.
  void expect_error(const std::string& body, int line, const std::string& field,
                    const std::string& text) const {
    try {
      (void)parse(body);
      FAIL() << "no error for:\n" << body;
    } catch (const SweepError& e) {
      EXPECT_EQ(e.file(), (dir_ / "t.yaml").string());
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  }

  static bool has(const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  }

  fs::path dir_;
};

TEST_F(SweepSpecTest, GridIsTheCartesianProductFirstAxisSlowest) {
  const auto s = parse(
      "axes:\n  bandwidth_mbps: [1, 6]\n  encoding: [jpeg-stored, png, {encoding: jpeg, scale: "
      "0.5, quality: 50}]\n");
  ASSERT_EQ(s.points.size(), 6u);
  EXPECT_EQ(s.axes, (std::vector<std::string>{"bandwidth_mbps", "encoding"}));
  EXPECT_EQ(s.points[0].id, "bw1_jpeg-stored");
  EXPECT_EQ(s.points[1].id, "bw1_png");
  EXPECT_EQ(s.points[2].id, "bw1_jpeg-s0.5-q50");
  EXPECT_EQ(s.points[3].id, "bw6_jpeg-stored");
  EXPECT_EQ(s.points[2].value("encoding")->label, "jpeg s0.5 q50");
  EXPECT_DOUBLE_EQ(*s.points[3].value("bandwidth_mbps")->number, 6.0);
  EXPECT_TRUE(has(s.points[2].overrides, "rsu.encoding=jpeg"));
  EXPECT_TRUE(has(s.points[2].overrides, "rsu.scale=0.5"));
  EXPECT_TRUE(has(s.points[2].overrides, "rsu.quality=50"));
}

TEST_F(SweepSpecTest, ExplicitPointsKeepTheirOrderAndAxisUnion) {
  const auto s = parse(
      "points:\n  - {bandwidth_mbps: 2}\n  - {encoding: no-rsu}\n  - {bandwidth_mbps: 0.5, "
      "weather: snow}\n");
  ASSERT_EQ(s.points.size(), 3u);
  EXPECT_EQ(s.axes, (std::vector<std::string>{"bandwidth_mbps", "encoding", "weather"}));
  EXPECT_EQ(s.points[1].id, "no-rsu");
  EXPECT_TRUE(has(s.points[1].overrides, "rsu.enabled=false"));
  EXPECT_EQ(s.points[2].id, "bw0.5_snow");
  EXPECT_TRUE(has(s.points[2].overrides, "dataset.weathers=[snow]"));
}

TEST_F(SweepSpecTest, BandwidthBecomesAnInlineLinkWithTheTemplate) {
  const auto s = parse(
      "link: {rate: {overhead_bytes: 28, queue_packets: 100}}\naxes: {bandwidth_mbps: [6, "
      "unlimited]}\n");
  ASSERT_EQ(s.points.size(), 2u);
  const std::string& link = s.points[0].overrides.back();
  EXPECT_EQ(link.rfind("links.rsu_to_vehicle=", 0), 0u) << link;
  EXPECT_NE(link.find("rate_bps: 6000000"), std::string::npos) << link;
  EXPECT_NE(link.find("queue_packets: 100"), std::string::npos) << link;
  EXPECT_NE(s.points[1].overrides.back().find("rate_bps: 0"), std::string::npos)
      << s.points[1].overrides.back();
  EXPECT_EQ(s.points[1].id, "bw-unlimited");
}

TEST_F(SweepSpecTest, TimeScaleMultipliesRatesAndDividesDelays) {
  const auto s = parse("set: {time_scale: 4}\naxes:\n  bandwidth_mbps: [1]\n  delay_ms: [100]\n");
  ASSERT_EQ(s.points.size(), 1u);
  EXPECT_DOUBLE_EQ(s.base.time_scale, 4.0);
  const std::string& link = s.points[0].overrides.back();
  EXPECT_NE(link.find("rate_bps: 4000000"), std::string::npos) << link;
  EXPECT_NE(link.find("delay_ms: 25"), std::string::npos) << link;
  EXPECT_TRUE(has(s.set, "time_scale=4"));
}

TEST_F(SweepSpecTest, StartsFromANamedProfile) {
  const auto s = parse("axes: {profile: [dsrc-6mbps], bandwidth_mbps: [3]}\n");
  const std::string& link = s.points[0].overrides.back();
  EXPECT_NE(link.find("overhead_bytes: 252"), std::string::npos) << link;  // from dsrc-6mbps.yaml
  EXPECT_NE(link.find("rate_bps: 3000000"), std::string::npos) << link;
}

TEST_F(SweepSpecTest, RawScenarioFieldAxesAndSeeds) {
  const auto s = parse("axes:\n  vehicle.staleness_ms: [100, 1000]\n  seed: [1, 2]\n");
  ASSERT_EQ(s.points.size(), 4u);
  EXPECT_EQ(s.points[0].id, "staleness_ms-100_seed1");
  EXPECT_TRUE(has(s.points[0].overrides, "vehicle.staleness_ms=100"));
  EXPECT_TRUE(has(s.points[3].overrides, "seed=2"));
}

TEST_F(SweepSpecTest, NegativeBandwidthIsRejectedWithLineAndField) {
  expect_error("axes:\n  bandwidth_mbps: [1, -2, 6]\n", 4, "axes.bandwidth_mbps[1]",
               "value -2 out of range (0, inf)");
}

TEST_F(SweepSpecTest, ZeroBandwidthIsRejected) {
  expect_error("points:\n  - {bandwidth_mbps: 0}\n", 4, "points[0].bandwidth_mbps",
               "value 0 out of range (0, inf)");
}

TEST_F(SweepSpecTest, UnknownEncodingIsRejectedWithLineAndField) {
  expect_error("axes:\n  encoding:\n    - jpeg\n    - webp\n", 6, "axes.encoding[1]",
               "unknown value 'webp'");
  expect_error("axes:\n  encoding: [{encoding: avif, scale: 0.5}]\n", 4,
               "axes.encoding[0].encoding", "unknown value 'avif'");
}

TEST_F(SweepSpecTest, OtherBadValuesAreRejected) {
  expect_error("axes: {loss: [1.5]}\n", 3, "axes.loss[0]", "value 1.5 out of range [0, 1]");
  expect_error("axes: {delay_ms: [-1]}\n", 3, "axes.delay_ms[0]", "value -1 out of range [0, inf)");
  expect_error("axes: {weather: [rain]}\n", 3, "axes.weather[0]",
               "unknown value 'rain' (expected one of: normal, snow, fog)");
  expect_error("axes: {encoding: [{encoding: jpeg, quality: 0}]}\n", 3, "axes.encoding[0].quality",
               "value 0 out of range [1, 100]");
  expect_error("axes: {bandwith_mbps: [1]}\n", 3, "axes.bandwith_mbps", "unknown axis");
  expect_error("axes: {profile: [no-such-profile]}\n", 3, "axes.profile[0]",
               "no such link profile");
  expect_error("axes: {loss: [{model: gilbert, p: 0.1}]}\n", 3, "axes.loss[0]",
               "not a valid link profile");
  expect_error("bogus: 1\naxes: {seed: [1]}\n", 3, "bogus", "unknown field");
}

TEST_F(SweepSpecTest, PointsAreValidatedAsScenarios) {
  // vehicle.threads 0 is outside the scenario schema: caught per point, blamed on the axis value.
  expect_error("axes:\n  vehicle.threads: [1, 0]\n", 4, "axes.vehicle.threads[1]",
               "is not a valid scenario");
}

TEST_F(SweepSpecTest, BadSetIsReported) {
  expect_error("set:\n  vehicle.device: tpu\naxes: {seed: [1]}\n", 4, "set.vehicle.device",
               "base scenario");
}

TEST_F(SweepSpecTest, DuplicatePointsAreRejected) {
  expect_error("points:\n  - {seed: 1}\n  - {seed: 1}\n", 5, "points[1].seed", "duplicate point");
}

TEST_F(SweepSpecTest, GridAboveThePointCapIsRefusedWithItsCountBeforeItIsBuilt) {
  // 4 axes of 1000 seeds: 10^12 points. Building them would take terabytes; the count is
  // refused first (this test would run out of memory otherwise).
  std::string body = "axes:\n";
  for (const char* axis : {"seed", "vehicle.staleness_ms", "vehicle.wait_ms", "rsu.quality"}) {
    body += std::string("  ") + axis + ": [";
    for (int i = 0; i < 1000; ++i) body += (i ? ", " : "") + std::to_string(i % 100 + 1);
    body += "]\n";
  }
  expect_error(body, 4, "axes",
               "the grid has 1000 x 1000 x 1000 x 1000 = 1000000000000 points, above the limit "
               "of 100000 points per sweep");
  // Products past 2^64 are refused as such, not wrapped around to a small count.
  std::string huge = "axes:\n";
  for (int a = 0; a < 7; ++a) {
    huge += "  vehicle.threads" + std::string(a, 'x') + ": [";
    for (int i = 0; i < 1000; ++i) huge += i ? ", 1" : "1";
    huge += "]\n";
  }
  expect_error(huge, 4, "axes", "= more than 2^64 points");
}

TEST_F(SweepSpecTest, RatesPastTheLargestDoubleOnTheWallClockAreRefusedSayingWhy) {
  // 1e308 Mbit/s x 1e6 overflowed to inf, refused as "must be a finite value" although finite.
  expect_error("points:\n  - {bandwidth_mbps: 1e308}\n", 4, "points[0].bandwidth_mbps",
               "1e+308 Mbit/s is too large: times 1e+06 bit/s per Mbit/s and time_scale 1 it is "
               "past the largest number a double holds; at most 1.79769e+302 Mbit/s here");
  // The maximum as printed (DBL_MAX / 1e6 to 6 digits) is accepted.
  EXPECT_EQ(parse("points:\n  - {bandwidth_mbps: 1.79769e302}\n").points.size(), 1u);
  // A link template's rate_bps is scaled by time_scale (2 here).
  expect_error("set: {time_scale: 2}\nlink: {rate: {rate_bps: 1e308}}\naxes: {seed: [1]}\n", 4,
               "link.rate.rate_bps", "at most 8.98847e+307 bit/s here");
}

TEST_F(SweepSpecTest, PointIdsThatCannotNameARunFolderAreRefused) {
  const std::string label(230, 'a');
  expect_error("axes:\n  encoding: [{encoding: jpeg, label: " + label + "}]\n", 4,
               "axes.encoding[0]", "ids name run folders and are limited to 200");
}

TEST_F(SweepSpecTest, SweepFilesThatAreNotRegularFilesAreRefused) {
  seal::sweep::LoadOptions o;
  o.base_dir = dir_;
  try {
    (void)seal::sweep::load_sweep("/dev/zero", o);
    FAIL() << "/dev/zero was read as a sweep";
  } catch (const SweepError& e) {
    EXPECT_EQ(e.file(), "/dev/zero");
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
}

TEST_F(SweepSpecTest, ConfigHashChangesWithOverrides) {
  const auto a = parse("axes: {seed: [1, 2]}\n");
  EXPECT_NE(seal::sweep::point_config_sha256(a, a.points[0]),
            seal::sweep::point_config_sha256(a, a.points[1]));
  const auto b = parse("axes: {seed: [1, 2]}\n");
  EXPECT_EQ(seal::sweep::point_config_sha256(a, a.points[0]),
            seal::sweep::point_config_sha256(b, b.points[0]));
}

TEST_F(SweepSpecTest, ErrorsCarryTheColumn) {
  try {
    (void)parse("axes:\n  bandwidth_mbps: [1, -2, 6]\n");
    FAIL();
  } catch (const SweepError& e) {
    EXPECT_EQ(e.column(), 23) << e.what();
    EXPECT_EQ(std::string(e.what()),
              (dir_ / "t.yaml").string() +
                  ":4:23: axes.bandwidth_mbps[1]: value -2 out of range (0, inf)");
  }
  expect_error("concurrency: 0\naxes: {seed: [1]}\n", 3, "concurrency",
               "value 0 out of range [1, 64]");
  expect_error("axes: {encoding: [{encoding: jpeg-stored, scale: 0.5}]}\n", 3,
               "axes.encoding[0].scale", "use encoding: jpeg");
  expect_error("report: {knee_min_distance: 1}\naxes: {seed: [1]}\n", 3, "report.knee_min_distance",
               "out of range (0, 1)");
}

// Every sweep file the repository ships loads, each point a valid scenario.
TEST_F(SweepSpecTest, ShippedSweepsParse) {
  const fs::path src = SEAL_SOURCE_DIR_FOR_TESTS;
  seal::sweep::LoadOptions o;
  o.base_dir = src;
  std::map<std::string, std::size_t> points;
  for (const auto& e : fs::directory_iterator(src / "sweeps")) {
    if (e.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(points[e.path().filename().string()] =
                        seal::sweep::load_sweep(e.path(), o).points.size())
        << e.path();
  }
  EXPECT_EQ(points["bandwidth.yaml"], 7u);
  EXPECT_EQ(points["smoke.yaml"], 3u);
  EXPECT_EQ(points["closed-loop-bandwidth.yaml"], 10u);
  EXPECT_EQ(points["closed-loop-objects-link.yaml"], 7u);
  EXPECT_EQ(points["closed-loop-objects-caps.yaml"], 8u);
  EXPECT_GE(points.size(), 6u);
}

}  // namespace
