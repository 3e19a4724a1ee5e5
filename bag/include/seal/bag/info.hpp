// info(): the summary seal-bag info prints, like `ros2 bag info` plus per-topic rates, sizes
// and (SEAL bags) reception latency and recorder drops.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "seal/bag/metadata.hpp"
#include "seal/bag/reader.hpp"

namespace seal::bag {

struct TopicSummary {
  TopicMetadata topic;
  std::uint64_t message_count = 0;
  std::int64_t first_ns = 0, last_ns = 0;  // 0 when the topic has no messages
  // (count - 1) / (last - first): the mean message rate; nullopt below two messages or when all
  // share one timestamp.
  std::optional<double> rate_hz;
  std::uint64_t total_bytes = 0;
  double mean_bytes = 0;
  // Reception - publication in milliseconds, over the messages recorded with a reception time.
  std::uint64_t latency_count = 0;
  std::optional<double> latency_mean_ms, latency_min_ms, latency_max_ms;
  // Messages of this topic the recorder could not store (queue full, serialization failure),
  // from the bag's dropped.json attachment; nullopt for bags without one (not SEAL-recorded).
  std::optional<std::uint64_t> dropped;
};

struct FileSummary {
  std::string path;  // relative to the bag folder
  std::uint64_t size_bytes = 0;
};

struct BagInfo {
  std::filesystem::path folder;
  std::string storage_identifier;
  int schema_version = 0;
  std::string ros_distro;
  std::int64_t start_ns = 0, end_ns = 0, duration_ns = 0;
  std::uint64_t message_count = 0;
  std::uint64_t bag_size_bytes = 0;  // every file in the bag folder
  std::vector<FileSummary> files;
  std::vector<TopicSummary> topics;            // in topic id order
  std::optional<std::uint64_t> dropped_total;  // sum of dropped.json; nullopt without it
  // Dropped messages of topics without a stored message (so without a row in topics).
  std::map<std::string, std::uint64_t> dropped_without_messages;
};

// The attachment in which SEAL's recorder stores its drops per ROS topic: {"/topic": count}.
inline constexpr const char* kDroppedAttachment = "dropped.json";

[[nodiscard]] BagInfo info(const Reader& reader);

// The table seal-bag info prints.
[[nodiscard]] std::string format_info(const BagInfo& info);
// A bag stamp as UTC with `digits` (0..9) of the second: utc_time(1704067200123456789, 3) is
// "2024-01-01 00:00:00.123 UTC".
[[nodiscard]] std::string utc_time(std::int64_t ns, int digits);
// The same as JSON (seal-bag info --json).
[[nodiscard]] std::string info_json(const BagInfo& info);

}  // namespace seal::bag
