// Report: base64, and the summary sentences computed from synthetic rows (knee, best encoding,
// Pareto front), plus the files write_report produces without gnuplot; closed-loop rows (cl.*
// columns): their interval plots and sentences.
#include "seal/sweep/report.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;

TEST(Base64, Rfc4648Vectors) {
  EXPECT_EQ(seal::sweep::base64(""), "");
  EXPECT_EQ(seal::sweep::base64("f"), "Zg==");
  EXPECT_EQ(seal::sweep::base64("fo"), "Zm8=");
  EXPECT_EQ(seal::sweep::base64("foo"), "Zm9v");
  EXPECT_EQ(seal::sweep::base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(seal::sweep::base64(std::string("\xff\x00\x10", 3)), "/wAQ");
}

TEST(PaperRows, CommCostsFromTheMethodPage) {
  const auto& rows = seal::sweep::paper_rows();
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_DOUBLE_EQ(rows[3].comm_bytes_per_s, 1.24e7);  // SEAL
  EXPECT_DOUBLE_EQ(rows[3].l2_45, 0.6885);
}

class ReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("seal-sweep-report-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    spec_.name = "synthetic";
    spec_.axes = {"bandwidth_mbps", "encoding"};
    spec_.base.rate_hz = 2.0;
    spec_.base.frames = 10;
    const double bw[] = {0.5, 1, 2, 6, 12, 27, 100};
    // Encoding A: big frames, bad at low caps, best at high caps. B: small frames, flat.
    const double l2a[] = {3.0, 2.6, 2.0, 0.95, 0.92, 0.91, 0.90};
    const double l2b[] = {1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5};
    std::size_t idx = 0;
    for (int i = 0; i < 7; ++i) {
      for (int e = 0; e < 2; ++e) {
        seal::sweep::PointRecord r;
        r.index = idx++;
        r.id = std::string(e ? "b" : "a") + std::to_string(i);
        r.status = "ok";
        r.axes = {{"bandwidth_mbps", std::to_string(bw[i])},
                  {"encoding", e ? "tokens-int8" : "jpeg-stored"}};
        r.axis_numbers = {{"bandwidth_mbps", bw[i]}};
        r.metrics = {{"l2_at.4.5", e ? l2b[i] : l2a[i]},
                     {"col_any.4.5", 0.1},
                     {"infra_fresh_fraction", e ? 1.0 : (bw[i] >= 6 ? 1.0 : 0.0)},
                     {"wire_mbps", e ? 0.3 : std::min(bw[i], 5.0)}};
        in_.rows.push_back(r);
      }
    }
    in_.spec = &spec_;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string joined() const {
    std::string all;
    for (const auto& s : seal::sweep::summarise(in_)) all += s + "\n";
    return all;
  }

  fs::path dir_;
  seal::sweep::SweepSpec spec_;
  seal::sweep::ReportInput in_;
};

TEST_F(ReportTest, SentencesNameTheKneeAndTheBestEncodings) {
  const std::string s = joined();
  EXPECT_NE(s.find("14 points: 14 measured"), std::string::npos) << s;
  EXPECT_NE(s.find("L2 at 4.5 s (jpeg-stored) goes from 3.00 m at 0.5 Mbit/s to 0.90 m at 100 "
                   "Mbit/s; knee at 6 Mbit/s (0.95 m)"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("L2 at 4.5 s (tokens-int8) stays at 1.50 m"), std::string::npos) << s;
  // Below the knee the small encoding wins, above it the images do.
  EXPECT_NE(s.find("0.500000 Mbit/s: tokens-int8 (1.50 m"), std::string::npos) << s;
  EXPECT_NE(s.find("100.000000 Mbit/s: jpeg-stored (0.90 m"), std::string::npos) << s;
  EXPECT_NE(s.find("Pareto front"), std::string::npos) << s;
  EXPECT_NE(s.find("b0 (0.3 Mbit/s, 1.50 m)"), std::string::npos) << s;
  EXPECT_NE(s.find("1.24e+07 B/s = 99.2 Mbit/s"), std::string::npos) << s;
}

TEST_F(ReportTest, FailedPointsAreCountedAndLeftOutOfCurves) {
  in_.rows[0].status = "failed";
  in_.rows[0].exit_code = 4;
  const std::string s = joined();
  EXPECT_NE(s.find("13 measured, 1 failed"), std::string::npos) << s;
  EXPECT_NE(s.find("(jpeg-stored) goes from 2.60 m at 1 Mbit/s"), std::string::npos) << s;
}

TEST_F(ReportTest, WritesMarkdownHtmlAndPlotScriptsWithoutGnuplot) {
  const auto out = seal::sweep::write_report(in_, dir_, "");
  EXPECT_TRUE(out.plots.empty());
  ASSERT_FALSE(out.warnings.empty());
  EXPECT_TRUE(fs::exists(dir_ / "report.md"));
  EXPECT_TRUE(fs::exists(dir_ / "report.html"));
  EXPECT_TRUE(fs::exists(dir_ / "plots" / "l2-vs-bandwidth-weather.gp"));
  EXPECT_TRUE(fs::exists(dir_ / "plots" / "pareto-l2-vs-bits.dat"));
  {
    // b0..b6 are one point (0.3 Mbit/s, 1.50 m): one label names them all; a3..a6 differ in L2.
    std::ifstream dat(dir_ / "plots" / "pareto-l2-vs-bits.dat");
    std::stringstream d;
    d << dat.rdbuf();
    EXPECT_NE(d.str().find("\"b0, b1, b2, b3, b4, b5, b6\""), std::string::npos) << d.str();
    EXPECT_EQ(d.str().find("\"b3\""), std::string::npos) << d.str();
    EXPECT_NE(d.str().find("\"a5\""), std::string::npos) << d.str();
  }
  std::ifstream md(dir_ / "report.md");
  std::stringstream ss;
  ss << md.rdbuf();
  EXPECT_NE(ss.str().find("| a3 | 6.000000 | jpeg-stored |"), std::string::npos) << ss.str();
}

// Hand-made closed-loop rows: five caps (the planner arm), a loss point and a vehicle-only point
// beside the cap axis, the expert in every row.
class ClosedLoopReportTest : public ::testing::Test {
 protected:
  struct Fig {
    double mean, lo, hi;
  };
  static void put(seal::sweep::PointRecord& r, const std::string& arm, const std::string& metric,
                  Fig f) {
    r.metrics["cl." + arm + "." + metric + ".mean"] = f.mean;
    r.metrics["cl." + arm + "." + metric + ".lo"] = f.lo;
    r.metrics["cl." + arm + "." + metric + ".hi"] = f.hi;
  }
  seal::sweep::PointRecord row(const std::string& id, const std::string& arm, Fig col, Fig score,
                               double infra_share) {
    seal::sweep::PointRecord r;
    r.index = in_.rows.size();
    r.id = id;
    r.status = "ok";
    r.exit_code = 0;
    put(r, arm, "collision_rate", col);
    put(r, arm, "score", score);
    put(r, "expert", "collision_rate", {0.05, 0.0, 0.15});
    put(r, "expert", "score", {0.9, 0.8, 1.0});
    r.metrics["cl.infra_used_share"] = infra_share;
    r.metrics["cl.plans"] = 800;
    r.metrics["cl.timeouts"] = 0;
    r.metrics["cl.episodes_done"] = 20;
    r.metrics["cl.episodes_planned"] = 20;
    r.metrics["cl.complete"] = 1;
    r.metrics["cl.duration_s"] = 20;
    r.metrics["cl.plan_hz"] = 2;
    return r;
  }
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("seal-sweep-cl-report-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    spec_.name = "cl-synthetic";
    spec_.axes = {"bandwidth_mbps", "loss", "vehicle.policy"};
    const double bw[] = {0.5, 1, 2, 6, 12};
    const double share[] = {0.0, 0.25, 0.95, 1.0, 1.0};
    const Fig col[] = {{0.30, 0.10, 0.50},
                       {0.25, 0.05, 0.45},
                       {0.20, 0.05, 0.40},
                       {0.15, 0.0, 0.35},
                       {0.15, 0.0, 0.35}};
    const Fig score[] = {{0.50, 0.30, 0.70},
                         {0.55, 0.35, 0.75},
                         {0.60, 0.40, 0.80},
                         {0.65, 0.45, 0.85},
                         {0.65, 0.45, 0.85}};
    for (int i = 0; i < 5; ++i) {
      std::ostringstream id;
      id << "bw" << bw[i];
      auto r = row(id.str(), "planner", col[i], score[i], share[i]);
      r.axes = {{"bandwidth_mbps", id.str().substr(2)}};
      r.axis_numbers = {{"bandwidth_mbps", bw[i]}};
      in_.rows.push_back(r);
    }
    auto loss = row("loss0.01", "planner", {0.35, 0.15, 0.55}, {0.45, 0.25, 0.65}, 0.5);
    loss.axes = {{"loss", "0.01"}};
    loss.axis_numbers = {{"loss", 0.01}};
    in_.rows.push_back(loss);
    auto vo =
        row("policy-vehicle-only", "vehicle-only", {0.40, 0.20, 0.60}, {0.45, 0.25, 0.65}, 0.0);
    vo.axes = {{"vehicle.policy", "vehicle-only"}};
    in_.rows.push_back(vo);
    in_.spec = &spec_;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string joined() const {
    std::string all;
    for (const auto& s : seal::sweep::summarise(in_)) all += s + "\n";
    return all;
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  fs::path dir_;
  seal::sweep::SweepSpec spec_;
  seal::sweep::ReportInput in_;
};

TEST_F(ClosedLoopReportTest, SentencesFromTheRows) {
  const std::string s = joined();
  EXPECT_NE(s.find("7 points: 7 measured; each plays 20 closed-loop episodes of 20 s planning at "
                   "2 Hz"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("Plans made with an RSU frame (infra_used_share): 0.00 at 0.5 Mbit/s to 1.00 "
                   "at 12 Mbit/s; the smallest cap at which it is >= 0.9 is 2 Mbit/s (0.95)."),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("Collision rate of the vehicle's arm (95 % intervals over episodes): from 0.15 "
                   "[0.00, 0.35] (bw6) to 0.40 [0.20, 0.60] (policy-vehicle-only); no point "
                   "differs beyond its interval."),
            std::string::npos)
      << s;
  EXPECT_NE(
      s.find("Expert reference (the privileged expert on the same worlds, no network; mean "
             "over the 7 points): collision rate 0.05 [0.00, 0.15], score 0.90 [0.80, 1.00]."),
      std::string::npos)
      << s;
  EXPECT_NE(s.find("policy-vehicle-only (vehicle-only): collision rate 0.40 [0.20, 0.60]"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("No plan timed out (5600 plans)."), std::string::npos) << s;
  EXPECT_EQ(s.find("L2 at 4.5 s"), std::string::npos) << s;  // no open-loop sentences
}

TEST_F(ClosedLoopReportTest, DisjointIntervalsAndAShareThatNeverArrives) {
  put(in_.rows[4], "planner", "collision_rate", {0.02, 0.0, 0.08});
  for (int i = 0; i < 5; ++i)
    in_.rows[static_cast<std::size_t>(i)].metrics["cl.infra_used_share"] = 0.1 * i;
  in_.rows[1].metrics["cl.timeouts"] = 3;
  const std::string s = joined();
  // bw12's [0.00, 0.08] lies below bw0.5's, the loss point's and the vehicle-only interval.
  EXPECT_NE(s.find("; disjoint intervals (3 pairs): bw0.5 0.30 [0.10, 0.50] vs bw12 0.02 [0.00, "
                   "0.08]; bw12 0.02 [0.00, 0.08] vs loss0.01 0.35 [0.15, 0.55]; bw12 0.02 [0.00, "
                   "0.08] vs policy-vehicle-only 0.40 [0.20, 0.60]."),
            std::string::npos)
      << s;
  EXPECT_EQ(s.find("Collision rate of the vehicle's arm (95 % intervals over episodes): from 0.02 "
                   "[0.00, 0.08] (bw12) to 0.40 [0.20, 0.60] (policy-vehicle-only); no point"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("it never reaches 0.9 (at most 0.40, at 12 Mbit/s)."), std::string::npos) << s;
  EXPECT_NE(s.find("3 of 5600 plans did not arrive within plan_timeout_s (bw1 3)."),
            std::string::npos)
      << s;
}

TEST_F(ClosedLoopReportTest, CollisionAndScorePlotsWithIntervalsAndReferenceLines) {
  const char* env = std::getenv("PATH");
  std::string gnuplot;
  for (std::stringstream path(env ? env : ""); std::getline(path, gnuplot, ':');) {
    if (fs::exists(fs::path(gnuplot) / "gnuplot")) {
      gnuplot = (fs::path(gnuplot) / "gnuplot").string();
      break;
    }
    gnuplot.clear();
  }
  const auto out = seal::sweep::write_report(in_, dir_, gnuplot);
  const fs::path plots = dir_ / "plots";
  for (const char* name :
       {"cl-collision-vs-bandwidth", "cl-score-vs-bandwidth", "cl-infra-used-vs-bandwidth"}) {
    EXPECT_GT(fs::file_size(plots / (std::string(name) + ".dat")), 0u) << name;
    EXPECT_GT(fs::file_size(plots / (std::string(name) + ".gp")), 0u) << name;
    if (gnuplot.empty()) continue;
    EXPECT_TRUE(std::find(out.plots.begin(), out.plots.end(), name) != out.plots.end()) << name;
    EXPECT_GT(fs::file_size(plots / (std::string(name) + ".png")), 1000u) << name;
    EXPECT_GT(fs::file_size(plots / (std::string(name) + ".svg")), 1000u) << name;
  }
  if (gnuplot.empty()) std::fprintf(stderr, "no gnuplot on PATH: PNG / SVG not checked\n");
  // x, mean, lo, hi per cap, sorted by x; the off-axis points are reference lines, not points.
  const std::string dat = slurp(plots / "cl-collision-vs-bandwidth.dat");
  EXPECT_NE(dat.find("0.5 0.3 0.1 0.5\n1 0.25 0.05 0.45\n"), std::string::npos) << dat;
  std::istringstream lines(dat);
  int points = 0;
  for (std::string line; std::getline(lines, line);) points += !line.empty() && line[0] != '#';
  EXPECT_EQ(points, 5) << dat;
  const std::string gp = slurp(plots / "cl-collision-vs-bandwidth.gp");
  EXPECT_NE(gp.find("using 1:2:3:4 with yerrorlines"), std::string::npos) << gp;
  EXPECT_NE(gp.find("expert (mean over the points) 0.05 [0.00, 0.15]"), std::string::npos) << gp;
  EXPECT_NE(gp.find("vehicle-only (policy-vehicle-only) 0.40 [0.20, 0.60]"), std::string::npos)
      << gp;
  EXPECT_NE(slurp(plots / "cl-score-vs-bandwidth.gp").find("expert (mean over the points) 0.90"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(plots / "l2-vs-bandwidth-weather.gp"));  // no open-loop plots
  const std::string md = slurp(dir_ / "report.md");
  EXPECT_NE(md.find("| bw2 | 2 | - | - | planner | 20 | 0.20 [0.05, 0.40] | 0.60 [0.40, 0.80] |"),
            std::string::npos)
      << md;
  EXPECT_EQ(md.find("The paper's figures"), std::string::npos);
}

// A cooperative-safety sweep: the vehicle's arm carries its safety layer in its name, the x axis
// is the object lists' delay, the vehicle camera's own safety layer is the off-axis reference.
TEST_F(ClosedLoopReportTest, SafetyArmsObjectListsAndTheirReference) {
  spec_.axes = {"delay_ms", "vehicle.safety"};
  in_.rows.clear();
  const double delay[] = {0, 1000, 2000};
  const Fig col[] = {{0.12, 0.06, 0.19}, {0.16, 0.09, 0.23}, {0.30, 0.21, 0.39}};
  for (int i = 0; i < 3; ++i) {
    const std::string id = "delay" + std::to_string(static_cast<int>(delay[i]));
    auto r = row(id, "vehicle-only+cooperative-safety", col[i], {0.5, 0.4, 0.6}, 0.0);
    r.axes = {{"delay_ms", id.substr(5)}};
    r.axis_numbers = {{"delay_ms", delay[i]}};
    r.metrics["cl.objects_used"] = 800;
    r.metrics["cl.objects_used_share"] = 1.0;
    r.metrics["cl.objects_age_ms_mean"] = delay[i];
    in_.rows.push_back(r);
  }
  auto ref = row("safety-vehicle", "vehicle-only+safety", {0.22, 0.14, 0.30}, {0.5, 0.4, 0.6}, 0);
  ref.axes = {{"vehicle.safety", "vehicle"}};
  ref.metrics["cl.objects_used"] = 0;
  in_.rows.push_back(ref);
  const std::string s = joined();
  EXPECT_NE(s.find("from 0.12 [0.06, 0.19] (delay0) to 0.30 [0.21, 0.39] (delay2000); disjoint "
                   "intervals (1 pair): delay0 0.12 [0.06, 0.19] vs delay2000 0.30 [0.21, 0.39]."),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("safety-vehicle (vehicle-only+safety): collision rate 0.22 [0.14, 0.30]"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("Plans made with an RSU object list (objects_used_share): 1.00 at 0 ms to 1.00 "
                   "at 2000 ms; the smallest delay_ms at which it is >= 0.9 is 0 ms (1.00)."),
            std::string::npos)
      << s;
  EXPECT_EQ(s.find("Plans made with an RSU frame"), std::string::npos) << s;  // none used one
  EXPECT_EQ(s.find("paired over the worlds"), std::string::npos) << s;        // no baseline given
  in_.paired_baseline = "delay0";
  put(in_.rows[1], "paired", "collision_rate", {0.04, -0.02, 0.10});
  put(in_.rows[2], "paired", "collision_rate", {0.18, 0.10, 0.26});
  put(in_.rows[3], "paired", "collision_rate", {0.10, 0.03, 0.17});
  EXPECT_NE(joined().find("Collision rate minus delay0's, paired over the worlds both played (95 % "
                          "bootstrap over episodes): delay1000 +0.040 [-0.020, +0.100]; delay2000 "
                          "+0.180 [+0.100, +0.260]; safety-vehicle +0.100 [+0.030, +0.170]; "
                          "excluding 0: delay2000, safety-vehicle."),
            std::string::npos)
      << joined();
  const auto out = seal::sweep::write_report(in_, dir_, "");
  const fs::path plots = dir_ / "plots";
  EXPECT_NE(slurp(dir_ / "report.md").find("| 1.00 | 2000 | +0.180 [+0.100, +0.260] | 0 |"),
            std::string::npos);
  const std::string gp = slurp(plots / "cl-collision-vs-delay_ms.gp");
  EXPECT_NE(gp.find("vehicle-only+safety (safety-vehicle) 0.22 [0.14, 0.30]"), std::string::npos)
      << gp;
  EXPECT_EQ(gp.find("(delay0)"), std::string::npos) << gp;  // on-axis points are not lines
  EXPECT_NE(slurp(plots / "cl-objects-used-vs-delay_ms.dat").find("0 1\n1000 1\n2000 1\n"),
            std::string::npos);
  const std::string md = slurp(dir_ / "report.md");
  EXPECT_NE(md.find("objects used share | objects age mean [ms] |"), std::string::npos) << md;
  EXPECT_NE(
      md.find("| delay1000 | 1000 | - | vehicle-only+cooperative-safety | 20 | 0.16 [0.09, "
              "0.23] | 0.50 [0.40, 0.60] | - [-, -] | 0.00 | - | 1.00 | 1000 | +0.040 [-0.020, "
              "+0.100] | 0 |"),
      std::string::npos)
      << md;
}

}  // namespace
