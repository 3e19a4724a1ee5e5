// Configuration files (scenarios, sweeps, link profiles, weather presets, train configs):
// YAML parsing, `--set` overrides, JSON Schema validation, and the one error type that says
// where in which file a value is wrong.
//
// Each format is declared once as a JSON Schema in schemas/ (types, ranges, enums, defaults,
// descriptions); Schema::validate checks a parsed document against it and throws the first
// violation at the offending node. Readers then only convert values and check what a schema
// cannot say (cross-field rules, names that must exist), failing with LocatedError too.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace seal::common {

// "file:line:col: field: message" (field omitted when empty). Line and column are 1-based,
// 0 when unknown (a value that came from --set, a document built in code).
class LocatedError : public std::runtime_error {
 public:
  LocatedError(std::string file, int line, int column, std::string field,
               const std::string& message);
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] int line() const { return line_; }
  [[nodiscard]] int column() const { return column_; }
  [[nodiscard]] const std::string& field() const { return field_; }
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string field_;
  std::string message_;
};

// Where a value was given: the file ("--set" for a value overridden by --set) and the 1-based
// line and column (0 when unknown), for checks made after parsing (files that must exist).
struct Location {
  std::string file;
  int line = 0;
  int column = 0;
};

// The location of `node` (its mark; 0:0 when it has none); a value overridden by --set (its
// dotted field in `from_set`) is located in the file "--set".
[[nodiscard]] Location locate(const YAML::Node& node, const std::string& file,
                              const std::string& field, const std::set<std::string>& from_set = {});

// Throws LocatedError at locate(node, file, field, from_set).
[[noreturn]] void fail_at(const YAML::Node& node, const std::string& file, const std::string& field,
                          const std::string& message, const std::set<std::string>& from_set = {});

// Parses YAML text; a syntax error is a LocatedError "YAML syntax: ...", a key given twice in
// one mapping is one too ("duplicate key"), and so is text that is not UTF-8.
[[nodiscard]] YAML::Node parse_yaml(const std::string& text, const std::string& file);
// Whether `text` is well-formed UTF-8 (RFC 3629: no overlong forms, surrogates or code points
// above U+10FFFF).
[[nodiscard]] bool is_valid_utf8(std::string_view text);
// Throws LocatedError at the first key or scalar under `node` that is not UTF-8 (the schema
// validator and JSON output both need it; YAML files and --set values may hold any bytes).
void check_utf8(const YAML::Node& node, const std::string& file,
                const std::set<std::string>& from_set = {});

// The largest configuration file read_config_file accepts: 16 MiB, far above any scenario,
// sweep, link profile, weather preset or evaluation file, so that a wrong path (/dev/zero, a
// dataset archive) fails at once instead of filling memory.
inline constexpr std::uintmax_t kMaxConfigFileBytes = std::uintmax_t{16} << 20;

// The most values (scalars, lists, mappings, keys) a configuration document may hold once its
// YAML aliases are expanded; parse_yaml refuses more (an alias bomb expands exponentially).
inline constexpr std::size_t kMaxConfigValues = std::size_t{1} << 18;

// A configuration file's text. Throws LocatedError (file:0:0) when `path` does not exist, is not
// a regular file (a folder, a device such as /dev/zero, a FIFO), is larger than
// kMaxConfigFileBytes or cannot be read.
[[nodiscard]] std::string read_config_file(const std::filesystem::path& path);
// read_config_file, then parse_yaml.
[[nodiscard]] YAML::Node load_yaml_file(const std::filesystem::path& path);

// Applies `key.path=value` overrides (value parsed as YAML; missing mappings on the path are
// created; a numeric part indexes an existing list: stages.0.epochs=3 or stages[0].epochs=3).
// Returns the dotted keys set. Errors are LocatedErrors of the file "--set".
std::set<std::string> apply_overrides(YAML::Node& root, const std::vector<std::string>& specs);

// "a" + "b" -> "a.b"; "" + "b" -> "b".
[[nodiscard]] std::string join_field(const std::string& parent, const std::string& key);

// A JSON Schema (draft 7 keywords: type, properties, additionalProperties, required, enum,
// const, minimum, maximum, exclusiveMinimum, exclusiveMaximum, items, minItems, maxItems,
// minLength, pattern, oneOf, anyOf, $ref to #/definitions/...) checked with valijson.
//
// YAML scalars are typed by what the schema expects at their place (a plain `3` is a number
// where a number is expected and a string where a string is), as yaml-cpp's own conversions
// would read them; quoted scalars are always strings.
// The numeric range a schema fragment allows as an interval ("[0, 1]", "(0, inf)"); "" when it
// sets no bound.
[[nodiscard]] std::string schema_interval(const nlohmann::json& fragment);

class Schema {
 public:
  // Throws std::invalid_argument when `json_text` is not a schema valijson can use.
  explicit Schema(std::string_view json_text);
  ~Schema();
  Schema(Schema&&) noexcept;
  Schema& operator=(Schema&&) noexcept;

  // Every violation, in document order, each at its node with its dotted field.
  [[nodiscard]] std::vector<LocatedError> violations(
      const YAML::Node& doc, const std::string& file,
      const std::set<std::string>& from_set = {}) const;
  // Throws the first violation.
  void validate(const YAML::Node& doc, const std::string& file,
                const std::set<std::string>& from_set = {}) const;

  // The schema document (field tables for docs, defaults).
  [[nodiscard]] const nlohmann::json& json() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seal::common
