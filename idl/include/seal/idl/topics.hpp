// Topic names and type aliases of the SEAL-V2X wire protocol.
//
// Topic names follow the ROS 2 convention ("rt/" prefix + ROS name), so `ros2 topic echo
// /seal/infra/camera` would see the RSU's frames. Names are constants: agents, tools and tests
// must use these, never string literals.
#pragma once

#include <fastcdr/exceptions/Exception.h>

#include <string_view>

#include "seal_msgs/seal_msgsPubSubTypes.h"

namespace seal::idl {

namespace msg = ::seal_msgs::msg::dds_;

// A generated type support whose deserialize() returns false for a malformed payload. The
// generated code catches only fastcdr's NotEnoughMemoryException; a damaged encapsulation
// header throws BadParamException through DataReader::take_next_sample and ends the process.
template <class PubSubType>
class Checked final : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSubType::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};
using Time = ::builtin_interfaces::msg::dds_::Time_;
using Header = ::std_msgs::msg::dds_::Header_;

using CameraFrame = msg::CameraFrame_;
using CameraFramePubSubType = Checked<msg::CameraFrame_PubSubType>;
using DetectedObject = msg::DetectedObject_;
using SceneDescriptor = msg::SceneDescriptor_;
using SceneDescriptorPubSubType = Checked<msg::SceneDescriptor_PubSubType>;
using VisualTokens = msg::VisualTokens_;
using VisualTokensPubSubType = Checked<msg::VisualTokens_PubSubType>;
using EgoState = msg::EgoState_;
using EgoStatePubSubType = Checked<msg::EgoState_PubSubType>;
using PlannedTrajectory = msg::PlannedTrajectory_;
using PlannedTrajectoryPubSubType = Checked<msg::PlannedTrajectory_PubSubType>;
using PerceivedObject = msg::PerceivedObject_;
using CooperativePerception = msg::CooperativePerception_;
using CooperativePerceptionPubSubType = Checked<msg::CooperativePerception_PubSubType>;
using VehicleObservation = msg::VehicleObservation_;
using VehicleObservationPubSubType = Checked<msg::VehicleObservation_PubSubType>;
using RunControl = msg::RunControl_;
using RunControlPubSubType = Checked<msg::RunControl_PubSubType>;

namespace topics {
inline constexpr std::string_view kInfraCamera = "rt/seal/infra/camera";
inline constexpr std::string_view kInfraDescriptor = "rt/seal/infra/descriptor";
inline constexpr std::string_view kInfraTokens = "rt/seal/infra/visual_tokens";
inline constexpr std::string_view kInfraPerception = "rt/seal/infra/cpm";
inline constexpr std::string_view kEgoState = "rt/seal/vehicle/ego_state";
inline constexpr std::string_view kTrajectory = "rt/seal/vehicle/planned_trajectory";
inline constexpr std::string_view kRunControl = "rt/seal/run_control";
// Closed loop: the world process to the vehicle (on board) and to the RSU (its camera, raw).
inline constexpr std::string_view kVehicleObservation = "rt/seal/world/vehicle_observation";
inline constexpr std::string_view kRsuCameraRaw = "rt/seal/world/rsu_camera";
// Closed loop: what the RSU's perception reports (oracle: the road users its camera shows).
inline constexpr std::string_view kRsuPerception = "rt/seal/world/rsu_perception";
inline constexpr std::string_view kWorldControl = "rt/seal/world/control";
// seal-ping and the loopback tests.
inline constexpr std::string_view kPing = "rt/seal/ping";
inline constexpr std::string_view kPong = "rt/seal/pong";
}  // namespace topics

// Codes carried in RunControl_::command.
// kRunning: the vehicle's run is under way since t0 (header.stamp); a late or restarted RSU joins
// it.
enum class RunCommand : unsigned char {
  kReady = 0,
  kStart = 1,
  kStop = 2,
  kFinished = 3,
  kRunning = 4
};

// Codes carried in PlannedTrajectory_::status.
enum class PlanStatus : unsigned char { kPlanned = 0, kFallbackLastValid = 1, kFallbackStop = 2 };

// Scenario labels (CameraFrame / SceneDescriptor / model).
enum class ScenarioLabel : unsigned char { kNormal = 0, kSnow = 1, kFog = 2 };

}  // namespace seal::idl
