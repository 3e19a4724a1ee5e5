#include "seal/bag/reader.hpp"

#include <algorithm>
#include <set>
#include <system_error>

#include "sqlite.hpp"

namespace seal::bag {
namespace fs = std::filesystem;

namespace {

// The db file metadata.yaml names: relative to the bag folder (Humble on), or to its parent
// (Foxy wrote "<folder>/<folder>_0.db3").
fs::path db_path(const fs::path& folder, const BagMetadata& m, const fs::path& metadata_file) {
  if (m.storage_identifier != "sqlite3") {
    throw BagError(metadata_file.string() + ": storage_identifier is '" + m.storage_identifier +
                   "'; seal::bag reads sqlite3 bags only");
  }
  if (!m.compression_format.empty()) {
    throw BagError(metadata_file.string() + ": compression_format is '" + m.compression_format +
                   "'; seal::bag reads uncompressed bags only");
  }
  if (m.relative_file_paths.size() != 1) {
    throw BagError(metadata_file.string() + ": relative_file_paths lists " +
                   std::to_string(m.relative_file_paths.size()) +
                   " files; seal::bag reads bags of exactly one .db3 (no split bags)");
  }
  const fs::path rel = m.relative_file_paths.front();
  std::error_code ec;
  if (fs::exists(folder / rel, ec)) return folder / rel;
  if (fs::exists(folder.parent_path() / rel, ec)) return folder.parent_path() / rel;
  throw BagError((folder / rel).string() + ": missing (" + metadata_file.string() +
                 " lists it in relative_file_paths)");
}

std::string quoted_list(const std::set<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

}  // namespace

Reader::Reader(const fs::path& folder) : folder_(folder) {
  std::error_code ec;
  if (!fs::is_directory(folder_, ec)) {
    throw BagError(folder_.string() + (fs::exists(folder_, ec)
                                           ? ": not a folder (a bag is a folder)"
                                           : ": no such bag folder"));
  }
  const fs::path metadata_file = folder_ / kMetadataFile;
  if (!fs::exists(metadata_file, ec)) {
    throw BagError(metadata_file.string() +
                   ": missing; not a rosbag2 bag, or its recording did not finish (metadata.yaml "
                   "is written when the recorder closes the bag)");
  }
  metadata_ = read_metadata(metadata_file);
  db_file_ = db_path(folder_, metadata_, metadata_file);
  db_ = std::make_unique<detail::Database>(db_file_, true);
  check_tables();
  load_topics();
  load_stats();
  check_against_metadata();
}

Reader::~Reader() = default;

void Reader::check_tables() {
  std::set<std::string> tables;
  auto list =
      db_->prepare("SELECT name FROM sqlite_master WHERE type = 'table'", "listing its tables");
  while (list.step()) tables.insert(list.text(0));
  for (const char* required : {"topics", "messages"}) {
    if (tables.count(required) == 0) {
      throw BagError(db_file_.string() + ": no table '" + required +
                     "' (a rosbag2 sqlite3 bag has schema, metadata, topics and messages; this "
                     "file has " +
                     quoted_list(tables) + ")");
    }
  }
  if (tables.count("schema") != 0) {
    auto schema = db_->prepare("SELECT schema_version, ros_distro FROM schema", "reading schema");
    if (schema.step()) {
      schema_version_ = static_cast<int>(schema.int64(0));
      ros_distro_ = schema.text(1);
    }
  }
  std::set<std::string> columns;
  auto info = db_->prepare("PRAGMA table_info(messages)", "reading the messages columns");
  while (info.step()) columns.insert(info.text(1));
  for (const char* required : {"id", "topic_id", "timestamp", "data"}) {
    if (columns.count(required) == 0) {
      throw BagError(db_file_.string() + ": table messages has no column '" + required +
                     "' (it has " + quoted_list(columns) + ")");
    }
  }
  has_reception_ = tables.count("seal_reception") != 0;
  has_attachments_ = tables.count("seal_attachments") != 0;
}

std::optional<std::string> Reader::attachment(const std::string& name) const {
  if (!has_attachments_) return std::nullopt;
  auto q = db_->prepare("SELECT data FROM seal_attachments WHERE name = ?",
                        "reading attachment " + name);
  q.bind(1, name);
  if (!q.step()) return std::nullopt;
  const auto bytes = q.blob(0);
  return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

std::vector<std::string> Reader::attachment_names() const {
  std::vector<std::string> out;
  if (!has_attachments_) return out;
  auto q = db_->prepare("SELECT name FROM seal_attachments ORDER BY name", "listing attachments");
  while (q.step()) out.push_back(q.text(0));
  return out;
}

void Reader::load_topics() {
  auto q = db_->prepare(
      "SELECT id, name, type, serialization_format, offered_qos_profiles FROM topics ORDER BY id",
      "reading table topics");
  while (q.step()) {
    topics_[static_cast<int>(q.int64(0))] =
        TopicMetadata{q.text(1), q.text(2), q.text(3), q.text(4)};
  }
}

void Reader::load_stats() {
  // One plain scan, aggregated here: length(data) reads the record header, not the blob, but a
  // GROUP BY would copy every blob into its sorter (~100x slower on 1 MiB frames).
  auto q = db_->prepare("SELECT topic_id, timestamp, length(data) FROM messages",
                        "counting its messages");
  while (q.step()) {
    const std::int64_t t = q.int64(1);
    TopicStats& s = stats_[static_cast<int>(q.int64(0))];
    s.first_ns = s.count == 0 ? t : std::min(s.first_ns, t);
    s.last_ns = s.count == 0 ? t : std::max(s.last_ns, t);
    ++s.count;
    s.total_bytes += static_cast<std::uint64_t>(q.int64(2));
  }
  if (has_reception_) load_latency();
  for (const auto& [id, s] : stats_) {
    if (topics_.count(id) != 0) continue;
    auto first = db_->prepare("SELECT min(id) FROM messages WHERE topic_id = ?",
                              "finding a message of an unknown topic");
    first.bind(1, std::int64_t{id});
    first.step();
    throw BagError(db_file_.string() + ": " + std::to_string(s.count) +
                   " messages (the first with id " + std::to_string(first.int64(0)) +
                   ") have topic_id " + std::to_string(id) + ", which no row of table topics has");
  }
}

void Reader::load_latency() {
  auto q = db_->prepare(
      "SELECT m.topic_id, count(*), avg(r.reception_timestamp - m.timestamp), "
      "min(r.reception_timestamp - m.timestamp), max(r.reception_timestamp - m.timestamp) "
      "FROM seal_reception r JOIN messages m ON m.id = r.message_id GROUP BY m.topic_id",
      "reading table seal_reception");
  while (q.step()) {
    TopicStats& s = stats_[static_cast<int>(q.int64(0))];
    s.latency_count = static_cast<std::uint64_t>(q.int64(1));
    s.latency_mean_ns = q.real(2);
    s.latency_min_ns = q.int64(3);
    s.latency_max_ns = q.int64(4);
  }
}

void Reader::check_against_metadata() const {
  const std::string meta = (folder_ / kMetadataFile).string();
  std::uint64_t total = 0;
  for (const auto& [id, s] : stats_) total += s.count;
  if (metadata_.message_count != total) {
    throw BagError(meta + ": message_count is " + std::to_string(metadata_.message_count) +
                   " but " + db_file_.string() + " holds " + std::to_string(total) + " messages");
  }
  if (!metadata_.files.empty() && metadata_.files.front().message_count != total) {
    throw BagError(meta + ": files[0].message_count is " +
                   std::to_string(metadata_.files.front().message_count) + " but " +
                   db_file_.string() + " holds " + std::to_string(total) + " messages");
  }
  std::set<std::string> listed;
  for (const auto& t : metadata_.topics_with_message_count) {
    listed.insert(t.topic.name);
    int id = -1;
    for (const auto& [tid, topic] : topics_) {
      if (topic.name == t.topic.name) id = tid;
    }
    if (id < 0) {
      throw BagError(meta + ": lists topic " + t.topic.name + ", which table topics of " +
                     db_file_.string() + " does not have");
    }
    const auto s = stats_.find(id);
    const std::uint64_t count = s == stats_.end() ? 0 : s->second.count;
    if (count != t.message_count) {
      throw BagError(meta + ": topic " + t.topic.name + " has message_count " +
                     std::to_string(t.message_count) + " but " + db_file_.string() + " holds " +
                     std::to_string(count) + " messages of it");
    }
  }
  for (const auto& [id, s] : stats_) {
    if (listed.count(topics_.at(id).name) == 0) {
      throw BagError(meta + ": topics_with_message_count lacks topic " + topics_.at(id).name +
                     ", of which " + db_file_.string() + " holds " + std::to_string(s.count) +
                     " messages");
    }
  }
}

MessageCursor Reader::messages(const std::vector<std::string>& topic_names) const {
  std::string ids;
  for (const auto& name : topic_names) {
    int id = -1;
    std::set<std::string> names;
    for (const auto& [tid, topic] : topics_) {
      names.insert(topic.name);
      if (topic.name == name) id = tid;
    }
    if (id < 0) {
      throw BagError(folder_.string() + ": no topic " + name + " in the bag (it has " +
                     quoted_list(names) + ")");
    }
    ids += (ids.empty() ? "" : ", ") + std::to_string(id);
  }
  // timestamp_idx orders by (timestamp, rowid): the scan needs no sort.
  const std::string sql =
      std::string("SELECT m.topic_id, m.timestamp, ") +
      (has_reception_ ? "r.reception_timestamp" : "NULL") + ", m.data FROM messages m" +
      (has_reception_ ? " LEFT JOIN seal_reception r ON r.message_id = m.id" : "") +
      (ids.empty() ? "" : " WHERE m.topic_id IN (" + ids + ")") + " ORDER BY m.timestamp, m.id";
  return MessageCursor(
      this, std::make_unique<detail::Statement>(db_->prepare(sql, "reading its messages")));
}

MessageCursor::MessageCursor(const Reader* reader, std::unique_ptr<detail::Statement> statement)
    : reader_(reader), statement_(std::move(statement)) {}
MessageCursor::MessageCursor(MessageCursor&&) noexcept = default;
MessageCursor& MessageCursor::operator=(MessageCursor&&) noexcept = default;
MessageCursor::~MessageCursor() = default;

bool MessageCursor::next(Message& out) {
  if (!statement_ || !statement_->step()) return false;
  const auto& s = *statement_;
  out.topic_id = static_cast<int>(s.int64(0));
  out.topic = reader_->topics().at(out.topic_id).name;
  out.publication_ns = s.int64(1);
  out.reception_ns = s.is_null(2) ? std::nullopt : std::optional<std::int64_t>(s.int64(2));
  const auto data = s.blob(3);
  out.data.assign(data.begin(), data.end());
  return true;
}

}  // namespace seal::bag
