// Reader: opens a rosbag2 sqlite3 bag folder, checks metadata.yaml against the db, lists its
// topics and iterates its messages in timestamp order.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "seal/bag/metadata.hpp"

namespace seal::bag {

namespace detail {
class Database;
class Statement;
}  // namespace detail

struct Message {
  int topic_id = 0;
  std::string topic;
  std::int64_t publication_ns = 0;           // rosbag2's timestamp column
  std::optional<std::int64_t> reception_ns;  // SEAL's seal_reception time, when recorded
  std::vector<std::uint8_t> data;            // the serialized (CDR) message
};

// What the db holds for one topic, from one scan of the messages table.
struct TopicStats {
  std::uint64_t count = 0;
  std::int64_t first_ns = 0, last_ns = 0;
  std::uint64_t total_bytes = 0;
  // Reception - publication over the messages that have a reception time (SEAL bags only).
  std::uint64_t latency_count = 0;
  double latency_mean_ns = 0;
  std::int64_t latency_min_ns = 0, latency_max_ns = 0;
};

class Reader;

// Messages in timestamp order (ties in insertion order). Valid while its Reader lives.
class MessageCursor {
 public:
  MessageCursor(MessageCursor&&) noexcept;
  MessageCursor& operator=(MessageCursor&&) noexcept;
  ~MessageCursor();
  // The next message into `out`; false at the end. Throws BagError (the db file named) when the
  // db cannot be read, e.g. a corrupt page.
  bool next(Message& out);

 private:
  friend class Reader;
  MessageCursor(const Reader* reader, std::unique_ptr<detail::Statement> statement);
  const Reader* reader_;
  std::unique_ptr<detail::Statement> statement_;
};

class Reader {
 public:
  // Opens and checks the bag; throws BagError naming the file and the problem: no
  // metadata.yaml, a listed .db3 missing, not an SQLite file, a rosbag2 table missing, a
  // truncated or corrupt db (with sqlite's own words), counts in metadata.yaml that disagree
  // with the db, or messages whose topic_id has no row in topics.
  explicit Reader(const std::filesystem::path& folder);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  [[nodiscard]] const std::filesystem::path& folder() const { return folder_; }
  [[nodiscard]] const std::filesystem::path& db_file() const { return db_file_; }
  [[nodiscard]] const BagMetadata& metadata() const { return metadata_; }
  // The topics table by id.
  [[nodiscard]] const std::map<int, TopicMetadata>& topics() const { return topics_; }
  // Per topic id, what the messages table holds (topics without messages are absent).
  [[nodiscard]] const std::map<int, TopicStats>& stats() const { return stats_; }
  // The schema table (0 and "" for bags older than rosbag2 schema 3).
  [[nodiscard]] int schema_version() const { return schema_version_; }
  [[nodiscard]] const std::string& ros_distro() const { return ros_distro_; }
  // Whether the db has SEAL's seal_reception table (bags from ros2 bag record do not).
  [[nodiscard]] bool has_reception_time() const { return has_reception_; }

  // The content of SEAL attachment `name` (Writer::attach), or nothing when the bag has none of
  // that name (or no seal_attachments table: bags of ros2 bag record).
  [[nodiscard]] std::optional<std::string> attachment(const std::string& name) const;
  [[nodiscard]] std::vector<std::string> attachment_names() const;

  // The messages of `topic_names` (all topics when empty) in timestamp order. Throws BagError
  // for a name that is not in the bag.
  [[nodiscard]] MessageCursor messages(const std::vector<std::string>& topic_names = {}) const;

 private:
  void check_tables();
  void load_topics();
  void load_stats();
  void load_latency();
  void check_against_metadata() const;

  std::filesystem::path folder_, db_file_;
  BagMetadata metadata_;
  std::unique_ptr<detail::Database> db_;
  std::map<int, TopicMetadata> topics_;
  std::map<int, TopicStats> stats_;
  int schema_version_ = 0;
  std::string ros_distro_;
  bool has_reception_ = false;
  bool has_attachments_ = false;
};

}  // namespace seal::bag
