// Wire samples that arrive damaged: the type supports refuse malformed payloads instead of
// throwing through the DataReader, and the checksum finds flipped bits in decoded samples.
#include "seal/idl/integrity.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include "dds_test_util.hpp"
#include "seal/idl/topics.hpp"

namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

SerializedPayload_t serialized(seal::idl::CameraFrame& f) {
  seal::idl::CameraFramePubSubType type;
  SerializedPayload_t p(type.getSerializedSizeProvider(&f)());
  EXPECT_TRUE(type.serialize(&f, &p));
  return p;
}

TEST(CheckedTypeSupport, DamagedEncapsulationIsRefusedNotThrown) {
  auto f = seal::test::make_frame(3, 64);
  seal::idl::seal(f);
  auto p = serialized(f);
  p.data[1] = 0x7f;  // encapsulation kind: no CDR representation has this id
  seal::idl::CameraFrame out;
  seal::idl::msg::CameraFrame_PubSubType generated;
  EXPECT_ANY_THROW(generated.deserialize(&p, &out)) << "the generated code no longer throws";
  seal::idl::CameraFramePubSubType checked;
  EXPECT_FALSE(checked.deserialize(&p, &out));
}

TEST(CheckedTypeSupport, TruncatedPayloadIsRefusedAndAnIntactOneRoundTrips) {
  auto f = seal::test::make_frame(4, 64);
  seal::idl::seal(f);
  auto p = serialized(f);
  seal::idl::CameraFramePubSubType checked;
  seal::idl::CameraFrame out;
  ASSERT_TRUE(checked.deserialize(&p, &out));
  EXPECT_TRUE(out == f);
  EXPECT_TRUE(seal::idl::intact(out));
  p.length = 40;  // cut inside the strings
  EXPECT_FALSE(checked.deserialize(&p, &out));
}

TEST(SampleChecksum, EveryKindDetectsAChangedField) {
  seal::idl::SceneDescriptor d;
  d.description("a pedestrian behind the bus");
  seal::idl::seal(d);
  EXPECT_TRUE(seal::idl::intact(d));
  d.description("a pedestrian behind the bun");
  EXPECT_FALSE(seal::idl::intact(d));
  seal::idl::VisualTokens t;
  t.data({1, 2, 3});
  seal::idl::seal(t);
  t.scale(2.0F);
  EXPECT_FALSE(seal::idl::intact(t));
  seal::idl::CooperativePerception c;
  c.objects().resize(2);
  seal::idl::seal(c);
  EXPECT_TRUE(seal::idl::intact(c));
  c.objects()[1].x(0.5F);
  EXPECT_FALSE(seal::idl::intact(c));
  seal::idl::RunControl r;
  r.agent_id("rsu");
  seal::idl::seal(r);
  r.command(1);
  EXPECT_FALSE(seal::idl::intact(r));
}

}  // namespace
