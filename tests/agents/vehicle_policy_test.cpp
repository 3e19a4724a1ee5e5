// The vehicle agent's decisions on hand-made inputs, without DDS or a model: which
// infrastructure data a tick uses (staleness policy), the fallback policy, plan validation.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

#include "seal/agents/infra_inbox.hpp"
#include "seal/agents/plan_fallback.hpp"
#include "seal/agents/tick_planner.hpp"
#include "seal/idl/integrity.hpp"
#include "seal/idl/time.hpp"

namespace {

using seal::agents::InfraInbox;
using seal::agents::InfraRule;
using seal::agents::PlanFallback;

constexpr std::int64_t kMs = 1'000'000;

// A clock that advances 1 ms on every reading and never sleeps.
class StepClock final : public seal::agents::Clock {
 public:
  [[nodiscard]] std::int64_t now_ns() const override { return now_ += kMs; }
  void sleep_until_ns(std::int64_t wall_ns) const override {
    now_ = std::max(now_.load(), wall_ns);
  }

 private:
  mutable std::atomic<std::int64_t> now_{0};
};

seal::idl::CameraFrame frame(std::uint32_t k, std::int64_t capture_ns, std::size_t bytes = 10) {
  seal::idl::CameraFrame f;
  f.header().stamp(seal::idl::to_time(capture_ns));
  f.frame_index(k);
  f.encoding("jpeg");
  f.data(std::vector<std::uint8_t>(bytes, 0));
  seal::idl::seal(f);
  return f;
}

seal::idl::SceneDescriptor descriptor(std::uint32_t k, std::int64_t capture_ns, int label) {
  seal::idl::SceneDescriptor d;
  d.header().stamp(seal::idl::to_time(capture_ns));
  d.frame_index(k);
  d.scenario_label(static_cast<std::uint8_t>(label));
  seal::idl::seal(d);
  return d;
}

seal::idl::VisualTokens tokens(std::uint32_t k, std::int64_t capture_ns) {
  seal::idl::VisualTokens t;
  t.header().stamp(seal::idl::to_time(capture_ns));
  t.frame_index(k);
  t.data(std::vector<std::uint8_t>(8, 1));
  seal::idl::seal(t);
  return t;
}

InfraRule image_rule(double staleness_ms = 500.0) {
  InfraRule r;
  r.wants_image = true;
  r.staleness_ns = staleness_ms * 1e6;
  return r;
}

const std::atomic<bool> kRunning{false};

TEST(InfraSelection, NewestFrameNotAfterTheTickAndFresh) {
  InfraInbox inbox;
  const StepClock clock;
  // Ticks every 500 ms; frames captured 20 ms after their tick.
  for (std::uint32_t k = 0; k < 4; ++k) inbox.add_frame(frame(k, k * 500 * kMs + 20 * kMs), 0);
  const auto rule = image_rule();
  // Tick 2: frame 3 is newer than the tick and never used; frame 2 is fresh.
  auto c = inbox.choose(2, 1000 * kMs, rule, std::nullopt, clock, kRunning);
  ASSERT_TRUE(c.frame);
  EXPECT_EQ(c.frame->sample.frame_index(), 2u);
  EXPECT_EQ(c.index(rule), 2);
  ASSERT_NE(c.counted(rule), nullptr);
  EXPECT_EQ(c.counted(rule)->capture_ns, 1020 * kMs);
  // Tick 6 (3 s): the newest frame (3, captured at 1.52 s) is 1.48 s old: stale, and an older
  // frame is never taken instead.
  c = inbox.choose(6, 3000 * kMs, rule, std::nullopt, clock, kRunning);
  EXPECT_FALSE(c.frame);
  EXPECT_EQ(c.counted(rule), nullptr);
  EXPECT_EQ(c.index(rule), -1);
  // The same with a 2 s staleness budget: frame 3.
  c = inbox.choose(6, 3000 * kMs, image_rule(2000), std::nullopt, clock, kRunning);
  ASSERT_TRUE(c.frame);
  EXPECT_EQ(c.frame->sample.frame_index(), 3u);
}

TEST(InfraSelection, DescriptorOfTheChosenFrameElseNewestFresh) {
  InfraInbox inbox;
  const StepClock clock;
  const auto rule = image_rule();
  inbox.add_frame(frame(1, 500 * kMs), 0);
  inbox.add_descriptor(descriptor(1, 500 * kMs, 1), 0);
  inbox.add_descriptor(descriptor(2, 1000 * kMs, 2), 0);
  // Frame 2 missing: tick 2 uses frame 1 and frame 1's descriptor, not the newer one.
  auto c = inbox.choose(2, 1000 * kMs, rule, std::nullopt, clock, kRunning);
  ASSERT_TRUE(c.frame && c.descriptor);
  EXPECT_EQ(c.frame->sample.frame_index(), 1u);
  EXPECT_EQ(c.descriptor->sample.frame_index(), 1u);
  EXPECT_EQ(c.descriptor->sample.scenario_label(), 1);
  // No fresh frame at tick 3 (staleness 100 ms): the newest fresh descriptor, yet nothing counted.
  c = inbox.choose(3, 1050 * kMs, image_rule(100), std::nullopt, clock, kRunning);
  EXPECT_FALSE(c.frame);
  ASSERT_TRUE(c.descriptor);
  EXPECT_EQ(c.descriptor->sample.frame_index(), 2u);
  EXPECT_EQ(c.counted(image_rule(100)), nullptr);
}

TEST(InfraSelection, DescriptorOnlyAndTokenEncodings) {
  InfraInbox inbox;
  const StepClock clock;
  InfraRule desc_only;
  desc_only.staleness_ns = 500e6;
  inbox.add_descriptor(descriptor(0, 0, 2), 0);
  auto c = inbox.choose(0, 10 * kMs, desc_only, std::nullopt, clock, kRunning);
  ASSERT_TRUE(c.descriptor);
  EXPECT_EQ(c.counted(desc_only), &*c.descriptor);  // the descriptor's age counts
  EXPECT_EQ(c.index(desc_only), 0);

  InfraRule token_rule = desc_only;
  token_rule.wants_tokens = true;
  inbox.add_tokens(tokens(0, 0), 0);
  c = inbox.choose(0, 10 * kMs, token_rule, std::nullopt, clock, kRunning);
  ASSERT_TRUE(c.tokens);
  EXPECT_FALSE(c.frame);
  EXPECT_EQ(c.counted(token_rule), &*c.tokens);

  InfraRule off = token_rule;
  off.use_infra = false;  // vehicle-only, no RSU or encoding none
  c = inbox.choose(0, 10 * kMs, off, std::nullopt, clock, kRunning);
  EXPECT_FALSE(c.tokens || c.frame || c.descriptor);
}

TEST(InfraSelection, RuleFollowsTheScenario) {
  seal::agents::ScenarioConfig c;
  c.rsu.encoding = seal::agents::RsuEncoding::kTokensInt8;
  c.vehicle.staleness_ms = 250;
  auto r = InfraRule::from(c);
  EXPECT_TRUE(r.use_infra && r.wants_tokens && !r.wants_image);
  EXPECT_DOUBLE_EQ(r.staleness_ns, 250e6);
  c.rsu.encoding = seal::agents::RsuEncoding::kDescriptorOnly;
  r = InfraRule::from(c);
  EXPECT_FALSE(r.wants_tokens || r.wants_image);
  c.rsu.encoding = seal::agents::RsuEncoding::kPng;
  c.vehicle.policy = seal::agents::StalenessPolicy::kVehicleOnly;
  r = InfraRule::from(c);
  EXPECT_TRUE(r.wants_image);
  EXPECT_FALSE(r.use_infra);
  c.vehicle.policy = seal::agents::StalenessPolicy::kNewest;
  c.rsu.enabled = false;
  EXPECT_FALSE(InfraRule::from(c).use_infra);
}

// What a tick chose, as the vehicle records it for seal-replan (ticks.jsonl), and back.
TEST(TickDecisionTest, NamesTheChosenSamplesAndRoundTripsThroughJson) {
  InfraInbox inbox;
  const StepClock clock;
  inbox.add_frame(frame(1, 500 * kMs), 0);
  inbox.add_descriptor(descriptor(1, 500 * kMs, 1), 0);
  inbox.add_tokens(tokens(2, 1000 * kMs), 0);
  const auto c = inbox.choose(2, 1000 * kMs, image_rule(), std::nullopt, clock, kRunning);
  const auto d = seal::agents::decision_of(2, 1000 * kMs, 77, c);
  ASSERT_TRUE(d.sample && d.descriptor);
  EXPECT_EQ(d.sample->topic, "/seal/infra/camera");
  EXPECT_EQ(d.sample->frame_index, 1u);
  EXPECT_EQ(d.sample->capture_ns, 500 * kMs);
  EXPECT_EQ(d.descriptor->topic, "/seal/infra/descriptor");
  const std::string line = seal::agents::decision_json(d);
  EXPECT_EQ(
      line,
      "{\"cpm\":null,\"decision_wall_ns\":77,\"descriptor\":{\"capture_ns\":500000000,\"frame_"
      "index\":1,"
      "\"topic\":\"/seal/infra/descriptor\"},\"sample\":{\"capture_ns\":500000000,"
      "\"frame_index\":1,\"topic\":\"/seal/infra/camera\"},\"tick\":2,\"tick_ns\":1000000000}\n");
  const auto back = seal::agents::parse_decision(line);
  EXPECT_EQ(back.tick, 2u);
  EXPECT_EQ(back.tick_ns, 1000 * kMs);
  EXPECT_EQ(back.decision_wall_ns, 77);
  ASSERT_TRUE(back.sample && back.descriptor);
  EXPECT_EQ(back.sample->topic, "/seal/infra/camera");
  EXPECT_EQ(back.descriptor->capture_ns, 500 * kMs);
  // Token encodings name the tokens topic; nothing chosen is null.
  InfraRule token_rule;
  token_rule.wants_tokens = true;
  const auto t = inbox.choose(2, 1000 * kMs, token_rule, std::nullopt, clock, kRunning);
  EXPECT_EQ(seal::agents::decision_of(2, 0, 0, t).sample->topic, "/seal/infra/visual_tokens");
  const auto none = seal::agents::decision_of(9, 0, 0, seal::agents::InfraChoice{});
  EXPECT_FALSE(none.sample || none.descriptor);
  EXPECT_FALSE(seal::agents::parse_decision(seal::agents::decision_json(none)).sample);
}

TEST(TickDecisionTest, BadLinesNameTheField) {
  const auto error = [](const std::string& line) {
    try {
      (void)seal::agents::parse_decision(line);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("{"), "not a JSON object");
  EXPECT_EQ(error("[1]"), "not a JSON object");
  EXPECT_EQ(error(R"({"tick_ns":0,"decision_wall_ns":0,"sample":null,"descriptor":null})"),
            "tick: field 'tick' missing");
  EXPECT_EQ(
      error(R"({"tick":"3","tick_ns":0,"decision_wall_ns":0,"sample":null,"descriptor":null})"),
      "tick: field 'tick' has the wrong type (\"3\")");
  EXPECT_EQ(error(R"({"tick":3,"tick_ns":0,"decision_wall_ns":0,"descriptor":null})"),
            "tick 3: field 'sample' missing");
  EXPECT_EQ(
      error(
          R"({"tick":3,"tick_ns":0,"decision_wall_ns":0,"sample":{"topic":"/x","capture_ns":1},"descriptor":null})"),
      "tick 3 sample: field 'frame_index' missing");
  EXPECT_EQ(error(R"({"tick":3,"tick_ns":0,"decision_wall_ns":0,"sample":7,"descriptor":null})"),
            "tick 3: field 'sample' is not an object");
}

TEST(InfraInboxTest, OversizedSamplesAreCountedAndDroppedAndOldOnesForgotten) {
  InfraInbox inbox(100, 4);
  const StepClock clock;
  inbox.set_counting(true);
  inbox.add_frame(frame(0, 0, 101), 0);
  EXPECT_EQ(inbox.oversized(), 1u);
  EXPECT_GT(inbox.payload_bytes(), 101u);  // received bytes count even when the sample is dropped
  EXPECT_FALSE(inbox.choose(0, 0, image_rule(), std::nullopt, clock, kRunning).frame);
  for (std::uint32_t k = 0; k < 6; ++k) inbox.add_frame(frame(k, 0), 0);
  // Only the newest 4 (2..5) are kept: tick 1 finds nothing at or before it.
  EXPECT_FALSE(inbox.choose(1, 0, image_rule(), std::nullopt, clock, kRunning).frame);
  EXPECT_TRUE(inbox.choose(2, 0, image_rule(), std::nullopt, clock, kRunning).frame);
  inbox.set_counting(false);
  const auto before = inbox.payload_bytes();
  inbox.add_frame(frame(9, 0), 0);
  EXPECT_EQ(inbox.payload_bytes(), before);
}

// The checksum is zlib's CRC-32 of the plain little-endian CDR before the checksum member: these
// 64 bytes were laid out by hand (strings: length with the NUL, then the NUL-terminated bytes;
// each 4-byte member 4-aligned, so 2 zero bytes pad the 6 data bytes) and their CRC computed
// with Python's zlib.crc32.
TEST(SampleIntegrity, ChecksumIsTheCrcOfTheCdrBeforeIt) {
  seal::idl::CameraFrame f;
  f.header().stamp().sec(1);
  f.header().stamp().nanosec(2);
  f.header().frame_id("a");
  f.sequence_id("s");
  f.frame_index(7);
  f.encoding("raw");
  f.width(2);
  f.height(1);
  f.scale(1.0F);
  f.data({1, 2, 3, 4, 5, 6});
  EXPECT_EQ(seal::idl::checksum(f), 0xabf5066dU);
  seal::idl::seal(f);
  EXPECT_EQ(f.checksum(), 0xabf5066dU);
  EXPECT_TRUE(seal::idl::intact(f));
  f.data()[5] ^= 0x10;  // one flipped bit in the image bytes
  EXPECT_FALSE(seal::idl::intact(f));
}

TEST(InfraInboxTest, DamagedSamplesAreCountedAndDropped) {
  InfraInbox inbox;
  const StepClock clock;
  auto flipped = frame(0, 0);
  flipped.data()[3] ^= 0x01;
  inbox.add_frame(std::move(flipped), 0);
  auto late = descriptor(0, 0, 1);
  late.frame_index(1);  // a flip in a header field is found too
  inbox.add_descriptor(std::move(late), 0);
  auto unsealed = tokens(0, 0);
  unsealed.checksum(0);
  inbox.add_tokens(std::move(unsealed), 0);
  EXPECT_EQ(inbox.corrupt(), 3u);
  EXPECT_FALSE(inbox.choose(0, 0, image_rule(), std::nullopt, clock, kRunning).frame);
  inbox.add_frame(frame(0, 0), 0);
  EXPECT_TRUE(inbox.choose(0, 0, image_rule(), std::nullopt, clock, kRunning).frame);
  EXPECT_EQ(inbox.corrupt(), 3u);
}

TEST(InfraInboxTest, WaitEndsWhenTheTickIsCompleteOrAtTheDeadline) {
  InfraInbox inbox;
  const StepClock clock;
  auto rule = image_rule();
  rule.descriptors = true;
  // Nothing arrives: the wait ends at the deadline on the injected clock.
  auto c = inbox.choose(0, 0, rule, clock.now_ns() + 50 * kMs, clock, kRunning);
  EXPECT_FALSE(c.frame);
  // Frame and descriptor arrive from another thread while the tick waits.
  std::thread sender([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    inbox.add_frame(frame(1, 500 * kMs), 0);
    inbox.add_descriptor(descriptor(1, 500 * kMs, 0), 0);
  });
  const seal::agents::WallClock wall;
  c = inbox.choose(1, 500 * kMs, rule, wall.now_ns() + 10'000 * kMs, wall, kRunning);
  sender.join();
  ASSERT_TRUE(c.frame && c.descriptor);
  EXPECT_EQ(c.frame->sample.frame_index(), 1u);
}

TEST(InfraInboxTest, StartAndFinishedComeFromTheRsuOnly) {
  InfraInbox inbox;
  seal::idl::RunControl m;
  m.agent_id("vehicle");
  m.command(static_cast<unsigned char>(seal::idl::RunCommand::kStart));
  seal::idl::seal(m);
  inbox.add_control(m);
  EXPECT_FALSE(inbox.wait_for_start(0.01, kRunning));
  m.agent_id("rsu");
  m.header().stamp(seal::idl::to_time(123 * kMs));
  inbox.add_control(m);  // damaged: changed after sealing
  EXPECT_FALSE(inbox.wait_for_start(0.01, kRunning));
  seal::idl::seal(m);
  inbox.add_control(m);
  EXPECT_EQ(inbox.wait_for_start(0.01, kRunning), 123 * kMs);
  EXPECT_FALSE(inbox.rsu_finished());
  m.command(static_cast<unsigned char>(seal::idl::RunCommand::kFinished));
  seal::idl::seal(m);
  inbox.add_control(m);
  EXPECT_TRUE(inbox.rsu_finished());
}

seal::model::Trajectory line(double step) {
  seal::model::Trajectory t{};
  for (std::size_t i = 0; i < t.size(); ++i) t[i].x = step * static_cast<double>(i + 1);
  return t;
}

TEST(PlanValidation, FiniteAndWithinReach) {
  EXPECT_TRUE(seal::agents::trajectory_valid(line(5.0), 80.0));
  EXPECT_FALSE(seal::agents::trajectory_valid(line(50.0), 80.0));
  auto t = line(1.0);
  t[2].yaw = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(seal::agents::trajectory_valid(t, 80.0));
}

TEST(Fallback, UseLastValidRepeatsTheLastGoodPlanElseStops) {
  PlanFallback f(seal::agents::FallbackPolicy::kUseLastValid);
  auto o = f.resolve(line(9.0), false);  // nothing valid yet: stop
  EXPECT_EQ(o.status, "fallback_stop");
  EXPECT_EQ(o.trajectory[3].x, 0.0);
  o = f.resolve(line(2.0), true);
  EXPECT_EQ(o.status, "planned");
  EXPECT_EQ(o.trajectory[0].x, 2.0);
  o = f.resolve(line(99.0), false);
  EXPECT_EQ(o.status, "fallback_last_valid");
  EXPECT_EQ(o.trajectory[0].x, 2.0);
}

TEST(Fallback, StopAndPublishPolicies) {
  PlanFallback stop(seal::agents::FallbackPolicy::kStop);
  (void)stop.resolve(line(2.0), true);
  auto o = stop.resolve(line(99.0), false);
  EXPECT_EQ(o.status, "fallback_stop");
  EXPECT_EQ(o.trajectory[0].x, 0.0);
  PlanFallback publish(seal::agents::FallbackPolicy::kPublish);
  o = publish.resolve(line(99.0), false);
  EXPECT_EQ(o.status, "published_invalid");
  EXPECT_EQ(o.trajectory[0].x, 99.0);
}

}  // namespace
