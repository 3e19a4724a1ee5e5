// A missing, truncated or corrupt detector model gives a ModelError naming the file and the
// fault. Each case breaks a real copy of the installed files (make deps) in a scratch folder.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "seal/common/files.hpp"
#include "seal/perception/detector.hpp"

namespace fs = std::filesystem;
using seal::perception::Detector;
using seal::perception::ModelError;
using seal::perception::ModelFiles;

namespace {

fs::path installed_dir() {
  const char* dir = std::getenv("SEAL_SOURCE_DIR");
  return (dir != nullptr ? fs::path(dir) : fs::path(".")) / "models/detector";
}

class ModelFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(installed_dir() / "centernet.bin"))
        << "detector not installed in " << installed_dir() << ": run make deps";
    dir_ = fs::temp_directory_path() / ("seal-perception-files-" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::copy_file(installed_dir() / "centernet.json", dir_ / "centernet.json");
    fs::copy_file(installed_dir() / "centernet.bin", dir_ / "centernet.bin");
    graph_ = seal::common::read_file(dir_ / "centernet.json");
    shard_ = seal::common::read_file(dir_ / "centernet.bin");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The copies with the pinned digests, or with the digests unchecked (to reach the parser).
  ModelFiles files(bool checked = true) const {
    ModelFiles f = ModelFiles::installed(dir_);
    if (!checked) f.graph_sha256.clear(), f.weights_sha256.clear();
    return f;
  }

  // The ModelError loading `f` throws (fails the test when none is thrown).
  static std::string error_of(const ModelFiles& f) {
    try {
      Detector d(f);
    } catch (const ModelError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no ModelError";
    return {};
  }

  void write(const char* name, const std::string& bytes) const {
    seal::common::write_file_atomic(dir_ / name, bytes);
  }

  fs::path dir_;
  std::string graph_, shard_;
};

TEST_F(ModelFilesTest, IntactCopiesLoadAndRejectAWrongInputSize) {
  const Detector d(files());
  EXPECT_THROW((void)d.forward(std::vector<float>(360 * 640 * 3), 360, 640), std::invalid_argument);
  EXPECT_THROW((void)d.forward(std::vector<float>(10), 384, 640), std::invalid_argument);
}

TEST_F(ModelFilesTest, MissingFileIsNamed) {
  fs::remove(dir_ / "centernet.bin");
  const std::string e = error_of(files());
  EXPECT_NE(e.find((dir_ / "centernet.bin").string()), std::string::npos) << e;
  EXPECT_NE(e.find("missing"), std::string::npos) << e;
  EXPECT_NE(e.find("make deps"), std::string::npos) << e;
}

TEST_F(ModelFilesTest, TruncatedShardFailsItsChecksum) {
  write("centernet.bin", shard_.substr(0, shard_.size() / 2));
  const std::string e = error_of(files());
  EXPECT_NE(e.find("centernet.bin: SHA-256"), std::string::npos) << e;
  EXPECT_NE(e.find("1b635a15009071f506f9f2b3519b31c072c534888989f30d269ffd44734ef7ef"),
            std::string::npos)
      << e;
}

TEST_F(ModelFilesTest, OneFlippedByteInTheGraphFailsItsChecksum) {
  std::string g = graph_;
  g[g.size() / 2] ^= 0x01;
  write("centernet.json", g);
  const std::string e = error_of(files());
  EXPECT_NE(e.find("centernet.json: SHA-256"), std::string::npos) << e;
}

TEST_F(ModelFilesTest, UncheckedTruncatedShardDoesNotMatchTheManifest) {
  write("centernet.bin", shard_.substr(0, shard_.size() - 2));
  const std::string e = error_of(files(false));
  EXPECT_NE(e.find("centernet.bin: 4030288 bytes, but the manifest in"), std::string::npos) << e;
  EXPECT_NE(e.find("lists 4030290"), std::string::npos) << e;
}

TEST_F(ModelFilesTest, UncheckedTruncatedGraphIsNotJson) {
  write("centernet.json", graph_.substr(0, graph_.size() / 3));
  const std::string e = error_of(files(false));
  EXPECT_NE(e.find("centernet.json: not valid JSON"), std::string::npos) << e;
}

TEST_F(ModelFilesTest, UncheckedUnknownOpIsNamed) {
  std::string g = graph_;
  const std::string from = "\"op\":\"Relu6\"";
  const std::size_t at = g.find(from);
  ASSERT_NE(at, std::string::npos);
  g.replace(at, from.size(), "\"op\":\"Relu7\"");
  write("centernet.json", g);
  const std::string e = error_of(files(false));
  EXPECT_NE(e.find("centernet.json: node '"), std::string::npos) << e;
  EXPECT_NE(e.find("op 'Relu7' is not implemented"), std::string::npos) << e;
}

TEST_F(ModelFilesTest, UncheckedGraphWithoutNodesIsNotAGraphModel) {
  write("centernet.json", R"({"format": "graph-model", "weightsManifest": []})");
  const std::string e = error_of(files(false));
  EXPECT_NE(e.find("centernet.json"), std::string::npos) << e;
}

}  // namespace
