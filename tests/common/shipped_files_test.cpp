// Every YAML file the project ships validates against its format's schema and names that
// schema on its first line (`# yaml-language-server: $schema=...`, for editors), by a relative
// path that really leads to it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "seal/common/config.hpp"
#include "seal/common/files.hpp"

namespace {

namespace fs = std::filesystem;

struct Shipped {
  std::string folder;  // relative to the source tree
  std::string format;  // schemas/<format>.schema.json
  int at_least;        // files expected there
};

const std::vector<Shipped> kShipped = {
    {"scenarios", "scenario", 5},
    {"sweeps", "sweep", 6},
    {"channel/profiles", "link-profile", 6},
    {"scenarios/presets/weather", "weather-preset", 4},
    {"models", "train-config", 10},
    {"experiments/rsu-view/configs", "train-config", 5},
    {"experiments/closed-loop", "closed-loop", 2},
    {"experiments/cooperative-safety", "closed-loop", 2},
};

TEST(ShippedFiles, ValidateAgainstTheirSchemaAndNameIt) {
  const char* src_env = std::getenv("SEAL_SOURCE_DIR");
  ASSERT_NE(src_env, nullptr);
  const fs::path src = src_env;
  const std::string prefix = "# yaml-language-server: $schema=";
  for (const auto& s : kShipped) {
    const fs::path schema_file = src / "schemas" / (s.format + ".schema.json");
    const seal::common::Schema schema(seal::common::read_file(schema_file));
    int n = 0;
    for (const auto& e : fs::directory_iterator(src / s.folder)) {
      if (e.path().extension() != ".yaml") continue;
      ++n;
      const std::string file = e.path().string();
      for (const auto& v : schema.violations(seal::common::load_yaml_file(e.path()), file))
        ADD_FAILURE() << v.what();
      std::ifstream in(e.path());
      std::string first;
      std::getline(in, first);
      ASSERT_EQ(first.rfind(prefix, 0), 0u) << file << ": first line " << first;
      const fs::path named = e.path().parent_path() / first.substr(prefix.size());
      EXPECT_TRUE(fs::exists(named) && fs::equivalent(named, schema_file))
          << file << " names " << named << ", not " << schema_file;
    }
    EXPECT_GE(n, s.at_least) << s.folder;
  }
}

}  // namespace
