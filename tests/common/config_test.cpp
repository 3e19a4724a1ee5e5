// seal::common configuration files: located errors, --set overrides, and schema validation
// with the messages and locations every format's reader reports.
#include "seal/common/config.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "seal/common/files.hpp"
#include "seal_embedded/sample_schema.hpp"

namespace {

using seal::common::LocatedError;
using seal::common::Schema;

const std::string_view kSchema = seal::embedded::sample_schema;

LocatedError first_error(const std::string& yaml) {
  const Schema s(kSchema);
  const auto v = s.violations(seal::common::parse_yaml(yaml, "f.yaml"), "f.yaml");
  if (v.empty()) throw std::runtime_error("no violation for: " + yaml);
  return v.front();
}

TEST(LocatedErrorTest, WhatSaysFileLineColumnFieldMessage) {
  const LocatedError e("a.yaml", 3, 7, "rsu.scale", "value 2 out of range [0, 1]");
  EXPECT_STREQ(e.what(), "a.yaml:3:7: rsu.scale: value 2 out of range [0, 1]");
  EXPECT_EQ(LocatedError("a.yaml", 1, 1, "", "bad").what(), std::string("a.yaml:1:1: bad"));
}

TEST(YamlTest, SyntaxErrorIsLocated) {
  try {
    (void)seal::common::parse_yaml("a: 1\nb: [1, 2\n", "x.yaml");
    FAIL();
  } catch (const LocatedError& e) {
    EXPECT_EQ(e.file(), "x.yaml");
    EXPECT_EQ(e.line(), 3);  // the unterminated list is noticed at the end of the text
    EXPECT_NE(e.message().find("YAML syntax"), std::string::npos);
  }
}

TEST(YamlTest, DuplicateKeysAreRefusedWhereTheSecondOneIs) {
  try {
    (void)seal::common::parse_yaml("a: 1\nrsu:\n  scale: 1\n  mode: x\n  scale: 2\n", "x.yaml");
    FAIL();
  } catch (const LocatedError& e) {
    EXPECT_STREQ(e.what(), "x.yaml:5:3: rsu.scale: duplicate key (first given on line 3)");
  }
  EXPECT_THROW((void)seal::common::parse_yaml("l: [{a: 1, a: 2}]\n", "x.yaml"), LocatedError);
  EXPECT_NO_THROW((void)seal::common::parse_yaml("a: {x: 1}\nb: {x: 1}\n", "x.yaml"));
}

// `levels` nested aliases, each a list repeating the one before `fan` times: fan^(levels+1)
// values once expanded, from a few hundred bytes.
std::string alias_bomb(int levels, int fan) {
  std::ostringstream text;
  text << "a0: &a0 [x";
  for (int k = 1; k < fan; ++k) text << ", x";
  text << "]\n";
  for (int i = 1; i <= levels; ++i) {
    text << 'a' << i << ": &a" << i << " [";
    for (int k = 0; k < fan; ++k) text << (k ? ", *a" : "*a") << i - 1;
    text << "]\n";
  }
  return text.str();
}

TEST(YamlTest, AliasBombsAreRefusedBeforeAnythingWalksThem) {
  const auto start = std::chrono::steady_clock::now();
  try {
    (void)seal::common::parse_yaml(alias_bomb(8, 8), "bomb.yaml");  // 8^9 = 134 million values
    FAIL() << "an alias bomb was accepted";
  } catch (const LocatedError& e) {
    EXPECT_EQ(e.file(), "bomb.yaml");
    EXPECT_NE(e.message().find("expands to more than 262144 values"), std::string::npos)
        << e.what();
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  // Aliases that expand within the cap are ordinary YAML: 8^5 = 32768 values.
  EXPECT_NO_THROW((void)seal::common::parse_yaml(alias_bomb(4, 8), "ok.yaml"));
}

// An anchor used inside its own node is a cycle: refused by the same cap, in bounded memory
// (the walk queued every node it met before counting it: a fuzzed closed-loop file of 189
// bytes ran out of 2 GiB).
TEST(YamlTest, AnAnchorInsideItsOwnNodeIsRefused) {
  // A wide one with the aliases last, as the fuzzer found it: the walk, last in first out,
  // used to take an alias, queue 200 nodes and take the next alias, about 50 million nodes
  // queued (past 2 GiB) before it had counted the cap.
  std::string wide = "a: &a [x";
  for (int i = 0; i < 200; ++i) wide += ", x";
  wide += ", *a, *a]\n";
  const auto start = std::chrono::steady_clock::now();
  for (const std::string& text : {std::string("a: &a [x, *a, *a, *a]\n"),
                                  std::string("m: &m {k: *m, j: [*m, *m]}\n"), wide}) {
    try {
      (void)seal::common::parse_yaml(text, "cycle.yaml");
      FAIL() << "a cyclic node was accepted: " << text;
    } catch (const LocatedError& e) {
      EXPECT_NE(e.message().find("expands to more than 262144 values"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

TEST(YamlTest, AnAliasBombInASetValueIsRefused) {
  YAML::Node root = seal::common::parse_yaml("a: 1\n", "x.yaml");
  // A flow list whose items repeat each other: 8^9 values once expanded.
  std::string value = "[&a0 [x, x, x, x, x, x, x, x]";
  for (int i = 1; i <= 8; ++i) {
    value += ", &a" + std::to_string(i) + " [";
    for (int k = 0; k < 8; ++k) value += std::string(k ? ", " : "") + "*a" + std::to_string(i - 1);
    value += "]";
  }
  value += "]";
  try {
    seal::common::apply_overrides(root, {"b=" + value});
    FAIL() << "an alias bomb given with --set was accepted";
  } catch (const LocatedError& e) {
    EXPECT_EQ(e.file(), "--set");
    EXPECT_NE(e.message().find("expands to more than"), std::string::npos) << e.what();
  }
}

TEST(YamlTest, TheValueCapCountsEveryValueOnce) {
  // A mapping, its key, a list and n items: n + 3 values.
  const auto list_of = [](std::size_t n) {
    std::string text = "l: [";
    for (std::size_t i = 0; i < n; ++i) text += i ? ",1" : "1";
    return text + "]\n";
  };
  EXPECT_NO_THROW((void)seal::common::parse_yaml(list_of(seal::common::kMaxConfigValues - 3), "x"));
  EXPECT_THROW((void)seal::common::parse_yaml(list_of(seal::common::kMaxConfigValues - 2), "x"),
               LocatedError);
}

// read_config_file's error for `path` (empty when it read the file).
std::string config_file_error(const std::filesystem::path& path) {
  try {
    (void)seal::common::read_config_file(path);
  } catch (const LocatedError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.line(), 0);
    return e.what();
  }
  return "";
}

TEST(ConfigFileTest, OnlyRegularFilesUpTo16MiBAreRead) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("seal-config-file-" + std::to_string(getpid()));
  fs::create_directories(dir);
  // A device would be read forever (this test hangs without the check), a folder is no file.
  EXPECT_NE(config_file_error("/dev/zero").find("/dev/zero:0:0: not a regular file"),
            std::string::npos)
      << config_file_error("/dev/zero");
  EXPECT_NE(config_file_error(dir).find("not a regular file (a folder)"), std::string::npos);
  EXPECT_NE(config_file_error(dir / "missing.yaml").find("no such file"), std::string::npos);
  // Exactly the cap is read; one byte more is refused with the size (sparse files: no disk used).
  const fs::path at_cap = dir / "at-cap.yaml";
  std::ofstream(at_cap).close();
  fs::resize_file(at_cap, seal::common::kMaxConfigFileBytes);
  EXPECT_EQ(config_file_error(at_cap), "");
  const fs::path above = dir / "above.yaml";
  std::ofstream(above).close();
  fs::resize_file(above, seal::common::kMaxConfigFileBytes + 1);
  EXPECT_NE(config_file_error(above).find("the file is 16777217 bytes; configuration files are "
                                          "limited to 16777216 bytes (16 MiB)"),
            std::string::npos)
      << config_file_error(above);
  // load_yaml_file (link profiles, weather presets, train configs) goes through it.
  EXPECT_THROW((void)seal::common::load_yaml_file("/dev/zero"), LocatedError);
  std::ofstream(dir / "ok.yaml") << "a: 1\n";
  EXPECT_EQ(seal::common::load_yaml_file(dir / "ok.yaml")["a"].as<int>(), 1);
  fs::remove_all(dir);
}

TEST(OverridesTest, SetsNestedFieldsAndReportsBadSpecs) {
  YAML::Node root = seal::common::parse_yaml("a: {b: 1}\n", "x.yaml");
  const auto keys = seal::common::apply_overrides(root, {"a.b=2.5", "c.d.e=[1, 2]", "name=x"});
  EXPECT_EQ(root["a"]["b"].as<double>(), 2.5);
  EXPECT_EQ(root["c"]["d"]["e"][1].as<int>(), 2);
  EXPECT_EQ(root["name"].as<std::string>(), "x");
  EXPECT_EQ(keys, (std::set<std::string>{"a.b", "c.d.e", "name"}));
  YAML::Node stages = seal::common::parse_yaml("stages: [{epochs: 1}, {epochs: 2}]\n", "x.yaml");
  seal::common::apply_overrides(stages, {"stages[1].epochs=5", "stages.0.init_from=runs/a.pt"});
  EXPECT_EQ(stages["stages"][0]["epochs"].as<int>(), 1);
  EXPECT_EQ(stages["stages"][1]["epochs"].as<int>(), 5);
  EXPECT_EQ(stages["stages"][0]["init_from"].as<std::string>(), "runs/a.pt");
  for (const std::string bad : {"stages.2.epochs=1", "stages.x=1", "stages.0.epochs.y=1"}) {
    EXPECT_THROW(seal::common::apply_overrides(stages, {bad}), LocatedError) << bad;
  }
  for (const std::string bad : {"novalue", "=3", "a..b=1", "a.b.c=1"}) {
    try {
      seal::common::apply_overrides(root, {bad});
      FAIL() << bad;
    } catch (const LocatedError& e) {
      EXPECT_EQ(e.file(), "--set") << bad;
    }
  }
}

TEST(SchemaTest, ValidDocumentPasses) {
  const Schema s(kSchema);
  const auto doc = seal::common::parse_yaml(
      "name: run\nrate_hz: 10\ncount: 3\nenabled: yes\npolicy: wait\nid: abc\nsizes: [0, 4]\nlink: "
      "{loss: 0.5}\n",
      "f.yaml");
  EXPECT_TRUE(s.violations(doc, "f.yaml").empty());
  EXPECT_NO_THROW(
      s.validate(seal::common::parse_yaml("name: '3'\nlink: dsrc\n", "f.yaml"), "f.yaml"));
  // An integer field takes what yaml-cpp's integer conversion reads (as the reader does).
  EXPECT_TRUE(
      s.violations(seal::common::parse_yaml("name: a\ncount: 0x3\n", "f.yaml"), "f.yaml").empty());
  // A plain scalar where a string is expected is that string.
  EXPECT_NO_THROW(s.validate(seal::common::parse_yaml("name: 2024\n", "f.yaml"), "f.yaml"));
}

TEST(SchemaTest, ErrorsSayWhereAndWhat) {
  struct Case {
    std::string yaml;
    int line, column;
    std::string field, message;
  };
  const std::vector<Case> cases = {
      {"name: a\nrate_hz: 0\n", 2, 10, "rate_hz", "value 0 out of range (0, 100]"},
      {"name: a\nrate_hz: fast\n", 2, 10, "rate_hz", "expected a number, got 'fast'"},
      // yaml-cpp reads hex as an integer but not as a double: a number field refuses it.
      {"name: a\nrate_hz: 0x10\n", 2, 10, "rate_hz", "expected a number, got '0x10'"},
      {"name: a\ncount: 1.5\n", 2, 8, "count", "expected an integer, got '1.5'"},
      {"name: a\ncount: 0\n", 2, 8, "count", "value 0 out of range [1, inf)"},
      {"name: a\nenabled: maybe\n", 2, 10, "enabled", "expected true or false, got 'maybe'"},
      {"name: a\npolicy: later\n", 2, 9, "policy",
       "unknown value 'later' (expected one of: wait, newest)"},
      {"name: a\nid: ABC\n", 2, 5, "id", "value 'ABC' does not match lowercase letters"},
      {"name: a\nsizes: []\n", 2, 8, "sizes", "expected at least 1 items, got 0"},
      {"name: a\nsizes: [1, -2]\n", 2, 12, "sizes[1]", "value -2 out of range [0, inf)"},
      {"name: a\nlink: {loss: 2}\n", 2, 14, "link.loss", "value 2 out of range [0, 1]"},
      {"name: a\nlink: {los: 0.1}\n", 2, 8, "link.los", "unknown field (expected one of: loss)"},
      {"name: a\nlink: [1]\n", 2, 7, "link",
       "expected one of: a profile name; a mapping; got a list"},
      {"name: a\nrsu: 1\n", 2, 1, "rsu",
       "unknown field (expected one of: count, enabled, id, link, name, policy, rate_hz, sizes)"},
      {"rate_hz: 1\n", 1, 1, "name", "missing required field"},
      {"name: ''\n", 1, 7, "name", "must not be empty"},
      {"name: {a: 1}\n", 1, 7, "name", "expected a string, got a mapping"},
      {"name: a\nrate_hz: " + std::string(70, 'x') + "\n", 2, 10, "rate_hz",
       "expected a number, got '" + std::string(60, 'x') + "...'"},
  };
  for (const auto& c : cases) {
    const LocatedError e = first_error(c.yaml);
    EXPECT_EQ(e.file(), "f.yaml") << c.yaml;
    EXPECT_EQ(e.line(), c.line) << c.yaml;
    EXPECT_EQ(e.column(), c.column) << c.yaml;
    EXPECT_EQ(e.field(), c.field) << c.yaml;
    EXPECT_EQ(e.message(), c.message) << c.yaml;
  }
}

TEST(SchemaTest, AllViolationsInDocumentOrderAndSetValuesNamed) {
  const Schema s(kSchema);
  YAML::Node doc = seal::common::parse_yaml("name: a\npolicy: later\ncount: 0\n", "f.yaml");
  const auto keys = seal::common::apply_overrides(doc, {"rate_hz=500"});
  const auto v = s.violations(doc, "f.yaml", keys);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0].file(), "--set");
  EXPECT_EQ(v[0].field(), "rate_hz");
  EXPECT_EQ(v[1].field(), "policy");
  EXPECT_EQ(v[2].field(), "count");
  try {
    s.validate(doc, "f.yaml", keys);
    FAIL();
  } catch (const LocatedError& e) {
    EXPECT_STREQ(e.what(), "--set:0:0: rate_hz: value 500 out of range (0, 100]");
  }
}

TEST(EmbedTest, EmbeddedTextIsTheFileByteForByte) {
  const char* src = std::getenv("SEAL_SOURCE_DIR");
  ASSERT_NE(src, nullptr);
  EXPECT_EQ(kSchema,
            seal::common::read_file(std::string(src) + "/tests/common/sample.schema.json"));
}

TEST(SchemaTest, ListItemsSetByOverrideAreReportedAgainstSet) {
  const Schema s(kSchema);
  YAML::Node doc = seal::common::parse_yaml("name: a\nsizes: [1, 2]\n", "f.yaml");
  for (const auto& spec : {std::string("sizes.1=-3"), std::string("sizes=[1, -3]")}) {
    YAML::Node copy = YAML::Clone(doc);
    const auto keys = seal::common::apply_overrides(copy, {spec});
    const auto v = s.violations(copy, "f.yaml", keys);
    ASSERT_EQ(v.size(), 1u) << spec;
    EXPECT_EQ(v[0].file(), "--set") << spec;
    EXPECT_EQ(v[0].field(), "sizes[1]") << spec;
  }
}

TEST(SchemaTest, BadSchemaIsRejected) { EXPECT_THROW(Schema("{not json"), std::invalid_argument); }

// Fuzzing found it (tests/fuzz/corpus/*/crash-invalid-utf8.yaml): valijson's minLength read
// past its UTF-8 table on a run of continuation bytes. Such text is now refused where it is.
TEST(YamlTest, TextThatIsNotUtf8IsRefusedWhereItIs) {
  try {
    (void)seal::common::parse_yaml("a: 1\nname: \"x\\x80\"\n", "x.yaml");  // escapes: valid
    (void)seal::common::parse_yaml("a: 1\nname: x\x80\x80\x80\x80\x80\x80\x80\n", "x.yaml");
    FAIL();
  } catch (const LocatedError& e) {
    EXPECT_STREQ(e.what(), "x.yaml:2:7: name: not valid UTF-8 text");
  }
  EXPECT_THROW((void)seal::common::parse_yaml("\xff: 1\n", "x.yaml"), LocatedError);
  EXPECT_THROW((void)seal::common::parse_yaml("l: [a, \"\xc3\"]\n", "x.yaml"), LocatedError);
  EXPECT_NO_THROW((void)seal::common::parse_yaml("name: Straße 😀\n", "x.yaml"));
}

TEST(SchemaTest, TextThatIsNotUtf8FromSetIsAViolationNotACrash) {
  const Schema s(kSchema);
  YAML::Node doc = seal::common::parse_yaml("name: a\n", "f.yaml");
  const auto keys = seal::common::apply_overrides(doc, {"name=x\x80\x80\x80\x80\x80\x80\x80"});
  const auto v = s.violations(doc, "f.yaml", keys);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_STREQ(v[0].what(), "--set:0:0: name: not valid UTF-8 text");
}

TEST(Utf8Test, WellFormedOnly) {
  using seal::common::is_valid_utf8;
  EXPECT_TRUE(is_valid_utf8(""));
  EXPECT_TRUE(is_valid_utf8("a\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80"));  // a, é, €, 😀
  EXPECT_FALSE(is_valid_utf8("\x80"));                                  // lone continuation byte
  EXPECT_FALSE(is_valid_utf8("\xc3"));                                  // truncated
  EXPECT_FALSE(is_valid_utf8("\xc0\xaf"));                              // overlong '/'
  EXPECT_FALSE(is_valid_utf8("\xed\xa0\x80"));                          // surrogate
  EXPECT_FALSE(is_valid_utf8("\xf4\x90\x80\x80"));                      // above U+10FFFF
}

}  // namespace
