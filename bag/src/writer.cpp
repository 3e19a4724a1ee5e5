#include "seal/bag/writer.hpp"

#include <algorithm>
#include <cstdio>
#include <system_error>

#include "seal/common/files.hpp"
#include "sqlite.hpp"

namespace seal::bag {
namespace fs = std::filesystem;

namespace {

// "out/run1/" -> "out/run1": the folder whose name the db file takes.
fs::path bag_folder(const fs::path& folder) {
  fs::path p = folder.lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  if (p.empty() || p.filename() == "." || p.filename() == "..") {
    throw BagError(folder.string() + ": a bag folder needs a name (it names the .db3 file)");
  }
  return p;
}

void create_empty_folder(const fs::path& folder) {
  std::error_code ec;
  if (fs::exists(folder, ec)) {
    if (!fs::is_directory(folder, ec)) {
      throw BagError(folder.string() + ": exists and is not a folder; a bag is a new folder");
    }
    if (!fs::is_empty(folder, ec)) {
      throw BagError(folder.string() +
                     ": output bag folder exists and is not empty; choose a new name or remove it");
    }
  }
  try {
    seal::common::create_folder(folder, "bag folder");
  } catch (const seal::common::FolderError& e) {
    throw BagError(e.what());
  }
}

// The rosbag2 schema-3 tables (rosbag2_storage_sqlite3 of Humble), unchanged, plus SEAL's side
// tables of reception times and of attachments. A side table, not a column after messages.data:
// reading a column behind a 1 MiB blob walks its overflow pages, which made scanning a 300 MiB bag
// ~10x slower.
void create_tables(detail::Database& db, const std::string& ros_distro) {
  db.exec(
      "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);"
      "CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL, "
      "metadata TEXT NOT NULL);"
      "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
      "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);"
      "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, "
      "timestamp INTEGER NOT NULL, data BLOB NOT NULL);"
      "CREATE INDEX timestamp_idx ON messages (timestamp ASC);"
      "CREATE TABLE seal_reception(message_id INTEGER PRIMARY KEY, "
      "reception_timestamp INTEGER NOT NULL);"
      "CREATE TABLE seal_attachments(name TEXT PRIMARY KEY, data BLOB NOT NULL);",
      "creating the rosbag2 tables");
  auto insert = db.prepare("INSERT INTO schema (schema_version, ros_distro) VALUES (3, ?)",
                           "writing the schema version");
  insert.bind(1, ros_distro);
  insert.step();
}

}  // namespace

Writer::Writer(const fs::path& folder, WriterOptions options)
    : folder_(bag_folder(folder)), options_(std::move(options)) {
  create_empty_folder(folder_);
  db_file_ = folder_ / (folder_.filename().string() + "_0.db3");
  db_ = std::make_unique<detail::Database>(db_file_, false);
  // Default rollback journal + synchronous=NORMAL: a recorder killed mid-batch leaves a hot
  // journal that rolls the open batch back, the committed ones intact.
  db_->exec("PRAGMA synchronous=NORMAL;", "setting synchronous=NORMAL");
  create_tables(*db_, options_.ros_distro);
  insert_ = std::make_unique<detail::Statement>(db_->prepare(
      "INSERT INTO messages (timestamp, topic_id, data) VALUES (?, ?, ?)", "inserting a message"));
  insert_reception_ = std::make_unique<detail::Statement>(
      db_->prepare("INSERT INTO seal_reception (message_id, reception_timestamp) VALUES (?, ?)",
                   "inserting a reception time"));
}

Writer::~Writer() {
  try {
    close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "seal::bag::Writer: %s\n", e.what());
  }
}

int Writer::add_topic(const TopicMetadata& topic) {
  if (closed_) throw BagError(db_file_.string() + ": add_topic after close()");
  if (const auto it = topic_ids_.find(topic.name); it != topic_ids_.end()) {
    const TopicMetadata& known = topics_.at(it->second).topic;
    if (known.type != topic.type || known.serialization_format != topic.serialization_format) {
      throw BagError(db_file_.string() + ": topic " + topic.name + " added as " + known.type +
                     " (" + known.serialization_format + ") and again as " + topic.type + " (" +
                     topic.serialization_format + ")");
    }
    return it->second;
  }
  auto insert = db_->prepare(
      "INSERT INTO topics (name, type, serialization_format, offered_qos_profiles) "
      "VALUES (?, ?, ?, ?)",
      "adding topic " + topic.name);
  insert.bind(1, topic.name);
  insert.bind(2, topic.type);
  insert.bind(3, topic.serialization_format);
  insert.bind(4, topic.offered_qos_profiles);
  insert.step();
  const int id = static_cast<int>(sqlite3_last_insert_rowid(db_->handle()));
  topics_[id] = TopicState{topic, 0};
  topic_ids_[topic.name] = id;
  return id;
}

void Writer::write(int topic_id, std::int64_t publication_ns, std::span<const std::uint8_t> data,
                   std::optional<std::int64_t> reception_ns) {
  if (closed_) throw BagError(db_file_.string() + ": write after close()");
  const auto topic = topics_.find(topic_id);
  if (topic == topics_.end()) {
    throw BagError(db_file_.string() + ": write to topic id " + std::to_string(topic_id) +
                   ", which add_topic did not return");
  }
  if (!in_transaction_) {
    db_->exec("BEGIN TRANSACTION;", "beginning a batch of messages");
    in_transaction_ = true;
  }
  insert_->bind(1, publication_ns);
  insert_->bind(2, std::int64_t{topic_id});
  insert_->bind(3, data);
  insert_->step();
  insert_->reset();
  if (reception_ns) {
    insert_reception_->bind(1, std::int64_t{sqlite3_last_insert_rowid(db_->handle())});
    insert_reception_->bind(2, *reception_ns);
    insert_reception_->step();
    insert_reception_->reset();
  }
  ++topic->second.count;
  first_ns_ = message_count_ == 0 ? publication_ns : std::min(first_ns_, publication_ns);
  last_ns_ = message_count_ == 0 ? publication_ns : std::max(last_ns_, publication_ns);
  ++message_count_;
  ++pending_messages_;
  pending_bytes_ += data.size();
  if (pending_messages_ >= options_.batch_messages || pending_bytes_ >= options_.batch_bytes) {
    commit();
  }
}

void Writer::write(const std::string& topic, std::int64_t publication_ns,
                   std::span<const std::uint8_t> data, std::optional<std::int64_t> reception_ns) {
  const auto it = topic_ids_.find(topic);
  if (it == topic_ids_.end()) {
    throw BagError(db_file_.string() + ": write to topic " + topic + ", which was not added");
  }
  write(it->second, publication_ns, data, reception_ns);
}

void Writer::attach(const std::string& name, std::string_view content) {
  if (closed_) throw BagError(db_file_.string() + ": attach after close()");
  if (name.empty()) throw BagError(db_file_.string() + ": an attachment needs a name");
  auto insert = db_->prepare("INSERT OR REPLACE INTO seal_attachments (name, data) VALUES (?, ?)",
                             "writing attachment " + name);
  insert.bind(1, name);
  insert.bind(2, std::span<const std::uint8_t>(
                     reinterpret_cast<const std::uint8_t*>(content.data()), content.size()));
  insert.step();
}

void Writer::commit() {
  if (!in_transaction_) return;
  db_->exec("COMMIT;", "committing a batch of messages");
  in_transaction_ = false;
  pending_messages_ = 0;
  pending_bytes_ = 0;
}

BagMetadata Writer::metadata() const {
  BagMetadata m;
  m.starting_time_ns = first_ns_;
  m.duration_ns = last_ns_ - first_ns_;
  m.message_count = message_count_;
  for (const auto& [id, state] : topics_) {
    m.topics_with_message_count.push_back({state.topic, state.count});
  }
  const std::string db_name = db_file_.filename().string();
  m.relative_file_paths = {db_name};
  m.files = {FileMetadata{db_name, m.starting_time_ns, m.duration_ns, m.message_count}};
  return m;
}

void Writer::close() {
  if (closed_) return;
  closed_ = true;  // a failure below is reported once, not again by the destructor
  commit();
  insert_.reset();
  insert_reception_.reset();
  const BagMetadata m = metadata();
  {
    // rosbag2 (Iron on) keeps the metadata in the db too (without the top-level key), so the
    // .db3 alone says what it holds.
    auto insert = db_->prepare("INSERT INTO metadata (metadata_version, metadata) VALUES (?, ?)",
                               "writing the metadata row");
    insert.bind(1, std::int64_t{m.version});
    insert.bind(2, metadata_yaml(m, false));
    insert.step();
  }
  db_->close();
  // metadata.yaml last: its presence says the recording finished.
  try {
    seal::common::write_file_atomic(folder_ / kMetadataFile, metadata_yaml(m));
  } catch (const std::runtime_error& e) {
    throw BagError(e.what());
  }
}

}  // namespace seal::bag
