// The agents' Recorder: names as rosbag2 stores them, CDR that deserializes back, many listener
// threads at once, the topic filter and the bounded queue.
#include "../../agents/src/recorder.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "seal/bag/info.hpp"
#include "seal/bag/reader.hpp"
#include "seal/idl/integrity.hpp"
#include "seal/idl/topics.hpp"

namespace {

namespace fs = std::filesystem;
using seal::agents::Recorder;

fs::path root() {
  return fs::temp_directory_path() / ("seal-recorder-" + std::to_string(getpid()));
}

// Removes this process's folders when the tests end.
struct Cleanup {
  ~Cleanup() { fs::remove_all(root()); }
} cleanup;

fs::path fresh_dir(const std::string& name) {
  const fs::path p = root() / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

seal::idl::RunControl control(std::uint32_t n) {
  seal::idl::RunControl m;
  m.header().frame_id("rsu0");
  m.header().stamp().sec(static_cast<std::int32_t>(n));
  m.run_id("t");
  m.agent_id("rsu");
  m.expected_frames(n);
  seal::idl::seal(m);
  return m;
}

TEST(Recorder, NamesAreRosbag2s) {
  EXPECT_EQ(seal::agents::ros_topic_name(seal::idl::topics::kInfraCamera), "/seal/infra/camera");
  EXPECT_EQ(seal::agents::ros_topic_name("/already/ros"), "/already/ros");
  EXPECT_EQ(seal::agents::ros_type_name(seal::idl::CameraFramePubSubType().getName()),
            "seal_msgs/msg/CameraFrame");
  EXPECT_EQ(seal::agents::ros_type_name("builtin_interfaces::msg::dds_::Time_"),
            "builtin_interfaces/msg/Time");
}

TEST(Recorder, ListenerThreadsAtOnceAndTheTopicFilter) {
  const fs::path dir = fresh_dir("threads");
  {
    Recorder rec(dir, {"/seal/run_control"});
    EXPECT_FALSE(rec.wants(seal::idl::topics::kInfraCamera));
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
      threads.emplace_back([&rec, t] {
        for (std::uint32_t i = 0; i < 200; ++i) {
          const std::uint32_t n = static_cast<std::uint32_t>(t) * 1000 + i;
          rec.record<seal::idl::RunControlPubSubType>(seal::idl::topics::kRunControl, control(n),
                                                      1'000'000'000 + n, 2'000'000'000 + n);
          seal::idl::CameraFrame f;  // filtered out
          rec.record<seal::idl::CameraFramePubSubType>(seal::idl::topics::kInfraCamera, f, n);
        }
      });
    }
    for (auto& th : threads) th.join();
    rec.close();
    EXPECT_EQ(rec.written(), 800u);
    EXPECT_EQ(rec.dropped(), 0u);
    rec.record<seal::idl::RunControlPubSubType>(seal::idl::topics::kRunControl, control(1), 1);
    rec.close();  // idempotent; the sample after close() is ignored
    EXPECT_EQ(rec.written(), 800u);
  }
  const seal::bag::Reader bag(dir);
  ASSERT_EQ(bag.topics().size(), 1u);
  EXPECT_EQ(bag.topics().begin()->second.type, "seal_msgs/msg/RunControl");
  EXPECT_EQ(bag.metadata().message_count, 800u);
  auto cursor = bag.messages();
  std::size_t n = 0;
  for (seal::bag::Message m; cursor.next(m); ++n) {
    seal::idl::RunControlPubSubType type;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(
        static_cast<std::uint32_t>(m.data.size()));
    std::copy(m.data.begin(), m.data.end(), payload.data);
    payload.length = static_cast<std::uint32_t>(m.data.size());
    seal::idl::RunControl back;
    ASSERT_TRUE(type.deserialize(&payload, &back));
    EXPECT_TRUE(seal::idl::intact(back));
    EXPECT_EQ(m.publication_ns, 1'000'000'000 + static_cast<std::int64_t>(back.expected_frames()));
    ASSERT_TRUE(m.reception_ns.has_value());
    EXPECT_EQ(*m.reception_ns, 2'000'000'000 + static_cast<std::int64_t>(back.expected_frames()));
  }
  EXPECT_EQ(n, 800u);
}

TEST(Recorder, AFullQueueDropsInsteadOfBlocking) {
  const fs::path dir = fresh_dir("full");
  Recorder rec(dir, {}, 1);  // one queued message at a time
  seal::idl::CameraFrame f;
  f.data(std::vector<std::uint8_t>(std::size_t{1} << 20, 7));
  for (int i = 0; i < 200; ++i)
    rec.record<seal::idl::CameraFramePubSubType>(seal::idl::topics::kInfraCamera, f, i + 1);
  rec.close();
  EXPECT_EQ(rec.written() + rec.dropped(), 200u);
  EXPECT_GT(rec.written(), 0u);
  const seal::bag::Reader bag(dir);
  EXPECT_EQ(bag.metadata().message_count, rec.written());
  // The drops per topic go into the bag (seal-bag info's dropped column).
  const seal::bag::BagInfo info = seal::bag::info(bag);
  ASSERT_EQ(info.topics.size(), 1u);
  EXPECT_EQ(info.topics[0].dropped, std::optional<std::uint64_t>(rec.dropped()));
  EXPECT_EQ(info.dropped_total, std::optional<std::uint64_t>(rec.dropped()));
  EXPECT_GT(rec.dropped(), 0u);
}

TEST(Recorder, ABagWithoutDropsSaysZero) {
  const fs::path dir = fresh_dir("nodrops");
  {
    Recorder rec(dir, {});
    seal::idl::RunControl m;
    rec.record<seal::idl::RunControlPubSubType>(seal::idl::topics::kRunControl, m, 1);
  }
  const seal::bag::BagInfo info = seal::bag::info(seal::bag::Reader(dir));
  ASSERT_EQ(info.topics.size(), 1u);
  EXPECT_EQ(info.topics[0].dropped, std::optional<std::uint64_t>(0));
  EXPECT_EQ(info.dropped_total, std::optional<std::uint64_t>(0));
  EXPECT_NE(
      seal::bag::format_info(info).find("Dropped:    0 (messages the recorder could not store)"),
      std::string::npos);
}

// Each topic's offered_qos_profiles: rosbag2's YAML list with the QoS SEAL's writers offer.
TEST(Recorder, TopicsCarryTheQosTheirWritersOffer) {
  const auto profile = [](std::string_view topic) {
    const YAML::Node list = YAML::Load(seal::agents::offered_qos_profiles(topic));
    EXPECT_TRUE(list.IsSequence() && list.size() == 1) << topic;
    return list[0];
  };
  const YAML::Node camera = profile(seal::idl::topics::kInfraCamera);
  EXPECT_EQ(camera["history"].as<int>(), 1);
  EXPECT_EQ(camera["depth"].as<int>(), 2);
  EXPECT_EQ(camera["reliability"].as<int>(), 2);  // best effort
  EXPECT_EQ(camera["durability"].as<int>(), 2);   // volatile
  EXPECT_EQ(camera["deadline"]["sec"].as<int>(), 0);
  EXPECT_EQ(camera["liveliness"].as<int>(), 1);
  EXPECT_FALSE(camera["avoid_ros_namespace_conventions"].as<bool>());
  const YAML::Node control = profile(seal::idl::topics::kRunControl);
  EXPECT_EQ(control["reliability"].as<int>(), 1);  // reliable
  EXPECT_EQ(control["durability"].as<int>(), 1);   // transient local
  EXPECT_EQ(control["depth"].as<int>(), 16);
  const YAML::Node plans = profile(seal::idl::topics::kTrajectory);
  EXPECT_EQ(plans["reliability"].as<int>(), 1);
  EXPECT_EQ(plans["durability"].as<int>(), 2);
  EXPECT_EQ(profile(seal::idl::topics::kVehicleObservation)["depth"].as<int>(), 8);
  EXPECT_EQ(seal::agents::offered_qos_profiles("rt/other/topic"), "");
  // The recorder writes them into the topics table.
  const fs::path dir = fresh_dir("qos");
  {
    Recorder rec(dir, {});
    seal::idl::RunControl m;
    rec.record<seal::idl::RunControlPubSubType>(seal::idl::topics::kRunControl, m, 1);
  }
  const seal::bag::Reader bag(dir);
  ASSERT_EQ(bag.topics().size(), 1u);
  EXPECT_EQ(bag.topics().begin()->second.offered_qos_profiles,
            seal::agents::offered_qos_profiles(seal::idl::topics::kRunControl));
}

TEST(Recorder, AnExistingBagIsRefused) {
  const fs::path dir = fresh_dir("exists");
  { Recorder rec(dir, {}); }
  EXPECT_THROW(Recorder(dir, {}), std::exception);
}

}  // namespace
