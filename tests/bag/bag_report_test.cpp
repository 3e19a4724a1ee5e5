// seal-bag report: two bags of real SEAL CDR (an RSU's 10 camera frames, a vehicle that got 8
// of them with hand-chosen latencies and made 10 plans) checked figure by figure against
// hand-computed values, the page's numbers and shape, and seal-bag report run as a process
// (a run folder, a corrupt bag, bad output paths).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "report.hpp"
#include "seal/bag/reader.hpp"
#include "seal/bag/writer.hpp"
#include "seal/common/files.hpp"
#include "seal/common/process.hpp"
#include "seal/idl/topics.hpp"

namespace fs = std::filesystem;
namespace report = seal::bag::report;

namespace {

constexpr std::int64_t kT0 = 1704067200000000000;  // 2024-01-01 00:00:00 UTC
constexpr std::int64_t kMs = 1000000;

// The vehicle's reception latency (ms) of frames 0..9; frames 3 and 7 never arrive (-1).
// Received, sorted: 11 12 13 14 15 16 30 50 -> p50 (rank 3.5) 14.5, p95 (rank 6.65)
// 30 + 0.65 * 20 = 43, max 50.
constexpr int kLatencyMs[10] = {12, 15, 11, -1, 30, 14, 13, -1, 50, 16};
// The vehicle's plans per tick: status (8 planned, 1 last valid, 1 stop), infrastructure
// used on all but ticks 3 and 7 (80 %) with an age (ms; -30 on tick 9: a frame stamped ahead of
// the tick clock, as replay runs show, counts as an age) and total_ms (mean 145, p95 at rank
// 8.55: 180 + 0.55 * 10 = 185.5).
constexpr int kStatus[10] = {0, 0, 0, 1, 0, 0, 0, 2, 0, 0};
constexpr bool kUsed[10] = {true, true, true, false, true, true, true, false, true, true};
constexpr float kAgeMs[10] = {20, 25, 30, -1, 35, 40, 45, -1, 50, -30};
const std::string kModel = "vlm-test<&>";  // escaped in the page

fs::path scratch() {
  return fs::temp_directory_path() / ("seal_bag_report_test_" + std::to_string(::getpid()));
}

class Scratch : public ::testing::Environment {
 public:
  void TearDown() override { fs::remove_all(scratch()); }
};
const auto* const kScratch = ::testing::AddGlobalTestEnvironment(new Scratch);

fs::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = scratch() / info->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A sample's CDR with encapsulation header, as a DataWriter (and the Recorder) serializes it.
template <class PubSubType, class T>
std::vector<std::uint8_t> cdr(T sample) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(type.serialize(&sample, &payload));
  return {payload.data, payload.data + payload.length};
}

std::vector<std::uint8_t> camera(std::uint32_t index) {
  seal::idl::CameraFrame f;
  f.frame_index(index);
  f.sequence_id("seq");
  f.encoding("jpeg");
  f.data(std::vector<std::uint8_t>(32, static_cast<std::uint8_t>(index)));
  return cdr<seal::idl::CameraFramePubSubType>(f);
}

std::vector<std::uint8_t> plan(std::uint32_t index) {
  seal::idl::PlannedTrajectory p;
  p.frame_index(index);
  p.model_id(kModel);
  p.status(static_cast<std::uint8_t>(kStatus[index]));
  p.used_infrastructure(kUsed[index]);
  p.infra_age_ms(kAgeMs[index]);
  p.network_ms(kUsed[index] ? 5.0F : 0.0F);
  p.total_ms(100.0F + 10.0F * static_cast<float>(index));
  return cdr<seal::idl::PlannedTrajectoryPubSubType>(p);
}

// RUN/bag-rsu: frames 0..9 published at t0 + 100 ms * i, no reception times.
// RUN/bag-vehicle: the frames received (source time 1 ms after the RSU's host clock, so the
// bag's own latency is 1 ms below the delivery latency), 10 plans at t0 + 50 + 100 i ms, and at
// t0 + 1500 ms one /seal/run_control message of bytes that are no CDR.
fs::path write_run(const fs::path& dir) {
  const fs::path run = dir / "run";
  {
    seal::bag::Writer w(run / "bag-rsu");
    const int cam = w.add_topic({"/seal/infra/camera", "seal_msgs/msg/CameraFrame", "cdr", ""});
    for (std::uint32_t i = 0; i < 10; ++i) w.write(cam, kT0 + i * 100 * kMs, camera(i));
  }
  seal::bag::Writer w(run / "bag-vehicle");
  const int cam = w.add_topic({"/seal/infra/camera", "seal_msgs/msg/CameraFrame", "cdr", ""});
  const int traj = w.add_topic(
      {"/seal/vehicle/planned_trajectory", "seal_msgs/msg/PlannedTrajectory", "cdr", ""});
  const int rc = w.add_topic({"/seal/run_control", "seal_msgs/msg/RunControl", "cdr", ""});
  for (std::uint32_t i = 0; i < 10; ++i) {
    const std::int64_t sent = kT0 + i * 100 * kMs;
    if (kLatencyMs[i] >= 0) w.write(cam, sent + kMs, camera(i), sent + kLatencyMs[i] * kMs);
    w.write(traj, kT0 + 50 * kMs + i * 100 * kMs, plan(i));
  }
  w.write(rc, kT0 + 1500 * kMs, std::vector<std::uint8_t>{0xde, 0xad, 0xbe});
  w.close();
  return run;
}

report::Report compute(const std::vector<fs::path>& bags) {
  std::vector<std::unique_ptr<seal::bag::Reader>> readers;
  std::vector<const seal::bag::Reader*> ptrs;
  for (const fs::path& b : bags) {
    readers.push_back(std::make_unique<seal::bag::Reader>(b));
    ptrs.push_back(readers.back().get());
  }
  return report::compute(ptrs);
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

int run_seal_bag(const std::vector<std::string>& args, std::string* out) {
  const char* bin = std::getenv("SEAL_BIN_DIR");
  std::vector<std::string> argv{std::string(bin ? bin : ".") + "/seal-bag"};
  argv.insert(argv.end(), args.begin(), args.end());
  return seal::common::run_capture(argv, out);
}

}  // namespace

TEST(BagReport, DeliveryLossAndLatencyPerFrame) {
  const fs::path run = write_run(test_dir());
  // Vehicle first: the sides come from the bags' contents, not the order.
  const report::Report r = compute({run / "bag-vehicle", run / "bag-rsu"});
  ASSERT_EQ(r.bags.size(), 2u);
  EXPECT_EQ(r.bags[0].side, report::Side::kVehicle);
  EXPECT_EQ(r.bags[0].side_reason, "reception times on /seal/infra/camera");
  EXPECT_EQ(r.bags[1].side, report::Side::kRsu);
  ASSERT_EQ(r.delivery.size(), 1u);
  const report::DeliveryFigures& d = r.delivery[0];
  EXPECT_EQ(d.topic, "/seal/infra/camera");
  EXPECT_EQ(d.sent_frames, 10u);
  EXPECT_EQ(d.received_frames, 8u);
  EXPECT_EQ(d.lost, (std::vector<std::uint32_t>{3, 7}));
  EXPECT_DOUBLE_EQ(d.lost_share, 0.2);
  EXPECT_EQ(d.received_not_sent, 0u);
  ASSERT_EQ(d.latency_ms.size(), 8u);
  EXPECT_DOUBLE_EQ(d.latency_ms[3].x, 4);  // frame 4, the fourth received
  EXPECT_DOUBLE_EQ(d.latency_ms[3].y, 30);
  EXPECT_DOUBLE_EQ(d.latency.p50, 14.5);
  EXPECT_DOUBLE_EQ(d.latency.p95, 43);
  EXPECT_DOUBLE_EQ(d.latency.max, 50);
  EXPECT_DOUBLE_EQ(d.latency.mean, (11 + 12 + 13 + 14 + 15 + 16 + 30 + 50) / 8.0);
}

TEST(BagReport, PerTopicRatesAndLatencyAndUndecodable) {
  const fs::path run = write_run(test_dir());
  const report::Report r = compute({run / "bag-rsu", run / "bag-vehicle"});
  const report::BagFigures& rsu = r.bags[0];
  ASSERT_EQ(rsu.topics.size(), 1u);
  EXPECT_EQ(rsu.topics[0].per_bin, (std::vector<std::uint64_t>{10}));  // 0.9 s: one bin
  EXPECT_TRUE(rsu.topics[0].latency_ms.empty());
  // The vehicle bag runs from t0 + 1 ms (frame 0) to t0 + 1500 ms: two 1-s bins.
  const report::BagFigures& veh = r.bags[1];
  ASSERT_EQ(veh.topics.size(), 3u);
  EXPECT_EQ(veh.topics[0].per_bin, (std::vector<std::uint64_t>{8, 0}));
  EXPECT_EQ(veh.topics[1].per_bin, (std::vector<std::uint64_t>{10, 0}));
  EXPECT_EQ(veh.topics[2].per_bin, (std::vector<std::uint64_t>{0, 1}));
  // The bag's own latency is reception - its publication (the source time, 1 ms later).
  EXPECT_DOUBLE_EQ(veh.topics[0].latency.p50, 13.5);
  EXPECT_DOUBLE_EQ(veh.topics[0].latency_ms[0].y, 11);  // frame 0: 12 - 1
  EXPECT_EQ(veh.topics[0].undecodable, 0u);
  EXPECT_EQ(veh.topics[2].undecodable, 1u);  // the bytes that are no RunControl
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("/seal/run_control: 1 messages whose CDR did not deserialize"),
            std::string::npos)
      << r.notes[0];
}

TEST(BagReport, PlanStatusAgeAndTimes) {
  const fs::path run = write_run(test_dir());
  const report::Report r = compute({run / "bag-rsu", run / "bag-vehicle"});
  ASSERT_TRUE(r.plans.has_value());
  const report::PlanFigures& p = *r.plans;
  ASSERT_EQ(p.ticks.size(), 10u);
  EXPECT_EQ(p.status_counts[0], 8u);
  EXPECT_EQ(p.status_counts[1], 1u);
  EXPECT_EQ(p.status_counts[2], 1u);
  EXPECT_EQ(p.status_other, 0u);
  EXPECT_DOUBLE_EQ(p.used_share, 0.8);
  EXPECT_DOUBLE_EQ(p.total_ms.mean, 145);
  EXPECT_DOUBLE_EQ(p.total_ms.p95, 185.5);
  EXPECT_EQ(p.infra_age_ms.count, 8u);
  EXPECT_DOUBLE_EQ(p.infra_age_ms.p50, 32.5);  // -30 20 25 30 | 35 40 45 50
  EXPECT_DOUBLE_EQ(p.infra_age_ms.min, -30);
  EXPECT_EQ(p.model_ids, (std::vector<std::string>{kModel}));
  EXPECT_FALSE(p.ticks[3].used_infrastructure);
  EXPECT_DOUBLE_EQ(p.ticks[2].t_s, 0.249);  // t0 + 250 ms in a bag starting at t0 + 1 ms
}

TEST(BagReport, PageHoldsTheNumbersAndIsWellFormed) {
  const fs::path run = write_run(test_dir());
  const std::string html = report::render_html(compute({run / "bag-rsu", run / "bag-vehicle"}));
  EXPECT_EQ(count(html, "<html"), 1u);
  EXPECT_EQ(count(html, "</html>"), 1u);
  EXPECT_EQ(count(html, "<body>"), 1u);
  // Charts: the RSU's rate; the vehicle's three rates and one latency; delivery; plans.
  EXPECT_EQ(count(html, "<svg "), 7u);
  EXPECT_EQ(count(html, "</svg>"), 7u);
  EXPECT_EQ(count(html, "<table"), count(html, "</table>"));
  EXPECT_EQ(count(html, "<script"), 0u);
  EXPECT_EQ(count(html, " src="), 0u);
  EXPECT_EQ(count(html, "<link"), 0u);
  for (const char* want :
       {"<td>/seal/infra/camera</td><td>10 frames (10 messages)</td><td>8 frames (8 messages)"
        "</td><td>2</td><td>20.0 %</td><td>0</td><td>14.500 / 43.000 / 50.000</td>",
        "(2, 20.0 % of the frames sent): 3, 7</p>", "<td>planned (status 0)</td><td>8</td>",
        "<td>fallback: last valid (status 1)</td><td>1</td>",
        "<td>fallback: stop (status 2)</td><td>1</td>",
        "<td>used infrastructure</td><td>80.0 % of the ticks</td>",
        "<td>total_ms mean / p95</td><td>145.000 / 185.500</td>",
        "<td>model id</td><td>vlm-test&lt;&amp;&gt;</td>",
        // p95 of -30 20 25 30 35 40 45 50 at rank 6.65: 45 + 0.65 * 5
        "<td>infra_age_ms p50 / p95 (ticks that used it)</td><td>32.500 / 48.250</td>",
        "<td>messages</td><td>10</td>", "<td>duration</td><td>1.499 s</td>",
        "<td>start</td><td>2024-01-01 00:00:00.001 UTC</td>",
        "1 messages whose CDR did not deserialize as seal_msgs/msg/RunControl"}) {
    EXPECT_NE(html.find(want), std::string::npos) << want;
  }
  EXPECT_EQ(html.find("vlm-test<&>"), std::string::npos);  // never unescaped
}

TEST(BagReport, ResolvesARunFolderAndRefusesThreeBags) {
  const fs::path run = write_run(test_dir());
  EXPECT_EQ(report::resolve_bags({run.string()}),
            (std::vector<fs::path>{run / "bag-rsu", run / "bag-vehicle"}));
  EXPECT_EQ(report::resolve_bags({(run / "bag-rsu").string()}),
            (std::vector<fs::path>{run / "bag-rsu"}));
  EXPECT_THROW((void)report::resolve_bags({run.string(), (run / "bag-rsu").string()}),
               std::invalid_argument);
  // One bag alone: its figures and plans, no delivery.
  const report::Report one = compute({run / "bag-vehicle"});
  EXPECT_TRUE(one.delivery.empty());
  EXPECT_TRUE(one.plans.has_value());
}

// A bag of foreign types and an empty topic: nothing decoded, nothing counted as damaged, a
// page all the same; a bag without messages too.
TEST(BagReport, ForeignTypesAndEmptyBags) {
  const fs::path dir = test_dir();
  {
    seal::bag::Writer w(dir / "foreign");
    const int x = w.add_topic({"/x", "other_msgs/msg/X", "cdr", ""});
    (void)w.add_topic({"/seal/infra/camera", "seal_msgs/msg/CameraFrame", "cdr", ""});
    w.write(x, kT0, std::vector<std::uint8_t>{1, 2, 3});
    w.write(x, kT0 + 2500 * kMs, std::vector<std::uint8_t>{4}, kT0 + 2600 * kMs);
    seal::bag::Writer empty(dir / "empty");
  }
  const report::Report r = compute({dir / "foreign", dir / "empty"});
  ASSERT_EQ(r.bags.size(), 2u);
  const report::TopicFigures& x = r.bags[0].topics[0];
  EXPECT_FALSE(x.decoded);
  EXPECT_EQ(x.undecodable, 0u);
  EXPECT_EQ(x.per_bin, (std::vector<std::uint64_t>{1, 0, 1}));
  EXPECT_DOUBLE_EQ(x.latency.max, 100);
  EXPECT_TRUE(r.bags[0].topics[1].per_bin.empty());  // no camera messages
  EXPECT_EQ(r.bags[0].side, report::Side::kUnknown);
  EXPECT_TRUE(r.delivery.empty());
  EXPECT_FALSE(r.plans.has_value());
  ASSERT_EQ(r.notes.size(), 1u);  // no RSU / vehicle pair
  EXPECT_EQ(r.notes[0].rfind("delivery not computed", 0), 0u) << r.notes[0];
  const std::string html = report::render_html(r);
  EXPECT_EQ(count(html, "<svg "), 2u);  // /x: rate and latency
  EXPECT_EQ(count(html, "</svg>"), 2u);
  EXPECT_NE(html.find("<td>not decoded</td>"), std::string::npos);
}

TEST(BagReport, EscapesText) {
  EXPECT_EQ(report::html_escape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
}

TEST(SealBagReportTool, WritesThePageForARunFolder) {
  const fs::path dir = test_dir();
  const fs::path run = write_run(dir);
  std::string out;
  ASSERT_EQ(run_seal_bag({"report", run.string(), "-o", (dir / "r.html").string()}, &out), 0)
      << out;
  const std::string html = seal::common::read_file(dir / "r.html");
  EXPECT_NE(html.find("3, 7</p>"), std::string::npos);
  EXPECT_EQ(run_seal_bag({"report", "--help"}, &out), 0);
  EXPECT_NE(out.find("-o,--output"), std::string::npos) << out;
  EXPECT_NE(out.find("bag-vehicle"), std::string::npos) << out;
}

TEST(SealBagReportTool, ExitsTwoOnACorruptBag) {
  const fs::path dir = test_dir();
  const fs::path run = write_run(dir);
  const fs::path db = run / "bag-vehicle" / "bag-vehicle_0.db3";
  fs::resize_file(db, fs::file_size(db) / 2);
  std::string out;
  EXPECT_EQ(run_seal_bag({"report", run.string(), "-o", (dir / "r.html").string()}, &out), 2);
  EXPECT_EQ(out.rfind("seal-bag: " + db.string() + ": corrupt SQLite database", 0), 0u) << out;
  EXPECT_FALSE(fs::exists(dir / "r.html"));
}

TEST(SealBagReportTool, BadOutputPathsAndArguments) {
  const fs::path dir = test_dir();
  const fs::path run = write_run(dir);
  std::string out;
  const fs::path nowhere = dir / "no-such-folder" / "r.html";
  EXPECT_EQ(run_seal_bag({"report", run.string(), "-o", nowhere.string()}, &out), 2);
  EXPECT_EQ(out, "seal-bag: cannot write the report to " + nowhere.string() + ": no such folder " +
                     (dir / "no-such-folder").string() + "\n");
  EXPECT_EQ(run_seal_bag({"report", run.string(), "-o", dir.string()}, &out), 2);
  EXPECT_EQ(out, "seal-bag: cannot write the report to " + dir.string() + ": it is a folder\n");
  EXPECT_EQ(run_seal_bag({"report", run.string()}, &out), 2);  // -o is required
  EXPECT_NE(out.find("--output"), std::string::npos) << out;
  EXPECT_EQ(run_seal_bag({"report", run.string(), run.string(), "-o", "x.html"}, &out), 2);
  EXPECT_NE(out.find("takes one or two bags"), std::string::npos) << out;
}
