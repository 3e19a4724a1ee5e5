#include "seal/idl/qos.hpp"

#include <stdexcept>

namespace seal::idl {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

QosPreset default_preset(TopicKind kind) {
  switch (kind) {
    case TopicKind::kSensor:
      return {kind, 2};
    case TopicKind::kReliable:
      return {kind, 64};
    case TopicKind::kControl:
      return {kind, 16};
  }
  throw std::invalid_argument("default_preset: unknown TopicKind");
}

dds::DataWriterQos writer_qos(const QosPreset& preset) {
  if (preset.depth < 1) throw std::invalid_argument("writer_qos: depth must be >= 1");
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = preset.depth;
  qos.endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  qos.publish_mode().kind = dds::ASYNCHRONOUS_PUBLISH_MODE;
  switch (preset.kind) {
    case TopicKind::kSensor:
      qos.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
      qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
      break;
    case TopicKind::kReliable:
      qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
      qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
      break;
    case TopicKind::kControl:
      qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
      qos.durability().kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
      break;
  }
  return qos;
}

dds::DataReaderQos reader_qos(const QosPreset& preset) {
  if (preset.depth < 1) throw std::invalid_argument("reader_qos: depth must be >= 1");
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = preset.depth;
  qos.endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  switch (preset.kind) {
    case TopicKind::kSensor:
      qos.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
      qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
      break;
    case TopicKind::kReliable:
      qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
      qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
      break;
    case TopicKind::kControl:
      qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
      qos.durability().kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
      break;
  }
  return qos;
}

}  // namespace seal::idl
