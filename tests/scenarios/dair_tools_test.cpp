// The tools on real-data conventions: seal-gen --check naming the frames a folder's timestamps
// contradict or that go backwards, seal-eval and seal-train on an official split
// (--split FILE:NAME), and seal-eval scoring the constant-velocity baseline on exactly the
// frames the model planned, and seal-eval / seal-gen --check on broken files (images that do
// not decode, a number out of double range): counted by reason, the summary still printed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../model/tool_runner.hpp"
#include "dair_folder.hpp"

namespace {

namespace fs = std::filesystem;
namespace dair = seal::scenarios::dair;
using namespace seal::model::testing;

class DairTools : public ::testing::Test {
 protected:
  // In dir_: a DAIR-convention folder "dair", its split file, a tiny model trained on it.
  static void SetUpTestSuite() {
    ASSERT_FALSE(bin_dir().empty()) << "SEAL_BIN_DIR";
    dir_ = fresh_dir("seal_dair_tools_test");
    fs::current_path(dir_);
    dair::write_folder(dir_ / "dair");
    dair::write_split(dir_ / "split.json");
    std::ofstream(dir_ / "tiny.yaml")
        << "seed: 3\nthreads: 1\nout_dir: run\ndata:\n  train: [dair]\n  val: [dair]\n"
           "stages:\n  - name: student\n    preset: tiny\n    epochs: 1\n"
           "    batch_size: 2\n    max_steps: 2\n";
    std::string out;
    ASSERT_EQ(run_tool("seal-train", words("--quiet --config tiny.yaml"), &out), 0) << out;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  // seal-eval of the tiny model on `args`; the results JSON (written to json).
  static nlohmann::json eval(const std::string& args, const std::string& json) {
    std::string out;
    EXPECT_EQ(
        run_tool("seal-eval",
                 words("--quiet --checkpoint run/student.pt --json " + json + " " + args), &out),
        0)
        << out;
    return nlohmann::json::parse(std::ifstream(json));
  }

  static inline fs::path dir_;
};

TEST_F(DairTools, CheckNamesPairsTheTimestampsContradictAndFramesGoingBackwards) {
  std::string out;
  ASSERT_EQ(run_tool("seal-gen", words("--check dair"), &out), 0) << out;
  const fs::path bad = dir_ / "dair_bad";
  dair::write_folder(bad);
  dair::set_pair(bad, dair::vehicle_id(0, 3), dair::infra_id(0, 20));
  dair::set_vehicle_timestamp(bad, dair::vehicle_id(0, 9), dair::vehicle_us(0, 6));
  EXPECT_EQ(run_tool("seal-gen", {"--check", bad.string()}, &out), 1) << out;
  EXPECT_NE(out.find("vehicle frame " + dair::vehicle_id(0, 3) + ", infrastructure frame " +
                     dair::infra_id(0, 20)),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("vehicle frame " + dair::vehicle_id(0, 9) + " (sequence 0010)"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("before frame " + dair::vehicle_id(0, 8) + "'s"), std::string::npos) << out;
  fs::remove_all(bad);
}

// --split FILE:NAME evaluates only that split's sequences; a name the file lacks or a value
// without a name is refused.
TEST_F(DairTools, SealEvalOnAnOfficialSplit) {
  EXPECT_EQ(eval("--data dair", "all.json")["overall"]["frames"], 24);
  EXPECT_EQ(eval("--data dair --split split.json:val", "val.json")["overall"]["frames"], 12);
  std::string out;
  EXPECT_EQ(
      run_tool("seal-eval",
               words("--quiet --checkpoint run/student.pt --data dair --split split.json:tset"),
               &out),
      1);
  EXPECT_NE(out.find("batch_split.tset: no such split"), std::string::npos) << out;
  EXPECT_EQ(
      run_tool("seal-eval",
               words("--quiet --checkpoint run/student.pt --data dair --split split.json"), &out),
      2);
  EXPECT_NE(out.find("--split"), std::string::npos) << out;
}

TEST_F(DairTools, SealTrainOnAnOfficialSplit) {
  std::string out;
  ASSERT_EQ(
      run_tool("seal-train",
               words("--quiet --config tiny.yaml --set out_dir=run_split --split split.json:train "
                     "--val-split split.json:val"),
               &out),
      0)
      << out;
  EXPECT_NE(out.find("12 training samples"), std::string::npos) << out;
  EXPECT_NE(out.find(", 12 validation"), std::string::npos) << out;
}

// Defect: frames the model could not plan were still scored for the constant-velocity table
// ("same frames"). Two frames with an acceleration the planner refuses (a pose 20 m off makes
// their finite differences absurd): both tables count the same frames.
TEST_F(DairTools, SealEvalScoresTheBaselineOnTheFramesTheModelPlanned) {
  const fs::path jumpy = dir_ / "dair_jumpy";
  dair::write_folder(jumpy);
  {
    const std::string id = dair::vehicle_id(1, 3);
    const fs::path p = jumpy / "vehicle-side" / "calib" / "novatel_to_world" / (id + ".json");
    nlohmann::json j = nlohmann::json::parse(std::ifstream(p));
    j["translation"][0][0] = j["translation"][0][0].get<double>() + 20.0;
    std::ofstream(p, std::ios::trunc) << j.dump();
  }
  const auto r = eval("--data dair_jumpy", "jumpy.json");
  EXPECT_GT(r["model"]["plan_failures"].get<int>(), 0);
  EXPECT_EQ(r["overall"]["frames"], r["baselines"]["constant_velocity"]["overall"]["frames"]);
  EXPECT_EQ(r["overall"]["frames"].get<int>() + r["model"]["plan_failures"].get<int>(), 24);
  fs::remove_all(jumpy);
}

// Defect: a number out of double range (1e999) stopped seal-gen --check with a bare
// nlohmann exception naming no file, and without its summary. Now the file, the JSON pointer
// and the line are named, and the summary counts it.
TEST_F(DairTools, CheckNamesANumberOutOfRangeAndPrintsItsSummary) {
  const fs::path bad = dir_ / "dair_overflow";
  dair::write_folder(bad);
  const fs::path label =
      bad / "vehicle-side" / "label" / "camera" / (dair::vehicle_id(0, 2) + ".json");
  std::ofstream(label, std::ios::trunc)
      << "[{\"type\": \"Car\", \"3d_dimensions\": {\"h\": 1, \"w\": 1, \"l\": 1},\n"
         " \"3d_location\": {\"x\": 1e999, \"y\": 0, \"z\": 0}, \"rotation\": 0}]";
  std::string out;
  EXPECT_EQ(run_tool("seal-gen", {"--check", bad.string()}, &out), 1) << out;
  EXPECT_NE(out.find("ERROR " + label.string() + ": /0/3d_location/x: malformed JSON at line 2"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("number overflow parsing '1e999'"), std::string::npos) << out;
  EXPECT_NE(out.find("vehicle frames 124, infrastructure frames 124"), std::string::npos) << out;
  EXPECT_NE(out.find("FAILED: 1 errors"), std::string::npos) << out;
  fs::remove_all(bad);
}

// Defect: frames whose image did not decode were dropped without a word or a count. Seven
// frames, one per way an image path can fail: each is counted under its reason in the JSON
// (dropped_frames), named in the warning, and none hangs (/dev/zero, a symlink loop).
TEST_F(DairTools, SealEvalCountsFramesWhoseImageFailsByReason) {
  const fs::path broken = dir_ / "dair_broken";
  dair::write_folder(broken);
  const fs::path images = broken / "vehicle-side" / "image";
  auto image = [&](int i) { return images / (dair::vehicle_id(0, i) + ".jpg"); };
  auto write = [](const fs::path& p, const std::vector<std::uint8_t>& b) {
    std::ofstream(p, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  };
  auto jpeg = [](int w, int h) {
    seal::scenarios::RgbImage im{
        w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 3, 90)};
    return seal::scenarios::encode_jpeg(im, 90);
  };
  write(image(0), {});  // empty_file
  auto cut = jpeg(64, 36);
  cut.resize(cut.size() / 2);
  write(image(1), cut);  // truncated
  fs::remove(image(2));  // missing
  fs::remove(image(3));
  fs::create_symlink(image(3), image(3));  // unreadable (symlink loop)
  {                                        // not_a_regular_file
    const fs::path p = broken / "vehicle-side" / "data_info.json";
    nlohmann::json j = nlohmann::json::parse(std::ifstream(p));
    for (auto& e : j)
      if (e["frame_id"] == dair::vehicle_id(0, 4)) e["image_path"] = "/dev/zero";
    std::ofstream(p, std::ios::trunc) << j.dump();
  }
  auto huge = jpeg(64, 36);  // dimensions_over_cap
  std::size_t sof = 2;
  while (!(huge[sof] == 0xFF && huge[sof + 1] == 0xC0))
    sof += 2 + ((huge[sof + 2] << 8) | huge[sof + 3]);
  for (std::size_t k : {sof + 5, sof + 7}) {
    huge[k] = 0xFF;  // 65500 = 0xFFDC
    huge[k + 1] = 0xDC;
  }
  write(image(5), huge);
  write(image(6), jpeg(128, 72));  // size_mismatch (intrinsic 64x36)
  std::string out;
  ASSERT_EQ(
      run_tool("seal-eval",
               words("--checkpoint run/student.pt --json broken.json --data " + broken.string()),
               &out),
      0)
      << out;
  const auto r = nlohmann::json::parse(std::ifstream("broken.json"));
  const auto& d = r["dropped_frames"];
  EXPECT_EQ(d["total"], 7) << d.dump();
  for (const char* reason : {"empty_file", "truncated", "missing", "unreadable",
                             "not_a_regular_file", "dimensions_over_cap", "size_mismatch"})
    EXPECT_EQ(d["by_reason"].value(reason, 0), 1) << reason << ": " << d.dump();
  EXPECT_EQ(d["examples"].size(), 5u);
  EXPECT_EQ(r["overall"]["frames"], 24 - 7);
  EXPECT_NE(out.find("warning: 7 of 24 frames dropped"), std::string::npos) << out;
  EXPECT_NE(out.find(image(0).string()), std::string::npos) << out;
  EXPECT_NE(out.find("7 frames dropped before planning"), std::string::npos) << out;
  EXPECT_EQ(eval("--data dair", "clean.json")["dropped_frames"]["total"], 0);
  fs::remove_all(broken);
}

}  // namespace
