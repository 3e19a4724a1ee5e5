// Writer: records serialized messages into a new rosbag2 sqlite3 bag folder.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "seal/bag/metadata.hpp"

namespace seal::bag {

namespace detail {
class Database;
class Statement;
}  // namespace detail

struct WriterOptions {
  // Messages are inserted inside one transaction that commits after this many messages or
  // bytes (whichever comes first) and on close(): one fsync per batch, so 1 MiB frames at 10 Hz
  // cost about one commit a second, and a killed recorder loses at most the open batch.
  std::size_t batch_messages = 100;
  std::size_t batch_bytes = std::size_t{8} << 20;
  std::string ros_distro = "humble";  // the schema table's ros_distro
};

// Creates `folder` (refusing an existing non-empty one) with `<folder name>_0.db3` in the
// rosbag2 schema-3 layout (tables schema, metadata, topics, messages + timestamp_idx), and
// writes metadata.yaml on close(). SEAL's reception times go to one table more,
// seal_reception(message_id, reception_timestamp), and named files to seal_attachments; rosbag2
// readers never look at either. Not
// thread-safe: one recorder thread writes.
class Writer {
 public:
  explicit Writer(const std::filesystem::path& folder, WriterOptions options = {});
  ~Writer();  // close()s; an error there is printed to stderr (call close() to see it thrown)
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Adds a topic and returns its id for write(). Adding a name again returns its id when the
  // type and format agree, else throws BagError.
  int add_topic(const TopicMetadata& topic);

  // Stores one message: `publication_ns` (the source timestamp, nanoseconds since the epoch) in
  // rosbag2's timestamp column, `reception_ns` (when this host received it, when given) in
  // seal_reception.
  void write(int topic_id, std::int64_t publication_ns, std::span<const std::uint8_t> data,
             std::optional<std::int64_t> reception_ns = std::nullopt);
  void write(const std::string& topic, std::int64_t publication_ns,
             std::span<const std::uint8_t> data,
             std::optional<std::int64_t> reception_ns = std::nullopt);

  // Stores a named file in SEAL's side table seal_attachments(name, data) (MCAP calls these
  // attachments: what a recording needs besides its messages, e.g. the run's scenario); a name
  // written again replaces the earlier content. rosbag2 readers never look at the table.
  void attach(const std::string& name, std::string_view content);

  // Commits the open batch, closes the db and writes metadata.yaml. Idempotent.
  void close();

  [[nodiscard]] const std::filesystem::path& folder() const { return folder_; }
  [[nodiscard]] const std::filesystem::path& db_file() const { return db_file_; }

 private:
  struct TopicState {
    TopicMetadata topic;
    std::uint64_t count = 0;
  };
  void commit();
  [[nodiscard]] BagMetadata metadata() const;

  std::filesystem::path folder_, db_file_;
  WriterOptions options_;
  std::unique_ptr<detail::Database> db_;
  std::unique_ptr<detail::Statement> insert_, insert_reception_;
  std::map<int, TopicState> topics_;
  std::map<std::string, int> topic_ids_;
  std::size_t pending_messages_ = 0, pending_bytes_ = 0;
  std::uint64_t message_count_ = 0;
  std::int64_t first_ns_ = 0, last_ns_ = 0;
  bool in_transaction_ = false, closed_ = false;
};

}  // namespace seal::bag
