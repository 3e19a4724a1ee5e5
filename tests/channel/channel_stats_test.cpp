// Unit tests: histogram quantiles and the JSON shape of ChannelStats.
#include "seal/channel/channel_stats.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace sc = seal::channel;

TEST(Histogram, EmptyIsZero) {
  sc::Histogram h;
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.quantile_ns(0.5), 0.0);
}

TEST(Histogram, QuantilesWithinBucketWidth) {
  sc::Histogram h;
  // 1..1000 ms uniformly: p50 = 500 ms, p95 = 950 ms, p99 = 990 ms.
  for (int ms = 1; ms <= 1000; ++ms) h.record(static_cast<std::int64_t>(ms) * 1'000'000);
  EXPECT_EQ(h.count(), 1000u);
  EXPECT_NEAR(h.mean_ns(), 500.5e6, 1.0);
  EXPECT_EQ(h.max_ns(), 1'000'000'000);
  EXPECT_NEAR(h.quantile_ns(0.50), 500e6, 500e6 * 0.0625);
  EXPECT_NEAR(h.quantile_ns(0.95), 950e6, 950e6 * 0.0625);
  EXPECT_NEAR(h.quantile_ns(0.99), 990e6, 990e6 * 0.0625);
  EXPECT_LE(h.quantile_ns(1.0), 1e9);
}

TEST(Histogram, SubMicrosecondAndMerge) {
  sc::Histogram a, b;
  a.record(0);
  a.record(500);
  b.record(-5);  // clamped to 0
  b.record(2'000'000);
  a.merge(b);
  EXPECT_EQ(a.count(), 4u);
  EXPECT_EQ(a.max_ns(), 2'000'000);
  EXPECT_LE(a.quantile_ns(0.5), 1000.0);
}

TEST(ChannelStats, JsonHasEveryCause) {
  sc::ChannelStats s;
  sc::LinkStatsSnapshot l;
  l.link = "x egress default";
  l.profile = "dsrc-6mbps";
  l.counters.offered_datagrams = 10;
  l.counters.delivered_datagrams = 7;
  l.counters.dropped_datagrams[static_cast<std::size_t>(sc::DropCause::kLoss)] = 2;
  l.counters.dropped_datagrams[static_cast<std::size_t>(sc::DropCause::kQueueFull)] = 1;
  l.counters.total_delay.record(3'000'000);
  s.links.push_back(l);
  EXPECT_EQ(l.counters.dropped_total(), 3u);
  const auto j = nlohmann::json::parse(s.to_json());
  const auto& link = j.at("links").at(0);
  EXPECT_EQ(link.at("profile"), "dsrc-6mbps");
  EXPECT_EQ(link.at("offered").at("datagrams"), 10);
  for (const char* cause :
       {"queue_full", "medium_full", "loss", "distance", "shutdown", "outage"}) {
    EXPECT_TRUE(link.at("dropped").contains(cause)) << cause;
  }
  EXPECT_EQ(link.at("dropped").at("loss").at("datagrams"), 2);
  EXPECT_NEAR(link.at("total_delay_ms").at("max").get<double>(), 3.0, 1e-9);
}
