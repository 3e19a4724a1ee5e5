// The rosbag2 bag model shared by Writer, Reader and info(): topics, the metadata.yaml contents
// (rosbag2_bagfile_information, version 5 as ROS 2 Humble writes it) and the error type.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace seal::bag {

// A bag that cannot be written or read: the message names the file and what is wrong with it.
// Bad input for the tools (exit 2), never a crash.
class BagError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One recorded topic, as rosbag2 stores it in the topics table and in metadata.yaml.
struct TopicMetadata {
  std::string name;  // e.g. /seal/camera
  std::string type;  // e.g. seal_msgs/msg/CameraFrame
  std::string serialization_format = "cdr";
  std::string offered_qos_profiles;  // rosbag2's QoS YAML; empty: the reader's defaults
};

struct TopicMessageCount {
  TopicMetadata topic;
  std::uint64_t message_count = 0;
};

// One storage file of the bag (metadata.yaml `files`).
struct FileMetadata {
  std::string path;  // relative to the bag folder
  std::int64_t starting_time_ns = 0;
  std::int64_t duration_ns = 0;
  std::uint64_t message_count = 0;
};

// metadata.yaml: rosbag2_bagfile_information. Times are nanoseconds (since the epoch for
// starting_time); duration is last - first message timestamp.
struct BagMetadata {
  int version = 5;
  std::string storage_identifier = "sqlite3";
  std::int64_t duration_ns = 0;
  std::int64_t starting_time_ns = 0;
  std::uint64_t message_count = 0;
  std::vector<TopicMessageCount> topics_with_message_count;
  std::string compression_format;
  std::string compression_mode;
  std::vector<std::string> relative_file_paths;
  std::vector<FileMetadata> files;
};

// The file name rosbag2 gives a bag's metadata.
inline constexpr const char* kMetadataFile = "metadata.yaml";

// metadata.yaml's text for `m`: rosbag2_bagfile_information at the top, or (`with_root` false)
// only its contents, as rosbag2 stores them in the db's metadata table.
[[nodiscard]] std::string metadata_yaml(const BagMetadata& m, bool with_root = true);

// Parses `file` (a bag's metadata.yaml). Throws BagError naming the file: missing, not YAML, or
// a required field absent or of the wrong type (the field's path in the message).
[[nodiscard]] BagMetadata read_metadata(const std::filesystem::path& file);

}  // namespace seal::bag
