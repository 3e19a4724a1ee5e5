// QoS presets per topic kind (idl/qos.hpp).
#include "seal/idl/qos.hpp"

#include <gtest/gtest.h>

namespace {

namespace dds = eprosima::fastdds::dds;
using seal::idl::TopicKind;

TEST(QosPresets, SensorIsBestEffortKeepLastVolatile) {
  const auto p = seal::idl::default_preset(TopicKind::kSensor);
  const auto w = seal::idl::writer_qos(p);
  const auto r = seal::idl::reader_qos(p);
  EXPECT_EQ(w.reliability().kind, dds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(r.reliability().kind, dds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(w.history().kind, dds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(w.history().depth, p.depth);
  EXPECT_EQ(r.durability().kind, dds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(w.publish_mode().kind, dds::ASYNCHRONOUS_PUBLISH_MODE);
  EXPECT_EQ(r.endpoint().history_memory_policy,
            eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE);
}

TEST(QosPresets, TrajectoriesReliableControlTransientLocal) {
  const auto rel = seal::idl::writer_qos(seal::idl::default_preset(TopicKind::kReliable));
  EXPECT_EQ(rel.reliability().kind, dds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(rel.durability().kind, dds::VOLATILE_DURABILITY_QOS);
  const auto ctl = seal::idl::reader_qos(seal::idl::default_preset(TopicKind::kControl));
  EXPECT_EQ(ctl.reliability().kind, dds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(ctl.durability().kind, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
}

TEST(QosPresets, RejectsEmptyHistory) {
  seal::idl::QosPreset p;
  p.depth = 0;
  EXPECT_THROW((void)seal::idl::writer_qos(p), std::invalid_argument);
  EXPECT_THROW((void)seal::idl::reader_qos(p), std::invalid_argument);
}

}  // namespace
