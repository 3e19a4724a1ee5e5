// DDS test (label dds): a writer participant whose egress is shaped to 10 Mbit/s, 50 ms and 10%
// loss, and a reader participant with an ideal shim, in one process on domain 60. The reader
// must see the delay (every sample at least 50 ms old), the loss (received fraction inside a
// 99% binomial interval around 0.9) and the cap (payload rate under 10 Mbit/s while 20 Mbit/s
// is offered). Also checks that the stats add up and that shutdown leaves nothing scheduled.
#include "seal/channel/shim_transport.hpp"

#include <fastrtps/utils/IPLocator.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <mutex>
#include <thread>
#include <vector>

#include "seal/idl/integrity.hpp"
#include "seal/idl/qos.hpp"
#include "seal/idl/topics.hpp"

namespace {

namespace dds = eprosima::fastdds::dds;
using seal::channel::LinkProfile;
using seal::channel::ShimConfig;
using Clock = std::chrono::steady_clock;

constexpr int kDomain = 60;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

struct Received {
  std::int64_t rx_ns;
  std::int64_t tx_ns;
  std::uint32_t index;
  std::size_t bytes;
};

class Collector : public dds::DataReaderListener {
 public:
  void on_data_available(dds::DataReader* reader) override {
    seal::idl::CameraFrame f;
    dds::SampleInfo info;
    while (reader->take_next_sample(&f, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::int64_t tx = static_cast<std::int64_t>(f.header().stamp().sec()) * 1'000'000'000 +
                              f.header().stamp().nanosec();
      std::lock_guard<std::mutex> lock(mutex);
      got.push_back({now_ns(), tx, f.frame_index(), f.data().size()});
    }
  }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
    matched = s.current_count;
  }
  std::vector<Received> take() {
    std::lock_guard<std::mutex> lock(mutex);
    return std::move(got);
  }
  std::mutex mutex;
  std::vector<Received> got;
  std::atomic<int> matched{0};
};

struct Side {
  dds::DomainParticipant* participant = nullptr;
  dds::Topic* topic = nullptr;
  std::shared_ptr<seal::channel::ShimHandle> shim;
  ~Side() {
    if (participant) {
      participant->delete_contained_entities();
      dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
    }
  }
};

// `user_port` > 0: the participant's user traffic arrives on 127.0.0.1:user_port.
void make_side(Side& s, const ShimConfig& cfg, int domain = kDomain, std::uint32_t user_port = 0) {
  dds::DomainParticipantQos qos = dds::PARTICIPANT_QOS_DEFAULT;
  s.shim = seal::channel::install_shim(qos, cfg);
  if (user_port > 0) {
    eprosima::fastrtps::rtps::Locator_t l;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(l, 127, 0, 0, 1);
    l.port = user_port;
    qos.wire_protocol().default_unicast_locator_list.push_back(l);
  }
  s.participant = dds::DomainParticipantFactory::get_instance()->create_participant(domain, qos);
  ASSERT_NE(s.participant, nullptr);
  dds::TypeSupport type(new seal::idl::CameraFramePubSubType());
  ASSERT_EQ(type.register_type(s.participant), ReturnCode_t::RETCODE_OK);
  s.topic = s.participant->create_topic("rt/seal/test/channel_shim", type.get_type_name(),
                                        dds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(s.topic, nullptr);
}

seal::idl::CameraFrame frame(std::uint32_t index, std::size_t bytes) {
  seal::idl::CameraFrame f;
  f.header().frame_id("test/camera");
  f.frame_index(index);
  f.encoding("raw");
  f.width(static_cast<std::uint32_t>(bytes));
  f.height(1);
  f.data().assign(bytes, static_cast<std::uint8_t>(index));
  const std::int64_t t = now_ns();
  f.header().stamp().sec(static_cast<std::int32_t>(t / 1'000'000'000));
  f.header().stamp().nanosec(static_cast<std::uint32_t>(t % 1'000'000'000));
  return f;
}

TEST(ShimTransportDds, CapDelayAndLossAreVisibleToAReader) {
  LinkProfile shaped;
  shaped.name = "test-10mbps-50ms-10pct";
  shaped.rate.rate_bps = 10e6;
  shaped.rate.queue_bytes = 256 * 1024;
  shaped.delay.delay_ms = 50.0;
  shaped.loss.model = seal::channel::LossModel::kBernoulli;
  shaped.loss.probability = 0.10;

  ShimConfig wcfg;
  wcfg.name = "writer";
  wcfg.egress = shaped;
  wcfg.seed = 42;
  wcfg.udp.interface_whitelist = {"127.0.0.1"};  // one locator per reader: no duplicate sends
  ShimConfig rcfg;
  rcfg.name = "reader";
  rcfg.udp.interface_whitelist = {"127.0.0.1"};

  Side w, r;
  make_side(w, wcfg);
  make_side(r, rcfg);
  Collector collector;
  auto* sub = r.participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  auto rqos = seal::idl::reader_qos({seal::idl::TopicKind::kSensor, 256});
  auto* reader = sub->create_datareader(r.topic, rqos, &collector);
  ASSERT_NE(reader, nullptr);
  auto* pub = w.participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  auto wqos = seal::idl::writer_qos({seal::idl::TopicKind::kSensor, 8});
  wqos.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;  // one sample per datagram
  auto* writer = pub->create_datawriter(w.topic, wqos);
  ASSERT_NE(writer, nullptr);

  const auto deadline = Clock::now() + std::chrono::seconds(15);
  while (collector.matched.load() == 0 && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_GT(collector.matched.load(), 0) << "writer and reader did not discover each other";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let discovery traffic drain

  // Phase 1: 400 small samples at 200 Hz (one datagram each).
  constexpr int kSmall = 400;
  auto t0 = Clock::now();
  for (int i = 0; i < kSmall; ++i) {
    auto f = frame(static_cast<std::uint32_t>(i), 1024);
    ASSERT_TRUE(writer->write(&f));
    std::this_thread::sleep_until(t0 + std::chrono::microseconds(5000 * (i + 1)));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  auto small = collector.take();
  const double n = kSmall;
  const double half = 2.5758 * std::sqrt(n * 0.1 * 0.9);
  EXPECT_GE(static_cast<double>(small.size()), n * 0.9 - half);
  EXPECT_LE(static_cast<double>(small.size()), n * 0.9 + half);
  ASSERT_FALSE(small.empty());
  std::vector<double> lat_ms;
  for (const auto& s : small) lat_ms.push_back(static_cast<double>(s.rx_ns - s.tx_ns) / 1e6);
  std::sort(lat_ms.begin(), lat_ms.end());
  EXPECT_GE(lat_ms.front(), 50.0) << "a sample arrived faster than the configured delay";
  EXPECT_LT(lat_ms[lat_ms.size() / 2], 60.0) << "median latency far above 50 ms";
  std::printf("small samples: received %zu of %d (%.1f%% lost), latency min %.2f ms p50 %.2f ms\n",
              small.size(), kSmall, 100.0 * (1.0 - small.size() / n), lat_ms.front(),
              lat_ms[lat_ms.size() / 2]);

  // Phase 2: 32 KiB samples offered at ~20 Mbit/s for 2.5 s; the reader sees <= 10 Mbit/s.
  constexpr std::size_t kBig = 32 * 1024;
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(kBig * 8 / 20e6 * 1e9));
  t0 = Clock::now();
  std::uint32_t idx = 100000;
  while (Clock::now() - t0 < std::chrono::milliseconds(2500)) {
    auto f = frame(idx++, kBig);
    ASSERT_TRUE(writer->write(&f));
    std::this_thread::sleep_until(t0 + period * (idx - 100000));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  auto big = collector.take();
  ASSERT_GT(big.size(), 20u);
  // Payload rate between the first and the last arrival (the link is saturated throughout).
  const double span_s = static_cast<double>(big.back().rx_ns - big.front().rx_ns) / 1e9;
  const double payload_bps = static_cast<double>((big.size() - 1) * kBig * 8) / span_s;
  std::printf("32 KiB samples: %zu received, payload %.3f Mbit/s (cap 10, loss 10%%)\n", big.size(),
              payload_bps / 1e6);
  EXPECT_LE(payload_bps, 10e6 * 1.02) << "reader saw more than the 10 Mbit/s cap";
  EXPECT_GE(payload_bps, 10e6 * 0.9 * 0.85) << "reader saw far less than cap x (1 - loss)";

  const auto stats = w.shim->stats();
  const auto& eg = stats.links.front().counters;
  EXPECT_EQ(stats.links.front().link, "writer egress default");
  EXPECT_GT(eg.dropped_datagrams[static_cast<std::size_t>(seal::channel::DropCause::kLoss)], 0u);
  EXPECT_GT(eg.dropped_datagrams[static_cast<std::size_t>(seal::channel::DropCause::kQueueFull)],
            0u);
  EXPECT_EQ(eg.offered_datagrams, eg.delivered_datagrams + eg.dropped_total() + w.shim->pending());
  EXPECT_GE(eg.total_delay.quantile_ns(0.5), 50e6);
  EXPECT_NE(stats.to_json().find("\"queue_full\""), std::string::npos);

  // Clean shutdown: deleting the writer participant drops what is scheduled, joins the worker.
  auto handle = w.shim;
  w.participant->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(w.participant);
  w.participant = nullptr;
  EXPECT_EQ(handle->pending(), 0u);
  EXPECT_EQ(handle->active_transports(), 0);
  const auto after = handle->stats().links.front().counters;
  EXPECT_EQ(after.offered_datagrams, after.delivered_datagrams + after.dropped_total());
}

// Bits flipped in user-data datagrams only (the egress route to the reader's user port; discovery
// stays clean, so the two always match): every frame the reader gets either equals what was sent
// or fails its checksum, and some fail.
TEST(ShimTransportDds, EveryCorruptedFrameFailsItsChecksum) {
  constexpr int kCorruptDomain = 68;
  constexpr std::uint32_t kUserPort = 17811;
  LinkProfile flips;
  flips.name = "test-corrupt-30pct";
  flips.corrupt.probability = 0.3;
  ShimConfig wcfg;
  wcfg.name = "writer";
  wcfg.egress_routes = {{"127.0.0.1", kUserPort, flips}};
  wcfg.seed = 7;
  wcfg.udp.interface_whitelist = {"127.0.0.1"};
  ShimConfig rcfg;
  rcfg.name = "reader";
  rcfg.udp.interface_whitelist = {"127.0.0.1"};
  Side w, r;
  make_side(w, wcfg, kCorruptDomain);
  make_side(r, rcfg, kCorruptDomain, kUserPort);

  struct Frames : dds::DataReaderListener {
    void on_data_available(dds::DataReader* reader) override {
      seal::idl::CameraFrame f;
      dds::SampleInfo info;
      while (reader->take_next_sample(&f, &info) == ReturnCode_t::RETCODE_OK) {
        std::lock_guard<std::mutex> lock(mutex);
        if (info.valid_data) got.push_back(f);
      }
    }
    void on_subscription_matched(dds::DataReader*,
                                 const dds::SubscriptionMatchedStatus& s) override {
      matched = s.current_count;
    }
    std::mutex mutex;
    std::vector<seal::idl::CameraFrame> got;
    std::atomic<int> matched{0};
  } frames;
  auto* sub = r.participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  auto* reader = sub->create_datareader(
      r.topic, seal::idl::reader_qos({seal::idl::TopicKind::kSensor, 256}), &frames);
  ASSERT_NE(reader, nullptr);
  auto* pub = w.participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  auto wqos = seal::idl::writer_qos({seal::idl::TopicKind::kSensor, 256});
  wqos.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;
  auto* writer = pub->create_datawriter(w.topic, wqos);
  ASSERT_NE(writer, nullptr);
  const auto deadline = Clock::now() + std::chrono::seconds(15);
  while (frames.matched.load() == 0 && Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GT(frames.matched.load(), 0) << "writer and reader did not discover each other";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));

  constexpr int kFrames = 200;
  std::vector<seal::idl::CameraFrame> sent;
  for (int i = 0; i < kFrames; ++i) {
    auto f = frame(static_cast<std::uint32_t>(i), 4096);
    for (std::size_t j = 0; j < f.data().size(); ++j)
      f.data()[j] = static_cast<std::uint8_t>(j * 31 + static_cast<std::size_t>(i));
    seal::idl::seal(f);
    ASSERT_TRUE(writer->write(&f));
    sent.push_back(f);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::lock_guard<std::mutex> lock(frames.mutex);
  int damaged = 0;
  for (const auto& f : frames.got) {
    ASSERT_LT(f.frame_index(), sent.size());
    const auto& original = sent[f.frame_index()];
    const bool same = f.data() == original.data() && f.header() == original.header() &&
                      f.width() == original.width() && f.checksum() == original.checksum();
    EXPECT_EQ(seal::idl::intact(f), same) << "frame " << f.frame_index();
    if (!same) ++damaged;
  }
  std::uint64_t corrupted = 0;
  for (const auto& l : w.shim->stats().links) corrupted += l.counters.corrupted;
  std::printf("%zu of %d frames received, %d damaged, %llu datagrams corrupted\n",
              frames.got.size(), kFrames, damaged, static_cast<unsigned long long>(corrupted));
  EXPECT_GT(damaged, 0);
  EXPECT_LE(static_cast<std::uint64_t>(damaged), corrupted);
}

}  // namespace
