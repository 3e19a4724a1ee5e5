// Recorder: an agent's DDS samples into a rosbag2 bag (seal::bag), re-serialized to CDR with the
// sample's type support. Private to seal::agents; docs/bag.md, "Recording a run".
//
// record() serializes on the caller's thread (a Fast DDS listener or the agent's loop) and queues
// the bytes; one writer thread owns the seal::bag::Writer, so no caller waits for an SQLite
// commit. The queue is bounded (bytes): past it a sample is dropped and counted, never blocked.
#pragma once

#include <fastdds/rtps/common/SerializedPayload.h>

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace seal::bag {
class Writer;
}

namespace seal::agents {

// "rt/seal/infra/camera" -> "/seal/infra/camera" (ROS 2's name for a DDS topic).
[[nodiscard]] std::string ros_topic_name(std::string_view dds_topic);
// "seal_msgs::msg::dds_::CameraFrame_" -> "seal_msgs/msg/CameraFrame" (rosbag2's type column).
[[nodiscard]] std::string ros_type_name(std::string_view dds_type);

// rosbag2's offered_qos_profiles of a SEAL DDS topic: the QoS SEAL's writers of that topic offer
// (seal/idl/qos.hpp presets), as the YAML list rosbag2 records (one profile); "" for a topic
// SEAL does not write. `ros2 bag play` offers it again, so transient-local control topics stay so.
[[nodiscard]] std::string offered_qos_profiles(std::string_view dds_topic);

// The host's CLOCK_REALTIME [ns since the epoch]: what Fast DDS stamps as a sample's source
// timestamp in write() (faults.rsu_clock_offset_s shifts the agents' Clock, not this).
[[nodiscard]] std::int64_t host_now_ns();

// The CDR bytes (with the encapsulation header, as on the wire) of `sample` through `type`.
[[nodiscard]] std::vector<std::uint8_t> serialize_sample(
    eprosima::fastdds::dds::TopicDataType& type, const void* sample);

// The inverse: `bytes` (CDR with encapsulation header) into `sample` through `type`; false when
// they do not deserialize (truncated, another type).
[[nodiscard]] bool deserialize_sample(eprosima::fastdds::dds::TopicDataType& type,
                                      const std::vector<std::uint8_t>& bytes, void* sample);

class Recorder {
 public:
  // Opens a new bag at `folder` (seal::bag::Writer refuses an existing non-empty one, which
  // throws here). `topics`: ROS names to keep; empty keeps every topic.
  Recorder(const std::filesystem::path& folder, std::vector<std::string> topics,
           std::size_t max_queued_bytes = std::size_t{256} << 20);
  ~Recorder();  // close()
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Whether samples of DDS topic `dds_topic` are kept (the topic filter).
  [[nodiscard]] bool wants(std::string_view dds_topic) const;

  // Queues `sample` (a value of PubSubType's data type) on DDS topic `dds_topic`, published at
  // `publication_ns` and received at `reception_ns` (wall clock, ns since the epoch). Ignored
  // for a filtered-out topic or after close(). Never throws (listener threads call it): a
  // sample that cannot be serialized or queued is counted as dropped.
  template <class PubSubType, class T>
  void record(std::string_view dds_topic, const T& sample, std::int64_t publication_ns,
              std::optional<std::int64_t> reception_ns = std::nullopt) noexcept {
    try {
      if (!wants(dds_topic)) return;
      static thread_local PubSubType type;  // serialize() keeps no state, but one per thread
      enqueue(dds_topic, type.getName(), serialize_sample(type, &sample), publication_ns,
              reception_ns);
    } catch (const std::exception&) {
      drop(dds_topic);
    }
  }

  // Keeps a named file for the bag's attachments (seal::bag::Writer::attach), written when the
  // bag closes; the last content given for a name wins. Ignored after close().
  void attach(const std::string& name, std::string content);

  // Writes what is queued and the attachments (with its drops per topic as dropped.json,
  // seal::bag::kDroppedAttachment), closes the bag (metadata.yaml) and stops the writer
  // thread; says on stderr how many messages it holds and how many were dropped. Idempotent.
  void close();

  [[nodiscard]] const std::filesystem::path& folder() const { return folder_; }
  // Messages written to the bag / dropped (queue full, serialization or bag errors) so far.
  [[nodiscard]] std::uint64_t written() const;
  [[nodiscard]] std::uint64_t dropped() const;

 private:
  struct Item {
    std::string topic, type;  // ROS names
    std::int64_t publication_ns = 0;
    std::optional<std::int64_t> reception_ns;
    std::vector<std::uint8_t> data;
  };
  void enqueue(std::string_view dds_topic, const char* dds_type, std::vector<std::uint8_t> data,
               std::int64_t publication_ns, std::optional<std::int64_t> reception_ns);
  void run();
  void drop(std::string_view dds_topic) noexcept;

  const std::filesystem::path folder_;
  const std::set<std::string> topics_;
  const std::size_t max_queued_bytes_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Item> queue_;
  std::size_t queued_bytes_ = 0;
  std::uint64_t written_ = 0, dropped_ = 0;
  std::map<std::string, std::uint64_t> dropped_by_topic_;  // ROS names
  bool closing_ = false;
  std::map<std::string, std::string> attachments_;
  std::string error_;                          // the writer's exception, when it failed
  std::unique_ptr<seal::bag::Writer> writer_;  // made here, then used by the writer thread only
  std::thread thread_;
};

}  // namespace seal::agents
