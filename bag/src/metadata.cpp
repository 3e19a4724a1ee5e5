// metadata.yaml in the shape rosbag2 (Humble, metadata version 5) writes and reads it.
#include "seal/bag/metadata.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>
#include <type_traits>

namespace seal::bag {
namespace {

YAML::Node nanoseconds(std::int64_t ns) {
  YAML::Node n;
  n["nanoseconds"] = ns;
  return n;
}

YAML::Node since_epoch(std::int64_t ns) {
  YAML::Node n;
  n["nanoseconds_since_epoch"] = ns;
  return n;
}

YAML::Node topic_node(const TopicMessageCount& t) {
  YAML::Node meta;
  meta["name"] = t.topic.name;
  meta["type"] = t.topic.type;
  meta["serialization_format"] = t.topic.serialization_format;
  meta["offered_qos_profiles"] = t.topic.offered_qos_profiles;
  YAML::Node n;
  n["topic_metadata"] = meta;
  n["message_count"] = t.message_count;
  return n;
}

YAML::Node file_node(const FileMetadata& f) {
  YAML::Node n;
  n["path"] = f.path;
  n["starting_time"] = since_epoch(f.starting_time_ns);
  n["duration"] = nanoseconds(f.duration_ns);
  n["message_count"] = f.message_count;
  return n;
}

// Reads metadata.yaml fields, each failure naming the file and the field's path.
class FieldReader {
 public:
  explicit FieldReader(std::string file) : file_(std::move(file)) {}

  YAML::Node child(const YAML::Node& node, const std::string& key, const std::string& path) const {
    if (!node.IsMap() || !node[key]) fail(path + "." + key, "missing");
    return node[key];
  }

  template <class T>
  T get(const YAML::Node& node, const std::string& key, const std::string& path) const {
    const YAML::Node value = child(node, key, path);
    try {
      return value.as<T>();
    } catch (const YAML::Exception&) {
      fail(path + "." + key,
           "not a " + kind<T>() + " (line " + std::to_string(value.Mark().line + 1) + ")");
    }
  }

  // Optional text field (compression_* appear from metadata version 3).
  std::string text_or(const YAML::Node& node, const std::string& key, const std::string& path,
                      const std::string& fallback) const {
    return node.IsMap() && node[key] ? get<std::string>(node, key, path) : fallback;
  }

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw BagError(file_ + ": " + field + " " + what);
  }

 private:
  template <class T>
  static std::string kind() {
    if constexpr (std::is_same_v<T, std::string>) return "string";
    return "number";
  }
  std::string file_;
};

TopicMessageCount parse_topic(const FieldReader& r, const YAML::Node& node,
                              const std::string& path) {
  TopicMessageCount t;
  const YAML::Node meta = r.child(node, "topic_metadata", path);
  const std::string mp = path + ".topic_metadata";
  t.topic.name = r.get<std::string>(meta, "name", mp);
  t.topic.type = r.get<std::string>(meta, "type", mp);
  t.topic.serialization_format = r.get<std::string>(meta, "serialization_format", mp);
  t.topic.offered_qos_profiles = r.text_or(meta, "offered_qos_profiles", mp, "");
  t.message_count = r.get<std::uint64_t>(node, "message_count", path);
  return t;
}

FileMetadata parse_file(const FieldReader& r, const YAML::Node& node, const std::string& path) {
  FileMetadata f;
  f.path = r.get<std::string>(node, "path", path);
  f.starting_time_ns = r.get<std::int64_t>(r.child(node, "starting_time", path),
                                           "nanoseconds_since_epoch", path + ".starting_time");
  f.duration_ns =
      r.get<std::int64_t>(r.child(node, "duration", path), "nanoseconds", path + ".duration");
  f.message_count = r.get<std::uint64_t>(node, "message_count", path);
  return f;
}

// A sequence field: each element parsed by `parse` with its indexed path.
template <class T, class Parse>
std::vector<T> parse_list(const FieldReader& r, const YAML::Node& node, const std::string& key,
                          const std::string& path, Parse parse) {
  const YAML::Node list = r.child(node, key, path);
  if (!list.IsSequence()) r.fail(path + "." + key, "not a list");
  std::vector<T> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    out.push_back(parse(list[i], path + "." + key + "[" + std::to_string(i) + "]"));
  }
  return out;
}

}  // namespace

std::string metadata_yaml(const BagMetadata& m, bool with_root) {
  YAML::Node info;
  info["version"] = m.version;
  info["storage_identifier"] = m.storage_identifier;
  info["duration"] = nanoseconds(m.duration_ns);
  info["starting_time"] = since_epoch(m.starting_time_ns);
  info["message_count"] = m.message_count;
  info["topics_with_message_count"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& t : m.topics_with_message_count) {
    info["topics_with_message_count"].push_back(topic_node(t));
  }
  info["compression_format"] = m.compression_format;
  info["compression_mode"] = m.compression_mode;
  info["relative_file_paths"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& p : m.relative_file_paths) info["relative_file_paths"].push_back(p);
  info["files"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& f : m.files) info["files"].push_back(file_node(f));
  YAML::Node root;
  root["rosbag2_bagfile_information"] = info;
  std::ostringstream out;
  out << (with_root ? root : info) << "\n";
  return out.str();
}

BagMetadata read_metadata(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw BagError(file.string() + ": missing or unreadable");
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw BagError(file.string() + ": not valid YAML: " + e.what());
  }
  const FieldReader r(file.string());
  const YAML::Node node = r.child(root, "rosbag2_bagfile_information", "");
  const std::string p = "rosbag2_bagfile_information";
  BagMetadata m;
  m.version = r.get<int>(node, "version", p);
  m.storage_identifier = r.get<std::string>(node, "storage_identifier", p);
  m.duration_ns = r.get<std::int64_t>(r.child(node, "duration", p), "nanoseconds", p + ".duration");
  m.starting_time_ns = r.get<std::int64_t>(r.child(node, "starting_time", p),
                                           "nanoseconds_since_epoch", p + ".starting_time");
  m.message_count = r.get<std::uint64_t>(node, "message_count", p);
  m.topics_with_message_count = parse_list<TopicMessageCount>(
      r, node, "topics_with_message_count", p,
      [&](const YAML::Node& n, const std::string& at) { return parse_topic(r, n, at); });
  m.compression_format = r.text_or(node, "compression_format", p, "");
  m.compression_mode = r.text_or(node, "compression_mode", p, "");
  m.relative_file_paths = parse_list<std::string>(r, node, "relative_file_paths", p,
                                                  [&](const YAML::Node& n, const std::string& at) {
                                                    if (!n.IsScalar()) r.fail(at, "not a string");
                                                    return n.as<std::string>();
                                                  });
  if (node["files"]) {  // from metadata version 5
    m.files = parse_list<FileMetadata>(
        r, node, "files", p,
        [&](const YAML::Node& n, const std::string& at) { return parse_file(r, n, at); });
  }
  return m;
}

}  // namespace seal::bag
