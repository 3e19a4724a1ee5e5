// Closed-loop metrics: the score by hand, episode metrics from results, the bootstrap's
// intervals and the paired differences, the CSV layout.
#include "seal/closedloop/evaluation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace {
using namespace seal::closedloop;

EpisodeMetrics clean(double ratio, double ttc, bool comfortable) {
  EpisodeMetrics m;
  m.progress_ratio = ratio;
  m.min_ttc = ttc;
  m.comfortable = comfortable;
  return m;
}

TEST(Score, MultipliersZeroIt) {
  EpisodeMetrics m = clean(1.0, 10.0, true);
  EXPECT_DOUBLE_EQ(closed_loop_score(m), 1.0);
  m.collided = true;
  EXPECT_DOUBLE_EQ(closed_loop_score(m), 0.0);
  m = clean(1.0, 10.0, true);
  m.red_lights = 1;
  EXPECT_DOUBLE_EQ(closed_loop_score(m), 0.0);
  EXPECT_DOUBLE_EQ(closed_loop_score(clean(0.19, 10.0, true)), 0.0);
}

TEST(Score, WeightedTermsByHand) {
  // (5 * 0.5 + 5 * 1 + 2 * 1) / 12
  EXPECT_DOUBLE_EQ(closed_loop_score(clean(0.5, 2.0, true)), 9.5 / 12.0);
  // progress capped at 1, TTC under 0.95 s, not comfortable: 5 / 12
  EXPECT_DOUBLE_EQ(closed_loop_score(clean(1.3, 0.5, false)), 5.0 / 12.0);
  // exactly at the bounds: both count
  EXPECT_DOUBLE_EQ(closed_loop_score(clean(0.2, 0.95, false)), (1.0 + 5.0) / 12.0);
}

TEST(EpisodeMetricsTest, FromResults) {
  seal::scenarios::WorldConfig w;
  w.hidden_hazard = true;
  EpisodeResult r, e;
  r.collided = true;
  r.seen_by_rsu = true;
  r.other_class = "Car";
  r.driven_time = 6.3;
  r.progress = 30;
  r.distance = 31;
  r.max_decel = 4.5;  // beyond 4.05: not comfortable
  e.progress = 60;
  const EpisodeMetrics m = episode_metrics(3, "planner", w, r, e);
  EXPECT_EQ(m.episode, 3);
  EXPECT_EQ(m.arm, "planner");
  EXPECT_EQ(m.layout, "4way");
  EXPECT_TRUE(m.hidden_hazard);
  EXPECT_EQ(m.seen_by, "rsu");
  EXPECT_DOUBLE_EQ(m.collision_time, 6.3);
  EXPECT_DOUBLE_EQ(m.progress_ratio, 0.5);
  EXPECT_FALSE(m.comfortable);
  EXPECT_DOUBLE_EQ(m.score, 0.0);
  // An expert that hardly moved: every arm's progress counts as full.
  e.progress = 0.5;
  r.collided = false;
  EXPECT_DOUBLE_EQ(episode_metrics(0, "x", w, r, e).progress_ratio, 1.0);
  EXPECT_EQ(episode_metrics(0, "x", w, r, e).seen_by, "");
}

TEST(Bootstrap, MeanAndIntervalOfKnownData) {
  const std::vector<double> v{0, 1, 0, 1, 0, 1, 0, 1};
  const Interval i = bootstrap_ratio(v, std::vector<double>(v.size(), 1.0), 4000, 7);
  EXPECT_DOUBLE_EQ(i.mean, 0.5);
  EXPECT_LT(i.lo, 0.5);
  EXPECT_GT(i.hi, 0.5);
  EXPECT_GE(i.lo, 0.0);
  EXPECT_LE(i.hi, 1.0);
  // A binomial mean of 8 draws: the 95 % interval is about +- 1.96 * sqrt(0.25 / 8) = +- 0.35.
  EXPECT_NEAR(i.hi - i.lo, 0.7, 0.15);
  // Deterministic for a seed; constant data give a point interval.
  const Interval j = bootstrap_ratio(v, std::vector<double>(v.size(), 1.0), 4000, 7);
  EXPECT_EQ(i.lo, j.lo);
  EXPECT_EQ(i.hi, j.hi);
  const Interval c = bootstrap_ratio({2, 2, 2}, {1, 1, 1}, 500, 1);
  EXPECT_DOUBLE_EQ(c.lo, 2.0);
  EXPECT_DOUBLE_EQ(c.hi, 2.0);
}

TEST(Bootstrap, RatioOfSums) {
  // 1 collision over 4 km: 0.25 per km (not the mean of per-episode ratios, 0.5 / 2 = 0.25 here
  // too, so use unequal distances: 1 / (1 + 3) = 0.25 against (1/1 + 0/3) / 2 = 0.5).
  const Interval i = bootstrap_ratio({1, 0}, {1, 3}, 1000, 3);
  EXPECT_DOUBLE_EQ(i.mean, 0.25);
  EXPECT_THROW((void)bootstrap_ratio({}, {}, 10, 1), std::invalid_argument);
  EXPECT_THROW((void)bootstrap_ratio({1}, {1, 2}, 10, 1), std::invalid_argument);
}

TEST(Summary, RatesAndCounts) {
  std::vector<EpisodeMetrics> e(4, clean(1.0, 10.0, true));
  for (int i = 0; i < 4; ++i) {
    e[i].episode = i;
    e[i].arm = "planner";
    e[i].distance = 500;
    e[i].plans = 10;
  }
  e[1].collided = true;
  e[1].other_class = "Pedestrian";
  e[1].seen_by = "vehicle";
  e[2].invalid_plans = 4;
  for (auto& m : e) m.score = closed_loop_score(m);
  const ArmSummary s = summarise(e, 1000, 1);
  EXPECT_EQ(s.episodes, 4);
  EXPECT_DOUBLE_EQ(s.collision_rate.mean, 0.25);
  EXPECT_DOUBLE_EQ(s.collisions_per_km.mean, 0.5);  // 1 over 2 km
  EXPECT_DOUBLE_EQ(s.score.mean, 0.75);
  EXPECT_DOUBLE_EQ(s.invalid_plans.mean, 0.1);  // 4 of 40
  EXPECT_EQ(s.collisions_by_class.at("Pedestrian"), 1);
  EXPECT_EQ(s.collisions_seen_by.at("vehicle"), 1);
  EXPECT_TRUE(std::isnan(s.l2_3s.mean));  // no open-loop ticks
}

TEST(Paired, DifferenceOverTheSameEpisodes) {
  std::vector<EpisodeMetrics> a(4, clean(1.0, 10.0, true)), b = a;
  for (int i = 0; i < 4; ++i) {
    a[i].episode = b[i].episode = i;
    a[i].arm = "vehicle-only";
    b[i].arm = "planner";
  }
  a[0].collided = a[1].collided = true;  // b avoids two of a's collisions
  b[3].collided = true;                  // and has one of its own
  for (auto& m : a) m.score = closed_loop_score(m);
  for (auto& m : b) m.score = closed_loop_score(m);
  const PairedDifference d = paired_difference(a, b, 1000, 1);
  EXPECT_EQ(d.a, "vehicle-only");
  EXPECT_EQ(d.b, "planner");
  EXPECT_DOUBLE_EQ(d.collision_rate.mean, -0.25);  // (-1 - 1 + 0 + 1) / 4
  EXPECT_DOUBLE_EQ(d.score.mean, 0.25);
  b[2].episode = 7;
  EXPECT_THROW((void)paired_difference(a, b, 10, 1), std::invalid_argument);
  b.pop_back();
  EXPECT_THROW((void)paired_difference(a, b, 10, 1), std::invalid_argument);
}

TEST(Csv, RowsHaveTheHeadersColumns) {
  auto count = [](const std::string& s) { return std::count(s.begin(), s.end(), ','); };
  EpisodeMetrics m = clean(1.0, std::numeric_limits<double>::infinity(), true);
  m.arm = "expert";
  EXPECT_EQ(count(episode_csv_row(m)), count(episode_csv_header()));
  EXPECT_NE(episode_csv_row(m).find(",inf,"), std::string::npos);
  EpisodeResult r;
  r.ticks.resize(3);
  const std::string rows = tick_csv_rows(2, "planner", r);
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 3);
  EXPECT_EQ(count(rows.substr(0, rows.find('\n'))), count(tick_csv_header()));
}

}  // namespace
