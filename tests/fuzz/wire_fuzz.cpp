// Wire samples as a DataReader hands them to the type supports (seal::idl::Checked over the
// fastddsgen ones): the first byte picks the topic type, the rest is the serialized payload
// (encapsulation + CDR). A CameraFrame that deserializes has its CRC checked and is decoded as
// the vehicle does (decode_infra_frame, 64 x 36 target); a CooperativePerception is checked as
// the vehicle checks it (cpm_problem).
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>

#include "fuzz_util.hpp"
#include "seal/agents/cpm_check.hpp"
#include "seal/agents/infra_inbox.hpp"
#include "seal/idl/integrity.hpp"
#include "seal/idl/topics.hpp"

namespace {

namespace idl = seal::idl;
using eprosima::fastrtps::rtps::SerializedPayload_t;

// Deserializes into a fresh sample; on success serializes it again (the size provider must
// cover what serialize writes). Returns whether the payload was accepted.
template <class PubSub>
bool round_trip(SerializedPayload_t& payload, typename PubSub::type& sample) {
  PubSub type;
  if (!type.deserialize(&payload, &sample)) return false;  // seal::idl::Checked: never throws
  SerializedPayload_t out(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &out)) __builtin_trap();
  return true;
}

template <class PubSub>
void sample_of(SerializedPayload_t& payload) {
  typename PubSub::type sample;
  (void)round_trip<PubSub>(payload, sample);
}

void camera_frame(SerializedPayload_t& payload) {
  idl::CameraFrame frame;
  if (!round_trip<idl::CameraFramePubSubType>(payload, frame)) return;
  // The inbox drops a frame whose CRC does not match; the decode runs on every frame that
  // deserializes, since a sender can seal any content.
  (void)idl::intact(frame);
  seal::scenarios::RgbImage image;
  if (seal::agents::decode_infra_frame(frame, 64, 36, image).empty() &&
      image.data.size() != 64u * 36u * 3u)
    __builtin_trap();
}

// The vehicle checks every list that deserializes (the checksum aside: a sender can seal any
// content) before acting on it.
void cooperative_perception(SerializedPayload_t& payload) {
  idl::CooperativePerception m;
  if (!round_trip<idl::CooperativePerceptionPubSubType>(payload, m)) return;
  (void)idl::intact(m);
  if (seal::agents::cpm_problem(m).empty()) (void)seal::agents::cpm_latest_measurement_ns(m);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  SerializedPayload_t payload(static_cast<std::uint32_t>(size - 1));
  if (size > 1) std::memcpy(payload.data, data + 1, size - 1);
  payload.length = static_cast<std::uint32_t>(size - 1);
  switch (data[0] % 8u) {
    case 0: camera_frame(payload); break;
    case 1: sample_of<idl::SceneDescriptorPubSubType>(payload); break;
    case 2: sample_of<idl::VisualTokensPubSubType>(payload); break;
    case 3: sample_of<idl::EgoStatePubSubType>(payload); break;
    case 4: sample_of<idl::PlannedTrajectoryPubSubType>(payload); break;
    case 5: cooperative_perception(payload); break;
    case 6: sample_of<idl::VehicleObservationPubSubType>(payload); break;
    default: sample_of<idl::RunControlPubSubType>(payload); break;
  }
  return 0;
}
