#include "seal/common/config.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <vector>

#include "seal/common/files.hpp"

namespace seal::common {

namespace {

// The value past kMaxConfigValues when `root` is walked with its aliases expanded, as every
// reader walks it; none when it holds fewer. Nested aliases (`b: &b [*a, *a]`, ...) make a few
// hundred bytes expand exponentially, and an anchor used inside its own node (`a: &a [*a]`)
// makes a cycle: every walk of either hangs. Values are counted as they are queued, so the walk
// itself holds at most kMaxConfigValues nodes.
std::optional<YAML::Node> past_value_cap(const YAML::Node& root) {
  std::size_t values = 1;
  std::vector<YAML::Node> stack{root};
  const auto queue = [&](const YAML::Node& n) {
    if (++values > kMaxConfigValues) return false;
    stack.push_back(n);
    return true;
  };
  while (!stack.empty()) {
    const YAML::Node node = stack.back();
    stack.pop_back();
    if (node.IsSequence()) {
      for (const auto& item : node)
        if (!queue(item)) return item;
    } else if (node.IsMap()) {
      for (const auto& kv : node)
        if (!queue(kv.first) || !queue(kv.second)) return kv.second;
    }
  }
  return std::nullopt;
}

const std::string kAliasBombMessage = "expands to more than " + std::to_string(kMaxConfigValues) +
                                      " values (YAML aliases that repeat other aliases?)";

std::string located_what(const std::string& file, int line, int column, const std::string& field,
                         const std::string& message) {
  return file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
         (field.empty() ? std::string() : field + ": ") + message;
}

[[noreturn]] void fail_set(const std::string& field, const std::string& message) {
  throw LocatedError("--set", 0, 0, field, message);
}

void apply_override(YAML::Node& root, const std::string& spec, std::set<std::string>& keys) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) fail_set(spec, "expected key.path=value");
  // `stages[0].lr` is the same key as `stages.0.lr`.
  std::string key;
  for (const char ch : spec.substr(0, eq)) {
    if (ch == '[')
      key += '.';
    else if (ch != ']')
      key += ch;
  }
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) fail_set(key, "empty path component");
    parts.push_back(part);
  }
  if (key.back() == '.') fail_set(key, "empty path component");
  YAML::Node parsed;
  try {
    parsed = YAML::Load(spec.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    fail_set(key, std::string("value is not valid YAML: ") + e.what());
  }
  if (past_value_cap(parsed)) fail_set(key, "the value " + kAliasBombMessage);
  // Walk with node handles so that the assignment lands in the tree. A numeric part indexes
  // an existing list item (stages.0.epochs); any other part names a mapping key.
  std::function<void(YAML::Node, std::size_t)> set = [&](YAML::Node node, std::size_t i) {
    const std::string& part = parts[i];
    const bool index = node.IsSequence() && !part.empty() &&
                       part.find_first_not_of("0123456789") == std::string::npos;
    if (node.IsSequence() && !index) fail_set(key, "'" + part + "' is not a list index");
    if (index && std::stoul(part) >= node.size()) {
      fail_set(key, "index " + part + " is past the end of the list (" +
                        std::to_string(node.size()) + " items)");
    }
    YAML::Node child = index ? node[std::stoul(part)] : node[part];
    if (i + 1 == parts.size()) {
      if (index)
        node[std::stoul(part)] = parsed;
      else
        node[part] = parsed;
      return;
    }
    if (!index && (!child.IsDefined() || child.IsNull())) {
      node[part] = YAML::Node(YAML::NodeType::Map);
      child.reset(node[part]);  // rebind (operator= would assign into the tree)
    }
    if (!child.IsMap() && !child.IsSequence())
      fail_set(key, "'" + part + "' is not a mapping or a list");
    set(child, i + 1);
  };
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) fail_set(key, "the document is not a mapping");
  set(root, 0);
  keys.insert(key);
}

// YAML requires unique keys; yaml-cpp keeps duplicates and reads the first, which would make a
// later line silently lose.
void reject_duplicate_keys(const YAML::Node& node, const std::string& file,
                           const std::string& field) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      reject_duplicate_keys(node[i], file, field + "[" + std::to_string(i) + "]");
    }
    return;
  }
  if (!node.IsMap()) return;
  std::set<std::string> seen;
  for (const auto& kv : node) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string();
    if (!kv.first.IsScalar()) fail_at(kv.first, file, field, "a mapping key must be a plain value");
    if (!seen.insert(key).second) {
      const YAML::Node first = node[key];
      fail_at(kv.first, file, join_field(field, key),
              "duplicate key (first given on line " + std::to_string(first.Mark().line + 1) + ")");
    }
    reject_duplicate_keys(kv.second, file, join_field(field, key));
  }
}

void check_utf8_at(const YAML::Node& node, const std::string& file, const std::string& field,
                   const std::set<std::string>& from_set) {
  if (node.IsScalar() && !is_valid_utf8(node.Scalar()))
    fail_at(node, file, field, "not valid UTF-8 text", from_set);
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      check_utf8_at(node[i], file, field + "[" + std::to_string(i) + "]", from_set);
  }
  if (!node.IsMap()) return;
  for (const auto& kv : node) {
    check_utf8_at(kv.first, file, field, from_set);
    check_utf8_at(kv.second, file, join_field(field, kv.first.Scalar()), from_set);
  }
}

// The length of the UTF-8 sequence that starts at text[i], 0 when it is malformed.
std::size_t utf8_sequence(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b = byte(i);
  if (b < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // allowed range of the second byte
  if (b >= 0xC2 && b <= 0xDF) {
    n = 2;
  } else if (b >= 0xE0 && b <= 0xEF) {
    n = 3;
    if (b == 0xE0) lo = 0xA0;  // overlong
    if (b == 0xED) hi = 0x9F;  // surrogates
  } else if (b >= 0xF0 && b <= 0xF4) {
    n = 4;
    if (b == 0xF0) lo = 0x90;  // overlong
    if (b == 0xF4) hi = 0x8F;  // above U+10FFFF
  } else {
    return 0;
  }
  if (i + n > text.size() || byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return n;
}

}  // namespace

bool is_valid_utf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_sequence(text, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

void check_utf8(const YAML::Node& node, const std::string& file,
                const std::set<std::string>& from_set) {
  check_utf8_at(node, file, "", from_set);
}

LocatedError::LocatedError(std::string file, int line, int column, std::string field,
                           const std::string& message)
    : std::runtime_error(located_what(file, line, column, field, message)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      field_(std::move(field)),
      message_(message) {}

Location locate(const YAML::Node& node, const std::string& file, const std::string& field,
                const std::set<std::string>& from_set) {
  // Fields name list items as a[0]; --set keys as a.0. Compare in the --set form.
  auto dotted = [](std::string f) {
    std::string out;
    for (char c : f) {
      if (c == '[')
        out += '.';
      else if (c != ']')
        out += c;
    }
    return out;
  };
  const std::string f = dotted(field);
  bool overridden = false;
  for (const auto& k : from_set) {
    const std::string key = dotted(k);
    if (f == key || f.rfind(key + ".", 0) == 0) overridden = true;
  }
  const std::string where = overridden ? std::string("--set") : file;
  const YAML::Mark m = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
  if (overridden || m.is_null()) return {where, 0, 0};
  return {where, m.line + 1, m.column + 1};
}

void fail_at(const YAML::Node& node, const std::string& file, const std::string& field,
             const std::string& message, const std::set<std::string>& from_set) {
  const Location l = locate(node, file, field, from_set);
  throw LocatedError(l.file, l.line, l.column, field, message);
}

YAML::Node parse_yaml(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw LocatedError(file, e.mark.line + 1, e.mark.column + 1, "",
                       std::string("YAML syntax: ") + e.msg);
  }
  if (const auto past = past_value_cap(root))
    fail_at(*past, file, "", "the document " + kAliasBombMessage);
  reject_duplicate_keys(root, file, "");
  check_utf8(root, file);
  return root;
}

std::string read_config_file(const std::filesystem::path& path) {
  const auto fail = [&](const std::string& why) {
    throw LocatedError(path.string(), 0, 0, "", why);
  };
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(st)) fail("cannot read the file: no such file");
  if (ec) fail("cannot read the file: " + ec.message());
  if (!std::filesystem::is_regular_file(st)) {
    fail(std::string("not a regular file (") +
         (std::filesystem::is_directory(st) ? "a folder" : "a device, FIFO or socket") +
         "): a configuration file is a YAML text file");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) fail("cannot read the file: " + ec.message());
  if (size > kMaxConfigFileBytes) {
    fail("the file is " + std::to_string(size) + " bytes; configuration files are limited to " +
         std::to_string(kMaxConfigFileBytes) + " bytes (16 MiB)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(std::string("cannot read the file: ") + std::strerror(errno));
  // Read in chunks up to one byte past the cap: a file that grew since the size check (or a
  // file system that reports no size) is refused too, without reading it all.
  std::string text;
  text.reserve(static_cast<std::size_t>(size));
  char chunk[65536];
  while (in && text.size() <= kMaxConfigFileBytes) {
    in.read(chunk, sizeof chunk);
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) fail("cannot read the file: read error");
  if (text.size() > kMaxConfigFileBytes)
    fail("the file is larger than the 16 MiB limit of configuration files");
  return text;
}

YAML::Node load_yaml_file(const std::filesystem::path& path) {
  return parse_yaml(read_config_file(path), path.string());
}

std::set<std::string> apply_overrides(YAML::Node& root, const std::vector<std::string>& specs) {
  std::set<std::string> keys;
  for (const auto& s : specs) apply_override(root, s, keys);
  return keys;
}

std::string join_field(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

}  // namespace seal::common
