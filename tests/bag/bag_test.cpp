// seal::bag: Writer -> Reader round trip with hand-computed counts, times and rates; the db as
// the sqlite3 CLI sees it; metadata.yaml against the db; the error for each broken bag; and
// seal-bag info run as a process.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "seal/bag/info.hpp"
#include "seal/bag/reader.hpp"
#include "seal/bag/writer.hpp"
#include "seal/common/files.hpp"
#include "seal/common/process.hpp"

namespace fs = std::filesystem;
using seal::bag::BagError;

namespace {

constexpr std::int64_t kT0 = 1704067200000000000;  // 2024-01-01 00:00:00 UTC
constexpr std::int64_t kMs = 1000000;

// This run's scratch folder, removed when the tests end.
fs::path scratch() {
  return fs::temp_directory_path() / ("seal_bag_test_" + std::to_string(::getpid()));
}

class Scratch : public ::testing::Environment {
 public:
  void TearDown() override { fs::remove_all(scratch()); }
};
const auto* const kScratch = ::testing::AddGlobalTestEnvironment(new Scratch);

// A fresh folder for the running test; the bag goes to <folder>/bag.
fs::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = scratch() / info->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::uint8_t> bytes(std::size_t n, std::uint8_t fill) {
  return std::vector<std::uint8_t>(n, fill);
}

// Three topics with known timestamps, written out of time order and in batches of 4:
//   /a  10 x 100 B at t0 + 0, 100, ..., 900 ms, received 5 ms later  -> 10 Hz
//   /b   5 messages of 10, 20, 30, 40, 50 B at t0 + 50, 300, ..., 1050 ms  -> 4 Hz
//   /c   1 x 7 B at t0 + 2000 ms                                          -> no rate
// 16 messages, 1157 bytes, start t0, duration 2 s.
fs::path write_reference_bag(const fs::path& dir) {
  seal::bag::WriterOptions options;
  options.batch_messages = 4;
  seal::bag::Writer w(dir / "bag", options);
  const int a = w.add_topic({"/a", "seal_msgs/msg/A", "cdr", ""});
  const int b = w.add_topic({"/b", "seal_msgs/msg/B", "cdr", ""});
  const int c = w.add_topic({"/c", "seal_msgs/msg/C", "cdr", ""});
  w.write(c, kT0 + 2000 * kMs, bytes(7, 0xc));
  for (int i = 0; i < 5; ++i) {
    w.write(b, kT0 + 50 * kMs + i * 250 * kMs, bytes(10 * (i + 1), 0xb));
  }
  for (int i = 0; i < 10; ++i) {
    w.write(a, kT0 + i * 100 * kMs, bytes(100, static_cast<std::uint8_t>(i)),
            kT0 + i * 100 * kMs + 5 * kMs);
  }
  w.close();
  return dir / "bag";
}

fs::path db_of(const fs::path& bag) { return bag / "bag_0.db3"; }

// The sqlite3 CLI's output (rows as a|b lines) for `sql` on `db`.
std::string sqlite(const fs::path& db, const std::string& sql) {
  std::string out;
  const int rc = seal::common::run_capture({"sqlite3", db.string(), sql}, &out);
  EXPECT_EQ(rc, 0) << out;
  return out;
}

// The BagError text of opening `bag`; "" (and a failure) when it opens.
std::string open_error(const fs::path& bag) {
  try {
    const seal::bag::Reader r(bag);
  } catch (const BagError& e) {
    return e.what();
  }
  ADD_FAILURE() << bag << " opened";
  return "";
}

int run_seal_bag(const std::vector<std::string>& args, std::string* out) {
  const char* bin = std::getenv("SEAL_BIN_DIR");
  std::vector<std::string> argv{std::string(bin ? bin : ".") + "/seal-bag"};
  argv.insert(argv.end(), args.begin(), args.end());
  return seal::common::run_capture(argv, out);
}

void replace_in_file(const fs::path& file, const std::string& from, const std::string& to) {
  std::string text = seal::common::read_file(file);
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << file;
  text.replace(at, from.size(), to);
  seal::common::write_file_atomic(file, text);
}

}  // namespace

TEST(Bag, RoundTripCountsTimesAndRates) {
  const fs::path bag = write_reference_bag(test_dir());
  const seal::bag::Reader r(bag);
  ASSERT_EQ(r.topics().size(), 3u);
  EXPECT_TRUE(r.has_reception_time());
  EXPECT_EQ(r.schema_version(), 3);
  EXPECT_EQ(r.ros_distro(), "humble");
  const seal::bag::BagInfo info = seal::bag::info(r);
  EXPECT_EQ(info.message_count, 16u);
  EXPECT_EQ(info.start_ns, kT0);
  EXPECT_EQ(info.end_ns, kT0 + 2000 * kMs);
  EXPECT_EQ(info.duration_ns, 2000 * kMs);
  ASSERT_EQ(info.topics.size(), 3u);
  const auto& a = info.topics[0];
  EXPECT_EQ(a.topic.name, "/a");
  EXPECT_EQ(a.topic.type, "seal_msgs/msg/A");
  EXPECT_EQ(a.message_count, 10u);
  EXPECT_EQ(a.first_ns, kT0);
  EXPECT_EQ(a.last_ns, kT0 + 900 * kMs);
  EXPECT_DOUBLE_EQ(*a.rate_hz, 10.0);  // 9 intervals over 0.9 s
  EXPECT_EQ(a.total_bytes, 1000u);
  EXPECT_DOUBLE_EQ(a.mean_bytes, 100.0);
  EXPECT_EQ(a.latency_count, 10u);
  EXPECT_DOUBLE_EQ(*a.latency_mean_ms, 5.0);
  EXPECT_DOUBLE_EQ(*a.latency_max_ms, 5.0);
  const auto& b = info.topics[1];
  EXPECT_EQ(b.message_count, 5u);
  EXPECT_EQ(b.first_ns, kT0 + 50 * kMs);
  EXPECT_EQ(b.last_ns, kT0 + 1050 * kMs);
  EXPECT_DOUBLE_EQ(*b.rate_hz, 4.0);  // 4 intervals over 1 s
  EXPECT_EQ(b.total_bytes, 150u);
  EXPECT_DOUBLE_EQ(b.mean_bytes, 30.0);
  EXPECT_EQ(b.latency_count, 0u);
  EXPECT_FALSE(b.latency_mean_ms);
  const auto& c = info.topics[2];
  EXPECT_EQ(c.message_count, 1u);
  EXPECT_FALSE(c.rate_hz);
  EXPECT_EQ(c.total_bytes, 7u);
  EXPECT_EQ(info.files.size(), 1u);
  EXPECT_EQ(info.files[0].path, "bag_0.db3");
  EXPECT_EQ(info.files[0].size_bytes, fs::file_size(db_of(bag)));
  EXPECT_EQ(info.bag_size_bytes, fs::file_size(db_of(bag)) + fs::file_size(bag / "metadata.yaml"));
}

TEST(Bag, MessagesComeInTimestampOrderAndFilterByTopic) {
  const fs::path bag = write_reference_bag(test_dir());
  const seal::bag::Reader r(bag);
  auto all = r.messages();
  seal::bag::Message m;
  std::vector<std::string> topics;
  std::int64_t last = 0;
  while (all.next(m)) {
    EXPECT_GE(m.publication_ns, last);
    last = m.publication_ns;
    topics.push_back(m.topic);
  }
  ASSERT_EQ(topics.size(), 16u);
  // t0 + 0 ms /a, 50 /b, 100 /a, 200 /a, 300 /b and /a, ..., 2000 /c
  EXPECT_EQ(topics[0], "/a");
  EXPECT_EQ(topics[1], "/b");
  EXPECT_EQ(topics[2], "/a");
  EXPECT_EQ(topics[4], "/b");  // /b at 300 ms was inserted before /a at 300 ms
  EXPECT_EQ(topics[5], "/a");
  EXPECT_EQ(topics.back(), "/c");

  auto only_a = r.messages({"/a"});
  int n = 0;
  while (only_a.next(m)) {
    EXPECT_EQ(m.topic, "/a");
    EXPECT_EQ(m.publication_ns, kT0 + n * 100 * kMs);
    ASSERT_TRUE(m.reception_ns);
    EXPECT_EQ(*m.reception_ns - m.publication_ns, 5 * kMs);
    EXPECT_EQ(m.data, bytes(100, static_cast<std::uint8_t>(n)));
    ++n;
  }
  EXPECT_EQ(n, 10);
  auto only_b = r.messages({"/b"});
  ASSERT_TRUE(only_b.next(m));
  EXPECT_FALSE(m.reception_ns);
  EXPECT_EQ(m.data.size(), 10u);
  try {
    (void)r.messages({"/nope"});
    FAIL() << "unknown topic accepted";
  } catch (const BagError& e) {
    EXPECT_NE(std::string(e.what()).find("no topic /nope in the bag (it has /a, /b, /c)"),
              std::string::npos)
        << e.what();
  }
}

TEST(Bag, SqliteCliSeesTheRosbag2Tables) {
  const fs::path db = db_of(write_reference_bag(test_dir()));
  EXPECT_EQ(sqlite(db, "SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name"),
            "messages\nmetadata\nschema\nseal_attachments\nseal_reception\ntopics\n");
  EXPECT_EQ(sqlite(db, "SELECT name FROM sqlite_master WHERE type = 'index' ORDER BY name"),
            "sqlite_autoindex_seal_attachments_1\ntimestamp_idx\n");
  EXPECT_EQ(sqlite(db, "SELECT count(*) FROM messages"), "16\n");
  EXPECT_EQ(sqlite(db, "SELECT schema_version, ros_distro FROM schema"), "3|humble\n");
  EXPECT_EQ(sqlite(db, "SELECT id, name, type, serialization_format FROM topics ORDER BY id"),
            "1|/a|seal_msgs/msg/A|cdr\n2|/b|seal_msgs/msg/B|cdr\n3|/c|seal_msgs/msg/C|cdr\n");
  // rosbag2's own read query (rosbag2_storage_sqlite3 selects its columns by name).
  EXPECT_EQ(sqlite(db,
                   "SELECT length(data), timestamp, topics.name FROM messages JOIN topics ON "
                   "messages.topic_id = topics.id ORDER BY timestamp LIMIT 2"),
            "100|1704067200000000000|/a\n10|1704067200050000000|/b\n");
  EXPECT_EQ(sqlite(db, "SELECT count(*), min(reception_timestamp) FROM seal_reception"),
            "10|1704067200005000000\n");
  EXPECT_EQ(sqlite(db, "SELECT metadata_version, length(metadata) > 0 FROM metadata"), "5|1\n");
}

TEST(Bag, MetadataYamlMatchesTheDb) {
  const fs::path bag = write_reference_bag(test_dir());
  const YAML::Node root = YAML::LoadFile((bag / "metadata.yaml").string());
  const YAML::Node m = root["rosbag2_bagfile_information"];
  ASSERT_TRUE(m);
  EXPECT_EQ(m["version"].as<int>(), 5);
  EXPECT_EQ(m["storage_identifier"].as<std::string>(), "sqlite3");
  EXPECT_EQ(m["duration"]["nanoseconds"].as<std::int64_t>(), 2000 * kMs);
  EXPECT_EQ(m["starting_time"]["nanoseconds_since_epoch"].as<std::int64_t>(), kT0);
  EXPECT_EQ(m["message_count"].as<std::string>(),
            sqlite(db_of(bag), "SELECT count(*) FROM messages").substr(0, 2));
  EXPECT_EQ(m["compression_format"].as<std::string>(), "");
  EXPECT_EQ(m["compression_mode"].as<std::string>(), "");
  ASSERT_EQ(m["relative_file_paths"].size(), 1u);
  EXPECT_EQ(m["relative_file_paths"][0].as<std::string>(), "bag_0.db3");
  ASSERT_EQ(m["files"].size(), 1u);
  EXPECT_EQ(m["files"][0]["path"].as<std::string>(), "bag_0.db3");
  EXPECT_EQ(m["files"][0]["message_count"].as<int>(), 16);
  EXPECT_EQ(m["files"][0]["duration"]["nanoseconds"].as<std::int64_t>(), 2000 * kMs);
  // Per topic: name, type, format, QoS and the count the db holds.
  std::string from_yaml;
  for (const auto& t : m["topics_with_message_count"]) {
    const auto meta = t["topic_metadata"];
    from_yaml += meta["name"].as<std::string>() + "|" + meta["type"].as<std::string>() + "|" +
                 meta["serialization_format"].as<std::string>() + "|" +
                 t["message_count"].as<std::string>() + "\n";
    EXPECT_TRUE(meta["offered_qos_profiles"]);
  }
  EXPECT_EQ(from_yaml, sqlite(db_of(bag),
                              "SELECT t.name, t.type, t.serialization_format, count(m.id) FROM "
                              "topics t LEFT JOIN messages m ON m.topic_id = t.id GROUP BY t.id "
                              "ORDER BY t.id"));
}

TEST(Bag, WriterClosesInItsDestructorAndEmptyTopicsCount) {
  const fs::path dir = test_dir();
  {
    seal::bag::Writer w(dir / "bag/");  // a trailing slash still names the db bag_0.db3
    w.add_topic({"/quiet", "seal_msgs/msg/Q", "cdr", ""});
    w.write(w.add_topic({"/x", "seal_msgs/msg/X", "cdr", ""}), kT0, bytes(3, 1));
    EXPECT_EQ(w.add_topic({"/x", "seal_msgs/msg/X", "cdr", ""}), 2);
    EXPECT_THROW(w.add_topic({"/x", "seal_msgs/msg/Other", "cdr", ""}), BagError);
    w.write("/x", kT0 + 1, bytes(4, 2));  // by name
    w.write("/x", kT0 + 1, {});           // an empty payload is a zero-length blob, not NULL
    EXPECT_THROW(w.write("/y", kT0, bytes(1, 0)), BagError);
    EXPECT_THROW(w.write(7, kT0, bytes(1, 0)), BagError);
  }
  const seal::bag::Reader r(dir / "bag");
  const auto info = seal::bag::info(r);
  ASSERT_EQ(info.topics.size(), 2u);
  EXPECT_EQ(info.topics[0].message_count, 0u);
  EXPECT_EQ(info.topics[1].message_count, 3u);
  EXPECT_EQ(info.topics[1].total_bytes, 7u);
  EXPECT_EQ(info.duration_ns, 1);
}

TEST(Bag, AttachmentsRoundTripAndAreReplacedByName) {
  const fs::path dir = test_dir();
  {
    seal::bag::Writer w(dir / "bag");
    w.attach("scenario.yaml", "name: a\n");
    w.attach("empty", "");
    w.attach("scenario.yaml", "name: b\n");  // replaces
    EXPECT_THROW(w.attach("", "x"), BagError);
    w.close();
    EXPECT_THROW(w.attach("late", "x"), BagError);
  }
  const seal::bag::Reader r(dir / "bag");
  EXPECT_EQ(r.attachment("scenario.yaml"), std::optional<std::string>("name: b\n"));
  EXPECT_EQ(r.attachment("empty"), std::optional<std::string>(""));
  EXPECT_EQ(r.attachment("absent"), std::nullopt);
  EXPECT_EQ(r.attachment_names(), (std::vector<std::string>{"empty", "scenario.yaml"}));
  EXPECT_EQ(
      sqlite(db_of(dir / "bag"), "SELECT name, length(data) FROM seal_attachments ORDER BY name"),
      "empty|0\nscenario.yaml|8\n");
}

TEST(Bag, InfoShowsTheRecordersDropsPerTopic) {
  const fs::path dir = test_dir();
  {
    seal::bag::Writer w(dir / "bag");
    w.write(w.add_topic({"/a", "seal_msgs/msg/A", "cdr", ""}), kT0, bytes(3, 1));
    w.write(w.add_topic({"/b", "seal_msgs/msg/B", "cdr", ""}), kT0, bytes(3, 1));
    w.attach(seal::bag::kDroppedAttachment, R"({"/a": 4, "/b": 0, "/gone": 2})");
  }
  const auto info = seal::bag::info(seal::bag::Reader(dir / "bag"));
  EXPECT_EQ(info.topics[0].dropped, std::optional<std::uint64_t>(4));
  EXPECT_EQ(info.topics[1].dropped, std::optional<std::uint64_t>(0));
  EXPECT_EQ(info.dropped_total, std::optional<std::uint64_t>(6));
  EXPECT_EQ(info.dropped_without_messages, (std::map<std::string, std::uint64_t>{{"/gone", 2}}));
  const std::string text = seal::bag::format_info(info);
  EXPECT_NE(
      text.find("Dropped:    6 (messages the recorder could not store); /gone 2 (none stored)\n"),
      std::string::npos)
      << text;
  EXPECT_NE(text.find("latency mean/max ms  dropped"), std::string::npos) << text;
  const auto j = nlohmann::json::parse(seal::bag::info_json(info));
  EXPECT_EQ(j["dropped_total"], 6);
  EXPECT_EQ(j["topics"][0]["dropped"], 4);
  // A bag without the attachment (not SEAL-recorded) has no dropped column.
  const auto plain = seal::bag::info(seal::bag::Reader(write_reference_bag(test_dir() / "plain")));
  EXPECT_FALSE(plain.dropped_total);
  EXPECT_EQ(seal::bag::format_info(plain).find("dropped"), std::string::npos);
}

TEST(BagErrors, AMalformedDropsAttachmentIsNamed) {
  for (const char* bad : {"[1]", "{\"/a\": -1}", "{\"/a\": \"x\"}", "not json"}) {
    const fs::path dir = test_dir() / std::to_string(std::hash<std::string>{}(bad));
    {
      seal::bag::Writer w(dir / "bag");
      w.attach(seal::bag::kDroppedAttachment, bad);
    }
    try {
      (void)seal::bag::info(seal::bag::Reader(dir / "bag"));
      ADD_FAILURE() << bad;
    } catch (const BagError& e) {
      EXPECT_NE(std::string(e.what()).find("bag_0.db3: attachment dropped.json: "),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(Bag, ReadsABagInTheExactRosbag2Layout) {
  // A bag as `ros2 bag record` (Humble) writes it: no reception_timestamp column.
  const fs::path bag = test_dir() / "ros";
  fs::create_directories(bag);
  sqlite(bag / "ros_0.db3",
         "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL);"
         "INSERT INTO schema VALUES(3,'humble');"
         "CREATE TABLE metadata(id INTEGER PRIMARY KEY,metadata_version INTEGER NOT NULL,"
         "metadata TEXT NOT NULL);"
         "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
         "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL);"
         "CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,"
         "timestamp INTEGER NOT NULL, data BLOB NOT NULL);"
         "CREATE INDEX timestamp_idx ON messages (timestamp ASC);"
         "INSERT INTO topics VALUES(1,'/chatter','std_msgs/msg/String','cdr','');"
         "INSERT INTO messages VALUES(1,1,100,x'0001000006000000');"
         "INSERT INTO messages VALUES(2,1,600,x'00010000060000000000');");
  seal::common::write_file_atomic(bag / "metadata.yaml", R"(rosbag2_bagfile_information:
  version: 5
  storage_identifier: sqlite3
  duration:
    nanoseconds: 500
  starting_time:
    nanoseconds_since_epoch: 100
  message_count: 2
  topics_with_message_count:
    - topic_metadata:
        name: /chatter
        type: std_msgs/msg/String
        serialization_format: cdr
        offered_qos_profiles: ""
      message_count: 2
  compression_format: ""
  compression_mode: ""
  relative_file_paths:
    - ros_0.db3
  files:
    - path: ros_0.db3
      starting_time:
        nanoseconds_since_epoch: 100
      duration:
        nanoseconds: 500
      message_count: 2
)");
  const seal::bag::Reader r(bag);
  EXPECT_FALSE(r.has_reception_time());
  EXPECT_EQ(r.attachment("scenario.yaml"), std::nullopt);
  EXPECT_TRUE(r.attachment_names().empty());
  const auto info = seal::bag::info(r);
  ASSERT_EQ(info.topics.size(), 1u);
  EXPECT_DOUBLE_EQ(*info.topics[0].rate_hz, 2e6);  // 1 interval of 500 ns
  EXPECT_EQ(info.topics[0].total_bytes, 18u);
  seal::bag::Message m;
  auto cursor = r.messages();
  ASSERT_TRUE(cursor.next(m));
  EXPECT_FALSE(m.reception_ns);
  EXPECT_EQ(m.data.size(), 8u);
}

TEST(Bag, AKilledRecorderKeepsItsCommittedBatches) {
  const fs::path bag = test_dir() / "bag";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // the recorder: 10 messages in batches of 4, then killed before close()
    seal::bag::WriterOptions options;
    options.batch_messages = 4;
    seal::bag::Writer w(bag, options);
    const int id = w.add_topic({"/a", "seal_msgs/msg/A", "cdr", ""});
    for (int i = 0; i < 10; ++i) w.write(id, kT0 + i, bytes(1000, 1));
    ::raise(SIGKILL);
  }
  EXPECT_EQ(seal::common::wait_exit(pid), 128 + SIGKILL);
  // Two batches committed; the open one (2 messages) rolled back by sqlite's hot journal.
  EXPECT_EQ(sqlite(db_of(bag), "SELECT count(*) FROM messages"), "8\n");
  EXPECT_EQ(sqlite(db_of(bag), "PRAGMA integrity_check"), "ok\n");
  const std::string e = open_error(bag);
  EXPECT_NE(e.find("metadata.yaml: missing; not a rosbag2 bag, or its recording did not finish"),
            std::string::npos)
      << e;
}

TEST(BagErrors, ExistingNonEmptyOutputFolder) {
  const fs::path dir = test_dir() / "bag";
  fs::create_directories(dir);
  std::ofstream(dir / "notes.txt") << "x";
  try {
    seal::bag::Writer w(dir);
    FAIL() << "wrote into a non-empty folder";
  } catch (const BagError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir.string() +
                  ": output bag folder exists and is not empty; choose a new name or remove it");
  }
  // An existing empty folder is fine.
  fs::remove(dir / "notes.txt");
  seal::bag::Writer w(dir);
  w.close();
  EXPECT_TRUE(fs::exists(dir / "metadata.yaml"));
}

TEST(BagErrors, TruncatedDb) {
  const fs::path bag = write_reference_bag(test_dir());
  const auto size = fs::file_size(db_of(bag));
  fs::resize_file(db_of(bag), size / 2);
  const std::string e = open_error(bag);
  EXPECT_NE(e.find(db_of(bag).string() + ": corrupt SQLite database"), std::string::npos) << e;
  EXPECT_NE(e.find("(sqlite: database disk image is malformed)"), std::string::npos) << e;
  EXPECT_NE(e.find("but the file has " + std::to_string(size / 2) + " bytes: truncated"),
            std::string::npos)
      << e;
}

TEST(BagErrors, GarbageDb) {
  const fs::path bag = write_reference_bag(test_dir());
  const auto size = fs::file_size(db_of(bag));
  std::string junk(size, '\0');
  std::uint32_t x = 12345;
  for (auto& ch : junk) {
    x = x * 1103515245u + 12345u;
    ch = static_cast<char>(x >> 24);
  }
  seal::common::write_file_atomic(db_of(bag), junk);
  EXPECT_EQ(open_error(bag),
            db_of(bag).string() + ": not an SQLite database (sqlite: file is not a database)");
}

TEST(BagErrors, MissingMetadataYaml) {
  const fs::path bag = write_reference_bag(test_dir());
  fs::remove(bag / "metadata.yaml");
  const std::string e = open_error(bag);
  EXPECT_EQ(e.rfind((bag / "metadata.yaml").string() + ": missing; not a rosbag2 bag, or its "
                                                       "recording did not finish",
                    0),
            0u)
      << e;
}

TEST(BagErrors, MissingDb) {
  const fs::path bag = write_reference_bag(test_dir());
  fs::remove(db_of(bag));
  EXPECT_EQ(open_error(bag), db_of(bag).string() + ": missing (" +
                                 (bag / "metadata.yaml").string() +
                                 " lists it in relative_file_paths)");
}

TEST(BagErrors, MessageCountDisagrees) {
  const fs::path bag = write_reference_bag(test_dir());
  replace_in_file(bag / "metadata.yaml", "  message_count: 16", "  message_count: 17");
  EXPECT_EQ(open_error(bag), (bag / "metadata.yaml").string() + ": message_count is 17 but " +
                                 db_of(bag).string() + " holds 16 messages");
}

TEST(BagErrors, FileMessageCountDisagrees) {
  const fs::path bag = write_reference_bag(test_dir());
  replace_in_file(bag / "metadata.yaml", "      message_count: 16", "      message_count: 15");
  EXPECT_EQ(open_error(bag), (bag / "metadata.yaml").string() +
                                 ": files[0].message_count is 15 but " + db_of(bag).string() +
                                 " holds 16 messages");
}

TEST(BagErrors, OutputFolderIsAFile) {
  const fs::path file = test_dir() / "bag";
  std::ofstream(file) << "x";
  try {
    seal::bag::Writer w(file / "inner");
    FAIL() << "created a bag below a file";
  } catch (const BagError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

TEST(BagErrors, TopicMessageCountDisagrees) {
  const fs::path bag = write_reference_bag(test_dir());
  sqlite(db_of(bag), "DELETE FROM messages WHERE id = (SELECT max(id) FROM messages)");
  replace_in_file(bag / "metadata.yaml", "  message_count: 16", "  message_count: 15");
  replace_in_file(bag / "metadata.yaml", "      message_count: 16", "      message_count: 15");
  EXPECT_EQ(open_error(bag), (bag / "metadata.yaml").string() +
                                 ": topic /a has message_count 10 but " + db_of(bag).string() +
                                 " holds 9 messages of it");
}

TEST(BagErrors, StorageWeCannotRead) {
  const fs::path bag = write_reference_bag(test_dir());
  const std::string meta = (bag / "metadata.yaml").string();
  replace_in_file(bag / "metadata.yaml", "storage_identifier: sqlite3", "storage_identifier: mcap");
  EXPECT_EQ(open_error(bag),
            meta + ": storage_identifier is 'mcap'; seal::bag reads sqlite3 bags only");
  replace_in_file(bag / "metadata.yaml", "storage_identifier: mcap", "storage_identifier: sqlite3");
  replace_in_file(bag / "metadata.yaml", "    - bag_0.db3\n", "    - bag_0.db3\n    - bag_1.db3\n");
  EXPECT_EQ(open_error(bag), meta +
                                 ": relative_file_paths lists 2 files; seal::bag reads bags of "
                                 "exactly one .db3 (no split bags)");
}

TEST(Bag, EmptyBagInfo) {
  const fs::path dir = test_dir();
  seal::bag::Writer(dir / "bag").close();
  const seal::bag::Reader r(dir / "bag");
  const std::string text = seal::bag::format_info(seal::bag::info(r));
  EXPECT_NE(text.find("Messages:   0\nTopics:     0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("Start:      -\n"), std::string::npos) << text;
  seal::bag::Message m;
  auto cursor = r.messages();
  EXPECT_FALSE(cursor.next(m));
}

TEST(BagErrors, MissingTable) {
  const fs::path bag = write_reference_bag(test_dir());
  sqlite(db_of(bag), "DROP TABLE topics");
  EXPECT_EQ(open_error(bag), db_of(bag).string() +
                                 ": no table 'topics' (a rosbag2 sqlite3 bag has schema, "
                                 "metadata, topics and messages; this file has messages, "
                                 "metadata, schema, seal_attachments, seal_reception)");
}

TEST(BagErrors, MessageWithoutTopic) {
  const fs::path bag = write_reference_bag(test_dir());
  sqlite(db_of(bag), "UPDATE messages SET topic_id = 9 WHERE id IN (3, 5)");
  EXPECT_EQ(open_error(bag), db_of(bag).string() +
                                 ": 2 messages (the first with id 3) have topic_id 9, which no "
                                 "row of table topics has");
}

TEST(BagErrors, BadMetadataField) {
  const fs::path bag = write_reference_bag(test_dir());
  replace_in_file(bag / "metadata.yaml", "storage_identifier: sqlite3", "storage_id: sqlite3");
  EXPECT_EQ(open_error(bag), (bag / "metadata.yaml").string() +
                                 ": rosbag2_bagfile_information.storage_identifier missing");
}

TEST(SealBagTool, InfoPrintsTheCounts) {
  const fs::path bag = write_reference_bag(test_dir());
  std::string out;
  ASSERT_EQ(run_seal_bag({"info", bag.string()}, &out), 0) << out;
  EXPECT_NE(out.find("Messages:   16\n"), std::string::npos) << out;
  EXPECT_NE(out.find("Duration:   2.000000000 s\n"), std::string::npos) << out;
  EXPECT_NE(out.find("Start:      2024-01-01 00:00:00.000000000 UTC"), std::string::npos) << out;
  EXPECT_NE(out.find("/a     seal_msgs/msg/A  10     +0.000   +0.900  10.000"), std::string::npos)
      << out;
  EXPECT_NE(out.find("/b     seal_msgs/msg/B  5      +0.050   +1.050  4.000"), std::string::npos)
      << out;

  ASSERT_EQ(run_seal_bag({"info", bag.string(), "--json"}, &out), 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["message_count"], 16);
  EXPECT_EQ(j["duration_ns"], 2000 * kMs);
  EXPECT_EQ(j["topics"][0]["rate_hz"], 10.0);
  EXPECT_EQ(j["topics"][1]["message_count"], 5);
  EXPECT_TRUE(j["topics"][2]["rate_hz"].is_null());
}

TEST(SealBagTool, ExitsTwoOnACorruptBag) {
  const fs::path bag = write_reference_bag(test_dir());
  fs::resize_file(db_of(bag), fs::file_size(db_of(bag)) / 2);
  std::string out;
  EXPECT_EQ(run_seal_bag({"info", bag.string()}, &out), 2);
  EXPECT_EQ(out.rfind("seal-bag: " + db_of(bag).string() + ": corrupt SQLite database", 0), 0u)
      << out;
  EXPECT_EQ(run_seal_bag({"info", (bag / "nope").string()}, &out), 2);
  EXPECT_NE(out.find("no such bag folder"), std::string::npos) << out;
  EXPECT_EQ(run_seal_bag({}, &out), 2);  // a subcommand is required
  EXPECT_EQ(run_seal_bag({"--help"}, &out), 0);
  EXPECT_NE(out.find("info"), std::string::npos) << out;
}
