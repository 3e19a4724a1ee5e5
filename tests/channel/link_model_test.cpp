// Unit tests of every link-model stage against hand-computed sequences (scripted uniforms).
#include "seal/channel/link_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sc = seal::channel;
using sc::Nanos;

namespace {

constexpr Nanos kMs = 1'000'000;

sc::Link scripted_link(sc::LinkProfile p, std::vector<double> draws) {
  return sc::Link(std::move(p), std::make_unique<sc::ScriptedUniform>(std::move(draws)));
}

// 8 Mbit/s = 1 byte/us; no overhead, so serialisation time is bytes * 1 us.
sc::LinkProfile rate_8mbps() {
  sc::LinkProfile p;
  p.name = "t";
  p.rate.rate_bps = 8e6;
  p.rate.overhead_bytes = 0;
  return p;
}

}  // namespace

TEST(WireSize, OverheadPerFrame) {
  sc::RateConfig r;
  EXPECT_EQ(sc::wire_size(r, 1000).frames, 1u);
  EXPECT_EQ(sc::wire_size(r, 1000).wire_bytes, 1028u);
  r.mtu_bytes = 1472;
  EXPECT_EQ(sc::wire_size(r, 1472).frames, 1u);
  EXPECT_EQ(sc::wire_size(r, 3000).frames, 3u);
  EXPECT_EQ(sc::wire_size(r, 3000).wire_bytes, 3000u + 3 * 28);
}

TEST(RateQueue, SerialisesBackToBack) {
  sc::RateQueue q(8e6, 0, 0, 0);
  auto a = q.offer(0, 1000);
  auto b = q.offer(0, 500);
  auto c = q.offer(3 * kMs, 1000);
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(a->start_ns, 0);
  EXPECT_EQ(a->finish_ns, 1 * kMs);
  EXPECT_EQ(b->start_ns, 1 * kMs);
  EXPECT_EQ(b->finish_ns, 1500'000);
  EXPECT_EQ(c->start_ns, 3 * kMs);  // link idle again
  EXPECT_EQ(c->finish_ns, 4 * kMs);
}

TEST(RateQueue, DropTailByPacketsAndBytes) {
  sc::RateQueue qp(8e6, 0, 0, 2);
  EXPECT_TRUE(qp.offer(0, 100));
  EXPECT_TRUE(qp.offer(0, 100));
  EXPECT_FALSE(qp.offer(0, 100));       // third in the FIFO
  EXPECT_TRUE(qp.offer(100'000, 100));  // first finished at 100 us
  sc::RateQueue qb(8e6, 0, 1500, 0);
  EXPECT_TRUE(qb.offer(0, 1000));
  EXPECT_FALSE(qb.offer(0, 600));  // 1600 > 1500
  EXPECT_TRUE(qb.offer(0, 500));   // exactly 1500
  EXPECT_EQ(qb.backlog_bytes(0), 1500u);
  EXPECT_EQ(qb.backlog_bytes(1 * kMs), 500u);
  EXPECT_EQ(qb.backlog_packets(1500'000), 0u);
}

TEST(RateQueue, PacketLimitCountsLinkFrames) {
  // queue_packets = 4 frames: a 3-frame datagram fits, a 2-frame one then does not, a 1-frame one
  // fills the FIFO exactly (txqueuelen counts the IP fragments of a large UDP datagram).
  sc::RateQueue q(8e6, 0, 0, 4);
  EXPECT_TRUE(q.offer(0, 3000, 3));
  EXPECT_FALSE(q.offer(0, 1000, 2));
  EXPECT_TRUE(q.offer(0, 1000, 1));
  EXPECT_EQ(q.backlog_packets(0), 4u);
  EXPECT_EQ(q.backlog_packets(3 * kMs), 1u);  // the 3-frame datagram finished at 3 ms
  // Through a Link: a 64 KiB datagram is 45 frames at mtu 1472 and cannot enter a 10-frame FIFO,
  // while 1472-byte datagrams queue up to 10.
  sc::LinkProfile p;
  p.name = "frames";
  p.rate.rate_bps = 1e6;
  p.rate.mtu_bytes = 1472;
  p.rate.queue_packets = 10;
  sc::Link link(p, std::make_unique<sc::SeededUniform>(1));
  EXPECT_FALSE(link.offer(0, 65536).delivered);
  EXPECT_EQ(link.offer(0, 65536).cause, sc::DropCause::kQueueFull);
  int admitted = 0;
  for (int i = 0; i < 12; ++i) admitted += link.offer(0, 1472).delivered ? 1 : 0;
  EXPECT_EQ(admitted, 10);
}

TEST(RateQueue, TokenBucketBurst) {
  sc::RateQueue q(8e6, 2000, 0, 0);
  auto a = q.offer(0, 1500);         // 2000 tokens: instant, 500 left
  auto b = q.offer(0, 1000);         // needs 500 more: 500 us
  auto c = q.offer(10 * kMs, 1500);  // bucket refilled to 2000
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(a->finish_ns, 0);
  EXPECT_EQ(b->finish_ns, 500'000);
  EXPECT_EQ(c->finish_ns, 10 * kMs);
}

TEST(RateQueue, UnlimitedRateIsInstant) {
  sc::RateQueue q(0, 0, 0, 0);
  auto a = q.offer(5, 1'000'000);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->finish_ns, 5);
}

TEST(DelaySampler, DistributionsByHand) {
  sc::DelayConfig c;
  c.delay_ms = 10;
  c.jitter_ms = 2;
  c.distribution = sc::DelayDistribution::kUniform;
  EXPECT_DOUBLE_EQ(sc::DelaySampler(c).delay_ms_at(0.25), 9.0);
  c.distribution = sc::DelayDistribution::kNormal;
  EXPECT_NEAR(sc::DelaySampler(c).delay_ms_at(0.975), 10 + 2 * 1.959963984540054, 1e-9);
  c.distribution = sc::DelayDistribution::kPareto;  // u = 7/8: x = 2, z = 0.5 / (sqrt(3)/2)
  EXPECT_NEAR(sc::DelaySampler(c).delay_ms_at(0.875), 10 + 2 * (0.5 / (std::sqrt(3.0) / 2)), 1e-9);
  c.distribution = sc::DelayDistribution::kParetoNormal;  // increasing in u
  EXPECT_LT(sc::DelaySampler(c).delay_ms_at(0.3), sc::DelaySampler(c).delay_ms_at(0.7));
  c.distribution = sc::DelayDistribution::kGamma;  // MOSAIC: min 50, expected 150
  c.delay_ms = 50;
  c.expected_ms = 150;
  // u = F(2) for Gamma(2, 1): G = 2, delay = 50 + 100 * 2 / 2 = 150.
  EXPECT_NEAR(sc::DelaySampler(c).delay_ms_at(1.0 - 3.0 * std::exp(-2.0)), 150.0, 1e-8);
  EXPECT_NEAR(sc::DelaySampler(c).delay_ms_at(0.0), 50.0, 1e-12);
}

TEST(DelaySampler, ParetoNormalIsStandardised) {
  sc::DelayConfig c;
  c.delay_ms = 0;
  c.jitter_ms = 1;
  c.distribution = sc::DelayDistribution::kParetoNormal;
  sc::DelaySampler s(c);
  // Raw (unclamped) moments of z over a fine u grid: mean ~ 0, sd = 1 by construction.
  double s1 = 0, s2 = 0;
  constexpr int kN = 100000;
  for (int i = 0; i < kN; ++i) {
    const double u = (i + 0.5) / kN;
    // delay 0 clamps negatives; shift to keep them: evaluate with a large delay instead.
    sc::DelayConfig shifted = c;
    shifted.delay_ms = 100;
    const double z = sc::DelaySampler(shifted).delay_ms_at(u) - 100;
    s1 += z;
    s2 += z * z;
  }
  EXPECT_NEAR(s1 / kN, 0.0, 0.01);
  EXPECT_NEAR(std::sqrt(s2 / kN - (s1 / kN) * (s1 / kN)), 1.0, 0.01);
  EXPECT_GE(s.delay_ms_at(0.001), 0.0);  // clamped at 0
}

TEST(DelaySampler, CorrelationAndSpeedPenalty) {
  sc::DelayConfig c;
  c.delay_ms = 10;
  c.jitter_ms = 2;
  c.correlation = 0.5;
  sc::DelaySampler s(c);
  sc::ScriptedUniform u({0.2, 0.6});
  EXPECT_EQ(s.sample(u), std::llround((10 + 2 * (2 * 0.2 - 1)) * 1e6));  // 8.8 ms
  EXPECT_EQ(s.sample(u), std::llround((10 + 2 * (2 * 0.4 - 1)) * 1e6));  // u' = 0.4: 9.6 ms
  sc::DelayConfig k;
  k.delay_ms = 100;
  k.speed_penalty = true;
  sc::DelaySampler sp(k);
  sc::ScriptedUniform none({});
  // 20 m/s = 72 km/h: 1 - 9.258e-4 * 72 + 7.357e-5 * 72^2 = 1.31473...
  const double pen = 1 - 9.258e-4 * 72 + 7.357e-5 * 72 * 72;
  EXPECT_EQ(sp.sample(none, 20.0), std::llround(100 * pen * 1e6));
  EXPECT_EQ(sp.sample(none, 1.0), 100 * kMs);   // penalty < 1 is limited to 1
  EXPECT_EQ(sp.sample(none, -1.0), 100 * kMs);  // speed unknown
}

TEST(LossProcess, BernoulliSequence) {
  sc::LossConfig c;
  c.model = sc::LossModel::kBernoulli;
  c.probability = 0.3;
  sc::LossProcess l(c);
  sc::ScriptedUniform u({0.1, 0.5, 0.29999, 0.3});
  EXPECT_TRUE(l.lost(u));
  EXPECT_FALSE(l.lost(u));
  EXPECT_TRUE(l.lost(u));
  EXPECT_FALSE(l.lost(u));
}

TEST(LossProcess, GilbertElliottNetemOrder) {
  sc::LossConfig c;
  c.model = sc::LossModel::kGilbertElliott;
  c.p = 0.1;
  c.r = 0.4;
  c.loss_bad = 1.0;
  c.loss_good = 0.0;
  sc::LossProcess l(c);
  // (transition, loss) pairs; loss uses the state before the transition, as netem does.
  sc::ScriptedUniform u({0.05, 0.5, 0.9, 0.99, 0.3, 0.2, 0.5, 0.0});
  EXPECT_FALSE(l.lost(u));  // good -> bad, judged as good
  EXPECT_EQ(l.state(), 2);
  EXPECT_TRUE(l.lost(u));  // stays bad, lost
  EXPECT_TRUE(l.lost(u));  // bad -> good, judged as bad
  EXPECT_EQ(l.state(), 1);
  EXPECT_FALSE(l.lost(u));                       // good
  EXPECT_NEAR(l.stationary_loss(), 0.2, 1e-12);  // pi_bad = 0.1 / 0.5
}

TEST(LossProcess, Markov4NetemTransitions) {
  sc::LossConfig c;
  c.model = sc::LossModel::kMarkov4;
  c.p13 = 0.1;
  c.p31 = 0.5;
  c.p32 = 0.2;
  c.p23 = 0.3;
  c.p14 = 0.05;
  sc::LossProcess l(c);
  sc::ScriptedUniform u({0.03, 0.99, 0.1, 0.1, 0.2, 0.9, 0.5, 0.5});
  EXPECT_TRUE(l.lost(u));  // 1 -> 4 (u < p14)
  EXPECT_EQ(l.state(), 4);
  EXPECT_FALSE(l.lost(u));  // 4 -> 1 always
  EXPECT_TRUE(l.lost(u));   // 1 -> 3 (p14 <= u < p14 + p13)
  EXPECT_EQ(l.state(), 3);
  EXPECT_FALSE(l.lost(u));  // 3 -> 2 (u < p32)
  EXPECT_TRUE(l.lost(u));   // 2 -> 3 (u < p23)
  EXPECT_TRUE(l.lost(u));   // 3 stays (u >= p32 + p31)
  EXPECT_FALSE(l.lost(u));  // 3 -> 1 (p32 <= u < p32 + p31)
  EXPECT_FALSE(l.lost(u));  // 1 stays (u >= p13 + p14)
  EXPECT_EQ(l.state(), 1);
}

TEST(LossProcess, StationaryLossMatchesLongRun) {
  for (const auto model : {sc::LossModel::kGilbertElliott, sc::LossModel::kMarkov4}) {
    sc::LossConfig c;
    c.model = model;
    c.p = 0.02, c.r = 0.25, c.loss_bad = 0.7, c.loss_good = 0.01;
    c.p13 = 0.03, c.p31 = 0.4, c.p32 = 0.1, c.p23 = 0.2, c.p14 = 0.01;
    sc::LossProcess l(c);
    sc::SeededUniform u(3);
    int lost = 0;
    constexpr int kN = 400000;
    for (int i = 0; i < kN; ++i) lost += l.lost(u) ? 1 : 0;
    EXPECT_NEAR(static_cast<double>(lost) / kN, l.stationary_loss(), 0.006) << sc::to_string(model);
  }
}

TEST(PrrCurve, InterpolatesAndClamps) {
  sc::PrrCurve c{{{0, 1.0}, {100, 0.9}, {300, 0.5}}};
  EXPECT_DOUBLE_EQ(sc::prr_at(c, -5), 1.0);
  EXPECT_DOUBLE_EQ(sc::prr_at(c, 50), 0.95);
  EXPECT_DOUBLE_EQ(sc::prr_at(c, 200), 0.7);
  EXPECT_DOUBLE_EQ(sc::prr_at(c, 1000), 0.5);
  EXPECT_DOUBLE_EQ(sc::prr_at(sc::PrrCurve{}, 1000), 1.0);
}

TEST(Link, RateLossAndDelayInDrawOrder) {
  auto p = rate_8mbps();
  p.delay.delay_ms = 10;
  p.delay.jitter_ms = 2;
  p.loss.model = sc::LossModel::kBernoulli;
  p.loss.probability = 0.2;
  // d1: loss 0.5 (kept), delay 0.75 -> 11 ms. d2: loss 0.1 (lost). d3: loss 0.9, delay 0 -> 8 ms.
  auto link = scripted_link(p, {0.5, 0.75, 0.1, 0.9, 0.0});
  auto v1 = link.offer(0, 1000);
  auto v2 = link.offer(0, 1000);
  auto v3 = link.offer(0, 500);
  ASSERT_TRUE(v1.delivered);
  EXPECT_EQ(v1.deliveries[0].at_ns, 1 * kMs + 11 * kMs);
  EXPECT_EQ(v1.deliveries[0].queue_ns, 0);
  ASSERT_FALSE(v2.delivered);
  EXPECT_EQ(v2.cause, sc::DropCause::kLoss);
  ASSERT_TRUE(v3.delivered);  // the lost datagram still used 1..2 ms of air time
  EXPECT_EQ(v3.deliveries[0].queue_ns, 2 * kMs);
  EXPECT_EQ(v3.deliveries[0].at_ns, 2500'000 + 8 * kMs);  // overtakes d1
  const auto& c = link.counters();
  EXPECT_EQ(c.offered_datagrams, 3u);
  EXPECT_EQ(c.dropped_datagrams[static_cast<std::size_t>(sc::DropCause::kLoss)], 1u);
  EXPECT_EQ(c.queue_delay.count(), 2u);
}

TEST(Link, MtuFramesAreLostIndividuallyAndRetried) {
  auto p = rate_8mbps();
  p.rate.rate_bps = 0;
  p.rate.mtu_bytes = 1000;
  p.rate.overhead_bytes = 10;
  p.loss.model = sc::LossModel::kBernoulli;
  p.loss.probability = 0.3;
  auto link = scripted_link(p, {0.5, 0.6, 0.1});  // frame 3 of 3 lost
  auto v = link.offer(0, 2500);
  EXPECT_FALSE(v.delivered);
  EXPECT_EQ(v.wire_bytes, 2530u);
  p.loss.max_retries = 1;
  p.delay.delay_ms = 5;  // constant: no draws
  // frame 1 ok, frame 2 lost then ok on retry, frame 3 ok: one retry -> 2 x 5 ms.
  auto retry = scripted_link(p, {0.5, 0.1, 0.7, 0.4});
  auto r = retry.offer(0, 2500);
  ASSERT_TRUE(r.delivered);
  EXPECT_EQ(r.deliveries[0].at_ns, 10 * kMs);
  EXPECT_EQ(retry.counters().retried_frames, 1u);
}

TEST(Link, DistancePrr) {
  sc::LinkProfile p;
  p.name = "prr";
  p.prr.points = {{0, 1.0}, {100, 0.5}};
  auto link = scripted_link(p, {0.8, 0.7});
  sc::LinkInputs at50{50.0, -1.0};  // PRR 0.75
  auto a = link.offer(0, 100, at50);
  auto b = link.offer(0, 100, at50);
  EXPECT_FALSE(a.delivered);
  EXPECT_EQ(a.cause, sc::DropCause::kDistance);
  EXPECT_TRUE(b.delivered);
}

TEST(Link, DuplicateAndCorrupt) {
  sc::LinkProfile p;
  p.name = "dup";
  p.duplicate.probability = 0.5;
  p.corrupt.probability = 0.5;
  p.delay.delay_ms = 10;
  p.delay.jitter_ms = 2;
  // dup 0.4 (yes), corrupt 0.3 (yes), bit 0.5 -> 4000 of 8000, delay 0.5 -> 10 ms,
  // duplicate's delay 0.25 -> 9 ms.
  auto link = scripted_link(p, {0.4, 0.3, 0.5, 0.5, 0.25});
  auto v = link.offer(0, 1000);
  ASSERT_TRUE(v.delivered);
  ASSERT_EQ(v.count, 2u);
  EXPECT_TRUE(v.deliveries[0].corrupt);
  EXPECT_EQ(v.deliveries[0].corrupt_bit, 4000u);
  EXPECT_EQ(v.deliveries[0].at_ns, 10 * kMs);
  EXPECT_TRUE(v.deliveries[1].duplicate);
  EXPECT_FALSE(v.deliveries[1].corrupt);
  EXPECT_EQ(v.deliveries[1].at_ns, 9 * kMs);
  EXPECT_EQ(link.counters().duplicated, 1u);
  EXPECT_EQ(link.counters().corrupted, 1u);
}

TEST(Link, ReorderNetemGap) {
  sc::LinkProfile p;
  p.name = "reorder";
  p.delay.delay_ms = 10;  // constant: no delay draws
  p.reorder.probability = 0.5;
  p.reorder.gap = 3;
  // d1, d2: counter < gap - 1, delayed without a draw. d3: draw 0.4 < 0.5 -> sent at once,
  // counter reset. d4, d5 delayed; d6: draw 0.7 -> delayed.
  auto link = scripted_link(p, {0.4, 0.7});
  std::vector<Nanos> at;
  for (int i = 0; i < 6; ++i) at.push_back(link.offer(i, 100).deliveries[0].at_ns);
  EXPECT_EQ(at, (std::vector<Nanos>{10 * kMs, 10 * kMs + 1, 2, 10 * kMs + 3, 10 * kMs + 4,
                                    10 * kMs + 5}));
  EXPECT_EQ(link.counters().reordered, 1u);
}

TEST(Link, SharedMediumSerialisesAcrossLinks) {
  sc::MediumConfig m{"air", 8e6, 0};
  auto medium = std::make_shared<sc::SharedMedium>(m);
  sc::LinkProfile p;
  p.name = "v";
  p.rate.overhead_bytes = 0;
  p.medium = m;
  sc::Link a(p, std::make_unique<sc::ScriptedUniform>(std::vector<double>{}), medium);
  sc::Link b(p, std::make_unique<sc::ScriptedUniform>(std::vector<double>{}), medium);
  EXPECT_EQ(a.offer(0, 1000).deliveries[0].at_ns, 1 * kMs);
  auto vb = b.offer(0, 1000);
  EXPECT_EQ(vb.deliveries[0].at_ns, 2 * kMs);
  EXPECT_EQ(vb.deliveries[0].queue_ns, 1 * kMs);
  sc::MediumConfig small{"air2", 8e6, 1500};
  auto m2 = std::make_shared<sc::SharedMedium>(small);
  p.medium = small;
  sc::Link c(p, std::make_unique<sc::ScriptedUniform>(std::vector<double>{}), m2);
  sc::Link d(p, std::make_unique<sc::ScriptedUniform>(std::vector<double>{}), m2);
  EXPECT_TRUE(c.offer(0, 1000).delivered);
  auto vd = d.offer(0, 1000);
  EXPECT_FALSE(vd.delivered);
  EXPECT_EQ(vd.cause, sc::DropCause::kMediumFull);
}

TEST(Link, IdealDrawsNothing) {
  auto link = scripted_link(sc::LinkProfile{}, {});
  auto v = link.offer(123, 60000);
  ASSERT_TRUE(v.delivered);
  EXPECT_EQ(v.deliveries[0].at_ns, 123);
  EXPECT_TRUE(link.is_ideal());
}

TEST(Link, SameSeedSameSequence) {
  sc::LinkProfile p;
  p.name = "mix";
  p.rate.rate_bps = 5e6;
  p.rate.queue_bytes = 20000;
  p.delay.delay_ms = 20;
  p.delay.jitter_ms = 5;
  p.delay.distribution = sc::DelayDistribution::kParetoNormal;
  p.delay.correlation = 0.3;
  p.loss.model = sc::LossModel::kGilbertElliott;
  p.loss.p = 0.05;
  p.loss.r = 0.3;
  p.duplicate.probability = 0.01;
  p.reorder.probability = 0.05;
  auto run = [&](std::uint64_t seed) {
    sc::Link l(p, std::make_unique<sc::SeededUniform>(seed));
    std::vector<Nanos> out;
    for (int i = 0; i < 2000; ++i) {
      auto v = l.offer(static_cast<Nanos>(i) * 300'000, 1200);
      out.push_back(v.delivered ? v.deliveries[0].at_ns : -static_cast<Nanos>(v.cause) - 1);
    }
    return out;
  };
  EXPECT_EQ(run(11), run(11));
  EXPECT_NE(run(11), run(12));
}

TEST(Link, RejectsInvalidProfile) {
  sc::LinkProfile p;
  p.rate.rate_bps = -1;
  EXPECT_THROW(sc::Link(p, std::make_unique<sc::SeededUniform>(1)), sc::ProfileError);
}

namespace {

// A partition [1 s, 2 s): datagrams inside it are dropped as `outage` before any draw (the
// scripted source has none to give), outside it (and before the scenario clock is known) they
// pass.
TEST(LinkOutage, DropsOnlyInsideTheWindowOnceTheClockIsKnown) {
  sc::LinkProfile p;
  p.name = "partition";
  p.outages = {{1.0, 2.0}};
  ASSERT_FALSE(p.is_ideal());
  sc::Link link = scripted_link(p, {});
  auto at = [](double s) {
    sc::LinkInputs in;
    in.scenario_s = s;
    return in;
  };
  EXPECT_TRUE(link.offer(0, 100, sc::LinkInputs{}).delivered);  // clock not known yet
  EXPECT_TRUE(link.offer(0, 100, at(0.999)).delivered);
  const auto v = link.offer(0, 100, at(1.0));
  EXPECT_FALSE(v.delivered);
  EXPECT_EQ(v.cause, sc::DropCause::kOutage);
  EXPECT_FALSE(link.offer(0, 100, at(1.999)).delivered);
  EXPECT_TRUE(link.offer(0, 100, at(2.0)).delivered);
  EXPECT_EQ(link.counters().dropped_datagrams[static_cast<std::size_t>(sc::DropCause::kOutage)],
            2u);
}

}  // namespace
